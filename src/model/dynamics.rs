//! The Rakha–Lucic vehicle dynamics model (§1: Eq 20–33, 35): forces and the integrator.

use super::equilibrium::{equilibrium_speed_mps, EquilibriumCriterion};
use super::error::{check_range, ModelError};
use super::road::Road;
use super::units::{mps_to_kmh, C1, G_MPS2};
use super::vehicle::Vehicle;

/// The paper's step, s: smoothing factors are given per step of this length (Eq 35).
pub const PAPER_DT_S: f64 = 0.1;
/// Default bound on the number of integration steps of one run.
pub const DEFAULT_MAX_STEPS: usize = 1_000_000;

/// Which limit sets the tractive force (Eq 26).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Limit {
    /// `3600·η·β·P/u`: the engine's power.
    Power,
    /// `9.8066·M_ta·μ`: tyre–pavement friction.
    Friction,
}

/// The forces on the vehicle at one speed and grade, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forces {
    /// Tractive force `F = min(power limit, friction limit)` (Eq 26).
    pub tractive_n: f64,
    /// The limit that sets `F`.
    pub limit: Limit,
    /// Aerodynamic resistance `c1·C_d·C_h·A_f·u²` (Eq 29).
    pub aero_n: f64,
    /// Rolling resistance `9.8066·M·(C_r/1000)·(c2·u + c3)` (Eq 29, with the `/1000` the
    /// paper omits).
    pub rolling_n: f64,
    /// Grade resistance `9.8066·M·G` (Eq 29, `sin θ ≈ G`).
    pub grade_n: f64,
}

impl Forces {
    /// Total resistance `R = aero + rolling + grade`, N (Eq 29).
    #[inline]
    pub fn resistance_n(&self) -> f64 {
        self.aero_n + self.rolling_n + self.grade_n
    }

    /// Net force `F − R`, N.
    #[inline]
    pub fn net_n(&self) -> f64 {
        self.tractive_n - self.resistance_n()
    }
}

/// Tractive force and the three resistance parts at `speed_mps` on grade `grade` (fraction).
///
/// ```
/// use accel_profiles::catalogue::Catalogue;
/// use accel_profiles::model::{dynamics::{forces, Limit}, road::Road};
/// let intrepid = Catalogue::builtin().vehicle("dodge-intrepid-1995").unwrap().vehicle.clone();
/// let f = forces(&intrepid, &Road::flat(), 0.0, 0.0);
/// assert_eq!(f.limit, Limit::Friction); // at rest the power term is infinite (Eq 26)
/// assert!((f.tractive_n - 9.8066 * 0.535 * 2040.0 * 0.6).abs() < 1e-9);
/// ```
#[inline]
pub fn forces(vehicle: &Vehicle, road: &Road, speed_mps: f64, grade: f64) -> Forces {
    let v = vehicle.spec();
    let r = road.spec();
    let u = mps_to_kmh(speed_mps);
    let friction = vehicle.friction_limit_n(r.friction_coefficient);
    let (tractive_n, limit) = if speed_mps > 0.0 {
        let power = vehicle.power_limit_n(speed_mps);
        if power < friction {
            (power, Limit::Power)
        } else {
            (friction, Limit::Friction)
        }
    } else {
        (friction, Limit::Friction)
    };
    Forces {
        tractive_n,
        limit,
        aero_n: C1 * v.drag_coefficient * r.altitude_coefficient * v.frontal_area_m2 * u * u,
        rolling_n: G_MPS2 * v.mass_kg * (r.rolling_cr / 1000.0) * (r.rolling_c2 * u + r.rolling_c3),
        grade_n: G_MPS2 * v.mass_kg * grade,
    }
}

/// The driver: how much of the vehicle's maximum acceleration is used, and smoothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Driver {
    acceleration_factor: f64,
    smoothing_alpha: Option<f64>,
}

impl Default for Driver {
    fn default() -> Self {
        Self {
            acceleration_factor: 1.0,
            smoothing_alpha: None,
        }
    }
}

