//! The extended physics, published specs, fleet predictions and calibration through the HTTP
//! API (`app()`): docs/api.md's contract, with numbers checked against the model.

use crate::support::cars::{intrepid, rest_resistance, road, run_for};
use crate::support::*;
use accel_model::dynamics::equilibrium_speed_mps;
use accel_model::dynamics::vehicle::Vehicle;
use accel_model::intervals;
use accel_model::units::{mps_to_kmh, G_MPS2};
use approx::assert_relative_eq;
use serde_json::json;

#[tokio::test]
async fn calibrations_endpoint_fits_and_refuses() {
    let truth = run_for(intrepid(), road(0.6), 30.0);
    let t: Vec<f64> = truth.trajectory.t_s.iter().step_by(10).copied().collect();
    let u: Vec<f64> = truth
        .trajectory
        .speed_mps
        .iter()
        .step_by(10)
        .map(|&v| mps_to_kmh(v))
        .collect();
    let body = json!({
        "vehicle": {"id": "dodge-intrepid-1995", "efficiency": 0.75},
        "observations": {"t_s": t, "speed_kmh": u},
        "parameters": ["efficiency"]
    });
    let r = post("/v1/calibrations", &body).await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v = r.json();
    let eta = v["fitted"]["efficiency"].as_f64().unwrap();
    assert!((eta - 0.68).abs() < 1e-3, "{eta}");
    assert_eq!(v["initial"]["efficiency"], 0.75);
    assert!(v["after"]["domains"]["speed_time_kmh"].as_f64().unwrap() < 0.05);
    assert!(v["before"]["domains"]["speed_time_kmh"].as_f64().unwrap() > 1.0);
    // Friction from a run above the crossover speed: 422 at /parameters/0.
    let rolling: Vec<f64> = u.iter().map(|&s| s.max(90.0)).collect();
    let r = post(
        "/v1/calibrations",
        &json!({
            "vehicle": {"id": "dodge-intrepid-1995"},
            "simulation": {"initial_speed_kmh": 90.0},
            "observations": {"t_s": [0, 1, 2, 3], "speed_kmh": [rolling[0], 92.0, 94.0, 95.5]},
            "parameters": ["friction_coefficient"]
        }),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/parameters/0");
    // The mass factor needs the extended physics.
    let r = post(
        "/v1/calibrations",
        &json!({
            "vehicle": {"id": "dodge-intrepid-1995"},
            "observations": {"t_s": [0, 1, 2], "speed_kmh": [0, 10, 20]},
            "parameters": ["mass_factor"]
        }),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/parameters/0/mass_factor");
    // A road with (almost) no grip: the run cannot leave rest, so it has one row and no
    // observation depends on η. A generated request found this as a panic (500).
    let r = post(
        "/v1/calibrations",
        &json!({
            "vehicle": {"id": "dodge-intrepid-1995"},
            "driver": {"acceleration_factor": 5e-324, "smoothing_alpha": 5e-324},
            "road": {"friction_coefficient": 5e-324,
                "grade": {"kind": "polynomial", "coefficients": [0.0], "max_distance_m": 5e-324}},
            "simulation": {"dt_s": 0.001},
            "observations": {"t_s": [0, 2, 4, 6, 8, 10], "speed_kmh": [0, 22.5, 41.9, 57.2, 69.8, 80.6]},
            "parameters": ["efficiency"]
        }),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/parameters/0");
}

#[tokio::test]
async fn published_specs_are_estimated_and_reported() {
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"specs": {"power_kw": 74, "empty_mass_kg": 1225, "body": "hatchback",
            "width_m": 1.76, "height_m": 1.51, "driven_wheels": "front"}}}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v = r.json();
    let est = &v["vehicle"]["estimated"];
    assert_eq!(est["mass_kg"]["value"], 1300.0);
    assert_relative_eq!(
        est["frontal_area_m2"]["value"].as_f64().unwrap(),
        0.85 * 1.76 * 1.51,
        max_relative = 1e-12
    );
    assert_eq!(est["efficiency"]["value"], 0.7);
    assert!(
        v["vehicle"].get("physics").is_none(),
        "paper physics by default"
    );
    // Under the extended physics the gearing is refused without it, and the driveline
    // efficiency replaces the paper's; a value given beside the specs is not estimated.
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"specs": {"power_kw": 74, "empty_mass_kg": 1225, "body": "hatchback",
            "width_m": 1.76, "height_m": 1.51, "driven_wheels": "front"}, "drag_coefficient": 0.31,
            "physics": {"variant": "extended"}}}),
    )
    .await;
    let v = r.json();
    assert_eq!(v["vehicle"]["physics"], "extended");
    assert_eq!(
        v["vehicle"]["estimated"]["efficiency"]["value"],
        accel_model::specs::DRIVELINE_EFFICIENCY
    );
    assert!(v["vehicle"]["estimated"].get("drag_coefficient").is_none());
    assert_eq!(
        v["vehicle"]["estimated"]["road/friction_coefficient"]["value"],
        1.1
    );
    // Extended-only fields on a paper vehicle are refused, not ignored.
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"id": "geo-metro-1996", "gearing": {"gear_ratios": [3.5, 2.0],
            "final_drive": 4.0, "wheel_radius_m": 0.28, "rated_rpm": 5700}}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/vehicle/gearing");
    // The driven wheels in one place: beside the specs is refused under either physics.
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"specs": {"power_kw": 74, "empty_mass_kg": 1225, "body": "hatchback",
            "width_m": 1.76, "height_m": 1.51, "driven_wheels": "front"}, "driven_wheels": "rear",
            "physics": {"variant": "extended"}}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/vehicle/driven_wheels");
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"id": "geo-metro-1996"}, "road": {"surface": "wet", "friction_coefficient": 0.5}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/road/surface");
}

