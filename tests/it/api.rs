//! The HTTP API through `app()`: every endpoint with status, content type and numbers (the
//! error classes are in `errors.rs`, car following, batches, summaries and Arrow in
//! `outputs.rs`).

use crate::support::*;
use accel_profiles::http::endpoints::equilibrium::EquilibriumResponse;
use accel_profiles::http::openapi_json;
use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use serde_json::{json, Value};

#[tokio::test]
async fn vehicles_list_and_detail() {
    let r = get("/v1/vehicles").await;
    assert_eq!(r.status, 200);
    assert_eq!(r.content_type, "application/json");
    let v = r.json();
    assert_eq!(v["count"], 13);
    assert_eq!(v["vehicles"][8]["id"], "dodge-intrepid-1995");
    // docs/model.md §9: the Intrepid's flat-road u_f at C_h = 1.0 is 192.8 km/h.
    let uf = v["vehicles"][8]["flat_road_equilibrium_speed_kmh"]
        .as_f64()
        .unwrap();
    assert!((uf - 192.8).abs() < 0.05, "{uf}");
    let d = get("/v1/vehicles/chevrolet-s10-1995").await.json();
    assert_eq!(d["power_hp"], 155.0);
    assert_eq!(d["power_kw"], 145.47);
    assert!(d["notes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n.as_str().unwrap().contains("195 hp")));
    let p = get("/v1/vehicles/no-such-car")
        .await
        .problem(404, "unknown-vehicle");
    assert!(p["detail"].as_str().unwrap().contains("/v1/vehicles"));
}

#[tokio::test]
async fn trajectory_post_intrepid_on_the_smart_road() {
    let r = post(
        "/v1/trajectories",
        &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "road": {"grade": {"kind": "smart_road"}, "altitude_coefficient": 1.0}}),
    )
    .await;
    assert_eq!(r.status, 200);
    assert!(r.headers.contains_key(header::ETAG));
    let t = r.json();
    let n = t["t_s"].as_array().unwrap().len();
    for col in [
        "x_m",
        "speed_kmh",
        "accel_mps2",
        "grade_percent",
        "tractive_force_n",
        "aero_resistance_n",
        "rolling_resistance_n",
        "grade_resistance_n",
        "limit",
    ] {
        assert_eq!(t[col].as_array().unwrap().len(), n, "{col}");
    }
    // docs/model.md §9: u_f = 169.09 km/h, about 151.3 s and 5999 m to the default criterion.
    let s = &t["summary"];
    assert_eq!(s["stop_reason"], "equilibrium");
    assert!((s["equilibrium_speed_kmh"].as_f64().unwrap() - 169.09).abs() < 0.01);
    assert!((s["duration_s"].as_f64().unwrap() - 151.3).abs() < 0.25);
    assert!((s["distance_m"].as_f64().unwrap() - 5999.0).abs() < 10.0);
    assert_eq!(t["limit"][0], "friction");
    assert_eq!(t["limit"][n - 1], "power");
    // Eq 34 at 0 m: 5.9628 %.
    assert!((t["grade_percent"][0].as_f64().unwrap() - 5.9628).abs() < 1e-9);
}

#[tokio::test]
async fn trajectory_get_etag_csv_and_decimals() {
    let uri = "/v1/vehicles/dodge-intrepid-1995/trajectory?until_time_s=10&grade_percent=3";
    let r = get(uri).await;
    assert_eq!(r.status, 200);
    let etag = r.headers[header::ETAG].to_str().unwrap().to_owned();
    let t = r.json();
    assert_eq!(t["t_s"].as_array().unwrap().len(), 101);
    assert_eq!(t["summary"]["stop_reason"], "time");
    // Grade resistance 9.8066·2040·0.03 = 600.16 N (Eq 29).
    assert!((t["grade_resistance_n"][0].as_f64().unwrap() - 9.8066 * 2040.0 * 0.03).abs() < 1e-9);
    let again = send(
        Request::get(uri)
            .header(header::IF_NONE_MATCH, &etag)
            .body(Body::empty())
            .unwrap(),
    )
    .await;
    assert_eq!(again.status, StatusCode::NOT_MODIFIED);
    assert!(again.body.is_empty());
    let csv = send(
        Request::get(uri)
            .header(header::ACCEPT, "text/csv")
            .body(Body::empty())
            .unwrap(),
    )
    .await;
    assert_eq!(csv.status, 200);
    assert!(csv.content_type.starts_with("text/csv"));
    let text = String::from_utf8(csv.body).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t_s,x_m,speed_kmh,accel_mps2,grade_percent,tractive_force_n,aero_resistance_n,rolling_resistance_n,grade_resistance_n,limit");
    assert_eq!(lines.count(), 101);
    let rounded = get(&format!("{uri}&decimals=2")).await.json();
    assert_eq!(rounded["x_m"][1], json!(0.03));
    assert!(
        get(&format!("{uri}&decimals=13"))
            .await
            .problem(422, "invalid-input")["errors"][0]["pointer"]
            == "/decimals"
    );
}

