//! Checks that read the metrics, in a test binary of their own (the recorder is global: no
//! other test may count in it; each test here reads counters the other does not touch): a
//! request whose client went away stops its run (model/cancel.rs); identical misses at once
//! compute once (single flight, http/cache.rs); `Cache-Control: no-store` answers are not kept
//! and short runs are computed inline.

use accel_profiles::catalogue::Catalogue;
use accel_profiles::http::{app, AppState, Settings};
use axum::body::Body;
use axum::http::{header, Request};
use serde_json::json;
use tower::ServiceExt;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_request_whose_client_went_away_stops_its_run() {
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            max_steps: 10_000_000,
            ..Settings::default()
        },
    );
    // 9 999 000 steps (some 120 ms): longer than the 50 ms the client waits before it
    // goes away. The summary view keeps no columns, so the run holds no memory meanwhile.
    let long = json!({"vehicle": {"id": "geo-metro-1996", "mass_kg": 1001},
        "simulation": {"dt_s": 0.001, "until": {"time_s": 9999}}});
    let req = Request::post("/v1/trajectories?view=summary")
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(long.to_string()))
        .unwrap();
    let gone = tokio::time::timeout(
        std::time::Duration::from_millis(50),
        app(state.clone()).oneshot(req),
    )
    .await;
    assert!(gone.is_err(), "the run answered within 50 ms");
    // The run notices at its next check and stops (counted); without cancellation it would
    // run to its end and answer 200, never counted.
    let stopped = |text: &str| text.contains("computations_stopped_total 1");
    for _ in 0..200 {
        if stopped(&state.metrics.render()) {
            break;
        }
        tokio::time::sleep(std::time::Duration::from_millis(50)).await;
    }
    let text = state.metrics.render();
    assert!(stopped(&text), "{text}");
    assert!(text.contains("computations_cancelled_total 1"), "{text}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn identical_misses_at_once_compute_once() {
    let state = AppState::new(Catalogue::builtin(), Settings::default());
    let router = app(state.clone());
    // 99 000 steps: long enough that the eight requests arrive while the first computes.
    let body = json!({"vehicle": {"id": "dodge-intrepid-1995", "mass_kg": 1999},
        "simulation": {"dt_s": 0.001, "until": {"time_s": 99}}})
    .to_string();
    let calls: Vec<_> = (0..8)
        .map(|_| {
            let r = router.clone();
            let b = body.clone();
            tokio::spawn(async move {
                let res = r
                    .oneshot(
                        Request::post("/v1/trajectories")
                            .header(header::CONTENT_TYPE, "application/json")
                            .body(Body::from(b))
                            .unwrap(),
                    )
                    .await
                    .unwrap();
                let status = res.status();
                let bytes = http_body_util::BodyExt::collect(res.into_body())
                    .await
                    .unwrap()
                    .to_bytes();
                (status, bytes)
            })
        })
        .collect();
    let mut bodies = Vec::new();
    for c in calls {
        let (status, bytes) = c.await.unwrap();
        assert_eq!(status, 200);
        bodies.push(bytes);
    }
    assert!(
        bodies.windows(2).all(|w| w[0] == w[1]),
        "every waiter gets the same answer"
    );
    let text = state.metrics.render();
    let joins: u64 = text
        .lines()
        .find_map(|l| l.strip_prefix("single_flight_joins_total "))
        .map_or(0, |v| v.parse().unwrap());
    assert!(joins >= 1, "{text}");
    // Counted under the route the router matched (the log and metrics run outside it).
    assert!(
        text.contains(
            r#"http_requests_total{route="/v1/trajectories",method="POST",status="200"} 8"#
        ),
        "{text}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn no_store_answers_are_computed_inline_and_not_kept() {
    let state = AppState::new(Catalogue::builtin(), Settings::default());
    let router = app(state.clone());
    let eq = json!({"vehicle": {"id": "saturn-sl-1995", "mass_kg": 1111}}).to_string();
    let send = |uri: &'static str, ctype: &'static str, body: String, no_store: bool| {
        let mut req = Request::post(uri).header(header::CONTENT_TYPE, ctype);
        if no_store {
            req = req.header(header::CACHE_CONTROL, "max-age=0, No-Store");
        }
        router.clone().oneshot(req.body(Body::from(body)).unwrap())
    };
    // Twice with no-store: computed twice (the first answer was not kept), each inline (a
    // run of some 1 500 steps, under the 4 096 of one check).
    for _ in 0..2 {
        let res = send("/v1/equilibrium", "application/json", eq.clone(), true).await;
        assert_eq!(res.unwrap().status(), 200);
    }
    // A batch stores none of its items' answers either: these two are answered by the
    // endpoint's code directly (no cache, no router), counted on their own.
    let items = [1112, 1113]
        .map(|m| format!(r#"{{"url":"/v1/equilibrium","body":{{"vehicle":{{"id":"saturn-sl-1995","mass_kg":{m}}}}}}}"#))
        .join("\n");
    let res = send("/v1/batch", "application/x-ndjson", items, false)
        .await
        .unwrap();
    let lines = http_body_util::BodyExt::collect(res.into_body())
        .await
        .unwrap()
        .to_bytes();
    assert_eq!(
        String::from_utf8_lossy(&lines)
            .matches(r#""status":200"#)
            .count(),
        2
    );
    // Without it the answer is kept: the second request is a hit, not computed.
    for _ in 0..2 {
        let res = send(
            "/v1/equilibrium",
            "application/json",
            eq.replace("1111", "1114"),
            false,
        )
        .await;
        assert_eq!(res.unwrap().status(), 200);
    }
    let text = state.metrics.render();
    let counter = |name: &str| -> u64 {
        text.lines()
            .find_map(|l| l.strip_prefix(name)?.strip_prefix(' '))
            .map_or(0, |v| v.parse().unwrap())
    };
    assert_eq!(counter("cache_not_stored_total"), 2, "{text}");
    assert_eq!(counter("computations_inline_total"), 3, "{text}");
    assert_eq!(counter("batch_items_direct_total"), 2, "{text}");
}
