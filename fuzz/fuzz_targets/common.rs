//! What the HTTP targets share: the production router over a state with a small step bound
//! (so that an iteration stays short), driven on a current-thread runtime, and the
//! properties every answer must have.

use std::sync::OnceLock;

use accel_profiles::catalogue::Catalogue;
use accel_profiles::http::{app, AppState, Settings};
use axum::body::Body;
use axum::http::Request;
use http_body_util::BodyExt;
use tower::ServiceExt;

pub fn state() -> &'static AppState {
    static STATE: OnceLock<AppState> = OnceLock::new();
    STATE.get_or_init(|| {
        AppState::new(
            Catalogue::builtin(),
            Settings {
                max_steps: 5_000,
                cache_bytes: 0,
                ..Settings::default()
            },
        )
    })
}

/// The router, built once (building it renders the OpenAPI document).
fn router() -> &'static axum::Router {
    static APP: OnceLock<axum::Router> = OnceLock::new();
    APP.get_or_init(|| app(state().clone()))
}

fn runtime() -> &'static tokio::runtime::Runtime {
    static RT: OnceLock<tokio::runtime::Runtime> = OnceLock::new();
    RT.get_or_init(|| {
        tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .max_blocking_threads(1)
            .enable_all()
            .build()
            .unwrap()
    })
}

/// Sends `req` through the router; panics (a finding) if the answer is a 5xx, an error
/// that is not problem+json, or a JSON answer that does not parse or holds a NaN stand-in.
pub fn check(req: Request<Body>) {
    let (status, ctype, body) = runtime().block_on(async {
        let res = router().clone().oneshot(req).await.unwrap();
        let status = res.status();
        let ctype = res
            .headers()
            .get("content-type")
            .map(|v| v.to_str().unwrap().to_owned())
            .unwrap_or_default();
        let body = res.into_body().collect().await.unwrap().to_bytes();
        (status, ctype, body)
    });
    assert!(
        !status.is_server_error(),
        "{status}: {}",
        String::from_utf8_lossy(&body)
    );
    if status.is_client_error() {
        assert_eq!(ctype, "application/problem+json", "{status}");
    }
    if ctype == "application/x-ndjson" {
        // A batch: one answer line per item, each with its own status and body.
        for line in body.split(|&b| b == b'\n').filter(|l| !l.is_empty()) {
            let v: serde_json::Value = serde_json::from_slice(line).expect("a line is JSON");
            let status = v["status"].as_u64().expect("a line has a status");
            assert!((200..500).contains(&status), "{v}");
            if status >= 400 {
                assert!(
                    v["body"]["type"].is_string(),
                    "a refused item's body is a problem: {v}"
                );
            } else if v["body"].is_object() {
                no_nan(&v["body"]);
            }
        }
        return;
    }
    if ctype.contains("json") {
        let v: serde_json::Value = serde_json::from_slice(&body).expect("the answer is JSON");
        if status.is_success() {
            no_nan(&v);
        }
    }
}

/// A JSON answer never carries NaN (serde writes it as null) where a number belongs: the
/// only nulls of the API are documented absences, never inside a trajectory's numbers.
fn no_nan(v: &serde_json::Value) {
    for col in ["t_s", "x_m", "speed_kmh", "tractive_force_n"] {
        if let Some(values) = v.get(col).and_then(|c| c.as_array()) {
            assert!(
                values
                    .iter()
                    .all(|x| x.as_f64().is_some_and(f64::is_finite)),
                "{col}"
            );
        }
    }
}
