//! The integrator (Eq 24–25, 33, 35): the paper's explicit step, from a scenario to a run.

use super::driver::{alpha_for_step, Driver};
use super::equilibrium::equilibrium_speed_mps;
use super::extended::{traction, ShiftState};
use super::forces::forces;
use super::grade::GradeProfile;
use super::road::Road;
use super::run::{Record, Run, StopReason, Summary, Trajectory};
use super::simulation::{steps_for_time, Simulation, StopCondition};
use super::tally::Tally;
use super::vehicle::Vehicle;
use crate::model::cancel;
use crate::model::error::ModelError;
use crate::model::numeric::round_half_away;
use crate::model::units::{kmh_to_mps, mps_to_kmh};

/// A vehicle on a road with a driver, integrated as the simulation says.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The road.
    pub road: Road,
    /// The driver.
    pub driver: Driver,
    /// The integration.
    pub simulation: Simulation,
}

/// Where the run's own errors point, from the scenario's root.
const UNTIL_SPEED: &str = "simulation/until/speed_kmh";
const UNTIL_EQUILIBRIUM: &str = "simulation/until/equilibrium";

/// Runs the dynamics model step for step as the paper integrates it (Eq 24–25, 33, 35):
/// `a_n = γ·(F(v_{n−1}) − R(v_{n−1}, G(x_{n−1})))/M`, `v_n = max(0, v_{n−1} + a_n·Δt)`,
/// `x_n = x_{n−1} + v_n·Δt`; with smoothing, `ã_n = α·a_n + (1 − α)·ã_{n−1}` (ã_0 = 0)
/// drives the speed update instead.
///
/// # Errors
/// [`ModelError::Unreachable`] for a speed target above what the vehicle can reach, or an
/// equilibrium criterion that needs `u_f` on a grade the vehicle cannot climb;
/// [`ModelError::StepLimit`] when the stop condition is not met within the bound.
///
/// ```
/// use accel_profiles::catalogue::Catalogue;
/// use accel_profiles::model::dynamics::{simulate, Driver, Scenario, Simulation, StopReason};
/// use accel_profiles::model::dynamics::road::Road;
/// let vehicle = Catalogue::builtin().vehicle("dodge-intrepid-1995").unwrap().vehicle.clone();
/// let run = simulate(&Scenario { vehicle, road: Road::flat(), driver: Driver::default(),
///     simulation: Simulation::paper_default() }).unwrap();
/// assert_eq!(run.summary.stop, StopReason::Equilibrium);
/// assert!(run.summary.final_speed_mps * 3.6 > 190.0);
/// ```
pub fn simulate(s: &Scenario) -> Result<Run, ModelError> {
    let mut trajectory = Trajectory::default();
    let summary = run_into(s, &mut trajectory)?;
    Ok(Run {
        trajectory,
        summary,
    })
}

/// The run of [`simulate`] without its columns: its summary, and where each of
/// `speeds_mps` was first reached (as [`Trajectory::first_reaching`] finds it). The same
/// steps, none of the columns' memory: for answers that need no columns.
///
/// # Errors
/// As [`simulate`].
pub fn simulate_summary(s: &Scenario, speeds_mps: &[f64]) -> Result<(Summary, Tally), ModelError> {
    let mut tally = Tally::new(speeds_mps);
    let summary = run_into(s, &mut tally)?;
    Ok((summary, tally))
}

