//! `/v1/batch` answers its calls of `POST /v1/equilibrium` and of a trajectory's summary view
//! with the endpoint's code but not through the router; here every kind of such call, good
//! and bad, against the endpoint itself: the same bytes on every line.

mod support;

use axum::http::StatusCode;
use serde_json::{json, Value};
use support::*;
use tower::ServiceExt;

/// Calls of every kind: catalogue vehicles with overrides, published specs under both
/// physics, grades, surfaces, criteria, smoothing, a rolling start; and those the endpoint
/// refuses (a typo, a value out of range, an unknown vehicle, a grade it cannot climb, an
/// array for an object, a body over the limit) or runs on the pool (over 4 096 steps).
fn bodies() -> Vec<Value> {
    let specs = json!({"power_kw": 74, "empty_mass_kg": 1225, "body": "hatchback",
        "width_m": 1.76, "height_m": 1.51, "driven_wheels": "front"});
    let mut all = vec![
        json!({"vehicle": {"id": "dodge-intrepid-1995"}}),
        json!({"vehicle": {"id": "geo-metro-1996", "mass_kg": 900}}),
        json!({"vehicle": {"id": "ford-windstar-1998"}, "road": {"grade": {"kind": "constant", "grade_percent": 6}}}),
        json!({"vehicle": {"id": "dodge-intrepid-1995"}, "road": {"altitude_coefficient": 0.95, "surface": "wet"}}),
        json!({"vehicle": {"id": "dodge-intrepid-1995"}, "simulation": {"until": {"equilibrium": {"within_kmh": 1.0}}}}),
        json!({"vehicle": {"id": "honda-accord-1998"}, "simulation": {"initial_speed_kmh": 50, "until": {"equilibrium": {"fraction": 0.98}}}}),
        json!({"vehicle": {"id": "saturn-sl-1995"}, "driver": {"acceleration_factor": 0.8, "smoothing_alpha": 0.08}}),
        json!({"vehicle": {"specs": specs}}),
        json!({"vehicle": {"specs": specs, "physics": {"variant": "extended"}}}),
        // Refused, each with its own problem.
        json!({"vehicle": {"id": "dodge-intrepid-1995"}, "raod": {}}),
        json!({"vehicle": {"id": "geo-metro-1996", "mass_kg": -1}}),
        json!({"vehicle": {"id": "no-such-car"}}),
        json!({"vehicle": {"id": "dodge-intrepid-1995"}, "road": {"grade": {"kind": "constant", "grade_percent": 40}}}),
        json!({"vehicle": [{"id": "dodge-intrepid-1995"}]}),
        json!({"vehicle": {"id": "dodge-intrepid-1995", "name": "x".repeat(70_000)}}),
        // Over 4 096 steps: the pool's.
        json!({"vehicle": {"id": "dodge-intrepid-1995"}, "simulation": {"dt_s": 0.01}}),
    ];
    for m in [1000.0, 1333.3, 2500.0] {
        all.push(json!({"vehicle": {"id": "chevrolet-blazer-1995", "mass_kg": m}}));
    }
    all
}

fn direct_items(metrics: &str) -> u64 {
    metrics
        .lines()
        .find_map(|l| l.strip_prefix("batch_items_direct_total "))
        .map_or(0, |v| v.trim().parse().unwrap())
}

/// Calls of `POST /v1/trajectories` with summary views, good and bad queries, and the
/// full view (routed).
fn trajectory_calls() -> Vec<(&'static str, Value)> {
    let accord = json!({"vehicle": {"id": "honda-accord-1998"}});
    vec![
        ("/v1/trajectories?view=summary", accord.clone()),
        (
            "/v1/trajectories?view=summary&speeds_kmh=50,100,300",
            json!({"vehicle": {"id": "bmw-740i-1995"}, "road": {"grade": {"kind": "smart_road"}}}),
        ),
        (
            "/v1/trajectories?decimals=3&view=summary&speeds_kmh=60",
            accord.clone(),
        ),
        (
            "/v1/trajectories?view=summary&speeds_kmh=500",
            accord.clone(),
        ),
        ("/v1/trajectories?view=summary&decimals=13", accord.clone()),
        ("/v1/trajectories?view=summary&colour=red", accord.clone()),
        (
            "/v1/trajectories?view=summary",
            json!({"vehicle": {"id": "honda-accord-1998", "mass_kg": "heavy"}}),
        ),
        (
            "/v1/trajectories?view=full",
            json!({"vehicle": {"id": "geo-metro-1996"}, "simulation": {"until": {"time_s": 3}}}),
        ),
        (
            "/v1/trajectories",
            json!({"vehicle": {"id": "geo-metro-1996"}, "simulation": {"until": {"time_s": 2}}}),
        ),
    ]
}

