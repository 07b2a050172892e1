//! The integrator (Eq 24–25, 33, 35): the paper's explicit step, from a scenario to a run.

use super::driver::{alpha_for_step, Driver};
use super::equilibrium::{equilibrium_speed_mps, reaches, reaches_under};
use super::extended::traction::Geared;
use super::extended::ShiftState;
use super::forces::CannotClimb;
use super::grade::GradeProfile;
use super::propulsion::{Paper, Propulsion};
use super::road::Road;
use super::run::{step_time, Record, Run, StopReason, Summary};
use super::simulation::{steps_for_time, Simulation, StopCondition};
use super::step::step;
use super::tally::{Tally, WithColumns};
use super::vehicle::Vehicle;
use crate::cancel::Cancel;
use crate::error::ModelError;
use crate::units::{kmh_to_mps, mps_to_kmh};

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
    /// Whether the caller still waits: every run of this scenario looks now and then.
    pub cancel: Cancel,
}

impl Scenario {
    /// The scenario, never cancelled ([`Scenario::with_cancel`] gives it a token).
    pub fn new(vehicle: Vehicle, road: Road, driver: Driver, simulation: Simulation) -> Self {
        Self {
            vehicle,
            road,
            driver,
            simulation,
            cancel: Cancel::never(),
        }
    }

