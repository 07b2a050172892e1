//! A car governed at exactly 100 km/h reaches it (docs/electric.md, Eq 13.4): its 0–100 km/h
//! time in every form — the JSON run and its summary, the GET form, the fleet row — where a
//! run used to be refused with "100 km/h is not below" its top speed.

use crate::support::*;
use serde_json::json;

/// The Audi Q4 e-tron 40 of the development table (125 kW, 310 N·m, 1 985 kg, rear drive),
/// governed at 100 km/h.
fn governed() -> serde_json::Value {
    json!({"specs": {"power_kw": 125, "empty_mass_kg": 1985, "body": "suv_crossover",
        "width_m": 1.865, "height_m": 1.632, "driven_wheels": "rear", "powertrain": "bev",
        "max_torque_nm": 310, "motors": 1},
        "physics": {"variant": "extended"}, "top_speed_limit_kmh": 100})
}

#[tokio::test]
async fn a_car_governed_at_100_kmh_gets_its_time_in_every_form() {
    // The run to 100 km/h: it ends on the limit, the last row says why.
    let r = post(
        "/v1/trajectories",
        &json!({"vehicle": governed(), "road": {"surface": "dry"},
            "simulation": {"until": {"speed_kmh": 100}}}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let run = r.json();
    let speeds = run["speed_kmh"].as_array().unwrap();
    assert_eq!(speeds.last().unwrap().as_f64().unwrap(), 100.0);
    assert_eq!(
        run["limit"].as_array().unwrap().last().unwrap(),
        "speed_limit"
    );
    let t100 = run["summary"]["time_to_100_kmh_s"].as_f64().unwrap();
    let t_end = run["t_s"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .as_f64()
        .unwrap();
    assert_eq!(t100, t_end, "the step that reaches the limit ends at it");
    // The summary operation: the same time, the limit as the top speed.
    let r = post(
        "/v1/trajectories/summary",
        &json!({"vehicle": governed(), "road": {"surface": "dry"}}),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let summary = r.json();
    assert_eq!(summary["summary"]["time_to_100_kmh_s"].as_f64(), Some(t100));
    assert_eq!(summary["summary"]["equilibrium_speed_kmh"], 100.0);
    // The GET form: a catalogue car under the extended physics, governed at 100 km/h.
    let r = get(
        "/v1/vehicles/bmw-740i-1995/trajectory?physics=extended&top_speed_limit_kmh=100&until_speed_kmh=100",
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert!(r.json()["summary"]["time_to_100_kmh_s"].as_f64().is_some());
    // The fleet row: a time, no note, within the table's four decimals of the JSON's.
    let csv = "id,power_kw,max_torque_nm,motors,wheel_drive,carbody,width_m,height_m,empty_mass_kg,powertrain,top_speed_limit_kmh\n\
               q4,125,310,1,rear,suv/crossover,1.865,1.632,1985,bev,100\n";
    let r = send(body_request(
        "/v1/fleet/predictions",
        "text/csv",
        csv.into(),
    ))
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let row = r.first_row();
    let t = row["t0_100_s"].parse::<f64>().unwrap();
    assert!((t - t100).abs() < 1e-4, "{row:?}");
    assert_eq!(row["vmax_kmh"], "100");
    assert_eq!(row["note"], "");
}

#[tokio::test]
async fn above_the_limit_the_run_is_still_refused() {
    let r = post(
        "/v1/trajectories",
        &json!({"vehicle": governed(), "road": {"surface": "dry"},
            "simulation": {"until": {"speed_kmh": 100.5}}}),
    )
    .await;
    let p = r.problem(422, "unreachable");
    assert_eq!(pointers(&p), ["/simulation/until/speed_kmh"], "{p}");
}
