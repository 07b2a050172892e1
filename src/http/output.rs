//! Writing responses: content negotiation (JSON or CSV), rounding, the response cache, ETags.

use std::hash::{Hash, Hasher};
use std::sync::Arc;

use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use serde::{Deserialize, Serialize};
use utoipa::IntoParams;

use super::error::{ApiError, FieldError};
use super::{AppState, Cached};

/// The media type of CSV answers.
pub const TEXT_CSV: &str = "text/csv; charset=utf-8";
/// The media type of JSON answers.
pub const APPLICATION_JSON: &str = "application/json";

/// Output options of the POST endpoints, given in the query string.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct OutputQuery {
    /// Round output values to this many decimals, 0 to 12 (default: full precision). Shrinks
    /// the body for clients that need fewer digits.
    #[param(maximum = 12)]
    pub decimals: Option<u8>,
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

/// Rounds `v` to `decimals` places (none: unchanged).
#[inline]
pub fn round(v: f64, decimals: Option<u8>) -> f64 {
    match decimals {
        None => v,
        Some(d) => {
            let p = 10f64.powi(i32::from(d));
            let r = (v * p).round() / p;
            if r.is_finite() {
                r
            } else {
                v
            }
        }
    }
}

/// The format a client asked for with `Accept`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// `application/json` (the default).
    Json,
    /// `text/csv`.
    Csv,
}

impl Format {
    /// CSV when `Accept` prefers `text/csv`, else JSON.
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

/// Entity tag of the answer to a canonical request: a body is a pure function of the
/// request and the service's version, so hashing those (a few hundred bytes) tags it as
/// well as hashing the body would (hundreds of kB, measured at ~100 µs with SipHash).
pub fn etag_of(key: &str, body_len: usize) -> HeaderValue {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    env!("CARGO_PKG_VERSION").hash(&mut h);
    key.hash(&mut h);
    HeaderValue::from_str(&format!("\"{:016x}{:08x}\"", h.finish(), body_len))
        .expect("hex is a valid header value")
}

fn not_modified(headers: &HeaderMap, etag: &HeaderValue) -> bool {
    headers
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| {
            v.split(',').any(|t| {
                let t = t.trim();
                t == "*" || t.trim_start_matches("W/") == etag.to_str().unwrap_or("")
            })
        })
}

/// Answers from the cache under `key`, or computes the body with `make`, caches it and
/// answers. Sets `ETag`; answers 304 when `If-None-Match` matches.
///
/// The computation runs on the blocking pool, at most [`AppState::compute`]'s permits at a
/// time (twice the cores), so that the async workers keep accepting and answering, and the
/// memory of runs in progress stays bounded.
///
/// # Errors
/// Whatever `make` fails with (errors are not cached).
pub async fn cached<F>(
    state: &AppState,
    key: String,
    headers: &HeaderMap,
    make: F,
) -> Result<Response, ApiError>
where
    F: FnOnce(&AppState) -> Result<(Vec<u8>, &'static str), ApiError> + Send + 'static,
{
    let entry = if let Some(hit) = state.cache.get(&key) {
        metrics::counter!("cache_hits_total").increment(1);
        hit
    } else {
        metrics::counter!("cache_misses_total").increment(1);
        let _permit = state
            .compute
            .acquire()
            .await
            .map_err(|e| ApiError::Internal(e.to_string()))?;
        let worker = state.clone();
        let (mut body, content_type) = tokio::task::spawn_blocking(move || make(&worker))
            .await
            .map_err(|e| ApiError::Internal(e.to_string()))??;
        // A grown Vec may hold up to twice its length: the cache must weigh what it holds.
        body.shrink_to_fit();
        let etag = etag_of(&key, body.len());
        let entry = Arc::new(Cached {
            body: Bytes::from(body),
            content_type,
            etag,
        });
        state.cache.insert(key, entry.clone());
        entry
    };
    let mut res = if not_modified(headers, &entry.etag) {
        StatusCode::NOT_MODIFIED.into_response()
    } else {
        (
            [(
                header::CONTENT_TYPE,
                HeaderValue::from_static(entry.content_type),
            )],
            entry.body.clone(),
        )
            .into_response()
    };
    res.headers_mut().insert(header::ETAG, entry.etag.clone());
    Ok(res)
}

/// [`cached`] keyed by `kind` and the request's canonical JSON (its fields in declaration
/// order, defaults left out), so that equal requests share one answer.
///
/// # Errors
/// Whatever `make` fails with.
pub async fn cached_request<R, F>(
    state: &AppState,
    kind: &str,
    req: R,
    headers: &HeaderMap,
    make: F,
) -> Result<Response, ApiError>
where
    R: Serialize + Send + 'static,
    F: FnOnce(&AppState, &R) -> Result<(Vec<u8>, &'static str), ApiError> + Send + 'static,
{
    let canonical = serde_json::to_string(&req).map_err(|e| ApiError::Internal(e.to_string()))?;
    cached(
        state,
        format!("{kind}|{canonical}"),
        headers,
        move |state| make(state, &req),
    )
    .await
}

/// JSON bytes of `v`.
///
/// # Errors
/// 500 if serialisation fails (it does not for these types).
pub fn to_json<T: Serialize>(v: &T) -> Result<(Vec<u8>, &'static str), ApiError> {
    serde_json::to_vec(v)
        .map(|b| (b, APPLICATION_JSON))
        .map_err(|e| ApiError::Internal(e.to_string()))
}
