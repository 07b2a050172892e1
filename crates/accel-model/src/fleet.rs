//! What a fleet table asks of each vehicle (docs/model.md §11.3): the 0–100 km/h time, the
//! top speed, and what explains them, from one run from rest on a flat road.

use crate::dynamics::equilibrium::{equilibrium_speed_mps, reaches};
use crate::dynamics::integrate::simulate_summary_knowing;
use crate::dynamics::road::Road;
use crate::dynamics::vehicle::Vehicle;
use crate::dynamics::{simulate_summary, Driver, Scenario, Simulation, StopCondition};
use crate::error::ModelError;
use crate::units::{kmh_to_mps, mps_to_kmh};

/// 60 mph in km/h (60 × 1.609344).
pub const MPH60_KMH: f64 = 96.56064;

/// The prediction for one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// Time to 100 km/h, s (linear between the steps that bracket it); none if 100 km/h is
    /// not below the top speed (a car governed at exactly 100 km/h reaches it).
    pub t0_100_s: Option<f64>,
    /// Time to 60 mph, s.
    pub t0_60mph_s: Option<f64>,
    /// Distance to 100 km/h, m.
    pub x0_100_m: Option<f64>,
    /// Top speed: the equilibrium speed on the flat, km/h.
    pub vmax_kmh: f64,
    /// The speed where the engine takes over from friction, km/h, if below 100 km/h.
    pub crossover_kmh: Option<f64>,
}

/// Runs the vehicle from rest on `road` (its grade at 0) with the paper's step (0.1 s) to
/// 100 km/h, and finds its top speed.
///
/// # Errors
/// [`ModelError::Unreachable`] when the vehicle cannot move on the road;
/// [`ModelError::StepLimit`] beyond `max_steps`.
pub fn predict(vehicle: &Vehicle, road: &Road, max_steps: usize) -> Result<Prediction, ModelError> {
    let start_grade = road.grade().grade_at(0.0);
    let start_equilibrium = equilibrium_speed_mps(vehicle, road, start_grade);
    let uf = start_equilibrium.map_err(|e| ModelError::Unreachable {
        field: "vehicle".into(),
        reason: e.to_string(),
    })?;
    let vmax_kmh = mps_to_kmh(uf);
    // A car governed at 100 km/h reaches it (Eq 13.4); one whose own top speed is 100 km/h
    // only tends to it.
    let target = if reaches(vehicle, kmh_to_mps(100.0), uf) {
        100.0
    } else {
        MPH60_KMH.min(vmax_kmh * 0.999)
    };
    let simulation = Simulation::new(
        0.1,
        0.0,
        StopCondition::Speed { speed_kmh: target },
        max_steps,
    )?;
    let scenario = Scenario::new(vehicle.clone(), road.clone(), Driver::default(), simulation);
    let speeds = [kmh_to_mps(MPH60_KMH)];
    // On a road of one grade (the fleet's flat road) the run's u_f is this one: solved once.
    let (summary, tally) = if road.grade().end_grade() == start_grade {
        simulate_summary_knowing(&scenario, &speeds, start_equilibrium)?
    } else {
        simulate_summary(&scenario, &speeds)?
    };
    let to100 = summary.to_100_kmh;
    Ok(Prediction {
        t0_100_s: to100.map(|(t, _)| t),
        x0_100_m: to100.map(|(_, x)| x),
        t0_60mph_s: tally.reached(0).map(|(t, _)| t),
        vmax_kmh,
        crossover_kmh: summary.crossover_speed_mps.map(mps_to_kmh),
    })
}