/// The integration of [`simulate`], each row given to `out`, and the summary `out` makes.
fn run_into<R: Record>(s: &Scenario, out: &mut R) -> Result<Summary, ModelError> {
    let (vehicle, road, sim) = (&s.vehicle, &s.road, &s.simulation);
    let grade_profile = road.grade();
    let dt = sim.dt_s();
    let gamma = s.driver.acceleration_factor();
    let gamma_over_m = gamma / vehicle.spec().mass_kg;
    let extension = vehicle.extension();
    let mut shift = ShiftState::default();
    let alpha = s.driver.smoothing_alpha().map(|a| alpha_for_step(a, dt));
    // u_f where the profile ends (§3): the summary reports it, and the speed-based criteria
    // and targets need it.
    let end_equilibrium = equilibrium_speed_mps(vehicle, road, grade_profile.end_grade());
    let unreachable = |field: &str, reason: String| ModelError::Unreachable {
        field: field.to_owned(),
        reason,
    };

    // What the stop condition needs to know before the run.
    let mut time_steps = usize::MAX;
    let mut target = f64::INFINITY;
    let mut criterion_equilibrium_mps = None;
    match sim.until() {
        StopCondition::Time { t_s } => time_steps = steps_for_time(t_s, dt),
        StopCondition::Distance { x_m } => target = x_m,
        StopCondition::Speed { speed_kmh } => {
            target = kmh_to_mps(speed_kmh);
            // No run goes faster than the equilibrium speed of the road's least grade.
            let (least, _) = grade_profile.grade_range();
            let ceiling = equilibrium_speed_mps(vehicle, road, least)
                .map_err(|e| unreachable(UNTIL_SPEED, e.to_string()))?;
            if target >= ceiling && target > sim.initial_speed_mps() {
                return Err(unreachable(
                    UNTIL_SPEED,
                    format!(
                        "{speed_kmh} km/h is not below {:.3} km/h, the equilibrium speed on the road's least grade ({:.4} %)",
                        mps_to_kmh(ceiling),
                        least * 100.0
                    ),
                ));
            }
        }
        StopCondition::Equilibrium(c) => {
            if c.needs_equilibrium_speed() {
                criterion_equilibrium_mps = Some(
                    end_equilibrium.map_err(|e| unreachable(UNTIL_EQUILIBRIUM, e.to_string()))?,
                );
            }
        }
    }
    let end_x = grade_profile.end_distance_m();
    let capacity = if time_steps == usize::MAX {
        4096
    } else {
        time_steps + 1
    }
    .min(sim.max_steps() + 1);
    out.reserve(capacity);
    let finish = |out: &R, stop: StopReason| {
        let crossover = match extension {
            None => vehicle.crossover_speed_mps(road.spec().friction_coefficient),
            // Extended physics (docs/model.md §10): where the run first turns from the
            // friction limit to the engine's.
            Some(_) => out.friction_to_power_mps(),
        };
        Ok(out.summary(stop, crossover, end_equilibrium.ok()))
    };

    let (mut t, mut x, mut v) = (0.0_f64, 0.0_f64, sim.initial_speed_mps());
    let mut smoothed = 0.0_f64;
    let mut checked_end = false;
    // The grade of a constant profile, read once (the lookup was not inlined: 3 % of a run).
    let constant_grade = match grade_profile {
        GradeProfile::Constant(g) => Some(*g),
        _ => None,
    };
    for k in 0..=sim.max_steps() {
        if k % cancel::CHECK_EVERY == cancel::CHECK_EVERY - 1 && cancel::is_cancelled() {
            return Err(ModelError::Cancelled);
        }
        let grade = match constant_grade {
            Some(g) => g,
            None => grade_profile.grade_at(x),
        };
        let (f, raw, shifting) = match extension {
            None => {
                let f = forces(vehicle, road, v, grade);
                (f, gamma_over_m * f.net_n(), false)
            }
            Some(e) => {
                shift.select(e, vehicle.spec().power_kw, v, t);
                let shifting = shift.is_shifting(t);
                let step = traction::traction(vehicle, road, e, &shift, shifting, v, grade);
                (step.forces, gamma * step.accel_mps2, shifting)
            }
        };
        let a = match alpha {
            Some(alpha) => {
                smoothed = alpha * raw + (1.0 - alpha) * smoothed;
                smoothed
            }
            None => raw,
        };
        out.push(t, x, v, a, grade, &f);

        let stop = if v <= 0.0 && raw <= 0.0 && a <= 0.0 {
            Some(StopReason::CannotMove)
        } else {
            match sim.until() {
                StopCondition::Time { .. } => (k >= time_steps).then_some(StopReason::Time),
                StopCondition::Distance { .. } => (x >= target).then_some(StopReason::Distance),
                StopCondition::Speed { .. } => (v >= target).then_some(StopReason::Speed),
                // Not during a shift: the engine is off, not in balance.
                StopCondition::Equilibrium(c) => (!shifting
                    && c.is_met(a, v, criterion_equilibrium_mps))
                .then_some(StopReason::Equilibrium),
            }
        };
        if let Some(reason) = stop {
            return finish(out, reason);
        }
        if let StopCondition::Speed { speed_kmh } = sim.until() {
            if !checked_end && x >= end_x {
                // Beyond the profile's end the grade is constant: the speed tends
                // monotonically to that grade's equilibrium, which must exceed the target.
                checked_end = true;
                let uf = end_equilibrium.map_err(|e| unreachable(UNTIL_SPEED, e.to_string()))?;
                if uf <= target {
                    return Err(unreachable(
                        UNTIL_SPEED,
                        format!(
                            "{speed_kmh} km/h is not below {:.3} km/h, the equilibrium speed on the grade where the profile ends",
                            mps_to_kmh(uf)
                        ),
                    ));
                }
            }
        }
        v = (v + a * dt).max(0.0); // Eq 24; the speed never goes below 0.
        x += v * dt; // Eq 25, with the new speed.
                     // Rounded to the nanosecond so that 3·0.1 s reads 0.3 s, not 0.30000000000000004 s.
        t = round_half_away((k + 1) as f64 * dt * 1e9) / 1e9;
    }
    Err(ModelError::StepLimit {
        limit: sim.max_steps(),
        detail: "the stop condition was not met".into(),
    })
}