#[tokio::test]
async fn trajectory_inline_vehicle_and_overrides() {
    let inline = json!({"vehicle": {"power_kw": 120.1, "efficiency": 0.68, "mass_kg": 2040, "tractive_axle_fraction": 0.535,
        "frontal_area_m2": 2.3, "drag_coefficient": 0.31}, "simulation": {"until": {"time_s": 5}}});
    let a = post("/v1/trajectories", &inline).await.json();
    let b = post(
        "/v1/trajectories",
        &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "simulation": {"until": {"time_s": 5}}}),
    )
    .await
    .json();
    assert_eq!(a["speed_kmh"], b["speed_kmh"]);
    // Heavier: the friction-limited start is (F − R)/M with F ∝ M_ta: a_0 is independent of
    // mass only for the friction part; the rolling part is too, so a_0 is the same…
    let heavy = post("/v1/trajectories", &json!({"vehicle": {"id": "dodge-intrepid-1995", "mass_kg": 2500}, "simulation": {"until": {"time_s": 30}}})).await.json();
    let light = post(
        "/v1/trajectories",
        &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "simulation": {"until": {"time_s": 30}}}),
    )
    .await
    .json();
    assert!(
        (heavy["accel_mps2"][0].as_f64().unwrap() - light["accel_mps2"][0].as_f64().unwrap()).abs()
            < 1e-9
    );
    // …but once power-limited the heavier car is slower.
    assert!(
        heavy["summary"]["final_speed_kmh"].as_f64() < light["summary"]["final_speed_kmh"].as_f64()
    );
    let missing = post("/v1/trajectories", &json!({"vehicle": {"power_kw": 100}}))
        .await
        .problem(422, "invalid-input");
    assert_eq!(pointers(&missing).len(), 5);
}

#[tokio::test]
async fn equilibrium_endpoint() {
    let e = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "road": {"altitude_coefficient": 0.95}}),
    )
    .await;
    assert_eq!(e.status, 200);
    // The answer is its schema's type written out (the endpoint writes it from borrowed
    // parts): read into that type and written again, the very bytes.
    let typed: EquilibriumResponse = serde_json::from_slice(&e.body).unwrap();
    assert_eq!(serde_json::to_vec(&typed).unwrap(), e.body);
    let e = e.json();
    // docs/model.md §9: 195.7 km/h at C_h = 0.95.
    assert!((e["equilibrium_speed_kmh"].as_f64().unwrap() - 195.7).abs() < 0.05);
    assert_eq!(e["criterion"]["kind"], "accel_below_mps2");
    assert_eq!(e["criterion"]["value"], 0.005);
    let within = post("/v1/equilibrium", &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "simulation": {"until": {"equilibrium": {"within_kmh": 1.0}}}})).await.json();
    assert!(
        (within["equilibrium_speed_kmh"].as_f64().unwrap()
            - within["reached_speed_kmh"].as_f64().unwrap())
            <= 1.0
    );
    let steep = post("/v1/equilibrium", &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "road": {"grade": {"kind": "constant", "grade_percent": 40}}})).await;
    assert_eq!(
        pointers(&steep.problem(422, "unreachable")),
        ["/road/grade"]
    );
    let wrong = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "simulation": {"until": {"time_s": 3}}}),
    )
    .await;
    assert_eq!(
        pointers(&wrong.problem(422, "invalid-input")),
        ["/simulation/until"]
    );
    let two = post("/v1/equilibrium", &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "simulation": {"until": {"equilibrium": {"within_kmh": 1, "fraction": 0.9}}}})).await;
    assert_eq!(
        pointers(&two.problem(422, "invalid-input")),
        ["/simulation/until/equilibrium"]
    );
}

