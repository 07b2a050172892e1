//! The request types of car following (`/v1/platoons`, `/v1/queue-discharge`): a vehicle in
//! a lane with its car-following parameters, and their translation to the model's.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{DriverRequest, GradeRequest, Limits, RoadRequest, ScenarioRequest, VehicleRequest};
use crate::catalogue::Catalogue;
use crate::http::error::{check_in, invalid, ApiError};
use accel_model::following::{Dynamics, Follower, Rule, SteadyState};
use accel_model::units::kmh_to_mps;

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
    #[schema(minimum = 0.0, maximum = 3.0)]
    pub reaction_time_s: Option<f64>,
    /// Deceleration at which the driver starts braking for a slower leader (Eq 3–4), m/s²,
    /// in [0.5, 10] (default 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 0.5, maximum = 10.0)]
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
        let rule = self.rule.unwrap_or(Rule::Pipes);
        let p = |name: &str| format!("{base}/{name}");
        let uf_kmh = self.desired_speed_kmh.unwrap_or(50.0);
        let steady = match rule {
            Rule::Pipes => {
                for (name, given) in [
                    ("speed_at_capacity_kmh", self.speed_at_capacity_kmh.is_some()),
                    ("capacity_veh_per_h", self.capacity_veh_per_h.is_some()),
                    ("jam_density_veh_per_km", self.jam_density_veh_per_km.is_some()),
                ] {
                    if given {
                        return Err(invalid(&p(name), "is a van_aerde parameter; give rule \"van_aerde\" or leave it out"));
                    }
                }
                SteadyState::pipes(
                    self.jam_spacing_m.unwrap_or(7.0),
                    self.time_gap_s.unwrap_or(1.2),
                    kmh_to_mps(uf_kmh),
                )
            }
            Rule::VanAerde => {
                for (name, given) in [
                    ("jam_spacing_m", self.jam_spacing_m.is_some()),
                    ("time_gap_s", self.time_gap_s.is_some()),
                ] {
                    if given {
                        return Err(invalid(&p(name), "is a pipes parameter; van_aerde takes speed_at_capacity_kmh, capacity_veh_per_h and jam_density_veh_per_km"));
                    }
                }
                SteadyState::van_aerde(
                    kmh_to_mps(uf_kmh),
                    kmh_to_mps(self.speed_at_capacity_kmh.unwrap_or(0.8 * uf_kmh)),
                    self.capacity_veh_per_h.unwrap_or(1900.0),
                    self.jam_density_veh_per_km.unwrap_or(1000.0 / 7.0),
                )
            }
        }
        .map_err(|e| ApiError::from_model_at(base, e))?;
        let reaction = check_in(
            &p("reaction_time_s"),
            self.reaction_time_s.unwrap_or(1.0),
            0.0,
            3.0,
        )?;
        let braking = check_in(
            &p("braking_mps2"),
            self.braking_mps2.unwrap_or(3.0),
            0.5,
            10.0,
        )?;
        let used = CarFollowingUsed {
            rule,
            desired_speed_kmh: uf_kmh,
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
