//! The request types of car following (`/v1/platoons`, `/v1/queue-discharge`): a vehicle in
//! a lane with its car-following parameters, and their translation to the model's.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{DriverRequest, GradeRequest, Limits, RoadRequest, ScenarioRequest, VehicleRequest};
use crate::catalogue::Catalogue;
use crate::http::error::{invalid, ApiError};
use accel_model::following::{Dynamics, Follower, Rule, SteadyState};

/// A driver's car following: the model's input type, its schema `CarFollowingRequest`.
pub use accel_model::following::driver::FollowingSpec as CarFollowingRequest;

/// The car-following parameters used, every default filled in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CarFollowingUsed {
    /// The rule.
    pub rule: Rule,
    /// Desired speed, km/h.
    pub desired_speed_kmh: f64,
    /// Spacing at standstill, m.
    pub jam_spacing_m: f64,
    /// Reaction time, s.
    pub reaction_time_s: f64,
    /// Braking threshold, m/s².
    pub braking_mps2: f64,
}

/// The rule, reaction time and braking threshold of `c`, errors below `base`.
///
/// # Errors
/// 422 naming the parameter; parameters of the other rule are refused.
pub fn car_following(
    c: &CarFollowingRequest,
    base: &str,
) -> Result<(SteadyState, f64, f64, CarFollowingUsed), ApiError> {
    let f = c.resolve().map_err(|e| ApiError::from_model_at(base, e))?;
    let used = CarFollowingUsed {
        rule: f.rule,
        desired_speed_kmh: f.desired_speed_kmh,
        jam_spacing_m: f.steady.jam_spacing_m(),
        reaction_time_s: f.reaction_time_s,
        braking_mps2: f.braking_mps2,
    };
    Ok((f.steady, f.reaction_time_s, f.braking_mps2, used))
}

/// A vehicle's dynamics on `road` (its grade) with `driver`, resolved as any scenario's,
/// errors put below `base` (`/followers/2`) for the vehicle and driver, at `/road` for the
/// road.
///
/// # Errors
/// 422 or 404 as for a scenario.
pub fn dynamics_of(
    catalogue: &Catalogue,
    limits: &Limits,
    vehicle: &VehicleRequest,
    road: &RoadRequest,
    grade: Option<GradeRequest>,
    driver: &DriverRequest,
    base: &str,
) -> Result<(Dynamics, super::Resolved), ApiError> {
    if driver.smoothing_alpha.is_some() {
        return Err(invalid(
            &format!("{base}/driver/smoothing_alpha"),
            "smoothing (Eq 35) is for a single run; a follower's speed is set by Eq 1–4 each step",
        ));
    }
    let scenario = ScenarioRequest {
        vehicle: vehicle.clone(),
        road: RoadRequest {
            grade: grade.unwrap_or_else(|| road.grade.clone()),
            ..road.clone()
        },
        driver: driver.clone(),
        simulation: Default::default(),
    };
    let resolved = scenario
        .resolve(catalogue, limits.clone(), "")
        .map_err(|e| {
            e.map_pointers(|ptr| {
                if ptr.starts_with("/vehicle") || ptr.starts_with("/driver") {
                    format!("{base}{ptr}")
                } else {
                    ptr.to_owned()
                }
            })
        })?;
    Ok((Dynamics::of(&resolved.scenario), resolved))
}

/// A follower from its parts.
pub fn follower(
    dynamics: Dynamics,
    rule: SteadyState,
    reaction_time_s: f64,
    braking_mps2: f64,
    initial_spacing_m: f64,
    initial_speed_mps: f64,
) -> Follower {
    Follower {
        dynamics,
        rule,
        reaction_time_s,
        braking_mps2,
        initial_spacing_m,
        seen_spacing_m: initial_spacing_m,
        initial_speed_mps,
    }
}