#[tokio::test]
async fn polynomial_calibration_given_and_from_the_dynamics_model() {
    // docs/model.md §4: the paper's (169 km/h, 5994 m, 152 s) give ρ = 0.840, m = −0.643: not valid.
    let p = post(
        "/v1/polynomial/calibration",
        &json!({"uf_kmh": 169, "xf_m": 5994, "tf_s": 152}),
    )
    .await
    .json();
    assert!((p["m"].as_f64().unwrap() + 0.643).abs() < 5e-4);
    assert_eq!(p["valid"], false);
    assert!(p["invalid_reason"].as_str().unwrap().contains("−0.5"));
    let speeds = p["trajectory"]["speed_kmh"].as_array().unwrap();
    assert!((speeds.last().unwrap().as_f64().unwrap() - 169.0).abs() < 1e-6);
    // A valid one: ρ = 0.5 → m = (1.5 + √24.25)/2 (Eq 11).
    let v = post(
        "/v1/polynomial/calibration",
        &json!({"uf_kmh": 100, "xf_m": 0.5 * 100.0 / 3.6 * 40.0, "tf_s": 40}),
    )
    .await
    .json();
    assert_eq!(v["valid"], true);
    assert!((v["m"].as_f64().unwrap() - (1.5 + 24.25f64.sqrt()) / 2.0).abs() < 1e-9);
    let s = post("/v1/polynomial/calibration", &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "road": {"grade": {"kind": "smart_road"}}})).await.json();
    assert_eq!(s["source"], "dynamics_model");
    assert!((s["uf_kmh"].as_f64().unwrap() - 169.09).abs() < 0.01);
    let both = post(
        "/v1/polynomial/calibration",
        &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "uf_kmh": 100}),
    )
    .await;
    assert_eq!(pointers(&both.problem(422, "invalid-input")), ["/uf_kmh"]);
    // The trajectory's grid is bounded like any run: 1e5 s every 0.01 s would be 1e7 points.
    let long = post(
        "/v1/polynomial/calibration",
        &json!({"uf_kmh": 100, "xf_m": 1e6, "tf_s": 1e5, "dt_s": 0.01}),
    )
    .await;
    assert_eq!(pointers(&long.problem(422, "too-many-steps")), ["/dt_s"]);
    let none = post("/v1/polynomial/calibration", &json!({"uf_kmh": 100})).await;
    assert_eq!(
        pointers(&none.problem(422, "invalid-input")),
        ["/xf_m", "/tf_s"]
    );
}

#[tokio::test]
async fn comparisons_on_the_dynamics_model_and_on_observations() {
    let c = post("/v1/comparisons", &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "road": {"grade": {"kind": "smart_road"}}, "simulation": {"until": {"time_s": 50}}})).await.json();
    let names: Vec<&str> = c["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["model"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "dynamics",
            "polynomial",
            "dual_regime",
            "linear_decay",
            "searle"
        ]
    );
    assert_eq!(c["models"][0]["fit"]["speed_time_kmh"], 0.0); // the reference against itself
    for m in &c["models"].as_array().unwrap()[2..] {
        let rmse = m["fit"]["speed_time_kmh"].as_f64().unwrap();
        assert!(rmse > 0.0 && rmse < 15.0, "{m}");
    }
    // Observations that are exactly a Searle run (u = √(2kt), k = 20 m²/s³): Searle fits them
    // with k = 20 and zero speed–time error.
    let t: Vec<f64> = (0..=40).map(f64::from).collect();
    let u: Vec<f64> = t.iter().map(|t| (40.0 * t).sqrt() * 3.6).collect();
    let o = post("/v1/comparisons", &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "observations": {"t_s": t, "speed_kmh": u}})).await.json();
    assert_eq!(o["reference"], "observations");
    let searle = &o["models"][4];
    assert!((searle["parameters"]["k_m2ps3"].as_f64().unwrap() - 20.0).abs() < 1e-9);
    assert!(searle["fit"]["speed_time_kmh"].as_f64().unwrap() < 1e-9);
    let bad = post("/v1/comparisons", &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "observations": {"t_s": [0, 1, 1], "speed_kmh": [0, 1, 2]}})).await;
    assert_eq!(
        pointers(&bad.problem(422, "invalid-input")),
        ["/observations/t_s/2"]
    );
}

