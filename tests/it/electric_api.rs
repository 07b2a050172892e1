//! An electric drive and a top-speed limit through the JSON vehicle (docs/api.md): the numbers
//! of docs/electric.md by hand, the limit held, and both refused under the paper's physics.

use crate::support::*;
use serde_json::{json, Value};

/// A fleet table's answer.
async fn fleet(csv: &str) -> Reply {
    send(body_request(
        "/v1/fleet/predictions",
        "text/csv",
        csv.into(),
    ))
    .await
}

/// A 2 t car of 150 kW and 310 N·m through 11.5 on 0.35 m wheels (η 0.9, rear drive, μ 1.1),
/// limited to 160 km/h.
fn electric() -> Value {
    json!({"power_kw": 150, "efficiency": 0.9, "mass_kg": 2000, "tractive_axle_fraction": 0.55,
        "frontal_area_m2": 2.4, "drag_coefficient": 0.28, "driven_wheels": "rear",
        "physics": {"variant": "extended", "cg_height_to_wheelbase": 0, "mass_factor": 1.0},
        "motor": {"max_torque_nm": 310, "reduction_ratio": 11.5, "wheel_radius_m": 0.35},
        "top_speed_limit_kmh": 160})
}

#[tokio::test]
async fn an_electric_car_takes_its_torque_from_rest_and_holds_its_limit() {
    let r = post(
        "/v1/trajectories",
        &json!({"vehicle": electric(), "road": {"friction_coefficient": 1.1},
            "simulation": {"until": {"time_s": 60}}}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v = r.json();
    // Eq 13.1 at rest: η·T·G/r = 0.9·310·11.5/0.35 = 9 167.14 N.
    let f0 = v["tractive_force_n"][0].as_f64().unwrap();
    assert!((f0 - 0.9 * 310.0 * 11.5 / 0.35).abs() < 1e-6, "{f0}");
    // The rotors' share of the mass factor was estimated, and said so: 1 × 0.05/(2000·0.35²).
    let k = &v["vehicle"]["estimated"]["physics/mass_factor_per_ratio2"];
    assert!((k["value"].as_f64().unwrap() - 0.05 / (2000.0 * 0.35 * 0.35)).abs() < 1e-15);
    // The limit: reached, held, never passed, and named as what set the force.
    let speeds: Vec<f64> = v["speed_kmh"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_f64().unwrap())
        .collect();
    let top = speeds.iter().copied().fold(0.0, f64::max);
    assert!(top <= 160.0 + 1e-9 && top > 159.99, "{top}");
    assert_eq!(
        v["limit"].as_array().unwrap().last().unwrap(),
        "speed_limit"
    );
    assert_eq!(v["summary"]["equilibrium_speed_kmh"], 160.0);
}

#[tokio::test]
async fn the_paper_refuses_a_motor_and_a_limit_and_a_motor_refuses_gears() {
    let mut paper = electric();
    paper["physics"] = json!({"variant": "paper"});
    let r = post(
        "/v1/trajectories?view=summary",
        &json!({"vehicle": paper, "simulation": {"until": {"time_s": 1}}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    // (The driven wheels too: the paper's model reads only the tractive axle's share.)
    assert_eq!(
        pointers(&p),
        [
            "/vehicle/driven_wheels",
            "/vehicle/motor",
            "/vehicle/top_speed_limit_kmh"
        ]
    );
    let mut both = electric();
    both["gearing"] = json!({"gear_ratios": [3.5, 1.0], "final_drive": 4, "wheel_radius_m": 0.3,
        "rated_rpm": 6000});
    let r = post(
        "/v1/trajectories?view=summary",
        &json!({"vehicle": both, "simulation": {"until": {"time_s": 1}}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(pointers(&p), ["/vehicle/motor"]);
    let mut half = electric();
    half["motor"]["motors"] = json!(1.5);
    let r = post(
        "/v1/trajectories?view=summary",
        &json!({"vehicle": half, "simulation": {"until": {"time_s": 1}}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(pointers(&p), ["/vehicle/motor/motors"]);
}

#[tokio::test]
async fn an_electric_car_from_its_specs_gets_one_answer_as_json_and_as_a_fleet_row() {
    // The Audi Q4 e-tron 40 of the development table: 125 kW, 310 N·m, 1 985 kg, rear drive,
    // limited to 160 km/h.
    let specs = json!({"power_kw": 125, "empty_mass_kg": 1985, "body": "suv_crossover",
        "width_m": 1.865, "height_m": 1.632, "driven_wheels": "rear", "powertrain": "bev",
        "max_torque_nm": 310, "motors": 1});
    let r = post(
        "/v1/trajectories?view=summary",
        &json!({"vehicle": {"specs": specs, "physics": {"variant": "extended"},
            "top_speed_limit_kmh": 160}, "road": {"surface": "dry"}}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v = r.json();
    let estimated = &v["vehicle"]["estimated"];
    // The reduction that turns the motor at 21 000 rpm at 160 km/h on 0.34 m wheels:
    // 2 199.11 rad/s × 0.34 m / 44.444 m/s = 16.824 (hand calculation).
    let g = estimated["motor/reduction_ratio"]["value"]
        .as_f64()
        .unwrap();
    assert!((g - 21_000.0 * std::f64::consts::PI / 30.0 * 0.34 / (160.0 / 3.6)).abs() < 1e-12);
    assert!((g - 16.824).abs() < 1e-3, "{g}");
    assert_eq!(estimated["efficiency"]["value"], 0.85);
    assert_eq!(estimated["drag_coefficient"]["value"], 0.28);
    assert_eq!(v["summary"]["equilibrium_speed_kmh"], 160.0);
    let t100 = v["summary"]["time_to_100_kmh_s"].as_f64().unwrap();
    let csv = "id,power_kw,max_torque_nm,motors,wheel_drive,carbody,width_m,height_m,empty_mass_kg,powertrain,top_speed_limit_kmh\n\
               q4,125,310,1,rear,suv/crossover,1.865,1.632,1985,bev,160\n";
    let r = fleet(csv).await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let row = r.first_row();
    // The table rounds to four decimals.
    assert!(
        (row["t0_100_s"].parse::<f64>().unwrap() - t100).abs() < 1e-4,
        "{row:?}"
    );
    assert_eq!(row["vmax_kmh"], "160");
    assert_eq!(row["gearing"], "one reduction, from top_speed_limit_kmh");
    // An electric drive's columns on a combustion car's row are refused, named.
    let csv = "id,power_kw,wheel_drive,carbody,width_m,height_m,empty_mass_kg,reduction_ratio\n\
               a,74,front,hatchback,1.76,1.51,1225,9\n";
    let r = fleet(csv).await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(pointers(&p), ["/lines/2/reduction_ratio"]);
}

#[tokio::test]
async fn an_electric_vtype_tops_out_at_the_limit() {
    let r = post(
        "/v1/sumo/vtype",
        &json!({"vehicle": electric(), "road": {"friction_coefficient": 1.1}}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let xml = String::from_utf8(r.body).unwrap();
    // maxSpeed is the limit, 160/3.6 = 44.444444 m/s (to the microsecond the writer rounds to).
    assert!(xml.contains("maxSpeed=\"44.444444\""), "{xml}");
    let table = |name: &str| -> Vec<f64> {
        let start = xml.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        let end = start + xml[start..].find('"').unwrap();
        xml[start..end]
            .split(' ')
            .map(|x| x.parse().unwrap())
            .collect()
    };
    let (speeds, accel) = (table("speedTable"), table("maxAccelProfile"));
    assert_eq!(*speeds.last().unwrap(), 44.444444);
    assert_eq!(*accel.last().unwrap(), 0.0);
    // SUMO's electric energy model, with the vehicle's own figures.
    for p in [
        "emissionClass=\"MMPEVEM\" mass=\"2000\"",
        "<param key=\"maximumTorque\" value=\"310\"/>",
        "<param key=\"maximumPower\" value=\"150000\"/>",
        "<param key=\"gearRatio\" value=\"11.5\"/>",
        "<param key=\"gearEfficiency\" value=\"0.9\"/>",
        "<param key=\"wheelRadius\" value=\"0.35\"/>",
    ] {
        assert!(xml.contains(p), "{p} in {xml}");
    }
    // At rest the motor's torque: a_0 = (η·T·G/r − R)/(δ·M), R = 9.8066·2000·1.25/1000·4.575.
    // The profile for SUMO's energy model takes it at the fastest mean speed of a 0.1 s step
    // from rest, v = 0.5 + a_0·0.05 m/s (u in km/h: R grows by Eq 29's c2 and drag terms),
    // 0.1 % under it.
    let k = 0.05 / (2000.0 * 0.35 * 0.35);
    let mass = (1.0 + k * 11.5 * 11.5) * 2000.0;
    let force = 0.9 * 310.0 * 11.5 / 0.35;
    let resistance = |u: f64| {
        9.8066 * 2000.0 * 1.25 / 1000.0 * (0.0328 * u + 4.575) + 0.047285 * 0.28 * 2.4 * u * u
    };
    let a0 = (force - resistance(0.0)) / mass;
    let u = (0.5 + a0 * 0.05) * 3.6;
    let want = 0.999 * (force - resistance(u)) / mass;
    assert!(
        (accel[0] - want).abs() < 1e-6,
        "{} against {want}",
        accel[0]
    );
}

#[tokio::test]
async fn an_electric_vtypes_energy_model_is_the_services_to_set() {
    for name in ["emissionClass", "mass"] {
        let r = post(
            "/v1/sumo/vtype",
            &json!({"vehicle": electric(), "attributes": {name: "x"}}),
        )
        .await;
        assert_eq!(r.status, 422, "{name}");
        assert_eq!(pointers(&r.json()), [format!("/attributes/{name}")]);
    }
    // A combustion car's emission class is the caller's.
    let r = post(
        "/v1/sumo/vtype",
        &json!({"vehicle": {"id": "dodge-intrepid-1995"}, "attributes": {"emissionClass": "HBEFA4/PC_petrol_Euro-4"}}),
    )
    .await;
    assert_eq!(r.status, 200);
    assert!(!String::from_utf8(r.body).unwrap().contains("MMPEVEM"));
}

#[tokio::test]
async fn a_battery_limit_and_an_axle_split_get_one_answer_as_json_and_as_a_fleet_row() {
    // A dual-motor car of 300 kW on a 220 kW battery, 40 % of its drive in front.
    let specs = json!({"power_kw": 300, "empty_mass_kg": 2100, "body": "suv_crossover",
        "width_m": 1.9, "height_m": 1.65, "driven_wheels": "all", "powertrain": "bev",
        "max_torque_nm": 600, "motors": 2, "battery_power_kw": 220, "front_axle_share": 0.4});
    let summary = |specs: Value| async move {
        let r = post(
            "/v1/trajectories/summary",
            &json!({"vehicle": {"specs": specs, "physics": {"variant": "extended"},
                "top_speed_limit_kmh": 200}, "road": {"surface": "dry"}}),
        )
        .await;
        assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
        r.json()["summary"]["time_to_100_kmh_s"].as_f64().unwrap()
    };
    let limited = summary(specs.clone()).await;
    let mut rated = specs.clone();
    rated.as_object_mut().unwrap().remove("battery_power_kw");
    // The battery's 220 kW, not the motors' 300: slower.
    assert!(limited > summary(rated).await + 0.2, "{limited}");
    let csv = "id,power_kw,max_torque_nm,motors,wheel_drive,carbody,width_m,height_m,empty_mass_kg,powertrain,top_speed_limit_kmh,battery_power_kw,front_axle_share\n\
               x,300,600,2,all,suv/crossover,1.9,1.65,2100,bev,200,220,0.4\n";
    let r = fleet(csv).await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let text = String::from_utf8(r.body).unwrap();
    let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    // The table's four decimals.
    assert!(
        (row[1].parse::<f64>().unwrap() - limited).abs() < 5e-5,
        "{text}"
    );
    // Refused, named: a split off an all-wheel drive, a battery on a combustion car's row.
    let mut rear = specs.clone();
    rear["driven_wheels"] = json!("rear");
    let r = post(
        "/v1/trajectories/summary",
        &json!({"vehicle": {"specs": rear, "physics": {"variant": "extended"}}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(pointers(&p), ["/vehicle/specs/front_axle_share"], "{p}");
    let csv = "id,power_kw,wheel_drive,carbody,width_m,height_m,empty_mass_kg,battery_power_kw\n\
               x,300,all,sedan,1.9,1.45,1800,220\n";
    let r = fleet(csv).await;
    assert_eq!(r.status, 422);
    assert!(String::from_utf8_lossy(&r.body).contains("/lines/2/battery_power_kw"));
}

#[tokio::test]
async fn the_get_forms_take_the_makers_limit() {
    // The BMW 740i under the extended physics tops out above 180 km/h; limited there, its
    // equilibrium speed is the limit, as a run and as the SUMO vType's maxSpeed (50 m/s).
    let own = get("/v1/vehicles/bmw-740i-1995/trajectory?physics=extended&until_time_s=1")
        .await
        .json();
    assert!(own["summary"]["equilibrium_speed_kmh"].as_f64().unwrap() > 200.0);
    let r =
        get("/v1/vehicles/bmw-740i-1995/trajectory?physics=extended&top_speed_limit_kmh=180").await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v = r.json();
    assert_eq!(v["summary"]["equilibrium_speed_kmh"], 180.0);
    assert!(v["summary"]["top_speed_kmh"].as_f64().unwrap() <= 180.0 + 1e-9);
    let r =
        get("/v1/vehicles/bmw-740i-1995/sumo-vtype?physics=extended&top_speed_limit_kmh=180").await;
    let xml = String::from_utf8(r.body).unwrap();
    assert!(xml.contains("maxSpeed=\"50"), "{xml}");
    // Under the paper's physics it is refused, named as the parameter.
    let r = get("/v1/vehicles/bmw-740i-1995/trajectory?top_speed_limit_kmh=180").await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(pointers(&p), ["/top_speed_limit_kmh"], "{p}");
}

#[tokio::test]
async fn a_combustion_cars_specs_refuse_an_electric_drives_figures_as_its_fleet_row_does() {
    // Once read as JSON and not at all (the fleet row refused them): now one verdict, named.
    for (field, x) in [
        ("motors", 2.0),
        ("reduction_ratio", 9.0),
        ("battery_power_kw", 200.0),
        ("front_axle_share", 0.4),
    ] {
        let mut specs = json!({"power_kw": 150, "empty_mass_kg": 1500, "body": "sedan",
            "width_m": 1.8, "height_m": 1.45, "driven_wheels": "all"});
        specs[field] = json!(x);
        let r = post(
            "/v1/trajectories/summary",
            &json!({"vehicle": {"specs": specs, "physics": {"variant": "extended"}}}),
        )
        .await;
        let p = r.problem(422, "invalid-input");
        assert_eq!(pointers(&p), [format!("/vehicle/specs/{field}")], "{p}");
        let csv = format!(
            "id,power_kw,empty_mass_kg,carbody,width_m,height_m,wheel_drive,{field}\na,150,1500,sedan,1.8,1.45,all,{x}\n"
        );
        let q = fleet(&csv).await.problem(422, "invalid-input");
        assert_eq!(pointers(&q), [format!("/lines/2/{field}")], "{q}");
        // The same rule (a table's detail leads with its line and column).
        let rule = p["errors"][0]["detail"].as_str().unwrap();
        assert_eq!(rule, "is an electric car's: give powertrain bev");
        assert!(
            q["errors"][0]["detail"].as_str().unwrap().ends_with(rule),
            "{q}"
        );
    }
    // A combustion engine's torque belongs to its gearing in JSON: not left unread in specs.
    let r = post(
        "/v1/trajectories/summary",
        &json!({"vehicle": {"specs": {"power_kw": 150, "empty_mass_kg": 1500, "body": "sedan",
            "width_m": 1.8, "height_m": 1.45, "driven_wheels": "all", "max_torque_nm": 300},
            "physics": {"variant": "extended"}}}),
    )
    .await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(pointers(&p), ["/vehicle/specs/max_torque_nm"], "{p}");
}
