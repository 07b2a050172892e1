//! What several endpoints use: the response's vehicle, output options and rounding, content
//! negotiation, model trajectories as columns, the names of limits and stop reasons.

use axum::http::{header, HeaderMap};
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

use super::error::{ApiError, FieldError};
use super::scenario::Resolved;
use accel_model::units::mps_to_kmh;
use accel_model::Kinematics;

/// The media type of CSV answers.
pub const TEXT_CSV: &str = "text/csv; charset=utf-8";
/// The media type of JSON answers.
pub const APPLICATION_JSON: &str = "application/json";

/// The media type of an Apache Arrow IPC stream.
pub const ARROW_STREAM: &str = "application/vnd.apache.arrow.stream";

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

/// The format a client asked for with `Accept`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// `application/json` (the default).
    Json,
    /// `text/csv`.
    Csv,
    /// `application/vnd.apache.arrow.stream`.
    Arrow,
}

impl Format {
    /// CSV or Arrow when `Accept` prefers `text/csv` or
    /// `application/vnd.apache.arrow.stream`, else JSON.
    pub fn negotiate(headers: &HeaderMap) -> Self {
        let accept = headers
            .get(header::ACCEPT)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("");
        let mut best = (Self::Json, -1.0f32);
        for part in accept.split(',') {
            let mut it = part.split(';');
            let media = it.next().unwrap_or("").trim().to_ascii_lowercase();
            let q = it
                .find_map(|p| {
                    p.trim()
                        .strip_prefix("q=")
                        .and_then(|q| q.parse::<f32>().ok())
                })
                .unwrap_or(1.0);
            let f = match media.as_str() {
                "text/csv" => Self::Csv,
                ARROW_STREAM => Self::Arrow,
                "application/json" | "*/*" | "application/*" => Self::Json,
                _ => continue,
            };
            if q > best.1 {
                best = (f, q);
            }
        }
        best.0
    }
}

/// JSON bytes of `v`, with room for a small answer (an equilibrium's ~340 bytes) at once.
///
/// # Errors
/// 500 if serialisation fails (it does not for these types).
pub fn to_json<T: Serialize>(v: &T) -> Result<(Vec<u8>, &'static str), ApiError> {
    let mut body = Vec::with_capacity(512);
    serde_json::to_writer(&mut body, v)
        .map(|()| (body, APPLICATION_JSON))
        .map_err(|e| ApiError::Internal(e.to_string()))
}

/// The vehicle a response is about.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VehicleRef {
    /// Catalogue id, if from the catalogue.
    pub id: Option<String>,
    /// Name, if known.
    pub name: Option<String>,
    /// `extended` when the vehicle runs the extended physics (absent: the paper's model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physics: Option<String>,
    /// Every value the service estimated (from published specs, or an extended-physics
    /// default), by input name, with its rule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimated: Option<std::collections::BTreeMap<String, EstimatedValue>>,
}

/// An estimated input.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct EstimatedValue {
    /// The value used.
    pub value: f64,
    /// How it was estimated.
    pub rule: String,
}

impl From<&Resolved> for VehicleRef {
    /// Read from `vehicle_id`, `vehicle_name`, `physics` and `estimated` only: the equilibrium
    /// `Renderer` reuses one while those are equal (a field read here is compared there).
    fn from(r: &Resolved) -> Self {
        Self {
            id: r.vehicle_id.clone(),
            name: r.vehicle_name.clone(),
            physics: (r.physics == accel_model::specs::Physics::Extended)
                .then(|| "extended".to_owned()),
            estimated: (!r.estimated.is_empty()).then(|| {
                r.estimated
                    .iter()
                    .map(|e| {
                        (
                            e.field.to_owned(),
                            EstimatedValue {
                                value: e.value,
                                rule: e.rule.to_owned(),
                            },
                        )
                    })
                    .collect()
            }),
        }
    }
}

/// A model trajectory on a time grid.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct KinematicsColumns {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Distance, m.
    pub x_m: Vec<f64>,
    /// Speed, km/h.
    pub speed_kmh: Vec<f64>,
    /// Acceleration, m/s² (`null` where infinite: Searle's and an out-of-domain
    /// polynomial's at rest).
    pub accel_mps2: Vec<Option<f64>>,
}

impl From<&Kinematics> for KinematicsColumns {
    fn from(k: &Kinematics) -> Self {
        let fin = |v: f64| v.is_finite().then_some(v);
        Self {
            t_s: k.t_s.clone(),
            x_m: k.x_m.clone(),
            speed_kmh: k.speed_mps.iter().map(|&v| mps_to_kmh(v)).collect(),
            accel_mps2: k.accel_mps2.iter().map(|&v| fin(v)).collect(),
        }
    }
}

/// Marks an answer streamed as it is computed (`/v1/batch`): the connection then sends each
/// write at once (TCP_NODELAY, see `server`). With Nagle's algorithm a write shorter than a
/// segment waits for the client's acknowledgement of the one before, which a client may delay
/// (tens of milliseconds); a whole answer written at once loses nothing to it and gains full
/// segments, so the others keep the algorithm.
#[derive(Debug, Clone, Copy)]
pub struct Streamed;
