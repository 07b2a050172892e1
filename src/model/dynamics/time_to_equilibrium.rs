//! Time and distance to the equilibrium (§3): `u_f` by root finding, `t_f` and `x_f` by a run
//! until the criterion is met.

use super::equilibrium::{equilibrium_speed_mps, EquilibriumCriterion};
use super::integrate::{simulate_summary, Scenario};
use super::run::StopReason;
use super::simulation::StopCondition;
use crate::model::error::ModelError;
use crate::model::units::mps_to_kmh;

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
    let grade = scenario.road.grade().end_grade();
    let speed_mps =
        equilibrium_speed_mps(&scenario.vehicle, &scenario.road, grade).map_err(|e| {
            ModelError::Unreachable {
                field: "road/grade".into(),
                reason: e.to_string(),
            }
        })?;
    let (run, _) = simulate_summary(
        &Scenario {
            simulation: scenario
                .simulation
                .with_until(StopCondition::Equilibrium(criterion))
                .map_err(|e| e.within("simulation"))?,
            ..scenario.clone()
        },
        &[],
    )?;
    if run.stop == StopReason::CannotMove {
        return Err(ModelError::Unreachable {
            field: "road/grade".into(),
            reason: format!(
                "the vehicle stops at {:.1} m and cannot move on, so it never reaches its equilibrium speed of {:.3} km/h",
                run.distance_m,
                mps_to_kmh(speed_mps)
            ),
        });
    }
    Ok(Equilibrium {
        speed_mps,
        grade,
        time_s: run.duration_s,
        distance_m: run.distance_m,
        reached_speed_mps: run.final_speed_mps,
        criterion,
    })
}
