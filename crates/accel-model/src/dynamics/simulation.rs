//! How a run is integrated: the step, the initial speed, the stop condition, the step bound.

use super::driver::PAPER_DT_S;
use super::equilibrium::EquilibriumCriterion;
use crate::error::ModelError;
use crate::rules;
use crate::units::{kmh_to_mps, mps_to_kmh};

/// Default bound on the number of integration steps of one run.
pub const DEFAULT_MAX_STEPS: usize = 1_000_000;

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
        rules::DT_S.check(dt_s)?;
        rules::INITIAL_SPEED_KMH.check(initial_speed_kmh)?;
        if !(1..=10_000_000).contains(&max_steps) {
            return Err(ModelError::invalid("max_steps", "must be in [1, 10000000]"));
        }
        match until {
            StopCondition::Time { t_s } => {
                rules::UNTIL_TIME_S.check(t_s)?;
                let steps = steps_for_time(t_s, dt_s);
                if steps > max_steps {
                    return Err(ModelError::StepLimit {
                        limit: max_steps,
                        detail: format!("{t_s} s at dt_s = {dt_s} s is {steps} steps"),
                    });
                }
            }
            StopCondition::Distance { x_m } => {
                rules::UNTIL_DISTANCE_M.check(x_m)?;
            }
            StopCondition::Speed { speed_kmh } => {
                rules::UNTIL_SPEED_KMH.check(speed_kmh)?;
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
            // −0 km/h is rest, as +0 is: the runs read the sign (P/v at v = −0 is −∞, where
            // the integrator's `v > 0` test takes the friction limit), so it is made +0 here,
            // where every run's first speed enters.
            initial_speed_mps: kmh_to_mps(initial_speed_kmh) + 0.0,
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
pub(super) fn steps_for_time(t_s: f64, dt_s: f64) -> usize {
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
