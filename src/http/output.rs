//! The output options of the answers (the query string's `decimals` and `view`) and rounding.

use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

use super::error::{ApiError, FieldError};

/// Output options of the POST endpoints, given in the query string.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct OutputQuery {
    /// Round output values to this many decimals, 0 to 12 (default: full precision). Shrinks
    /// the body for clients that need fewer digits.
    #[param(maximum = 12)]
    pub decimals: Option<u8>,
    /// `full` (default: every column) or `summary` (the summary alone, as JSON: for fleets of
    /// 0–100 times, a few hundred bytes instead of hundreds of kB).
    #[param(inline)]
    pub view: Option<View>,
    /// With `view=summary`: speeds, km/h, comma-separated (at most 20), whose first time and
    /// distance the summary lists in `to_speeds`.
    pub speeds_kmh: Option<String>,
}

/// How much of a trajectory to answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum View {
    /// Every column and the summary.
    #[default]
    Full,
    /// The summary alone.
    Summary,
}

/// Checks `decimals`.
///
/// # Errors
/// 422 naming `/decimals` above 12.
pub fn check_decimals(d: Option<u8>) -> Result<Option<u8>, ApiError> {
    match d {
        Some(d) if d > 12 => Err(ApiError::Invalid(vec![FieldError::new(
            "/decimals",
            "must be an integer in [0, 12]",
        )])),
        other => Ok(other),
    }
}

/// Rounds `v` to `decimals` places (none: unchanged), as [`Rounding::of`] does.
#[inline]
pub fn round(v: f64, decimals: Option<u8>) -> f64 {
    Rounding::to(decimals).of(v)
}

pub use accel_model::numeric::Rounding;
