//! The limits through `app()`: load shedding, the request and body timeouts, bodies over the
//! limit, request ids.

use crate::support::*;
use accel_profiles::catalogue::Catalogue;
use accel_profiles::http::{app, AppState, Settings};
use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use http_body_util::BodyExt;
use serde_json::{json, Value};
use tower::ServiceExt;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn overload_sheds_with_retry_after() {
    // A concurrency limit of 1 and a long request holding it: the next one is refused at
    // once with 503 and Retry-After instead of queueing.
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            concurrency_limit: 1,
            max_steps: 1_000_000,
            // The long request must end 200, not by the request timeout, on a slow machine
            // with an unoptimised build (its 999 000 rows of JSON take seconds there).
            request_timeout: std::time::Duration::from_secs(300),
            ..Settings::default()
        },
    );
    let svc = app(state);
    // 999 000 steps: some 200 ms, far beyond the 40 ms after which the second one comes.
    let slow = json!({"vehicle": {"id": "geo-metro-1996"}, "simulation": {"dt_s": 0.001, "until": {"time_s": 999}}}).to_string();
    let first = {
        let svc = svc.clone();
        tokio::spawn(async move {
            svc.oneshot(
                Request::post("/v1/trajectories")
                    .header(header::CONTENT_TYPE, "application/json")
                    .body(Body::from(slow))
                    .unwrap(),
            )
            .await
            .unwrap()
        })
    };
    tokio::time::sleep(std::time::Duration::from_millis(40)).await;
    let second = svc
        .oneshot(Request::get("/healthz").body(Body::empty()).unwrap())
        .await
        .unwrap();
    assert_eq!(second.status(), StatusCode::SERVICE_UNAVAILABLE);
    assert_eq!(second.headers()[header::RETRY_AFTER], "1");
    assert_eq!(
        second.headers()[header::CONTENT_TYPE],
        "application/problem+json"
    );
    assert_eq!(first.await.unwrap().status(), StatusCode::OK);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_request_over_the_timeout_is_answered_503() {
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            request_timeout: std::time::Duration::from_millis(5),
            ..Settings::default()
        },
    );
    let slow = json!({"vehicle": {"id": "geo-metro-1996"}, "simulation": {"dt_s": 0.001, "until": {"time_s": 99}}}).to_string();
    let res = app(state)
        .oneshot(
            Request::post("/v1/trajectories")
                .header(header::CONTENT_TYPE, "application/json")
                .body(Body::from(slow))
                .unwrap(),
        )
        .await
        .unwrap();
    assert_eq!(res.status(), StatusCode::SERVICE_UNAVAILABLE);
    assert_eq!(
        res.headers()[header::CONTENT_TYPE],
        "application/problem+json"
    );
    let body: Value =
        serde_json::from_slice(&res.into_body().collect().await.unwrap().to_bytes()).unwrap();
    assert_eq!(body["type"], "/problems/timeout");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_body_that_does_not_arrive_in_time_is_answered_408_and_closed() {
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            body_timeout: std::time::Duration::from_millis(100),
            ..Settings::default()
        },
    );
    // Two bytes, then nothing: a client trickling its body.
    let trickle = tokio_stream::StreamExt::chain(
        tokio_stream::iter([Ok::<_, std::io::Error>(bytes::Bytes::from_static(b"{ "))]),
        tokio_stream::pending(),
    );
    let res = app(state)
        .oneshot(
            Request::post("/v1/equilibrium")
                .header(header::CONTENT_TYPE, "application/json")
                .body(Body::from_stream(trickle))
                .unwrap(),
        )
        .await
        .unwrap();
    assert_eq!(res.status(), StatusCode::REQUEST_TIMEOUT);
    assert_eq!(res.headers()[header::CONNECTION], "close");
    let body: Value =
        serde_json::from_slice(&res.into_body().collect().await.unwrap().to_bytes()).unwrap();
    assert_eq!(body["type"], "/problems/body-timeout");
    assert!(body["detail"].as_str().unwrap().contains("100 ms"));
}

#[tokio::test]
async fn an_oversized_body_is_drained_so_the_connection_can_stay() {
    // Declared over the limit and all of it sent: read and dropped, then 413 without a close.
    let body = "x".repeat(200 * 1024);
    let r = send(body_request("/v1/trajectories", "application/json", body)).await;
    r.problem(413, "payload-too-large");
    assert!(!r.headers.contains_key(header::CONNECTION));
    // A client waiting for 100-continue has sent nothing: refused at once, and closed.
    let r = send(
        Request::post("/v1/trajectories")
            .header(header::CONTENT_TYPE, "application/json")
            .header(header::EXPECT, "100-continue")
            .header(header::CONTENT_LENGTH, "200000")
            .body(Body::from_stream(tokio_stream::pending::<
                Result<bytes::Bytes, std::io::Error>,
            >()))
            .unwrap(),
    )
    .await;
    r.problem(413, "payload-too-large");
    assert_eq!(r.headers[header::CONNECTION], "close");
}

#[tokio::test]
async fn client_request_ids_are_echoed_only_when_safe() {
    for (id, kept) in [
        ("abc-123", true),
        (
            "00-4bf92f3577b34da6a3ce929d0e0e4736-00f067aa0ba902b7-01",
            true,
        ),
        ("has space", false),
        ("quote\"", false),
        (&*"x".repeat(129), false),
    ] {
        let r = send(
            Request::get("/healthz")
                .header("x-request-id", id)
                .body(Body::empty())
                .unwrap(),
        )
        .await;
        let got = r.headers["x-request-id"].to_str().unwrap();
        if kept {
            assert_eq!(got, id);
        } else {
            assert!(got != id && got.len() == 36, "{id:?} -> {got}");
        }
    }
}