fn xml_attr<'a>(xml: &'a str, name: &str) -> Vec<&'a str> {
    xml.match_indices(&format!(" {name}=\""))
        .map(|(i, m)| {
            let rest = &xml[i + m.len()..];
            &rest[..rest.find('"').unwrap()]
        })
        .collect()
}

#[tokio::test]
async fn sumo_vtype_get_and_post() {
    let r = get("/v1/vehicles/dodge-intrepid-1995/sumo-vtype?grade_percent=3").await;
    assert_eq!(r.status, 200);
    assert!(r.content_type.starts_with("application/xml"));
    let xml = String::from_utf8(r.body).unwrap();
    assert!(xml.contains("<!-- generated by accel-profiles") && xml.contains("grade 3 %"));
    let speeds: Vec<f64> = xml_attr(&xml, "speedTable")[0]
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let accel: Vec<f64> = xml_attr(&xml, "maxAccelProfile")[0]
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(speeds.len(), accel.len());
    // At rest: friction-limited, (9.8066·0.535·0.6 − 9.8066·(1.25e−3·4.575 + 0.03)) m/s².
    let a0 = 9.8066 * 0.535 * 0.6 - 9.8066 * (1.25e-3 * 4.575 + 0.03);
    assert!((accel[0] - a0).abs() < 1e-6);
    assert_eq!(*accel.last().unwrap(), 0.0);
    // The crossover 81668 / (9.8066·0.535·2040·0.6) m/s is a table point; maxSpeed is u_f.
    let crossover = 81668.0 / (9.8066 * 0.535 * 2040.0 * 0.6);
    assert!(speeds.iter().any(|v| (v - crossover).abs() < 1e-6));
    let max_speed: f64 = xml_attr(&xml, "maxSpeed")[0].parse().unwrap();
    assert_eq!(max_speed, *speeds.last().unwrap());
    let accel_attr: f64 = xml_attr(&xml, "accel")[0].parse().unwrap();
    assert!(accel_attr >= accel.iter().copied().fold(0.0, f64::max));

    let several = post("/v1/sumo/vtype", &json!({"vehicle": {"id": "geo-metro-1996"}, "grades_percent": [0, 3, -2.5],
        "driver": {"acceleration_factor": 0.5}, "attributes": {"sigma": 0, "color": "1,0,0"}, "car_follow_model": "IDM"})).await;
    assert_eq!(several.status, 200);
    let xml = String::from_utf8(several.body).unwrap();
    assert!(xml.contains("<additional>"));
    assert_eq!(
        xml_attr(&xml, "id"),
        [
            "geo-metro-1996_grade0",
            "geo-metro-1996_grade3",
            "geo-metro-1996_grade-2.5"
        ]
    );
    assert_eq!(xml_attr(&xml, "carFollowModel"), ["IDM"; 3]);
    assert_eq!(xml_attr(&xml, "sigma"), ["0"; 3]);
    // desAccelProfile = γ · maxAccelProfile.
    let max: Vec<f64> = xml_attr(&xml, "maxAccelProfile")[0]
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let des: Vec<f64> = xml_attr(&xml, "desAccelProfile")[0]
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(max
        .iter()
        .zip(&des)
        .all(|(m, d)| (m * 0.5 - d).abs() < 2e-6));

    for (body, pointer) in [
        (
            json!({"vehicle": {"id": "geo-metro-1996"}, "driver": {"smoothing_alpha": 0.08}}),
            "/driver/smoothing_alpha",
        ),
        (
            json!({"vehicle": {"id": "geo-metro-1996"}, "road": {"grade": {"kind": "smart_road"}}}),
            "/road/grade",
        ),
        (
            json!({"vehicle": {"id": "geo-metro-1996"}, "attributes": {"maxSpeed": 50}}),
            "/attributes/maxSpeed",
        ),
        (
            json!({"vehicle": {"id": "geo-metro-1996"}, "car_follow_model": "Kraus"}),
            "/car_follow_model",
        ),
        (
            json!({"vehicle": {"id": "geo-metro-1996"}, "grades_percent": [0, 90]}),
            "/grades_percent/1",
        ),
        (
            json!({"vehicle": {"id": "geo-metro-1996"}, "speed_step_mps": 0}),
            "/speed_step_mps",
        ),
    ] {
        let r = post("/v1/sumo/vtype", &body).await;
        assert_eq!(r.status, 422, "{body}");
        assert_eq!(pointers(&r.json()), [pointer], "{body}");
    }
    // Decimal grades only, as the document's pattern says ("1e1", "+3", "inf" are numbers to
    // Rust's parser, not to the pattern).
    for bad in ["0,x", "1e1", "%2B3", "inf", "3.", ".5", "0,,1"] {
        let p = get(&format!(
            "/v1/vehicles/geo-metro-1996/sumo-vtype?grades_percent={bad}"
        ))
        .await
        .problem(422, "invalid-input");
        assert_eq!(pointers(&p), ["/grades_percent"], "{bad}");
    }
    for good in ["0", "-2.5", "0,3,6", "%200%20,%20-1"] {
        let r = get(&format!(
            "/v1/vehicles/geo-metro-1996/sumo-vtype?grades_percent={good}"
        ))
        .await;
        assert_eq!(
            r.status,
            200,
            "{good}: {}",
            String::from_utf8_lossy(&r.body)
        );
    }
    let p = get("/v1/vehicles/geo-metro-1996/sumo-vtype?grade_percent=40")
        .await
        .problem(422, "unreachable");
    assert_eq!(pointers(&p), ["/grade_percent"]);
}