impl Driver {
    /// `acceleration_factor` γ in (0, 1] (Eq 33: 1 is maximum acceleration);
    /// `smoothing_alpha` α in (0, 1] per 0.1 s step (Eq 35; the paper's 0.08), or none.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `acceleration_factor` or `smoothing_alpha`.
    pub fn new(acceleration_factor: f64, smoothing_alpha: Option<f64>) -> Result<Self, ModelError> {
        check_range(
            "acceleration_factor",
            acceleration_factor,
            0.0,
            true,
            1.0,
            false,
        )?;
        if let Some(a) = smoothing_alpha {
            check_range("smoothing_alpha", a, 0.0, true, 1.0, false)?;
        }
        Ok(Self {
            acceleration_factor,
            smoothing_alpha,
        })
    }

    /// γ.
    pub fn acceleration_factor(&self) -> f64 {
        self.acceleration_factor
    }

    /// α per 0.1 s, if smoothing is on.
    pub fn smoothing_alpha(&self) -> Option<f64> {
        self.smoothing_alpha
    }
}

/// α for a step of `dt_s`, from α per 0.1 s: `1 − (1 − α)^(Δt/0.1)`, so that the smoothing's
/// time constant does not depend on the step (§1, Eq 35).
///
/// ```
/// use accel_profiles::model::dynamics::alpha_for_step;
/// assert!((alpha_for_step(0.08, 0.1) - 0.08).abs() < 1e-15);
/// // Two 0.05 s steps smooth as much as one 0.1 s step.
/// let a = alpha_for_step(0.08, 0.05);
/// assert!(((1.0 - a) * (1.0 - a) - 0.92).abs() < 1e-12);
/// ```
pub fn alpha_for_step(alpha_per_paper_step: f64, dt_s: f64) -> f64 {
    1.0 - (1.0 - alpha_per_paper_step).powf(dt_s / PAPER_DT_S)
}

/// When a run stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopCondition {
    /// After this many seconds.
    Time {
        /// s, > 0.
        t_s: f64,
    },
    /// At the first step at or beyond this distance.
    Distance {
        /// m, > 0.
        x_m: f64,
    },
    /// At the first step at or above this speed (an error if the vehicle cannot reach it).
    Speed {
        /// km/h, above the initial speed.
        speed_kmh: f64,
    },
    /// When the equilibrium criterion is met (§3).
    Equilibrium(EquilibriumCriterion),
}

/// How to integrate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulation {
    dt_s: f64,
    initial_speed_mps: f64,
    until: StopCondition,
    max_steps: usize,
}

impl Simulation {
    /// `dt_s` in [0.001, 1] s, `initial_speed_kmh` in [0, 400], the stop condition, and a
    /// bound on the number of steps in [1, 10 000 000].
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `dt_s`, `initial_speed_kmh`, `until/...` or
    /// `max_steps`; [`ModelError::StepLimit`] when a time condition needs more steps than
    /// the bound.
    pub fn new(
        dt_s: f64,
        initial_speed_kmh: f64,
        until: StopCondition,
        max_steps: usize,
    ) -> Result<Self, ModelError> {
        check_range("dt_s", dt_s, 0.001, false, 1.0, false)?;
        check_range(
            "initial_speed_kmh",
            initial_speed_kmh,
            0.0,
            false,
            400.0,
            false,
        )?;
        if !(1..=10_000_000).contains(&max_steps) {
            return Err(ModelError::invalid("max_steps", "must be in [1, 10000000]"));
        }
        match until {
            StopCondition::Time { t_s } => {
                check_range("until/time_s", t_s, 0.0, true, 1.0e7, false)?;
                let steps = steps_for_time(t_s, dt_s);
                if steps > max_steps {
                    return Err(ModelError::StepLimit {
                        limit: max_steps,
                        detail: format!("{t_s} s at dt_s = {dt_s} s is {steps} steps"),
                    });
                }
            }
            StopCondition::Distance { x_m } => {
                check_range("until/distance_m", x_m, 0.0, true, 1.0e7, false)?;
            }
            StopCondition::Speed { speed_kmh } => {
                check_range("until/speed_kmh", speed_kmh, 0.0, true, 400.0, false)?;
                if speed_kmh <= initial_speed_kmh {
                    return Err(ModelError::invalid(
                        "until/speed_kmh",
                        format!("must exceed initial_speed_kmh ({initial_speed_kmh})"),
                    ));
                }
            }
            StopCondition::Equilibrium(c) => {
                c.check().map_err(|e| e.within("until/equilibrium"))?
            }
        }
        Ok(Self {
            dt_s,
            initial_speed_mps: initial_speed_kmh / 3.6,
            until,
            max_steps,
        })
    }

