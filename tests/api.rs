//! The HTTP API through `app()`: every endpoint and every error class, with status, content
//! type, problem fields and numbers.

use accel_profiles::catalogue::Catalogue;
use accel_profiles::http::{app, openapi, AppState, Settings};
use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use axum::Router;
use http_body_util::BodyExt;
use serde_json::{json, Value};
use tower::ServiceExt;

fn service() -> Router {
    app(AppState::new(
        Catalogue::builtin(),
        Settings {
            body_limit: 64 * 1024,
            ..Settings::default()
        },
    ))
}

struct Reply {
    status: StatusCode,
    content_type: String,
    headers: axum::http::HeaderMap,
    body: Vec<u8>,
}

impl Reply {
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&self.body)))
    }
    fn problem(&self, status: u16, type_: &str) -> Value {
        assert_eq!(
            self.status.as_u16(),
            status,
            "{}",
            String::from_utf8_lossy(&self.body)
        );
        assert_eq!(self.content_type, "application/problem+json");
        let p = self.json();
        assert_eq!(p["status"], status);
        assert_eq!(p["type"], format!("/problems/{type_}"));
        assert!(p["title"].is_string() && p["detail"].is_string());
        p
    }
}

async fn send(req: Request<Body>) -> Reply {
    let res = service().oneshot(req).await.unwrap();
    let status = res.status();
    let headers = res.headers().clone();
    let content_type = headers
        .get(header::CONTENT_TYPE)
        .map(|v| v.to_str().unwrap().to_owned())
        .unwrap_or_default();
    let body = res.into_body().collect().await.unwrap().to_bytes().to_vec();
    Reply {
        status,
        content_type,
        headers,
        body,
    }
}

async fn get(uri: &str) -> Reply {
    send(Request::get(uri).body(Body::empty()).unwrap()).await
}

async fn post(uri: &str, body: &Value) -> Reply {
    send(
        Request::post(uri)
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from(body.to_string()))
            .unwrap(),
    )
    .await
}

fn pointers(p: &Value) -> Vec<String> {
    p["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap().to_owned())
        .collect()
}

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
    let p = get("/v1/vehicles/geo-metro-1996/sumo-vtype?grades_percent=0,x")
        .await
        .problem(422, "invalid-input");
    assert_eq!(pointers(&p), ["/grades_percent"]);
    let p = get("/v1/vehicles/geo-metro-1996/sumo-vtype?grade_percent=40")
        .await
        .problem(422, "unreachable");
    assert_eq!(pointers(&p), ["/grade_percent"]);
}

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

fn body_request(uri: &str, content_type: &str, body: String) -> Request<Body> {
    Request::post(uri)
        .header(header::CONTENT_TYPE, content_type)
        .body(Body::from(body))
        .unwrap()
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

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn overload_sheds_with_retry_after() {
    // A concurrency limit of 1 and a long request holding it: the next one is refused at
    // once with 503 and Retry-After instead of queueing.
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            concurrency_limit: 1,
            ..Settings::default()
        },
    );
    let svc = app(state);
    let slow = json!({"vehicle": {"id": "geo-metro-1996"}, "simulation": {"dt_s": 0.001, "until": {"time_s": 99}}}).to_string();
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