async fn post_csv(uri: &str, body: &str) -> Reply {
    send(
        axum::http::Request::post(uri)
            .header("content-type", "text/csv")
            .body(axum::body::Body::from(body.to_owned()))
            .unwrap(),
    )
    .await
}

#[tokio::test]
async fn fleet_predictions_carry_80_percent_intervals_under_the_extended_physics_only() {
    let body = "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m\n\
                a,74,1225,front,hatchback,1.76,1.51\nb,110,1400,rear,sedan,1.8,1.45\n";
    let header_and = |text: &str| -> Vec<Vec<String>> {
        text.lines()
            .map(|l| l.split(',').map(str::to_owned).collect())
            .collect()
    };
    let r = post_csv("/v1/fleet/predictions?physics=extended", body).await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let rows = header_and(&String::from_utf8(r.body).unwrap());
    let col = |name: &str| rows[0].iter().position(|c| c == name).unwrap();
    for (row, ratios_t, ratios_v) in [
        (&rows[1], intervals::T0_100.front, intervals::VMAX.front),
        (&rows[2], intervals::T0_100.rear, intervals::VMAX.rear),
    ] {
        let num = |name: &str| row[col(name)].parse::<f64>().unwrap();
        // low = p·e^(−upper), high = p·e^(−lower), written to 4 decimals (docs/model.md §11.5).
        let (t, v) = (num("t0_100_s"), num("vmax_kmh"));
        assert!((num("t0_100_s_low") - t * (-ratios_t.upper).exp()).abs() < 2e-4);
        assert!((num("t0_100_s_high") - t * (-ratios_t.lower).exp()).abs() < 2e-4);
        assert!((num("vmax_kmh_low") - v * (-ratios_v.upper).exp()).abs() < 2e-4);
        assert!((num("vmax_kmh_high") - v * (-ratios_v.lower).exp()).abs() < 2e-4);
        assert!(num("t0_100_s_low") < t && t < num("t0_100_s_high"));
    }
    // The paper mapping has no calibrated intervals: the cells are empty.
    let r = post_csv("/v1/fleet/predictions?physics=paper", body).await;
    let rows = header_and(&String::from_utf8(r.body).unwrap());
    for name in [
        "t0_100_s_low",
        "t0_100_s_high",
        "vmax_kmh_low",
        "vmax_kmh_high",
    ] {
        assert_eq!(rows[1][col(name)], "", "{name}");
    }
}