    /// The paper's run: Δt = 0.1 s from rest to the default equilibrium criterion.
    pub fn paper_default() -> Self {
        Self {
            dt_s: PAPER_DT_S,
            initial_speed_mps: 0.0,
            until: StopCondition::Equilibrium(EquilibriumCriterion::default()),
            max_steps: DEFAULT_MAX_STEPS,
        }
    }

    /// The step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
    /// The initial speed, m/s.
    pub fn initial_speed_mps(&self) -> f64 {
        self.initial_speed_mps
    }
    /// The stop condition.
    pub fn until(&self) -> StopCondition {
        self.until
    }
    /// The bound on the number of steps.
    pub fn max_steps(&self) -> usize {
        self.max_steps
    }
    /// The same simulation with another stop condition (checked as by [`Simulation::new`]).
    ///
    /// # Errors
    /// As [`Simulation::new`].
    pub fn with_until(&self, until: StopCondition) -> Result<Self, ModelError> {
        Self::new(
            self.dt_s,
            mps_to_kmh(self.initial_speed_mps),
            until,
            self.max_steps,
        )
    }
}

/// Number of steps that cover `t_s`, tolerant of `t_s/dt_s` landing a hair off an integer.
fn steps_for_time(t_s: f64, dt_s: f64) -> usize {
    let n = t_s / dt_s;
    let r = n.round();
    let steps = if (n - r).abs() < 1e-9 * n.max(1.0) {
        r
    } else {
        n.ceil()
    };
    // Saturating: anything beyond usize is beyond every bound.
    steps as usize
}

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

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The time of the stop condition was reached.
    Time,
    /// The distance of the stop condition was reached.
    Distance,
    /// The speed of the stop condition was reached.
    Speed,
    /// The equilibrium criterion was met.
    Equilibrium,
    /// At rest with `F ≤ R`: the vehicle cannot move here (too steep for its friction or
    /// power), and stays at rest.
    CannotMove,
}

/// A run of the dynamics model, one value per step in each column. Row `k` is the state at
/// `t_k = k·Δt`, with the forces at that state and the acceleration they give, which carries
/// the state to row `k + 1` (Eq 24–25).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Distance, m.
    pub x_m: Vec<f64>,
    /// Speed, m/s.
    pub speed_mps: Vec<f64>,
    /// Acceleration applied from this state on, m/s² (`γ(F − R)/M`, or its smoothed value
    /// with Eq 35).
    pub accel_mps2: Vec<f64>,
    /// Grade at this position, fraction.
    pub grade: Vec<f64>,
    /// Tractive force, N.
    pub tractive_force_n: Vec<f64>,
    /// Aerodynamic resistance, N.
    pub aero_resistance_n: Vec<f64>,
    /// Rolling resistance, N.
    pub rolling_resistance_n: Vec<f64>,
    /// Grade resistance, N.
    pub grade_resistance_n: Vec<f64>,
    /// The active limit of the tractive force.
    pub limit: Vec<Limit>,
    /// Why the run stopped.
    pub stop: Option<StopReason>,
}