#[tokio::test]
async fn operations_endpoints() {
    assert_eq!(get("/healthz").await.json()["status"], "ok");
    assert_eq!(get("/readyz").await.json()["vehicles"], 13);
    let r = get("/docs/").await;
    assert_eq!(r.status, 200);
    assert!(String::from_utf8_lossy(&r.body).contains("swagger"));
    let page = get("/").await;
    assert_eq!(page.status, 200);
    assert!(page.content_type.starts_with("text/html"));
    assert!(String::from_utf8_lossy(&page.body).contains("/static/app.js"));
    let js = get("/static/vendor/uplot/uPlot.iife.min.js").await;
    assert!(js.content_type.starts_with("text/javascript") && js.body.len() > 10_000);
    get("/static/nothing.js").await.problem(404, "not-found");
    let m = get("/metrics").await;
    assert!(m.content_type.starts_with("text/plain"));
    let id = send(
        Request::get("/healthz")
            .header("x-request-id", "abc-123")
            .body(Body::empty())
            .unwrap(),
    )
    .await;
    assert_eq!(id.headers["x-request-id"], "abc-123");
    assert!(get("/healthz").await.headers.contains_key("x-request-id"));
    let gz = send(
        Request::get("/v1/vehicles")
            .header(header::ACCEPT_ENCODING, "gzip")
            .body(Body::empty())
            .unwrap(),
    )
    .await;
    assert_eq!(gz.headers[header::CONTENT_ENCODING], "gzip");
}

#[tokio::test]
async fn openapi_document_is_served_and_matches_the_committed_file() {
    let served = get("/openapi.json").await.json();
    assert_eq!(served["openapi"], "3.1.0");
    let generated: Value = serde_json::from_str(&openapi_json()).unwrap();
    assert_eq!(served, generated);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json");
    if std::env::var_os("UPDATE_OPENAPI").is_some() {
        std::fs::write(path, openapi_json() + "\n").unwrap();
    }
    let committed: Value = serde_json::from_str(
        &std::fs::read_to_string(path).expect("openapi/openapi.json is committed"),
    )
    .unwrap();
    assert_eq!(
        committed, served,
        "openapi/openapi.json is stale: run UPDATE_OPENAPI=1 cargo test --test it api::openapi"
    );
    for p in [
        "/v1/vehicles",
        "/v1/vehicles/{id}",
        "/v1/trajectories",
        "/v1/vehicles/{id}/trajectory",
        "/v1/equilibrium",
        "/v1/polynomial/calibration",
        "/v1/comparisons",
        "/v1/sumo/vtype",
        "/v1/vehicles/{id}/sumo-vtype",
        "/",
        "/healthz",
        "/readyz",
        "/metrics",
        "/openapi.json",
    ] {
        assert!(served["paths"][p].is_object(), "{p}");
    }
    let err = &served["paths"]["/v1/trajectories"]["post"]["responses"]["422"]["content"];
    assert!(err["application/problem+json"].is_object());
}