#[tokio::test]
async fn direct_calls_in_a_batch_are_the_endpoints_answers_byte_for_byte() {
    let mut calls: Vec<(&str, Value)> = bodies()
        .into_iter()
        .map(|b| ("/v1/equilibrium", b))
        .collect();
    calls.extend(trajectory_calls());
    let mut expected = String::new();
    let mut statuses = Vec::new();
    for (i, (url, b)) in calls.iter().enumerate() {
        let r = post(url, b).await;
        statuses.push(r.status);
        let mut body = String::from_utf8(r.body).unwrap();
        if b["vehicle"].is_array() {
            // Refused as an item already (the batch reads each item whole): the same problem,
            // its pointer from the item's root.
            body = body.replace("\"/vehicle", "\"/body/vehicle");
        }
        expected += &format!(
            "{{\"id\":\"{}\",\"status\":{},\"body\":{body}}}\n",
            i + 1,
            r.status.as_u16()
        );
    }
    // Answers and refusals both (the body over the test service's 64 KiB is 413).
    let ok = statuses.iter().filter(|s| **s == StatusCode::OK).count();
    assert_eq!(ok, 13 + 5, "{statuses:?}");
    assert!(statuses.contains(&StatusCode::PAYLOAD_TOO_LARGE));
    assert!(statuses.contains(&StatusCode::UNPROCESSABLE_ENTITY));
    assert!(statuses.contains(&StatusCode::NOT_FOUND));

    let app = service();
    let before = direct_items(&get_from(&app, "/metrics").await);
    let ndjson: String = calls
        .iter()
        .map(|(url, b)| json!({"url": url, "body": b}).to_string() + "\n")
        .collect();
    let r = app
        .clone()
        .oneshot(body_request("/v1/batch", "application/x-ndjson", ndjson))
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let got = axum::body::to_bytes(r.into_body(), usize::MAX)
        .await
        .unwrap();
    assert_eq!(String::from_utf8(got.to_vec()).unwrap(), expected);
    // Answered directly: the 12 short equilibrium runs (the 13th, over 4 096 steps, on the
    // pool) and the 3 good summary views; none of the refused calls, not the full views.
    let after = direct_items(&get_from(&app, "/metrics").await);
    assert_eq!(after - before, 12 + 3);
}

async fn get_from(app: &axum::Router, uri: &str) -> String {
    let r = app
        .clone()
        .oneshot(
            axum::http::Request::get(uri)
                .body(axum::body::Body::empty())
                .unwrap(),
        )
        .await
        .unwrap();
    String::from_utf8(
        axum::body::to_bytes(r.into_body(), usize::MAX)
            .await
            .unwrap()
            .to_vec(),
    )
    .unwrap()
}

/// A batch does not count the bytes of a short line's body before answering it directly
/// (http/endpoints/batch.rs, `Direct::of`): written compactly, as the router would be sent
/// it, a parsed body takes at most 24 bytes for each byte of its text. The worst tokens are
/// numbers written short that read as floats (`1e15` is written `1000000000000000.0`).
#[test]
fn a_body_written_compactly_takes_at_most_24_bytes_per_byte_read() {
    for text in [
        "1e15",
        "-0",
        "0e0",
        "1E1",
        "-1e-7",
        "5e-324",
        "-2.2250738585072014e-308",
        "123456789012345678901234567890",
        "{\"a\" : [ 1e15 , -0, 9e15 ] }",
        "\"\\u00e9\\/\\ud83d\\ude00\"",
    ] {
        let v: serde_json::Value = serde_json::from_str(text).unwrap();
        let out = serde_json::to_string(&v).unwrap();
        assert!(out.len() <= 24 * text.len(), "{text} → {out}");
    }
    // The longest a number is written: 24 bytes.
    let longest = serde_json::to_string(&-2.225_073_858_507_201_4e-308_f64).unwrap();
    assert_eq!(longest.len(), 24, "{longest}");
    assert_eq!(
        serde_json::to_string(&1e15_f64).unwrap(),
        "1000000000000000.0"
    );
}