impl Trajectory {
    fn with_capacity(n: usize) -> Self {
        Self {
            t_s: Vec::with_capacity(n),
            x_m: Vec::with_capacity(n),
            speed_mps: Vec::with_capacity(n),
            accel_mps2: Vec::with_capacity(n),
            grade: Vec::with_capacity(n),
            tractive_force_n: Vec::with_capacity(n),
            aero_resistance_n: Vec::with_capacity(n),
            rolling_resistance_n: Vec::with_capacity(n),
            grade_resistance_n: Vec::with_capacity(n),
            limit: Vec::with_capacity(n),
            stop: None,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are no rows (never, for a run of [`simulate`]).
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn push(&mut self, t: f64, x: f64, v: f64, a: f64, grade: f64, f: &Forces) {
        self.t_s.push(t);
        self.x_m.push(x);
        self.speed_mps.push(v);
        self.accel_mps2.push(a);
        self.grade.push(grade);
        self.tractive_force_n.push(f.tractive_n);
        self.aero_resistance_n.push(f.aero_n);
        self.rolling_resistance_n.push(f.rolling_n);
        self.grade_resistance_n.push(f.grade_n);
        self.limit.push(f.limit);
    }
}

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
/// use accel_profiles::model::road::Road;
/// let vehicle = Catalogue::builtin().vehicle("dodge-intrepid-1995").unwrap().vehicle.clone();
/// let run = simulate(&Scenario { vehicle, road: Road::flat(), driver: Driver::default(),
///     simulation: Simulation::paper_default() }).unwrap();
/// assert_eq!(run.stop, Some(StopReason::Equilibrium));
/// assert!(run.speed_mps.last().unwrap() * 3.6 > 190.0);
/// ```
pub fn simulate(s: &Scenario) -> Result<Trajectory, ModelError> {
    let (vehicle, road, sim) = (&s.vehicle, &s.road, &s.simulation);
    let grade_profile = road.grade();
    let dt = sim.dt_s;
    let gamma_over_m = s.driver.acceleration_factor / vehicle.spec().mass_kg;
    let alpha = s.driver.smoothing_alpha.map(|a| alpha_for_step(a, dt));

    // What the stop condition needs to know before the run.
    let mut time_steps = usize::MAX;
    let mut target = f64::INFINITY;
    let mut end_equilibrium_mps = None;
    let equilibrium_at = |grade: f64, field: &str| {
        equilibrium_speed_mps(vehicle, road, grade).map_err(|e| ModelError::Unreachable {
            field: field.to_owned(),
            reason: e.to_string(),
        })
    };
    match sim.until {
        StopCondition::Time { t_s } => time_steps = steps_for_time(t_s, dt),
        StopCondition::Distance { x_m } => target = x_m,
        StopCondition::Speed { speed_kmh } => {
            target = speed_kmh / 3.6;
            // No run goes faster than the equilibrium speed of the road's least grade.
            let (least, _) = grade_profile.grade_range();
            let ceiling = equilibrium_at(least, "until/speed_kmh")?;
            if target >= ceiling && target > sim.initial_speed_mps {
                return Err(ModelError::Unreachable {
                    field: "until/speed_kmh".into(),
                    reason: format!(
                        "{speed_kmh} km/h is not below {:.3} km/h, the equilibrium speed on the road's least grade ({:.4} %)",
                        mps_to_kmh(ceiling),
                        least * 100.0
                    ),
                });
            }
        }
        StopCondition::Equilibrium(c) => {
            if c.needs_equilibrium_speed() {
                end_equilibrium_mps = Some(equilibrium_at(
                    grade_profile.end_grade(),
                    "until/equilibrium",
                )?);
            }
        }
    }
    let end_x = grade_profile.end_distance_m();
    let capacity = if time_steps == usize::MAX {
        4096
    } else {
        time_steps + 1
    }
    .min(sim.max_steps + 1);
    let mut out = Trajectory::with_capacity(capacity);

    let (mut t, mut x, mut v) = (0.0_f64, 0.0_f64, sim.initial_speed_mps);
    let mut smoothed = 0.0_f64;
    let mut checked_end = false;
    for k in 0..=sim.max_steps {
        let grade = grade_profile.grade_at(x);
        let f = forces(vehicle, road, v, grade);
        let raw = gamma_over_m * f.net_n();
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
            match sim.until {
                StopCondition::Time { .. } => (k >= time_steps).then_some(StopReason::Time),
                StopCondition::Distance { .. } => (x >= target).then_some(StopReason::Distance),
                StopCondition::Speed { .. } => (v >= target).then_some(StopReason::Speed),
                StopCondition::Equilibrium(c) => c
                    .is_met(a, v, end_equilibrium_mps)
                    .then_some(StopReason::Equilibrium),
            }
        };
        if let Some(reason) = stop {
            out.stop = Some(reason);
            return Ok(out);
        }
        if let StopCondition::Speed { speed_kmh } = sim.until {
            if !checked_end && x >= end_x {
                // Beyond the profile's end the grade is constant: the speed tends
                // monotonically to that grade's equilibrium, which must exceed the target.
                checked_end = true;
                let uf = equilibrium_at(grade_profile.end_grade(), "until/speed_kmh")?;
                if uf <= target {
                    return Err(ModelError::Unreachable {
                        field: "until/speed_kmh".into(),
                        reason: format!(
                            "{speed_kmh} km/h is not below {:.3} km/h, the equilibrium speed on the grade where the profile ends",
                            mps_to_kmh(uf)
                        ),
                    });
                }
            }
        }
        v = (v + a * dt).max(0.0); // Eq 24; the speed never goes below 0.
        x += v * dt; // Eq 25, with the new speed.
                     // Rounded to the nanosecond so that 3·0.1 s reads 0.3 s, not 0.30000000000000004 s.
        t = ((k + 1) as f64 * dt * 1e9).round() / 1e9;
    }
    Err(ModelError::StepLimit {
        limit: sim.max_steps,
        detail: "the stop condition was not met".into(),
    })
}

/// What a run amounts to: top speed, time and distance to 60 and 100 km/h, peak
/// acceleration, why it stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Why the run stopped.
    pub stop: StopReason,
    /// Number of rows (steps + 1).
    pub rows: usize,
    /// Time of the last row, s.
    pub duration_s: f64,
    /// Distance of the last row, m.
    pub distance_m: f64,
    /// Speed of the last row, m/s.
    pub final_speed_mps: f64,
    /// Highest speed, m/s.
    pub top_speed_mps: f64,
    /// Highest acceleration, m/s².
    pub peak_accel_mps2: f64,
    /// Time and distance at which 60 km/h is first reached (linear between steps).
    pub to_60_kmh: Option<(f64, f64)>,
    /// Time and distance at which 100 km/h is first reached (linear between steps).
    pub to_100_kmh: Option<(f64, f64)>,
}

