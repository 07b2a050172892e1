//! The media types of the answers, content negotiation (`Accept`), and the JSON body.

use axum::http::{header, HeaderMap};
use serde::Serialize;

use super::error::ApiError;

/// The media type of CSV answers.
pub const TEXT_CSV: &str = "text/csv; charset=utf-8";
/// The media type of JSON answers.
pub const APPLICATION_JSON: &str = "application/json";

/// The media type of an Apache Arrow IPC stream.
pub const ARROW_STREAM: &str = "application/vnd.apache.arrow.stream";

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
