//! Every error class through `app()` as problem+json naming the field and the rule (the
//! limits on load, time and request ids are in `limits.rs`).

use crate::support::*;
use axum::body::Body;
use axum::http::{header, Request};
use serde_json::{json, Value};

/// One error case: the request, and the status, problem type and pointers it must give.
struct ErrorCase {
    name: &'static str,
    request: Request<Body>,
    status: u16,
    type_: &'static str,
    /// The pointers of `errors`, in order; `None` where the case checks no pointers.
    pointers: Option<Vec<&'static str>>,
    /// A text the `detail` must contain.
    detail_has: &'static str,
}

/// A case with a request, checking the pointers.
fn with(
    name: &'static str,
    request: Request<Body>,
    status: u16,
    type_: &'static str,
    pointers: &[&'static str],
) -> ErrorCase {
    ErrorCase {
        name,
        request,
        status,
        type_,
        pointers: Some(pointers.to_vec()),
        detail_has: "",
    }
}

/// A POST of a JSON body.
fn post_case(
    name: &'static str,
    uri: &str,
    body: Value,
    status: u16,
    type_: &'static str,
    pointers: &[&'static str],
) -> ErrorCase {
    with(
        name,
        body_request(uri, "application/json", body.to_string()),
        status,
        type_,
        pointers,
    )
}

/// A GET.
fn get_case(
    name: &'static str,
    uri: &str,
    status: u16,
    type_: &'static str,
    pointers: &[&'static str],
) -> ErrorCase {
    with(
        name,
        Request::get(uri).body(Body::empty()).unwrap(),
        status,
        type_,
        pointers,
    )
}

#[tokio::test]
async fn every_error_class_is_problem_json() {
    let intrepid = "dodge-intrepid-1995";
    let big = format!("{{\"vehicle\":{{\"id\":\"{}\"}}}}", "x".repeat(100_000));
    let cases = vec![
        with(
            "malformed JSON",
            body_request(
                "/v1/trajectories",
                "application/json",
                "{\"vehicle\":".into(),
            ),
            400,
            "malformed-json",
            &[],
        ),
        post_case(
            "wrong type",
            "/v1/trajectories",
            json!({"vehicle": {"id": intrepid, "mass_kg": "heavy"}}),
            422,
            "invalid-input",
            &["/vehicle/mass_kg"],
        ),
        ErrorCase {
            pointers: None,
            detail_has: "vehicle",
            ..post_case(
                "missing field",
                "/v1/trajectories",
                json!({"road": {}}),
                422,
                "invalid-input",
                &[],
            )
        },
        post_case(
            "unknown field (a typo is not ignored)",
            "/v1/trajectories",
            json!({"vehicle": {"id": intrepid, "mass_kgs": 2000}}),
            422,
            "invalid-input",
            &["/vehicle/mass_kgs"],
        ),
        post_case(
            "unknown field in a tagged enum",
            "/v1/trajectories",
            json!({"vehicle": {"id": intrepid}, "road": {"grade": {"kind": "constant", "grade_percent": 1, "extra": 1}}}),
            422,
            "invalid-input",
            &["/road/grade/extra"],
        ),
        post_case(
            "a struct written as an array",
            "/v1/equilibrium",
            json!({"vehicle": {"id": intrepid}, "driver": [null, null]}),
            422,
            "invalid-input",
            &["/driver"],
        ),
        post_case(
            "stations written as arrays",
            "/v1/trajectories",
            json!({"vehicle": {"id": intrepid}, "road": {"grade": {"kind": "stations", "stations": [[0, 600], [100, 605]]}}}),
            422,
            "invalid-input",
            &["/road/grade/stations/0"],
        ),
        post_case(
            "several fields out of range at once",
            "/v1/trajectories",
            json!({"vehicle": {"id": intrepid, "efficiency": 1.5}, "driver": {"acceleration_factor": 0}, "simulation": {"dt_s": 5}}),
            422,
            "invalid-input",
            &[
                "/vehicle/efficiency",
                "/driver/acceleration_factor",
                "/simulation/dt_s",
            ],
        ),
        post_case(
            "stations not increasing",
            "/v1/trajectories",
            json!({"vehicle": {"id": intrepid}, "road": {"grade": {"kind": "stations", "stations": [{"distance_m": 0, "elevation_m": 0}, {"distance_m": 0, "elevation_m": 1}]}}}),
            422,
            "invalid-input",
            &["/road/grade/stations/1/distance_m"],
        ),
        post_case(
            "unknown vehicle",
            "/v1/trajectories",
            json!({"vehicle": {"id": "batmobile"}}),
            404,
            "unknown-vehicle",
            &[],
        ),
        get_case("unknown route", "/v2/nothing", 404, "not-found", &[]),
        with(
            "wrong method",
            Request::delete("/v1/vehicles").body(Body::empty()).unwrap(),
            405,
            "method-not-allowed",
            &[],
        ),
        with(
            "oversized body",
            body_request("/v1/trajectories", "application/json", big),
            413,
            "payload-too-large",
            &[],
        ),
        with(
            "oversized body without a length (chunked), read to the limit",
            Request::post("/v1/trajectories")
                .header(header::CONTENT_TYPE, "application/json")
                .body(Body::from_stream(futures_chunks(40, 4096)))
                .unwrap(),
            413,
            "payload-too-large",
            &[],
        ),
        post_case(
            "a control character in a SUMO attribute (XML cannot carry it)",
            "/v1/sumo/vtype",
            json!({"vehicle": {"id": intrepid}, "attributes": {"note": "a\u{1}b"}}),
            422,
            "invalid-input",
            &["/attributes/note"],
        ),
        post_case(
            "platoon: a parameter of the other car-following rule",
            "/v1/platoons",
            json!({"leader": {"kind": "stopped"}, "followers": [{"vehicle": {"id": intrepid}, "car_following": {"capacity_veh_per_h": 2000}}], "duration_s": 10}),
            422,
            "invalid-input",
            &["/followers/0/car_following/capacity_veh_per_h"],
        ),
        post_case(
            "platoon: a follower's vehicle out of range",
            "/v1/platoons",
            json!({"leader": {"kind": "stopped"}, "followers": [{"vehicle": {"id": intrepid}}, {"vehicle": {"id": intrepid, "mass_kg": -1}}], "duration_s": 10}),
            422,
            "invalid-input",
            &["/followers/1/vehicle/mass_kg"],
        ),
        post_case(
            "platoon: vehicles × steps over the bound",
            "/v1/platoons",
            json!({"leader": {"kind": "stopped"}, "followers": [{"vehicle": {"id": intrepid}}, {"vehicle": {"id": intrepid}}], "duration_s": 3600, "dt_s": 0.01}),
            422,
            "too-many-steps",
            &["/duration_s"],
        ),
        post_case(
            "queue: too short to measure a saturation headway",
            "/v1/queue-discharge",
            json!({"vehicle": {"id": intrepid}, "count": 3, "grades_percent": [0]}),
            422,
            "invalid-input",
            &["/count"],
        ),
        post_case(
            "queue: a mixed queue's vehicle out of range",
            "/v1/queue-discharge",
            json!({"vehicles": [{"id": intrepid}, {"id": intrepid}, {"id": intrepid}, {"id": intrepid}, {"id": intrepid, "power_kw": 0}, {"id": intrepid}], "grades_percent": [0]}),
            422,
            "invalid-input",
            &["/vehicles/4/power_kw"],
        ),
        with(
            "oversized head",
            Request::get("/healthz")
                .header("x-padding", "p".repeat(20_000))
                .body(Body::empty())
                .unwrap(),
            431,
            "headers-too-large",
            &[],
        ),
        with(
            "wrong content type",
            body_request("/v1/trajectories", "text/plain", "{}".into()),
            415,
            "unsupported-media-type",
            &[],
        ),
        ErrorCase {
            detail_has: "100000",
            ..post_case(
                "too many steps",
                "/v1/trajectories",
                json!({"vehicle": {"id": intrepid}, "simulation": {"dt_s": 0.001, "until": {"time_s": 1000}}}),
                422,
                "too-many-steps",
                &["/simulation"],
            )
        },
        get_case(
            "too many steps, by query parameter",
            "/v1/vehicles/geo-metro-1996/trajectory?dt_s=0.001&until_time_s=1000",
            422,
            "too-many-steps",
            &["/dt_s"],
        ),
        post_case(
            "a speed beyond reach",
            "/v1/trajectories",
            json!({"vehicle": {"id": "geo-metro-1996"}, "simulation": {"until": {"speed_kmh": 200}}}),
            422,
            "unreachable",
            &["/simulation/until/speed_kmh"],
        ),
        get_case(
            "a speed beyond reach, by query parameter",
            "/v1/vehicles/geo-metro-1996/trajectory?until_speed_kmh=200",
            422,
            "unreachable",
            &["/until_speed_kmh"],
        ),
        get_case(
            "overrides out of range, by query parameter",
            "/v1/vehicles/geo-metro-1996/trajectory?mass_kg=-1&grade_percent=99",
            422,
            "invalid-input",
            &["/mass_kg", "/grade_percent"],
        ),
        get_case(
            "an unknown query parameter",
            "/v1/vehicles/geo-metro-1996/trajectory?mass_kgs=1",
            422,
            "invalid-input",
            &["/mass_kgs"],
        ),
        post_case(
            "a grade the vehicle cannot climb, for an equilibrium",
            "/v1/equilibrium",
            json!({"vehicle": {"id": intrepid}, "road": {"grade": {"kind": "constant", "grade_percent": 40}}}),
            422,
            "unreachable",
            &["/road/grade"],
        ),
        post_case(
            "another stop condition for an equilibrium",
            "/v1/equilibrium",
            json!({"vehicle": {"id": intrepid}, "simulation": {"until": {"time_s": 3}}}),
            422,
            "invalid-input",
            &["/simulation/until"],
        ),
        post_case(
            "a reference too short to fit",
            "/v1/comparisons",
            json!({"vehicle": {"id": intrepid}, "simulation": {"until": {"time_s": 0.2}}}),
            422,
            "invalid-input",
            &["/simulation/until"],
        ),
        post_case(
            "a grade list item out of range",
            "/v1/sumo/vtype",
            json!({"vehicle": {"id": intrepid}, "grades_percent": [0, 99]}),
            422,
            "invalid-input",
            &["/grades_percent/1"],
        ),
        get_case(
            "a grade list item out of range, by query parameter",
            "/v1/vehicles/geo-metro-1996/sumo-vtype?grades_percent=0,99",
            422,
            "invalid-input",
            &["/grades_percent"],
        ),
        get_case(
            "a SUMO grade beyond reach, by query parameter",
            "/v1/vehicles/geo-metro-1996/sumo-vtype?grade_percent=40",
            422,
            "unreachable",
            &["/grade_percent"],
        ),
    ];
    let mut failures = Vec::new();
    for c in cases {
        let r = send(c.request).await;
        let body: Value = serde_json::from_slice(&r.body).unwrap_or(Value::Null);
        let ct = r
            .headers
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("");
        let mut wrong = Vec::new();
        if r.status.as_u16() != c.status || body["status"] != c.status {
            wrong.push(format!("status {}", r.status));
        }
        if ct != "application/problem+json" {
            wrong.push(format!("content type {ct:?}"));
        }
        if body["type"] != format!("/problems/{}", c.type_) {
            wrong.push(format!("type {}", body["type"]));
        }
        let detail_ok = body["detail"]
            .as_str()
            .is_some_and(|d| d.contains(c.detail_has));
        if !body["title"].is_string() || !detail_ok {
            wrong.push(format!("title {} detail {}", body["title"], body["detail"]));
        }
        if let Some(want) = &c.pointers {
            let got = if body["errors"].is_array() {
                pointers(&body)
            } else {
                Vec::new()
            };
            if got != *want {
                wrong.push(format!("pointers {got:?}, expected {want:?}"));
            }
        }
        if !wrong.is_empty() {
            failures.push(format!("{}: {}", c.name, wrong.join("; ")));
        }
    }
    assert!(
        failures.is_empty(),
        "{} cases failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    // A grade the vehicle cannot climb is no error for a trajectory: it says why it stays.
    let t = post("/v1/trajectories", &json!({"vehicle": {"id": "geo-metro-1996"}, "road": {"grade": {"kind": "constant", "grade_percent": 30}}})).await.json();
    assert_eq!(t["summary"]["stop_reason"], "cannot_move");
}

#[tokio::test]
async fn a_path_parameter_that_does_not_decode_is_a_problem_too() {
    // `%99` is no UTF-8: axum's own refusal was a plain-text 400 (found by the batch fuzz
    // target through a routed item).
    for uri in [
        "/v1/vehicles/geo-metro-%99",
        "/v1/vehicles/geo-metro-%99/trajectory",
        "/v1/vehicles/geo-metro-%99/sumo-vtype",
        "/static/app-%99.js",
    ] {
        let p = get(uri).await.problem(404, "not-found");
        assert!(p["detail"].as_str().unwrap().contains("%99"), "{p}");
    }
}
