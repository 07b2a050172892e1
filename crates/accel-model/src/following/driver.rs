//! A car-following driver as given, every part optional: the steady-state rule with its
//! parameters, the reaction time and the braking threshold, with the defaults of
//! docs/model.md §7 (Pipes with a jam spacing of 7 m — a 4.5 m car and 2.5 m at standstill,
//! 143 veh/km —, a time gap of 1.2 s, a desired speed of 50 km/h, an urban street; a
//! reaction time of 1 s; braking for a slower leader from 3 m/s²).

use super::rule::{Rule, SteadyState};
use crate::error::ModelError;
use crate::rules::{BRAKING_MPS2, REACTION_TIME_S};
use crate::units::kmh_to_mps;

/// Desired (free-flow) speed when none is given, km/h.
pub const DESIRED_SPEED_KMH: f64 = 50.0;
/// Pipes' jam spacing when none is given, m.
pub const JAM_SPACING_M: f64 = 7.0;
/// Pipes' time gap when none is given, s.
pub const TIME_GAP_S: f64 = 1.2;
/// Van Aerde's speed at capacity when none is given, as a share of the desired speed.
pub const SPEED_AT_CAPACITY_SHARE: f64 = 0.8;
/// Van Aerde's capacity when none is given, veh/h.
pub const CAPACITY_VEH_PER_H: f64 = 1900.0;
/// Van Aerde's jam density when none is given, veh/km (one vehicle per 7 m).
pub const JAM_DENSITY_VEH_PER_KM: f64 = 1000.0 / 7.0;
/// Reaction time when none is given, s.
pub const REACTION_S: f64 = 1.0;
/// Braking threshold when none is given, m/s².
pub const BRAKING: f64 = 3.0;

/// The steady-state car-following rule (Eq 1) and the driver's timing. Defaults: Pipes with
/// a jam spacing of 7 m (a 4.5 m car and 2.5 m at standstill, 143 veh/km), a time gap of
/// 1.2 s, a desired speed of 50 km/h (an urban street), a reaction time of 1 s and braking
/// for a slower leader from 3 m/s².
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
#[cfg_attr(feature = "utoipa", derive(utoipa::ToSchema), schema(as = CarFollowingRequest))]
pub struct FollowingSpec {
    /// `pipes` (Eq 1: spacing `h_j + c_3·u`) or `van_aerde` (spacing
    /// `c_1 + c_2/(u_f − u) + c_3·u` from free speed, speed at capacity, capacity and jam
    /// density).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub rule: Option<Rule>,
    /// Desired (free-flow) speed `u_f`, km/h, in [1, 360] (default 50).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub desired_speed_kmh: Option<f64>,
    /// Pipes: jam spacing `h_j`, m, front to front, in [2, 50] (default 7).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub jam_spacing_m: Option<f64>,
    /// Pipes: time gap `c_3`, s, in [0.1, 10] (default 1.2).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub time_gap_s: Option<f64>,
    /// Van Aerde: speed at capacity, km/h, in [u_f/2, u_f) (default 0.8·u_f).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub speed_at_capacity_kmh: Option<f64>,
    /// Van Aerde: capacity, veh/h, in [100, 5000] (default 1900).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub capacity_veh_per_h: Option<f64>,
    /// Van Aerde: jam density, veh/km, in [20, 500] (default 143).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub jam_density_veh_per_km: Option<f64>,
    /// Perception–reaction time `T` of Eq 1, s, in [0, 3] (default 1).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub reaction_time_s: Option<f64>,
    /// Deceleration at which the driver starts braking for a slower leader (Eq 3–4), m/s²,
    /// in [0.5, 10] (default 3).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub braking_mps2: Option<f64>,
}

/// A driver's car following with every default filled in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Following {
    /// The rule's steady state.
    pub steady: SteadyState,
    /// The rule.
    pub rule: Rule,
    /// Desired speed, km/h.
    pub desired_speed_kmh: f64,
    /// Reaction time, s.
    pub reaction_time_s: f64,
    /// Braking threshold, m/s².
    pub braking_mps2: f64,
}

impl FollowingSpec {
    /// The driver with its defaults; a parameter of the other rule is refused.
    ///
    /// ```
    /// use accel_model::following::driver::FollowingSpec;
    /// let f = FollowingSpec::default().resolve().unwrap();
    /// // Pipes at 50 km/h: spacing h_j + c_3·u = 7 + 1.2·50/3.6 m.
    /// assert!((f.steady.spacing_at(50.0 / 3.6) - (7.0 + 1.2 * 50.0 / 3.6)).abs() < 1e-12);
    /// assert_eq!((f.reaction_time_s, f.braking_mps2), (1.0, 3.0));
    /// ```
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the parameter.
    pub fn resolve(&self) -> Result<Following, ModelError> {
        let rule = self.rule.unwrap_or(Rule::Pipes);
        let uf_kmh = self.desired_speed_kmh.unwrap_or(DESIRED_SPEED_KMH);
        let refuse = |name: &str, rule: &str| Err(ModelError::invalid(name, rule));
        let steady = match rule {
            Rule::Pipes => {
                for (name, given) in [
                    (
                        "speed_at_capacity_kmh",
                        self.speed_at_capacity_kmh.is_some(),
                    ),
                    ("capacity_veh_per_h", self.capacity_veh_per_h.is_some()),
                    (
                        "jam_density_veh_per_km",
                        self.jam_density_veh_per_km.is_some(),
                    ),
                ] {
                    if given {
                        return refuse(
                            name,
                            "is a van_aerde parameter; give rule \"van_aerde\" or leave it out",
                        );
                    }
                }
                SteadyState::pipes(
                    self.jam_spacing_m.unwrap_or(JAM_SPACING_M),
                    self.time_gap_s.unwrap_or(TIME_GAP_S),
                    kmh_to_mps(uf_kmh),
                )?
            }
            Rule::VanAerde => {
                for (name, given) in [
                    ("jam_spacing_m", self.jam_spacing_m.is_some()),
                    ("time_gap_s", self.time_gap_s.is_some()),
                ] {
                    if given {
                        return refuse(name, "is a pipes parameter; van_aerde takes speed_at_capacity_kmh, capacity_veh_per_h and jam_density_veh_per_km");
                    }
                }
                SteadyState::van_aerde(
                    kmh_to_mps(uf_kmh),
                    kmh_to_mps(
                        self.speed_at_capacity_kmh
                            .unwrap_or(SPEED_AT_CAPACITY_SHARE * uf_kmh),
                    ),
                    self.capacity_veh_per_h.unwrap_or(CAPACITY_VEH_PER_H),
                    self.jam_density_veh_per_km
                        .unwrap_or(JAM_DENSITY_VEH_PER_KM),
                )?
            }
        };
        Ok(Following {
            steady,
            rule,
            desired_speed_kmh: uf_kmh,
            reaction_time_s: REACTION_TIME_S.check(self.reaction_time_s.unwrap_or(REACTION_S))?,
            braking_mps2: BRAKING_MPS2.check(self.braking_mps2.unwrap_or(BRAKING))?,
        })
    }
}