/// `n` chunks of `size` spaces, as a body stream with no length.
fn futures_chunks(
    n: usize,
    size: usize,
) -> impl futures_core::Stream<Item = Result<bytes::Bytes, std::io::Error>> {
    tokio_stream::iter((0..n).map(move |_| Ok(bytes::Bytes::from(vec![b' '; size]))))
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

#[tokio::test]
async fn platoon_behind_a_far_leader_is_the_trajectory_and_queue_discharge_per_grade() {
    // A follower 10 km behind a fast leader, with a desired speed above its top speed: its
    // columns are /v1/trajectories' for the same vehicle and road (the cap binds throughout).
    let p = post(
        "/v1/platoons",
        &json!({"leader": {"kind": "speed_profile", "t_s": [0], "speed_kmh": [400]},
            "followers": [{"vehicle": {"id": "geo-metro-1996"}, "initial_spacing_m": 10000,
                "car_following": {"desired_speed_kmh": 360}}],
            "road": {"grade": {"kind": "constant", "grade_percent": 2}}, "duration_s": 40}),
    )
    .await;
    assert_eq!(
        p.status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&p.body)
    );
    let p = p.json();
    let t = post(
        "/v1/trajectories",
        &json!({"vehicle": {"id": "geo-metro-1996"}, "road": {"grade": {"kind": "constant", "grade_percent": 2}},
            "simulation": {"until": {"time_s": 40}}}),
    )
    .await
    .json();
    let me = &p["vehicles"][1];
    assert_eq!(p["t_s"], t["t_s"]);
    assert_eq!(me["speed_kmh"], t["speed_kmh"]);
    assert_eq!(me["accel_mps2"], t["accel_mps2"]);
    // x from the follower's start at −10 000 m.
    let shifted: Vec<f64> = me["x_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap() + 10_000.0)
        .collect();
    for (a, b) in shifted.iter().zip(t["x_m"].as_array().unwrap()) {
        assert!((a - b.as_f64().unwrap()).abs() < 1e-9);
    }
    assert_eq!(me["steps_by_constraint"]["dynamics"], 401);

    let q = post(
        "/v1/queue-discharge",
        &json!({"vehicle": {"id": "honda-accord-1998"}, "count": 12, "grades_percent": [0, 6]}),
    )
    .await;
    assert_eq!(
        q.status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&q.body)
    );
    let q = q.json();
    let r = q["results"].as_array().unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(r[0]["headways_s"].as_array().unwrap().len(), 12);
    let h = r[0]["saturation_headway_s"].as_f64().unwrap();
    assert!((3600.0 / h - r[0]["saturation_flow_veh_per_h"].as_f64().unwrap()).abs() < 1e-9);
    assert_eq!(r[1]["hcm_grade_factor"], 0.97);
    assert!(r[1]["flow_ratio"].as_f64().unwrap() < 1.0);
}

#[tokio::test]
async fn a_summary_view_is_the_full_runs_summary_without_columns() {
    let body = json!({"vehicle": {"id": "honda-accord-1998"}});
    let full = post("/v1/trajectories", &body).await.json();
    let s = post("/v1/trajectories?view=summary&speeds_kmh=100,60,300", &body).await;
    assert!(s.body.len() < 1000, "{} bytes", s.body.len());
    let s = s.json();
    assert_eq!(s["summary"], full["summary"]);
    assert!(s.get("t_s").is_none());
    // The first time at 100 and 60 km/h are the summary's 0–100 and 0–60 (one definition).
    assert_eq!(
        s["to_speeds"][0]["time_s"],
        full["summary"]["time_to_100_kmh_s"]
    );
    assert_eq!(
        s["to_speeds"][1]["distance_m"],
        full["summary"]["distance_to_60_kmh_m"]
    );
    assert!(
        s["to_speeds"][2]["time_s"].is_null(),
        "300 km/h is beyond its top speed"
    );
}

async fn batch(content_type: &str, body: String) -> Vec<Value> {
    let r = send(body_request("/v1/batch", content_type, body)).await;
    assert_eq!(
        r.status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&r.body)
    );
    assert_eq!(r.content_type, "application/x-ndjson");
    String::from_utf8(r.body)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[tokio::test]
async fn a_batch_answers_each_item_as_its_endpoint_does_in_order() {
    let eq = json!({"vehicle": {"id": "geo-metro-1996", "mass_kg": 900}});
    let single = post("/v1/equilibrium", &eq).await.json();
    let items = json!({"requests": [
        {"id": "a", "method": "POST", "url": "/v1/equilibrium", "body": eq},
        {"id": "b", "url": "/v1/equilibrium", "body": {"vehicle": {"id": "geo-metro-1996", "mass_kg": -1}}},
        {"url": "/v1/vehicles/geo-metro-1996", "method": "GET"},
        {"id": "d", "url": "/v1/batch", "body": {}},
        {"id": "e", "method": "DELETE", "url": "/v1/vehicles"},
    ]});
    let lines = batch("application/json", items.to_string()).await;
    assert_eq!(lines.len(), 5);
    assert_eq!(lines[0]["id"], "a");
    assert_eq!(lines[0]["body"], single, "the endpoint's own answer");
    assert_eq!(lines[1]["status"], 422);
    assert_eq!(lines[1]["body"]["errors"][0]["pointer"], "/vehicle/mass_kg");
    assert_eq!(lines[2]["id"], "3", "the position when no id is given");
    assert_eq!(lines[2]["body"]["id"], "geo-metro-1996");
    assert_eq!(lines[3]["status"], 422, "no batch in a batch");
    assert_eq!(lines[4]["body"]["errors"][0]["pointer"], "/method");

    // NDJSON: a bad line is its own error, the others answered, in order.
    let ndjson = format!(
        "{}\nnot json\n\n{}\n",
        json!({"id": "x", "url": "/v1/equilibrium", "body": eq}),
        json!({"id": "z", "url": "/nope"})
    );
    let lines = batch("application/x-ndjson", ndjson).await;
    let got: Vec<(&str, i64)> = lines
        .iter()
        .map(|l| (l["id"].as_str().unwrap(), l["status"].as_i64().unwrap()))
        .collect();
    assert_eq!(got, [("x", 200), ("2", 400), ("z", 404)]);
}

