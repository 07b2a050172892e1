//! The response cache and entity tags: a body is a pure function of the canonical request,
//! computed once on the blocking pool and shared by every request that asks the same.

use std::hash::{Hash, Hasher};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use serde::Serialize;

use super::error::ApiError;
use super::state::{AppState, Cached, ADMIT_AT_ONCE_BYTES};
use accel_model::cancel::Cancel;

/// Entity tag of the answer to a canonical request: a body is a pure function of the
/// request and the service's version, so hashing those (a few hundred bytes) tags it as
/// well as hashing the body would (hundreds of kB, measured at ~100 µs with SipHash).
pub fn etag_of(key: &str, body_len: usize) -> HeaderValue {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    env!("CARGO_PKG_VERSION").hash(&mut h);
    key.hash(&mut h);
    tag(h.finish(), body_len)
}

/// Entity tag of a body that is no pure function of a request (it depends on the catalogue
/// loaded): the hash of the body itself.
pub fn etag_of_body(body: &[u8]) -> HeaderValue {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    body.hash(&mut h);
    tag(h.finish(), body.len())
}

fn tag(hash: u64, len: usize) -> HeaderValue {
    HeaderValue::from_str(&format!("\"{hash:016x}{len:08x}\""))
        .expect("hex is a valid header value")
}

pub(crate) fn not_modified(headers: &HeaderMap, etag: &HeaderValue) -> bool {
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

/// Answers from the cache under `key`, or computes the body with `make`, caches it (unless
/// the request says `Cache-Control: no-store`) and answers. Sets `ETag`; answers 304 when
/// `If-None-Match` matches.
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
    hand: Hand,
    make: F,
) -> Result<Response, ApiError>
where
    F: Fn(&AppState) -> Result<(Vec<u8>, &'static str), ApiError> + Send + 'static,
{
    let entry = if let Some(hit) = state.cache.get(&key) {
        metrics::counter!("cache_hits_total").increment(1);
        hit
    } else {
        metrics::counter!("cache_misses_total").increment(1);
        // Single flight: the first miss of a key computes; the others that arrive meanwhile
        // wait for its answer (if the first goes away, the next waiter computes).
        let cell = state
            .in_flight
            .lock()
            .map_err(|e| ApiError::Internal(e.to_string()))?
            .entry(key.clone())
            .or_default()
            .clone();
        let ran = AtomicBool::new(false);
        let result = cell
            .get_or_try_init(|| {
                ran.store(true, Ordering::Relaxed);
                compute(state, &key, hand, make)
            })
            .await
            .cloned();
        if let Ok(mut map) = state.in_flight.lock() {
            if map.get(&key).is_some_and(|c| Arc::ptr_eq(c, &cell)) {
                map.remove(&key);
            }
        }
        let entry = result?;
        if ran.load(Ordering::Relaxed) {
            if no_store(headers) {
                metrics::counter!("cache_not_stored_total").increment(1);
            } else if admit(state, &key, &entry) {
                state.cache.insert(key, entry.clone());
            }
        } else {
            metrics::counter!("single_flight_joins_total").increment(1);
        }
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
    let h = res.headers_mut();
    h.insert(header::ETAG, entry.etag.clone());
    // A pure function of the request and the version: any cache may keep it, for a while
    // (a new version's answers replace it within that), and revalidate by its ETag; the
    // format follows `Accept`.
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static(SHARED));
    h.insert(header::VARY, HeaderValue::from_static("accept"));
    Ok(res)
}

/// `Cache-Control` of a computed answer.
pub const SHARED: &str = "public, max-age=300";

/// Whether the request says `Cache-Control: no-store` (RFC 9111 §5.2.1.5): its answer is
/// not stored (an answer already stored is still served). `/v1/batch` sends it with each
/// item, so that one-off items do not push out the answers asked for again.
fn no_store(headers: &HeaderMap) -> bool {
    headers
        .get_all(header::CACHE_CONTROL)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|d| d.trim().eq_ignore_ascii_case("no-store"))
}

