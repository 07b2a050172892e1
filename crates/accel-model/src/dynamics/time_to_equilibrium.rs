//! Time and distance to the equilibrium (§3): `u_f` by root finding, `t_f` and `x_f` by a run
//! until the criterion is met.

use super::equilibrium::{equilibrium_speed_mps, EquilibriumCriterion};
use super::integrate::{simulate_summary, Scenario};
use super::run::StopReason;
use super::simulation::StopCondition;
use crate::error::ModelError;
use crate::units::mps_to_kmh;

/// The equilibrium of a scenario and the time and distance to reach it.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// `u_f`, m/s: the equilibrium speed on the grade where the road's profile ends.
    pub speed_mps: f64,
    /// The grade `u_f` refers to, fraction.
    pub grade: f64,
    /// `t_f`, s: time of the first step meeting the criterion.
    pub time_s: f64,
    /// `x_f`, m: distance at that step.
    pub distance_m: f64,
    /// Speed at that step, m/s.
    pub reached_speed_mps: f64,
    /// The criterion used.
    pub criterion: EquilibriumCriterion,
}

/// `u_f` by root finding on the grade where the profile ends (§3), and `t_f`, `x_f` by
/// running the scenario (its vehicle, road, driver, step and initial speed) until
/// `criterion` is met.
///
/// # Errors
/// [`ModelError::Unreachable`] (field `road/grade`) when the vehicle cannot climb the end
/// grade or cannot move at all; [`ModelError::StepLimit`] when the criterion is not met
/// within the bound.
pub fn equilibrium(
    scenario: &Scenario,
    criterion: EquilibriumCriterion,
) -> Result<Equilibrium, ModelError> {
    let start = Start::of(scenario, criterion)?;
    let (run, _) = simulate_summary(&start.scenario, &[])?;
    start.finish(
        run.stop,
        run.duration_s,
        run.distance_m,
        run.final_speed_mps,
    )
}

/// What the run to an equilibrium starts from: `u_f` and its grade, the scenario to run.
pub(super) struct Start {
    /// `u_f`, m/s.
    pub speed_mps: f64,
    /// The grade `u_f` refers to.
    pub grade: f64,
    /// The scenario, stopping when `criterion` is met.
    pub scenario: Scenario,
    /// The criterion.
    pub criterion: EquilibriumCriterion,
}

impl Start {
    /// `u_f` on the grade where the profile ends, and the scenario run until `criterion`.
    ///
    /// # Errors
    /// As [`equilibrium`], for the vehicle that cannot climb the end grade.
    pub(super) fn of(
        scenario: &Scenario,
        criterion: EquilibriumCriterion,
    ) -> Result<Self, ModelError> {
        let grade = scenario.road.grade().end_grade();
        let speed_mps =
            equilibrium_speed_mps(&scenario.vehicle, &scenario.road, grade).map_err(|e| {
                ModelError::Unreachable {
                    field: "road/grade".into(),
                    reason: e.to_string(),
                }
            })?;
        let scenario = Scenario {
            simulation: scenario
                .simulation
                .with_until(StopCondition::Equilibrium(criterion))
                .map_err(|e| e.within("simulation"))?,
            ..scenario.clone()
        };
        Ok(Self {
            speed_mps,
            grade,
            scenario,
            criterion,
        })
    }

    /// The equilibrium of the run, which stopped for `stop` at its last row (time, distance,
    /// speed).
    ///
    /// # Errors
    /// As [`equilibrium`], for the vehicle that cannot move.
    pub(super) fn finish(
        &self,
        stop: StopReason,
        time_s: f64,
        distance_m: f64,
        speed_mps: f64,
    ) -> Result<Equilibrium, ModelError> {
        if stop == StopReason::CannotMove {
            return Err(ModelError::Unreachable {
                field: "road/grade".into(),
                reason: format!(
                    "the vehicle stops at {distance_m:.1} m and cannot move on, so it never reaches its equilibrium speed of {:.3} km/h",
                    mps_to_kmh(self.speed_mps)
                ),
            });
        }
        Ok(Equilibrium {
            speed_mps: self.speed_mps,
            grade: self.grade,
            time_s,
            distance_m,
            reached_speed_mps: speed_mps,
            criterion: self.criterion,
        })
    }
}
