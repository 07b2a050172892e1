//! The output options of the answers (the query string's `decimals` and `view`) and rounding.

use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

use super::error::{ApiError, FieldError};

/// Output options of `POST /v1/trajectories`, given in the query string.
///
/// `view` and `speeds_kmh` are kept for clients written before the summary had its own
/// operation: `?view=summary` answers exactly as `POST /v1/trajectories/summary`. They are
/// left out of the document, so that the operation has one JSON answer shape (its
/// description says so).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct OutputQuery {
    /// Round output values to this many decimals, 0 to 12 (default: full precision). Shrinks
    /// the body for clients that need fewer digits.
    #[param(maximum = 12)]
    pub decimals: Option<u8>,
    /// `full` (default: every column) or `summary` (the answer of
    /// `POST /v1/trajectories/summary`).
    #[param(ignore)]
    pub view: Option<View>,
    /// With `view=summary`: as [`SummaryQuery::speeds_kmh`].
    #[param(ignore)]
    pub speeds_kmh: Option<String>,
}

/// Output options of `POST /v1/trajectories/summary`, given in the query string.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct SummaryQuery {
    /// Round output values to this many decimals, 0 to 12 (default: full precision).
    #[param(maximum = 12)]
    pub decimals: Option<u8>,
    /// Speeds, km/h, comma-separated (at most 20, each in (0, 400]), whose first time and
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
