//! A car governed at its maker's limit reaches it (Eq 13.4, docs/electric.md): the step that
//! would pass the limit lands on it to the bit, so a run to exactly that speed stops there, and
//! a car governed at 100 km/h has a 0–100 km/h time. A car whose own top speed is the target
//! only tends to it and is refused, as before.

use crate::electric::electric;
use crate::support::cars::{road, run_for};

use accel_model::dynamics::equilibrium::reaches;
use accel_model::dynamics::forces::Limit;
use accel_model::dynamics::StopCondition;
use accel_model::dynamics::{equilibrium_speed_mps, simulate, Driver, Scenario, Simulation};
use accel_model::fleet::predict;
use accel_model::ModelError;

fn to_speed(kmh: f64, limit_kmh: Option<f64>) -> Result<accel_model::dynamics::Run, ModelError> {
    simulate(&Scenario::new(
        electric(0.0, limit_kmh),
        road(1.1),
        Driver::default(),
        Simulation::new(0.1, 0.0, StopCondition::Speed { speed_kmh: kmh }, 100_000).unwrap(),
    ))
}

#[test]
fn a_car_governed_at_100_kmh_reaches_it_at_the_step_that_would_pass_it() {
    let limit = 100.0 / 3.6;
    let run = to_speed(100.0, Some(100.0)).expect("a governed car reaches its limit");
    let t = &run.trajectory;
    // The last row is the limit to the bit, and says so; no row passes it.
    assert_eq!(t.speed_mps.last(), Some(&limit));
    assert_eq!(t.limit.last(), Some(&Limit::SpeedLimit));
    assert!(t.speed_mps.iter().all(|&v| v <= limit));
    // Identity: the unlimited car's rows up to there, and the governed car's 0–100 km/h time
    // is the time of the unlimited car's first row at or above 100 km/h (that step, cut at the
    // limit, ends on it: its interpolation weight is 1).
    let free = run_for(electric(0.0, None), road(1.1), 30.0);
    let k = free
        .trajectory
        .speed_mps
        .iter()
        .position(|&v| v >= limit)
        .unwrap();
    assert_eq!(t.speed_mps.len(), k + 1);
    assert_eq!(&t.speed_mps[..k], &free.trajectory.speed_mps[..k]);
    let (t100, _) = run.summary.to_100_kmh.expect("a 0–100 km/h time");
    assert_eq!(t100, free.trajectory.t_s[k]);
    // The unlimited car crosses 100 km/h within that step: its interpolated time is earlier.
    let (free_t100, _) = free.summary.to_100_kmh.unwrap();
    assert!(free_t100 < t100 && t100 - free_t100 < 0.1);
}

#[test]
fn the_fleet_prediction_of_a_car_governed_at_100_kmh_has_its_time() {
    let governed = electric(0.0, Some(100.0));
    let p = predict(&governed, &road(1.1), 100_000).unwrap();
    let run = to_speed(100.0, Some(100.0)).unwrap();
    assert_eq!(p.t0_100_s, run.summary.to_100_kmh.map(|(t, _)| t));
    assert_eq!(p.x0_100_m, run.summary.to_100_kmh.map(|(_, x)| x));
    // Its top speed is the limit (never above it).
    assert!((p.vmax_kmh - 100.0).abs() < 1e-9, "{}", p.vmax_kmh);
    // Governed at 99 km/h it never reaches 100 km/h: no time, as before.
    let p99 = predict(&electric(0.0, Some(99.0)), &road(1.1), 100_000).unwrap();
    assert_eq!(p99.t0_100_s, None);
}

#[test]
fn a_car_that_only_tends_to_the_target_is_refused_as_before() {
    // Without a limit the equilibrium is tended to and never reached: a run to it is refused,
    // and one to the governed car's limit too where the limit is above the speed asked.
    let free = electric(0.0, None);
    let uf = equilibrium_speed_mps(&free, &road(1.1), 0.0).unwrap();
    assert!(!reaches(&free, uf, uf));
    let governed = electric(0.0, Some(100.0));
    assert!(reaches(&governed, 100.0 / 3.6, 100.0 / 3.6));
    assert!(!reaches(&governed, 100.0 / 3.6 + 1e-9, 100.0 / 3.6));
    assert!(matches!(
        to_speed(100.1, Some(100.0)),
        Err(ModelError::Unreachable { .. })
    ));
}
