//! The headers a security review expects: every answer `nosniff` and a Referrer-Policy; every
//! HTML page a Content-Security-Policy allowing only the service's own scripts and styles,
//! `frame-ancestors` as configured (`--frame-ancestors`).

use crate::support::*;
use accel_profiles::catalogue::Catalogue;
use accel_profiles::http::{app, AppState, Settings};
use axum::body::Body;
use axum::http::Request;
use tower::ServiceExt;

fn csp(r: &Reply) -> Option<String> {
    r.headers
        .get("content-security-policy")
        .map(|v| v.to_str().unwrap().to_owned())
}

#[tokio::test]
async fn every_answer_says_nosniff_and_no_referrer_and_pages_carry_their_policy() {
    for uri in [
        "/",
        "/docs/",
        "/v1/vehicles",
        "/openapi.json",
        "/static/app.js",
        "/nope",
    ] {
        let r = get(uri).await;
        assert_eq!(r.headers["x-content-type-options"], "nosniff", "{uri}");
        assert_eq!(r.headers["referrer-policy"], "no-referrer", "{uri}");
        let page = r.content_type.starts_with("text/html");
        assert_eq!(csp(&r).is_some(), page, "{uri}: {}", r.content_type);
    }
    let policy = csp(&get("/").await).unwrap();
    for directive in [
        "default-src 'none'",
        "script-src 'self'",
        "style-src 'self' 'sha256-RL3ie0nH+Lzz2YNqQN83mnU0J1ot4QL7b99vMdIX99w='",
        "frame-ancestors 'none'",
    ] {
        assert!(policy.split("; ").any(|d| d == directive), "{policy}");
    }
    assert!(!policy.contains("unsafe"), "{policy}");
    assert!(!policy.contains("'nonce"), "{policy}");
    // A refusal too.
    let r = post("/v1/equilibrium", &serde_json::json!({})).await;
    assert_eq!(r.headers["x-content-type-options"], "nosniff");
}

#[tokio::test]
async fn the_frame_ancestors_are_the_configured_ones() {
    let service = app(AppState::new(
        Catalogue::builtin(),
        Settings {
            frame_ancestors: "'self' https://planner.example".into(),
            ..Settings::default()
        },
    ));
    let r = service
        .oneshot(Request::get("/").body(Body::empty()).unwrap())
        .await
        .unwrap();
    let policy = r.headers()["content-security-policy"].to_str().unwrap();
    assert!(
        policy.ends_with("frame-ancestors 'self' https://planner.example"),
        "{policy}"
    );
}

#[test]
fn only_a_plain_source_list_is_taken() {
    use accel_profiles::http::guard::is_frame_ancestors;
    for good in [
        "'none'",
        "'self'",
        "'self' https://planner.example",
        "*.example.org:8443",
    ] {
        assert!(is_frame_ancestors(good), "{good}");
    }
    for bad in [
        "",
        "'none' 'self'",
        "'unsafe-inline'",
        "https://a.example; script-src *",
        "a\nb",
        "a,b",
    ] {
        assert!(!is_frame_ancestors(bad), "{bad:?}");
    }
}
