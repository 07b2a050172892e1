//! The vehicle's extended physics and published specifications as the API takes them
//! (docs/api.md, "Physics beyond the paper"); the model builds the vehicle from them
//! (`accel_model::build`).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use accel_model::specs::Physics;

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

/// Gearing (extended physics only): the model's input type, its schema `GearingRequest`.
pub use accel_model::build::GearingInput as GearingRequest;
/// An electric drive (extended physics only): the model's input type, its schema
/// `MotorRequest`.
pub use accel_model::build::MotorInput as MotorRequest;
/// Published specifications: the model's input type, its schema `SpecsRequest`.
pub use accel_model::build::SpecsInput as SpecsRequest;