    /// The scenario, its runs stopped at their next look once `cancel` is set.
    pub fn with_cancel(self, cancel: Cancel) -> Self {
        Self { cancel, ..self }
    }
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
/// use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
/// use accel_model::dynamics::{simulate, Driver, Scenario, Simulation, StopReason};
/// use accel_model::dynamics::road::Road;
/// // Table 1: the 1995 Dodge Intrepid.
/// let vehicle = Vehicle::new(VehicleSpec { power_kw: 120.1, efficiency: 0.68, mass_kg: 2040.0,
///     tractive_axle_fraction: 0.535, frontal_area_m2: 2.3, drag_coefficient: 0.31,
///     power_factor: PowerFactor::FULL }).unwrap();
/// let run = simulate(&Scenario::new(vehicle, Road::flat(), Driver::default(),
///     Simulation::paper_default())).unwrap();
/// assert_eq!(run.summary.stop, StopReason::Equilibrium);
/// assert!(run.summary.final_speed_mps * 3.6 > 190.0);
/// ```
pub fn simulate(s: &Scenario) -> Result<Run, ModelError> {
    let mut rows = WithColumns::new();
    let summary = run_into(s, &mut rows, None)?;
    Ok(Run {
        trajectory: rows.trajectory,
        summary,
    })
}

/// The run of [`simulate`] without its columns: its summary, and where each of
/// `speeds_mps` was first reached (as [`super::Trajectory::first_reaching`] finds it). The same
/// steps, none of the columns' memory: for answers that need no columns.
///
/// # Errors
/// As [`simulate`].
pub fn simulate_summary(s: &Scenario, speeds_mps: &[f64]) -> Result<(Summary, Tally), ModelError> {
    let mut tally = Tally::new(speeds_mps);
    let summary = run_into(s, &mut tally, None)?;
    Ok((summary, tally))
}

/// [`simulate_summary`] for a caller that has solved `u_f` where the road's profile ends
/// already (`end_equilibrium`, [`equilibrium_speed_mps`] on the profile's end grade), so
/// that it is solved once.
///
/// # Errors
/// As [`simulate`].
pub(crate) fn simulate_summary_knowing(
    s: &Scenario,
    speeds_mps: &[f64],
    end_equilibrium: Result<f64, CannotClimb>,
) -> Result<(Summary, Tally), ModelError> {
    let mut tally = Tally::new(speeds_mps);
    let summary = run_into(s, &mut tally, Some(end_equilibrium))?;
    Ok((summary, tally))
}

/// The integration of [`simulate`], each row given to `out`, and the summary `out` makes;
/// `known_end` is `u_f` on the profile's end grade when the caller has it.
fn run_into<R: Record>(
    s: &Scenario,
    out: &mut R,
    known_end: Option<Result<f64, CannotClimb>>,
) -> Result<Summary, ModelError> {
    let (vehicle, road, sim) = (&s.vehicle, &s.road, &s.simulation);
    let grade_profile = road.grade();
    let dt = sim.dt_s();
    let gamma = s.driver.acceleration_factor();
    let gamma_over_m = gamma / vehicle.spec().mass_kg;
    let extension = vehicle.extension();
    let alpha = s.driver.smoothing_alpha().map(|a| alpha_for_step(a, dt));
    // u_f where the profile ends (§3): the summary reports it, and the speed-based criteria
    // and targets need it.
    let end_grade = grade_profile.end_grade();
    let end_equilibrium =
        known_end.unwrap_or_else(|| equilibrium_speed_mps(vehicle, road, end_grade));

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
            // (On a constant grade that is where it ends: u_f solved once.)
            let ceiling = if least == end_grade {
                end_equilibrium
            } else {
                equilibrium_speed_mps(vehicle, road, least)
            }
            .map_err(|e| unreachable(UNTIL_SPEED, e.to_string()))?;
            if !reaches(vehicle, target, ceiling) && target > sim.initial_speed_mps() {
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
    out.start(capacity, dt, extension.is_some());
    let steps = Steps {
        grade_profile,
        dt,
        alpha,
        initial_speed_mps: sim.initial_speed_mps(),
        max_steps: sim.max_steps(),
        cancel: &s.cancel,
    };
    let until = Until {
        condition: sim.until(),
        time_steps,
        target,
        end_x,
        end_equilibrium,
        criterion_equilibrium_mps,
        limit_mps: extension.and_then(|e| e.top_speed_limit_mps()),
    };
    // The traction chosen once, not matched at each step: a loop for each.
    let stop = match extension {
        None => until.run(
            &steps,
            out,
            Paper {
                vehicle,
                road,
                gamma_over_m,
            },
        ),
        Some(ext) => until.run(
            &steps,
            out,
            Geared {
                vehicle,
                road,
                ext,
                gamma,
                shift: ShiftState::default(),
                dt,
            },
        ),
    }?;
    let crossover = match extension {
        None => vehicle.crossover_speed_mps(road.spec().friction_coefficient),
        // Extended physics (docs/model.md §10): where the run first turns from the friction
        // limit to the engine's.
        Some(_) => out.friction_to_power_mps(),
    };
    Ok(out.summary(stop, crossover, end_equilibrium.ok()))
}

/// A stop condition the vehicle cannot meet, at `field`.
fn unreachable(field: &str, reason: String) -> ModelError {
    ModelError::Unreachable {
        field: field.to_owned(),
        reason,
    }
}

/// The stop condition and what it needs, known before the run.
struct Until {
    condition: StopCondition,
    time_steps: usize,
    target: f64,
    end_x: f64,
    end_equilibrium: Result<f64, CannotClimb>,
    criterion_equilibrium_mps: Option<f64>,
    /// The maker's top-speed limit, which a run reaches (Eq 13.4).
    limit_mps: Option<f64>,
}

impl Until {
    /// The run's steps under `propulsion` until this condition: one loop for each condition.
    #[inline(always)]
    fn run<R: Record, P: Propulsion>(
        &self,
        steps: &Steps,
        out: &mut R,
        propulsion: P,
    ) -> Result<StopReason, ModelError> {
        let (time_steps, target, end_x) = (self.time_steps, self.target, self.end_x);
        let (end_equilibrium, criterion_equilibrium_mps) =
            (self.end_equilibrium, self.criterion_equilibrium_mps);
        let no_check = |_: f64| Ok(());
        match self.condition {
            StopCondition::Time { .. } => steps.run(
                propulsion,
                out,
                |k, _, _, _, _| k >= time_steps,
                StopReason::Time,
                no_check,
            ),
            StopCondition::Distance { .. } => steps.run(
                propulsion,
                out,
                |_, x, _, _, _| x >= target,
                StopReason::Distance,
                no_check,
            ),
            StopCondition::Speed { speed_kmh } => {
                let mut checked_end = false;
                steps.run(
                propulsion,
                out,
                |_, _, v, _, _| v >= target,
                StopReason::Speed,
                |x| {
                    if !checked_end && x >= end_x {
                        // Beyond the profile's end the grade is constant: the speed tends
                        // monotonically to that grade's equilibrium, which must exceed the
                        // target.
                        checked_end = true;
                        let uf = end_equilibrium
                            .map_err(|e| unreachable(UNTIL_SPEED, e.to_string()))?;
                        if !reaches_under(self.limit_mps, target, uf) {
                            return Err(unreachable(
                                UNTIL_SPEED,
                                format!(
                                    "{speed_kmh} km/h is not below {:.3} km/h, the equilibrium speed on the grade where the profile ends",
                                    mps_to_kmh(uf)
                                ),
                            ));
                        }
                    }
                    Ok(())
                },
            )
            }
            // Not during a shift: the engine is off, not in balance.
            StopCondition::Equilibrium(c) => steps.run(
                propulsion,
                out,
                |_, _, v, a, shifting| !shifting && c.is_met(a, v, criterion_equilibrium_mps),
                StopReason::Equilibrium,
                no_check,
            ),
        }
    }
}

/// What each step of a run reads.
struct Steps<'a> {
    grade_profile: &'a GradeProfile,
    dt: f64,
    alpha: Option<f64>,
    initial_speed_mps: f64,
    max_steps: usize,
    cancel: &'a Cancel,
}

impl Steps<'_> {
    /// The steps, each row given to `out`, until `met(k, x, v, a, shifting)` holds (then
    /// `reason`) or the vehicle cannot move; `after(x)` checks each row that does not stop.
    #[inline(always)]
    fn run<R: Record, P: Propulsion>(
        &self,
        mut propulsion: P,
        out: &mut R,
        met: impl Fn(usize, f64, f64, f64, bool) -> bool,
        reason: StopReason,
        mut after: impl FnMut(f64) -> Result<(), ModelError>,
    ) -> Result<StopReason, ModelError> {
        let dt = self.dt;
        let (mut x, mut v) = (0.0_f64, self.initial_speed_mps);
        let mut smoothed = 0.0_f64;
        // The grade of a constant profile, read once (the lookup was not inlined: 3 % of a run).
        let constant_grade = match self.grade_profile {
            GradeProfile::Constant(g) => Some(*g),
            _ => None,
        };
        for k in 0..=self.max_steps {
            if self.cancel.stops_at(k) {
                return Err(ModelError::Cancelled);
            }
            // Only a record of every row and the shifts read each step's time.
            let t = if R::TIMES || P::READS_TIME {
                step_time(k, dt)
            } else {
                0.0
            };
            let grade = match constant_grade {
                Some(g) => g,
                None => self.grade_profile.grade_at(x),
            };
            let (f, raw, shifting) = propulsion.at(v, grade, t);
            let a = smooth(self.alpha, raw, &mut smoothed);
            out.push(k, t, x, v, a, grade, &f);
            if v <= 0.0 && raw <= 0.0 && a <= 0.0 {
                return Ok(StopReason::CannotMove);
            }
            if met(k, x, v, a, shifting) {
                return Ok(reason);
            }
            after(x)?;
            (x, v) = step(x, v, a, dt); // Eq 24–25
        }
        Err(step_limit(self.max_steps))
    }
}

/// The acceleration that drives the step: `raw`, or with smoothing `α·raw + (1 − α)·ã`
/// (Eq 35), `smoothed` (ã, 0 at the start) carried from step to step.
#[inline(always)]
fn smooth(alpha: Option<f64>, raw: f64, smoothed: &mut f64) -> f64 {
    match alpha {
        Some(alpha) => {
            *smoothed = alpha * raw + (1.0 - alpha) * *smoothed;
            *smoothed
        }
        None => raw,
    }
}

/// The error of a run whose stop condition is not met within `max_steps` steps.
pub(super) fn step_limit(max_steps: usize) -> ModelError {
    ModelError::StepLimit {
        limit: max_steps,
        detail: "the stop condition was not met".into(),
    }
}
