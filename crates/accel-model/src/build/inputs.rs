//! What a form gives of a vehicle beside the six inputs: published specs, gearing, the power
//! factor (their serde and schema behind the crate's features).

use crate::dynamics::extended::DrivenAxle;
use crate::specs::{Body, Powertrain};

/// A vehicle by its published specifications: the service estimates mass, frontal area,
/// drag coefficient, axle share and efficiency (docs/model.md §11) and reports each.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
#[cfg_attr(feature = "utoipa", derive(utoipa::ToSchema), schema(as = SpecsRequest))]
pub struct SpecsInput {
    /// Rated engine power, kW.
    pub power_kw: f64,
    /// Empty mass, kg (75 kg are added for driver and fuel).
    pub empty_mass_kg: f64,
    /// Body type.
    pub body: Body,
    /// Width, m.
    pub width_m: f64,
    /// Height, m.
    pub height_m: f64,
    /// Driven wheels.
    pub driven_wheels: DrivenAxle,
    /// What drives the car (default `ice`); `bev` under the extended physics: an electric drive
    /// estimated from the specs (docs/electric.md).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub powertrain: Option<Powertrain>,
    /// An electric car's whole system torque, N·m, in (0, 5000] (extended physics only).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub max_torque_nm: Option<f64>,
    /// An electric car's motors, a whole number in [1, 4] (extended physics only).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub motors: Option<f64>,
    /// An electric car's reduction `G`, in [1, 20] (extended physics only; default: the rule
    /// of docs/electric.md from the top-speed limit).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub reduction_ratio: Option<f64>,
    /// An electric car's `motor.battery_power_kw` (extended physics only).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub battery_power_kw: Option<f64>,
    /// An all-wheel electric car's `motor.front_axle_share` (extended physics only).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub front_axle_share: Option<f64>,
}

/// An electric drive (extended physics only, docs/electric.md): the motors through one fixed
/// reduction, no gearbox.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
#[cfg_attr(feature = "utoipa", derive(utoipa::ToSchema), schema(as = MotorRequest))]
pub struct MotorInput {
    /// The whole system's torque at the motor shafts (every motor's, summed), N·m, in (0, 5000].
    pub max_torque_nm: f64,
    /// The fixed reduction from the motors to the wheels, `G`, in [1, 20].
    pub reduction_ratio: f64,
    /// Dynamic rolling radius of the driven wheels, m, in [0.15, 0.8].
    pub wheel_radius_m: f64,
    /// How many motors, a whole number in [1, 4] (default 1): their rotors' inertia.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub motors: Option<f64>,
    /// The most the battery gives the motors, kW, in (0, 2000] (default: their rated power,
    /// Eq 13.1).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub battery_power_kw: Option<f64>,
    /// All-wheel drive: the share of the torque and power on the front axle, in [0, 1], each
    /// axle's force capped by its own tyres (default: one force for the whole car, Eq 13.5).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub front_axle_share: Option<f64>,
}

/// Gearing (extended physics only).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
#[cfg_attr(feature = "utoipa", derive(utoipa::ToSchema), schema(as = GearingRequest))]
pub struct GearingInput {
    /// Gear ratios, first gear first, 1–12 of them, each in (0, 10].
    #[cfg_attr(feature = "utoipa", schema(min_items = 1, max_items = 12))]
    pub gear_ratios: Vec<f64>,
    /// Final drive ratio, in (0, 10].
    pub final_drive: f64,
    /// Dynamic rolling radius of the driven wheels, m, in [0.15, 0.8].
    pub wheel_radius_m: f64,
    /// Engine speed at rated power, rpm, in [1000, 20000].
    pub rated_rpm: f64,
    /// Highest engine speed, rpm (default: rated × 1.05 petrol, × 1.2 diesel).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub max_rpm: Option<f64>,
    /// Engine speed held while the clutch slips at launch, rpm (default rated × 0.7).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub launch_rpm: Option<f64>,
    /// Peak engine torque, N·m (the launch limit), if known.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub max_torque_nm: Option<f64>,
    /// The boost plateau of a turbocharged engine: peak torque over the torque at rated
    /// power, in [1, 2] (default 1.3 with `"turbo": true`; given, the engine is turbocharged).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub boost_torque_ratio: Option<f64>,
}

/// The power factor β of Eq 26.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)
)]
#[cfg_attr(feature = "utoipa", derive(utoipa::ToSchema), schema(as = PowerFactorRequest))]
pub enum PowerFactorInput {
    /// A constant β in (0, 1] (default 1.0).
    Constant {
        /// β.
        #[cfg_attr(feature = "serde", serde(default = "full_power"))]
        beta: f64,
    },
    /// Eq 27: β rises linearly from `1/u_p` at rest to 1 at `u_p`. Default `u_p` from Eq 28
    /// (`1164·(M/P)^−0.75`), fitted on trucks: on cars it gives far slower runs than observed.
    Variable {
        /// `u_p`, km/h, in [1, 500].
        #[cfg_attr(
            feature = "serde",
            serde(default, skip_serializing_if = "Option::is_none")
        )]
        max_power_speed_kmh: Option<f64>,
    },
}

/// β when none is given: the full power.
#[cfg(feature = "serde")]
fn full_power() -> f64 {
    1.0
}
