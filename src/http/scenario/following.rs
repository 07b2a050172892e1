//! The request types of car following (`/v1/platoons`, `/v1/queue-discharge`): a vehicle in
//! a lane with its car-following parameters, and their translation to the model's.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{DriverRequest, GradeRequest, Limits, RoadRequest, ScenarioRequest, VehicleRequest};
use crate::catalogue::Catalogue;
use crate::http::error::{invalid, ApiError};
use accel_model::following::driver::FollowingSpec;
use accel_model::following::{Dynamics, Follower, Rule, SteadyState};

/// The steady-state car-following rule (Eq 1) and the driver's timing. Defaults: Pipes with
/// a jam spacing of 7 m (a 4.5 m car and 2.5 m at standstill, 143 veh/km), a time gap of
/// 1.2 s, a desired speed of 50 km/h (an urban street), a reaction time of 1 s and braking
/// for a slower leader from 3 m/s².
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CarFollowingRequest {
    /// `pipes` (Eq 1: spacing `h_j + c_3·u`) or `van_aerde` (spacing
    /// `c_1 + c_2/(u_f − u) + c_3·u` from free speed, speed at capacity, capacity and jam
    /// density).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rule: Option<Rule>,
    /// Desired (free-flow) speed `u_f`, km/h, in [1, 360] (default 50).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub desired_speed_kmh: Option<f64>,
    /// Pipes: jam spacing `h_j`, m, front to front, in [2, 50] (default 7).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jam_spacing_m: Option<f64>,
    /// Pipes: time gap `c_3`, s, in [0.1, 10] (default 1.2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_gap_s: Option<f64>,
    /// Van Aerde: speed at capacity, km/h, in [u_f/2, u_f) (default 0.8·u_f).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_at_capacity_kmh: Option<f64>,
    /// Van Aerde: capacity, veh/h, in [100, 5000] (default 1900).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capacity_veh_per_h: Option<f64>,
    /// Van Aerde: jam density, veh/km, in [20, 500] (default 143).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jam_density_veh_per_km: Option<f64>,
    /// Perception–reaction time `T` of Eq 1, s, in [0, 3] (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reaction_time_s: Option<f64>,
    /// Deceleration at which the driver starts braking for a slower leader (Eq 3–4), m/s²,
    /// in [0.5, 10] (default 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub braking_mps2: Option<f64>,
}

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

impl CarFollowingRequest {
    /// The rule, reaction time and braking threshold, errors below `base`.
    ///
    /// # Errors
    /// 422 naming the parameter; parameters of the other rule are refused.
    pub fn to_model(
        &self,
        base: &str,
    ) -> Result<(SteadyState, f64, f64, CarFollowingUsed), ApiError> {
        let f = FollowingSpec {
            rule: self.rule,
            desired_speed_kmh: self.desired_speed_kmh,
            jam_spacing_m: self.jam_spacing_m,
            time_gap_s: self.time_gap_s,
            speed_at_capacity_kmh: self.speed_at_capacity_kmh,
            capacity_veh_per_h: self.capacity_veh_per_h,
            jam_density_veh_per_km: self.jam_density_veh_per_km,
            reaction_time_s: self.reaction_time_s,
            braking_mps2: self.braking_mps2,
        }
        .resolve()
        .map_err(|e| ApiError::from_model_at(base, e))?;
        let (steady, reaction, braking) = (f.steady, f.reaction_time_s, f.braking_mps2);
        let used = CarFollowingUsed {
            rule: f.rule,
            desired_speed_kmh: f.desired_speed_kmh,
            jam_spacing_m: steady.jam_spacing_m(),
            reaction_time_s: reaction,
            braking_mps2: braking,
        };
        Ok((steady, reaction, braking, used))
    }
}

/// A vehicle's dynamics on `road` (its grade) with `driver`, resolved as any scenario's,
/// errors put below `base` (`/followers/2`) for the vehicle and driver, at `/road` for the
/// road.
///
/// # Errors
/// 422 or 404 as for a scenario.
pub fn dynamics_of(
    catalogue: &Catalogue,
    limits: Limits,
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
    let resolved = scenario.resolve(catalogue, limits, "").map_err(|e| {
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
