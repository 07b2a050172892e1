//! How a platoon's leader is read (`POST /v1/platoons`): every field a leader may have, read
//! strictly, then the kind says which belong. Not serde's internally tagged enum, which
//! buffers the object and then takes a number as a variant's index, for the leader's own
//! `kind` and for every tag inside it (`"power_factor": {"mode": 0}` of its vehicle).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::http::scenario::{DriverRequest, VehicleRequest};

/// How the leader moves.
// Read through `LeaderFields` (the module's comment says why).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(
    tag = "kind",
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "LeaderFields"
)]
pub enum LeaderRequest {
    /// Accelerates at its maximum (the dynamics model) from rest, up to a desired speed.
    MaxAcceleration {
        /// The vehicle.
        vehicle: VehicleRequest,
        /// The driver (γ).
        #[serde(default)]
        driver: DriverRequest,
        /// Speed it keeps once reached, km/h (default: none, its equilibrium).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        desired_speed_kmh: Option<f64>,
    },
    /// Stands until `until_s`, then (with a vehicle) accelerates at its maximum.
    Stopped {
        /// Time it starts, s (default: never).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until_s: Option<f64>,
        /// The vehicle it starts as (needed with `until_s`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        vehicle: Option<VehicleRequest>,
        /// Speed it keeps once reached, km/h.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        desired_speed_kmh: Option<f64>,
    },
    /// Speed against time, linear between points, held after the last.
    SpeedProfile {
        /// Times, s, from 0, increasing (1 to 10 000 points).
        t_s: Vec<f64>,
        /// Speeds, km/h, in [0, 400].
        speed_kmh: Vec<f64>,
    },
}

/// The leader's `kind`, a name only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum LeaderKind {
    MaxAcceleration,
    Stopped,
    SpeedProfile,
}

/// Every field a leader may have, read strictly (each nested object by its own rules); the
/// kind then says which belong.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LeaderFields {
    kind: LeaderKind,
    #[serde(default)]
    vehicle: Option<VehicleRequest>,
    /// Not nullable, as in the variant (absent is the default driver).
    #[serde(default, deserialize_with = "present")]
    driver: Option<DriverRequest>,
    #[serde(default)]
    desired_speed_kmh: Option<f64>,
    #[serde(default)]
    until_s: Option<f64>,
    #[serde(default)]
    t_s: Option<Vec<f64>>,
    #[serde(default)]
    speed_kmh: Option<Vec<f64>>,
}

/// A field that may be absent but, given, is a value (`null` refused).
fn present<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(d).map(Some)
}

impl TryFrom<LeaderFields> for LeaderRequest {
    type Error = String;

    fn try_from(f: LeaderFields) -> Result<Self, String> {
        let (kind, allowed): (&str, &[&str]) = match f.kind {
            LeaderKind::MaxAcceleration => (
                "max_acceleration",
                &["kind", "vehicle", "driver", "desired_speed_kmh"],
            ),
            LeaderKind::Stopped => (
                "stopped",
                &["kind", "until_s", "vehicle", "desired_speed_kmh"],
            ),
            LeaderKind::SpeedProfile => ("speed_profile", &["kind", "t_s", "speed_kmh"]),
        };
        let given = [
            ("vehicle", f.vehicle.is_some()),
            ("driver", f.driver.is_some()),
            ("desired_speed_kmh", f.desired_speed_kmh.is_some()),
            ("until_s", f.until_s.is_some()),
            ("t_s", f.t_s.is_some()),
            ("speed_kmh", f.speed_kmh.is_some()),
        ];
        if let Some((name, _)) = given.iter().find(|(n, g)| *g && !allowed.contains(n)) {
            return Err(format!(
                "unknown field `{name}` for kind {kind}, expected one of {}",
                allowed
                    .iter()
                    .map(|a| format!("`{a}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        let missing = |name: &str| format!("missing field `{name}`");
        Ok(match f.kind {
            LeaderKind::MaxAcceleration => Self::MaxAcceleration {
                vehicle: f.vehicle.ok_or_else(|| missing("vehicle"))?,
                driver: f.driver.unwrap_or_default(),
                desired_speed_kmh: f.desired_speed_kmh,
            },
            LeaderKind::Stopped => Self::Stopped {
                until_s: f.until_s,
                vehicle: f.vehicle,
                desired_speed_kmh: f.desired_speed_kmh,
            },
            LeaderKind::SpeedProfile => Self::SpeedProfile {
                t_s: f.t_s.ok_or_else(|| missing("t_s"))?,
                speed_kmh: f.speed_kmh.ok_or_else(|| missing("speed_kmh"))?,
            },
        })
    }
}
