//! The driver (Eq 33, 35): the share γ of the maximum acceleration used, and the optional
//! exponential smoothing of the acceleration.

use crate::error::ModelError;
use crate::rules;

/// The paper's step, s: smoothing factors are given per step of this length (Eq 35).
pub const PAPER_DT_S: f64 = 0.1;

/// The driver factor γ when none is given: the vehicle's maximum acceleration (Eq 33).
pub const FULL_ACCELERATION: f64 = 1.0;

/// The driver: how much of the vehicle's maximum acceleration is used, and smoothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Driver {
    acceleration_factor: f64,
    smoothing_alpha: Option<f64>,
}

impl Default for Driver {
    fn default() -> Self {
        Self {
            acceleration_factor: 1.0,
            smoothing_alpha: None,
        }
    }
}

impl Driver {
    /// `acceleration_factor` γ in (0, 1] (Eq 33: 1 is maximum acceleration);
    /// `smoothing_alpha` α in (0, 1] per 0.1 s step (Eq 35; the paper's 0.08), or none.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `acceleration_factor` or `smoothing_alpha`.
    pub fn new(acceleration_factor: f64, smoothing_alpha: Option<f64>) -> Result<Self, ModelError> {
        rules::ACCELERATION_FACTOR.check(acceleration_factor)?;
        if let Some(a) = smoothing_alpha {
            rules::SMOOTHING_ALPHA.check(a)?;
        }
        Ok(Self {
            acceleration_factor,
            smoothing_alpha,
        })
    }

    /// γ.
    pub fn acceleration_factor(&self) -> f64 {
        self.acceleration_factor
    }

    /// α per 0.1 s, if smoothing is on.
    pub fn smoothing_alpha(&self) -> Option<f64> {
        self.smoothing_alpha
    }
}

/// α for a step of `dt_s`, from α per 0.1 s: `1 − (1 − α)^(Δt/0.1)`, so that the smoothing's
/// time constant does not depend on the step (§1, Eq 35).
///
/// ```
/// use accel_model::dynamics::alpha_for_step;
/// assert!((alpha_for_step(0.08, 0.1) - 0.08).abs() < 1e-15);
/// // Two 0.05 s steps smooth as much as one 0.1 s step.
/// let a = alpha_for_step(0.08, 0.05);
/// assert!(((1.0 - a) * (1.0 - a) - 0.92).abs() < 1e-12);
/// ```
pub fn alpha_for_step(alpha_per_paper_step: f64, dt_s: f64) -> f64 {
    1.0 - (1.0 - alpha_per_paper_step).powf(dt_s / PAPER_DT_S)
}
