//! The vehicle's extended physics and published specifications as the API takes them
//! (docs/api.md, "Physics beyond the paper"); the model builds the vehicle from them
//! (`accel_model::build`).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use accel_model::dynamics::extended::DrivenAxle;
use accel_model::specs::{Body, Physics};

/// Which model the vehicle runs, and the extended physics' parameters (each optional, with
/// the defaults of docs/model.md §11). Absent: the paper's model, bit for bit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PhysicsRequest {
    /// `paper` (the paper's model) or `extended` (docs/model.md §10).
    pub variant: Physics,
    /// Centre-of-gravity height over wheelbase `h/L`, in [0, 0.5] (default 0.25; 0: no
    /// weight transfer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_height_to_wheelbase: Option<f64>,
    /// Mass factor `δ_0` (rotating inertia of wheels and driveline), in [1, 2] (default
    /// 1.04).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_factor: Option<f64>,
    /// The engine's share `k` of `δ = δ_0 + k·(i_g·i_f)²`, in [0, 0.01] (default 0.001 with
    /// gearing; needs gearing unless 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_factor_per_ratio2: Option<f64>,
    /// Time without traction at each gear change, s, in [0, 3] (default: manual 0.3,
    /// automatic 0.1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shift_time_s: Option<f64>,
}

impl PhysicsRequest {
    /// `variant` with every parameter at its default.
    pub fn of(variant: Physics) -> Self {
        Self {
            variant,
            cg_height_to_wheelbase: None,
            mass_factor: None,
            mass_factor_per_ratio2: None,
            shift_time_s: None,
        }
    }
}

/// Gearing (extended physics only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct GearingRequest {
    /// Gear ratios, first gear first, 1–12 of them, each in (0, 10].
    #[schema(min_items = 1, max_items = 12)]
    pub gear_ratios: Vec<f64>,
    /// Final drive ratio, in (0, 10].
    pub final_drive: f64,
    /// Dynamic rolling radius of the driven wheels, m, in [0.15, 0.8].
    pub wheel_radius_m: f64,
    /// Engine speed at rated power, rpm, in [1000, 20000].
    pub rated_rpm: f64,
    /// Highest engine speed, rpm (default: rated × 1.05 petrol, × 1.2 diesel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_rpm: Option<f64>,
    /// Engine speed held while the clutch slips at launch, rpm (default rated × 0.7).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub launch_rpm: Option<f64>,
    /// Peak engine torque, N·m (the launch limit), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque_nm: Option<f64>,
    /// The boost plateau of a turbocharged engine: peak torque over the torque at rated
    /// power, in [1, 2] (default 1.3 with `"turbo": true`; given, the engine is turbocharged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boost_torque_ratio: Option<f64>,
}

/// A vehicle by its published specifications: the service estimates mass, frontal area,
/// drag coefficient, axle share and efficiency (docs/model.md §11) and reports each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SpecsRequest {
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
}
