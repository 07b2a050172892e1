//! `/v1/batch` answers its calls of `POST /v1/equilibrium` and of a trajectory's summary view
//! with the endpoint's code but not through the router; here every kind of such call, good
//! and bad, against the endpoint itself: the same bytes on every line.

use crate::support::*;
use axum::http::StatusCode;
use serde_json::{json, Value};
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
        // The same vehicle named otherwise: its own name on its line.
        json!({"vehicle": {"id": "dodge-intrepid-1995", "name": "Our Intrepid"}}),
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

/// Calls of `POST /v1/trajectories` with summary views, of `POST /v1/trajectories/summary`,
/// good and bad queries, and the full view (routed).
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
        ("/v1/trajectories/summary", accord.clone()),
        (
            "/v1/trajectories/summary?speeds_kmh=50,100,300&decimals=2",
            accord.clone(),
        ),
        ("/v1/trajectories/summary?view=summary", accord.clone()),
        ("/v1/trajectories/summary?speeds_kmh=0", accord.clone()),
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
    assert_eq!(ok, 14 + 7, "{statuses:?}");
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
    // Answered directly: the 13 short equilibrium runs (the 14th, over 4 096 steps, on the
    // pool), the 3 good summary views and the 2 good calls of the summary operation; none of
    // the refused calls, not the full views.
    let after = direct_items(&get_from(&app, "/metrics").await);
    assert_eq!(after - before, 13 + 3 + 2);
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

/// An NDJSON line is read as the item at once when it can be (http/calls/lines.rs,
/// `parse_item`), and otherwise as every body is read (a tree first, the last of duplicate
/// members kept, arrays where objects belong refused, the field named): either way the item
/// of the second reading. Lines of each kind, each answer as the second reading gives it.
#[tokio::test]
async fn a_batch_line_is_read_as_the_document_it_is() {
    let metro = r#"{"vehicle":{"id":"geo-metro-1996"}}"#;
    let lines = [
        // An item written as an array of its fields (serde would take it).
        format!(r#"["x","POST","/v1/equilibrium",{metro}]"#),
        // Duplicate members: the last one counts, in the item and in its body.
        format!(r#"{{"id":"a","id":"b","url":"/v1/equilibrium","body":{metro}}}"#),
        r#"{"id":"c","url":"/v1/equilibrium","body":{"vehicle":{"id":"geo-metro-1996","id":"dodge-intrepid-1995"}}}"#.to_owned(),
        format!(r#"{{"id":"d","url":"/v1/equilibrium","body":{metro},"body":{{"vehicle":{{"id":"dodge-intrepid-1995"}}}}}}"#),
        // Arrays where objects belong, a misspelt member, a wrong type.
        format!(r#"{{"id":["a"],"url":"/v1/equilibrium","body":{metro}}}"#),
        format!(r#"{{"id":"e","url":"/v1/equilibrium","body":[{metro}]}}"#),
        format!(r#"{{"id":"f","url":"/v1/equilibrium","body":{metro},"bdoy":1}}"#),
        r#"{"id":7,"url":"/v1/equilibrium"}"#.to_owned(),
        // Padded with spaces; nulls for absent members (a POST without a body: 415).
        format!(r#"  {{"id":"g","url":"/v1/equilibrium","body":{metro}}}  "#),
        r#"{"id":"h","method":null,"url":"/v1/equilibrium","body":null}"#.to_owned(),
    ];
    let ndjson: String = lines.iter().map(|l| l.clone() + "\n").collect();
    let r = service()
        .oneshot(body_request("/v1/batch", "application/x-ndjson", ndjson))
        .await
        .unwrap();
    // Marked as streamed, through every layer: its connection sends each write at once.
    assert!(r
        .extensions()
        .get::<accel_profiles::http::responses::Streamed>()
        .is_some());
    let got = axum::body::to_bytes(r.into_body(), usize::MAX)
        .await
        .unwrap();
    let answers: Vec<Value> = String::from_utf8(got.to_vec())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // (id, status, the vehicle answered or the pointer refused)
    let expected = [
        ("1", 422, ""),
        ("b", 200, "geo-metro-1996"),
        ("c", 200, "dodge-intrepid-1995"),
        ("d", 200, "dodge-intrepid-1995"),
        ("5", 422, "/id"),
        ("6", 422, "/body"),
        ("7", 422, "/bdoy"),
        ("8", 422, "/id"),
        ("g", 200, "geo-metro-1996"),
        ("h", 415, ""),
    ];
    assert_eq!(answers.len(), expected.len());
    for (a, (id, status, what)) in answers.iter().zip(expected) {
        assert_eq!(
            (a["id"].as_str(), a["status"].as_u64()),
            (Some(id), Some(status)),
            "{a}"
        );
        let b = &a["body"];
        match status {
            200 => assert_eq!(b["vehicle"]["id"], what, "{a}"),
            422 => assert_eq!(b["errors"][0]["pointer"], what, "{a}"),
            _ => assert_eq!(b["status"], status, "{a}"),
        }
    }
}