/// Whether a freshly computed entry goes into the cache: a small one always, a large one
/// only when its key was seen before, so that one-off 200 kB bodies do not push out the
/// ones that are asked for again.
fn admit(state: &AppState, key: &str, entry: &Cached) -> bool {
    if entry.held <= ADMIT_AT_ONCE_BYTES {
        return true;
    }
    let mut h = std::collections::hash_map::DefaultHasher::new();
    key.hash(&mut h);
    let hash = h.finish();
    if state.seen.contains_key(&hash) {
        true
    } else {
        state.seen.insert(hash, ());
        metrics::counter!("cache_admissions_deferred_total").increment(1);
        false
    }
}

/// Where a miss is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hand {
    /// On the blocking pool: work of unknown length (many runs, many vehicles).
    Pool,
    /// On the async worker that holds the request when its run is short (under
    /// [`CHECK_EVERY`](accel_model::cancel::CHECK_EVERY) steps, a few hundred microseconds with its encoding), else on
    /// the pool, started again there. Short runs so skip two thread wake-ups; measured in
    /// docs/performance.md.
    ShortInline,
}

/// The computation of a miss: inline if `hand` allows and the run is short, else on the
/// blocking pool, at most [`AppState::compute`]'s permits at a time; the body is kept as it
/// was encoded (no copy to trim its buffer).
async fn compute<F>(
    state: &AppState,
    key: &str,
    hand: Hand,
    make: F,
) -> Result<Arc<Cached>, ApiError>
where
    F: Fn(&AppState) -> Result<(Vec<u8>, &'static str), ApiError> + Send + 'static,
{
    if hand == Hand::ShortInline {
        match make(&state.with_cancel(Cancel::at_first_check())) {
            Err(ApiError::Cancelled) => {
                metrics::counter!("computations_moved_to_pool_total").increment(1);
            }
            made => {
                metrics::counter!("computations_inline_total").increment(1);
                let (body, content_type) = made?;
                return Ok(entry(key, body, content_type));
            }
        }
    }
    let permit = state
        .compute
        .clone()
        .acquire_owned()
        .await
        .map_err(|e| ApiError::Internal(e.to_string()))?;
    // If this future is dropped (the client went away), the run stops at its next check;
    // the permit goes with the computation, so the bound holds until it has.
    let gone = CancelOnDrop::default();
    let worker = state.with_cancel(Cancel::from_flag(gone.0.clone()));
    let (body, content_type) = tokio::task::spawn_blocking(move || {
        let _permit = permit;
        let made = make(&worker);
        if matches!(made, Err(ApiError::Cancelled)) {
            metrics::counter!("computations_stopped_total").increment(1);
        }
        made
    })
    .await
    .map_err(|e| ApiError::Internal(e.to_string()))??;
    gone.disarm();
    Ok(entry(key, body, content_type))
}

fn entry(key: &str, body: Vec<u8>, content_type: &'static str) -> Arc<Cached> {
    let etag = etag_of(key, body.len());
    let held = body.capacity();
    Arc::new(Cached {
        body: Bytes::from(body),
        content_type,
        etag,
        held,
    })
}

/// Sets its flag when dropped before [`CancelOnDrop::disarm`]: the request's future was
/// dropped, so nobody waits for the computation.
#[derive(Default)]
struct CancelOnDrop(Arc<AtomicBool>, bool);

impl CancelOnDrop {
    fn disarm(mut self) {
        self.1 = true;
    }
}

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        if !self.1 {
            self.0.store(true, Ordering::Relaxed);
            metrics::counter!("computations_cancelled_total").increment(1);
        }
    }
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
    hand: Hand,
    make: F,
) -> Result<Response, ApiError>
where
    R: Serialize + Send + 'static,
    F: Fn(&AppState, &R) -> Result<(Vec<u8>, &'static str), ApiError> + Send + 'static,
{
    let canonical = serde_json::to_string(&req).map_err(|e| ApiError::Internal(e.to_string()))?;
    cached(
        state,
        format!("{kind}|{canonical}"),
        headers,
        hand,
        move |state| make(state, &req),
    )
    .await
}