impl Trajectory {
    /// The run's summary.
    pub fn summary(&self) -> Summary {
        let n = self.len();
        let top = self.speed_mps.iter().copied().fold(0.0, f64::max);
        let peak = self
            .accel_mps2
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        Summary {
            stop: self.stop.unwrap_or(StopReason::Time),
            rows: n,
            duration_s: self.t_s[n - 1],
            distance_m: self.x_m[n - 1],
            final_speed_mps: self.speed_mps[n - 1],
            top_speed_mps: top,
            peak_accel_mps2: peak,
            to_60_kmh: self.first_reaching(60.0 / 3.6),
            to_100_kmh: self.first_reaching(100.0 / 3.6),
        }
    }

    /// `(t, x)` where the speed first reaches `v` (m/s), interpolated linearly between rows.
    pub fn first_reaching(&self, v: f64) -> Option<(f64, f64)> {
        if self.speed_mps.first().is_some_and(|&s| s >= v) {
            return Some((self.t_s[0], self.x_m[0]));
        }
        let i = self
            .speed_mps
            .windows(2)
            .position(|w| w[0] < v && w[1] >= v)?;
        let w = (v - self.speed_mps[i]) / (self.speed_mps[i + 1] - self.speed_mps[i]);
        Some((
            self.t_s[i] + w * (self.t_s[i + 1] - self.t_s[i]),
            self.x_m[i] + w * (self.x_m[i + 1] - self.x_m[i]),
        ))
    }
}
