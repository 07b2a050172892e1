//! An electric drive and a top-speed limit through the JSON vehicle (docs/api.md): the numbers
//! of docs/model.md §13 by hand, the limit held, and both refused under the paper's physics.

use crate::support::*;
use serde_json::{json, Value};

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