#[tokio::test]
async fn fleet_predictions_answer_every_row_or_list_every_bad_cell() {
    let head = "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m,colour";
    let r = post_csv(
        "/v1/fleet/predictions?physics=paper",
        &format!("{head}\na,74,1225,front,hatchback,1.76,1.51,red\nb,110,1400,rear,sedan,1.8,1.45,blue\n"),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert!(r.content_type.starts_with("text/csv"));
    assert_eq!(r.headers["x-ignored-columns"], "colour");
    let text = String::from_utf8(r.body.clone()).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 3);
    assert!(rows[0].starts_with("id,t0_100_s,vmax_kmh,"));
    assert!(rows[1].starts_with("a,") && rows[2].starts_with("b,"));
    // Row a under the paper mapping is the paper's model for the estimated vehicle: its top
    // speed is the equilibrium of η 0.70, M 1300, f 0.6, A 0.85·1.76·1.51, C_d 0.30.
    let v = Vehicle::new(accel_model::dynamics::vehicle::VehicleSpec {
        power_kw: 74.0,
        efficiency: 0.70,
        mass_kg: 1300.0,
        tractive_axle_fraction: 0.6,
        frontal_area_m2: 0.85 * 1.76 * 1.51,
        drag_coefficient: 0.30,
        power_factor: accel_model::dynamics::vehicle::PowerFactor::FULL,
    })
    .unwrap();
    let uf = mps_to_kmh(equilibrium_speed_mps(&v, &road(0.6), 0.0).unwrap());
    let got: f64 = rows[1].split(',').nth(2).unwrap().parse().unwrap();
    assert!((got - uf).abs() < 1e-4, "{got} vs {uf}");
    // Compressed (gzip, as httpx and browsers ask): the stream ends cleanly (it once panicked
    // when the encoder polled it after its end).
    let r = send(
        axum::http::Request::post("/v1/fleet/predictions")
            .header("content-type", "text/csv")
            .header("accept-encoding", "gzip")
            .body(axum::body::Body::from(format!(
                "{head}\na,74,1225,front,hatchback,1.76,1.51,red\n"
            )))
            .unwrap(),
    )
    .await;
    assert_eq!(r.status, 200);
    assert_eq!(r.headers["content-encoding"], "gzip");
    // Two bad cells in two rows: both listed, by line and column; nothing answered.
    let r = post_csv(
        "/v1/fleet/predictions",
        &format!("{head}\na,74,1225,front,hatchback,1.76,1.51,red\nb,-1,1400,rear,sedan,1.8,1.45,x\nc,90,1400,sideways,sedan,1.8,1.45,y\n"),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    let errors = p["errors"].as_array().unwrap();
    assert_eq!(errors.len(), 2, "{p}");
    assert_eq!(errors[0]["pointer"], "/lines/3/power_kw");
    assert_eq!(errors[1]["pointer"], "/lines/4/wheel_drive");
    // A missing required column, and JSON instead of CSV.
    let r = post_csv("/v1/fleet/predictions", "id,power_kw\na,74\n").await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/lines/1/empty_mass_kg");
    let r = post("/v1/fleet/predictions", &json!({})).await;
    r.problem(415, "unsupported-media-type");
}

#[tokio::test]
async fn the_sumo_export_takes_the_same_vehicles_and_physics() {
    // The same published specs under both physics: the vType's acceleration (its maximum,
    // from rest) is the friction limit's, μ·g·f_ta − R/M, in each; under the extended
    // physics on dry asphalt with weight transfer it is higher for this rear-driven car.
    let vehicle = |physics: &str| {
        json!({"specs": {"power_kw": 150, "empty_mass_kg": 1300, "body": "coupe", "width_m": 1.8,
            "height_m": 1.3, "driven_wheels": "rear"}, "physics": {"variant": physics}})
    };
    let accel = |xml: &[u8]| -> f64 {
        let s = String::from_utf8_lossy(xml).to_string();
        let at = s.find(" accel=\"").expect("an accel attribute") + 8;
        s[at..at + s[at..].find('"').unwrap()].parse().unwrap()
    };
    let paper = post("/v1/sumo/vtype", &json!({"vehicle": vehicle("paper")})).await;
    assert_eq!(
        paper.status,
        200,
        "{}",
        String::from_utf8_lossy(&paper.body)
    );
    let ext = post("/v1/sumo/vtype", &json!({"vehicle": vehicle("extended")})).await;
    assert_eq!(ext.status, 200, "{}", String::from_utf8_lossy(&ext.body));
    let (a_paper, a_ext) = (accel(&paper.body), accel(&ext.body));
    // Paper mapping: μ 0.6, f_ta 0.45, M 1375 kg: 0.6·9.8066·0.45 − R/M at rest.
    let want = 0.6 * G_MPS2 * 0.45 - rest_resistance(1375.0) / 1375.0;
    assert!((a_paper - want).abs() < 0.01, "{a_paper} vs {want}");
    assert!(a_ext > a_paper * 1.5, "{a_ext} vs {a_paper}");
}

#[tokio::test]
async fn the_get_forms_take_the_physics_choice_as_their_post_forms_do() {
    // GET with physics, driven wheels and surface is the POST of the same scenario.
    let q = "physics=extended&driven_wheels=rear&surface=wet&until_speed_kmh=100";
    let got = get(&format!(
        "/v1/vehicles/bmw-740i-1995/trajectory?{q}&decimals=6"
    ))
    .await;
    assert_eq!(got.status, 200, "{}", String::from_utf8_lossy(&got.body));
    let posted = post(
        "/v1/trajectories?decimals=6",
        &json!({"vehicle": {"id": "bmw-740i-1995", "physics": {"variant": "extended"},
                            "driven_wheels": "rear"},
                "road": {"surface": "wet"}, "simulation": {"until": {"speed_kmh": 100}}}),
    )
    .await;
    assert_eq!(got.json(), posted.json());
    assert_eq!(got.json()["vehicle"]["physics"], "extended");
    // The paper's model by default, bit for bit: absent and `paper` give the same answer.
    let paper = get("/v1/vehicles/bmw-740i-1995/trajectory?physics=paper").await;
    let absent = get("/v1/vehicles/bmw-740i-1995/trajectory").await;
    assert_eq!(paper.body, absent.body);
    // The vType of the extended physics is another profile than the paper's.
    let ext = get("/v1/vehicles/bmw-740i-1995/sumo-vtype?physics=extended&surface=dry").await;
    let plain = get("/v1/vehicles/bmw-740i-1995/sumo-vtype").await;
    assert_eq!(ext.status, 200, "{}", String::from_utf8_lossy(&ext.body));
    assert_ne!(ext.body, plain.body);
    // A rule between them is named by the query parameter.
    let r = get("/v1/vehicles/bmw-740i-1995/trajectory?driven_wheels=rear").await;
    assert_eq!(
        r.problem(422, "invalid-input")["errors"][0]["pointer"],
        "/driven_wheels"
    );
    let r = get("/v1/vehicles/bmw-740i-1995/sumo-vtype?surface=dry&friction_coefficient=0.7").await;
    let p = r.problem(422, "invalid-input");
    let pointer = p["errors"][0]["pointer"].as_str().unwrap().to_owned();
    assert!(
        pointer == "/surface" || pointer == "/friction_coefficient",
        "{pointer}"
    );
}

#[tokio::test]
async fn a_vehicle_from_published_specs_gets_the_fleet_tables_intervals_in_its_summary() {
    // The fleet table's row and the same car as published specs under the extended physics:
    // the same prediction, the same 80 % intervals (docs/model.md §11.5).
    let r = post_csv(
        "/v1/fleet/predictions",
        "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m\na,110,1400,rear,sedan,1.8,1.45\n",
    )
    .await;
    let text = String::from_utf8(r.body).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cell = |name: &str| -> f64 {
        row[head.iter().position(|c| *c == name).unwrap()]
            .parse()
            .unwrap()
    };
    let specs = json!({"specs": {"power_kw": 110, "empty_mass_kg": 1400, "body": "sedan",
                                  "width_m": 1.8, "height_m": 1.45, "driven_wheels": "rear"},
                       "physics": {"variant": "extended"}});
    let r = post(
        "/v1/trajectories?view=summary&decimals=4",
        &json!({"vehicle": specs, "road": {"surface": "dry"},
                "simulation": {"until": {"speed_kmh": 100}}}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let s = &r.json()["summary"];
    assert_eq!(s["time_to_100_kmh_s"].as_f64().unwrap(), cell("t0_100_s"));
    for (field, column) in [
        ("time_to_100_kmh_s_low", "t0_100_s_low"),
        ("time_to_100_kmh_s_high", "t0_100_s_high"),
        ("equilibrium_speed_kmh_low", "vmax_kmh_low"),
        ("equilibrium_speed_kmh_high", "vmax_kmh_high"),
    ] {
        assert_eq!(s[field].as_f64().unwrap(), cell(column), "{field}");
    }
    // The full answer carries them too; a catalogue vehicle under the extended physics
    // (not from published specs: no calibrated interval) does not.
    let full = post(
        "/v1/trajectories",
        &json!({"vehicle": specs, "road": {"surface": "dry"},
                "simulation": {"until": {"speed_kmh": 100}}}),
    )
    .await;
    assert!(full.json()["summary"]["time_to_100_kmh_s_low"].is_f64());
    let catalogue = post(
        "/v1/trajectories?view=summary",
        &json!({"vehicle": {"id": "bmw-740i-1995", "physics": {"variant": "extended"}}}),
    )
    .await;
    assert!(catalogue.json()["summary"]
        .get("time_to_100_kmh_s_low")
        .is_none());
}

#[tokio::test]
async fn a_turbocharged_engine_launches_on_its_boost_plateau() {
    // 74 kW at 6000 rpm: T_rated = 74000/(2π·100) = 117.77 N·m. At launch (4200 rpm, r = 0.7)
    // in first (3.55 × 4.0 on 0.30 m wheels) the wheel force is η·T·14.2/0.30 with T = 1.3 ×
    // T_rated turbocharged (the plateau) and (1 + 0.7 − 0.49) = 1.21 × T_rated without (the
    // petrol curve); the friction limit (≈ 7.1 kN) is above both.
    let run = async |extra: serde_json::Value| {
        let mut vehicle = json!({"specs": {"power_kw": 74, "empty_mass_kg": 1225,
            "body": "hatchback", "width_m": 1.76, "height_m": 1.51, "driven_wheels": "front"},
            "physics": {"variant": "extended"},
            "gearing": {"gear_ratios": [3.55, 1.9, 1.31, 0.97, 0.82], "final_drive": 4.0,
                        "wheel_radius_m": 0.30, "rated_rpm": 6000}});
        for (k, v) in extra.as_object().unwrap() {
            vehicle[k] = v.clone();
        }
        let body = json!({"vehicle": vehicle, "simulation": {"until": {"speed_kmh": 100}}});
        post("/v1/trajectories", &body).await
    };
    let eta = accel_model::specs::DRIVELINE_EFFICIENCY;
    let launch = |tau: f64| eta * tau * 74_000.0 / (200.0 * std::f64::consts::PI) * 14.2 / 0.30;
    let turbo = run(json!({"turbo": true})).await;
    assert_eq!(
        turbo.status,
        200,
        "{}",
        String::from_utf8_lossy(&turbo.body)
    );
    let t = turbo.json();
    assert_eq!(t["limit"][0], "power");
    let f0 = t["tractive_force_n"][0].as_f64().unwrap();
    assert_relative_eq!(f0, launch(1.3), max_relative = 1e-12);
    let est = &t["vehicle"]["estimated"]["gearing/boost_torque_ratio"];
    assert_eq!(est["value"], accel_model::specs::BOOST_TORQUE_RATIO);
    let plain = run(json!({})).await.json();
    let f0 = plain["tractive_force_n"][0].as_f64().unwrap();
    assert_relative_eq!(f0, launch(1.21), max_relative = 1e-12);
    assert!(plain["vehicle"]["estimated"]
        .get("gearing/boost_torque_ratio")
        .is_none());
    let time = |v: &serde_json::Value| v["summary"]["time_to_100_kmh_s"].as_f64().unwrap();
    assert!(time(&t) < time(&plain), "{} vs {}", time(&t), time(&plain));
    // The ratio given is the turbo's, and is not estimated.
    let mut gearing = json!({"gear_ratios": [3.55, 1.9, 1.31, 0.97, 0.82], "final_drive": 4.0,
                             "wheel_radius_m": 0.30, "rated_rpm": 6000, "boost_torque_ratio": 1.3});
    let given = run(json!({"gearing": gearing})).await.json();
    assert_eq!(given["tractive_force_n"], t["tractive_force_n"]);
    assert!(given["vehicle"]["estimated"]
        .get("gearing/boost_torque_ratio")
        .is_none());
    // Refused: a ratio with "turbo": false, one out of [1, 2], turbo on the paper's model.
    let r = run(json!({"turbo": false, "gearing": gearing.clone()})).await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(
        p["errors"][0]["pointer"],
        "/vehicle/gearing/boost_torque_ratio"
    );
    gearing["boost_torque_ratio"] = json!(2.5);
    let r = run(json!({"gearing": gearing})).await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(
        p["errors"][0]["pointer"],
        "/vehicle/gearing/boost_torque_ratio"
    );
    let r = post(
        "/v1/equilibrium",
        &json!({"vehicle": {"id": "geo-metro-1996", "turbo": true}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/vehicle/turbo");
    // In a fleet table: the turbo column, its words checked.
    let head = "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m,turbo";
    let r = post_csv(
        "/v1/fleet/predictions",
        &format!("{head}\na,74,1225,front,hatchback,1.76,1.51,twin\n"),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/lines/2/turbo");
}