#[tokio::test]
async fn a_batch_over_its_item_limit_says_so_and_reads_no_further() {
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            batch_max_items: 3,
            ..Settings::default()
        },
    );
    let line = json!({"url": "/v1/vehicles"}).to_string();
    let body = format!("{line}\n").repeat(5);
    let res = app(state)
        .oneshot(body_request("/v1/batch", "application/x-ndjson", body))
        .await
        .unwrap();
    let text =
        String::from_utf8(res.into_body().collect().await.unwrap().to_bytes().to_vec()).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4, "three answers and the limit");
    assert_eq!(lines[3]["status"], 422);
    assert!(lines[3]["body"]["detail"]
        .as_str()
        .unwrap()
        .contains("ACCEL_BATCH_MAX_ITEMS"));
    let json_form = json!({"requests": vec![json!({"url": "/v1/vehicles"}); 4]}).to_string();
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            batch_max_items: 3,
            ..Settings::default()
        },
    );
    let res = app(state)
        .oneshot(body_request("/v1/batch", "application/json", json_form))
        .await
        .unwrap();
    assert_eq!(res.status(), StatusCode::UNPROCESSABLE_ENTITY);
}

#[tokio::test]
async fn an_arrow_answer_holds_the_json_answers_numbers_bit_for_bit() {
    use arrow_array::{Array, Float64Array, StringArray};
    for q in ["", "?decimals=3"] {
        let body = json!({"vehicle": {"id": "honda-accord-1998"}, "road": {"grade": {"kind": "smart_road"}}});
        let j = post(&format!("/v1/trajectories{q}"), &body).await.json();
        let r = send(
            Request::post(format!("/v1/trajectories{q}"))
                .header(header::CONTENT_TYPE, "application/json")
                .header(header::ACCEPT, "application/vnd.apache.arrow.stream")
                .body(Body::from(body.to_string()))
                .unwrap(),
        )
        .await;
        assert_eq!(r.content_type, "application/vnd.apache.arrow.stream");
        let mut reader =
            arrow_ipc::reader::StreamReader::try_new(std::io::Cursor::new(r.body), None).unwrap();
        let meta = reader.schema().metadata().clone();
        let batch = reader.next().unwrap().unwrap();
        assert!(reader.next().is_none(), "one record batch");
        let summary: Value = serde_json::from_str(&meta["summary"]).unwrap();
        assert_eq!(summary, j["summary"]);
        let units: Value = serde_json::from_str(&meta["units"]).unwrap();
        assert_eq!(units["speed_kmh"], "km/h");
        assert_eq!(batch.num_columns(), 10);
        for (i, field) in batch.schema().fields().iter().enumerate() {
            let name = field.name();
            let expected = j[name].as_array().unwrap();
            let col = batch.column(i);
            assert_eq!(col.len(), expected.len(), "{name}");
            if name == "limit" {
                let s = col.as_any().downcast_ref::<StringArray>().unwrap();
                assert!((0..s.len()).all(|k| expected[k] == s.value(k)), "{name}");
            } else {
                let f = col.as_any().downcast_ref::<Float64Array>().unwrap();
                for (k, e) in expected.iter().enumerate() {
                    assert_eq!(
                        f.value(k).to_bits(),
                        e.as_f64().unwrap().to_bits(),
                        "{name}[{k}] {q}"
                    );
                }
            }
        }
    }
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
    let generated: Value = serde_json::from_str(&openapi().to_pretty_json().unwrap()).unwrap();
    assert_eq!(served, generated);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json");
    if std::env::var_os("UPDATE_OPENAPI").is_some() {
        std::fs::write(path, openapi().to_pretty_json().unwrap() + "\n").unwrap();
    }
    let committed: Value = serde_json::from_str(
        &std::fs::read_to_string(path).expect("openapi/openapi.json is committed"),
    )
    .unwrap();
    assert_eq!(
        committed, served,
        "openapi/openapi.json is stale: run UPDATE_OPENAPI=1 cargo test --test api"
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
