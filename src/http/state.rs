//! What every handler shares: the catalogue, the response cache, the settings, readiness,
//! metrics, the OpenAPI document and the permits for computations.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use axum::http::HeaderValue;
use bytes::Bytes;

use super::observe::metrics_handle;
use super::scenario::Limits;
use crate::catalogue::Catalogue;
use accel_model::cancel::Cancel;

/// Settings of the HTTP layer.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Bytes of computed responses the cache may hold.
    pub cache_bytes: u64,
    /// Longest a request may take.
    pub request_timeout: Duration,
    /// Largest request body, bytes.
    pub body_limit: usize,
    /// Most requests in flight; more are answered 503 at once.
    pub concurrency_limit: usize,
    /// Origins allowed by CORS (`*` for any); empty for none.
    pub cors_origins: Vec<String>,
    /// The pages' `frame-ancestors` sources ([`crate::http::guard::is_frame_ancestors`]).
    pub frame_ancestors: String,
    /// Most integration steps of one run.
    pub max_steps: usize,
    /// Longest a request body may take to arrive (then 408).
    pub body_timeout: Duration,
    /// Largest request head the router accepts, bytes (then 431).
    pub max_header_bytes: usize,
    /// Most items of one `/v1/batch`.
    pub batch_max_items: usize,
    /// Largest CSV body of `/v1/fleet/predictions`, bytes.
    pub fleet_max_bytes: usize,
    /// Most rows of one `/v1/fleet/predictions`.
    pub fleet_max_rows: usize,
    /// Bytes that request bodies and spooled answers may hold at once ([`crate::http::budget`]).
    pub memory_budget_bytes: usize,
    /// Longest a request waits for its share of the memory budget (then 503).
    pub memory_wait: Duration,
    /// Bytes of a batch's answer kept on disk while its client is still sending (then the
    /// batch stops reading until the client reads).
    pub batch_spool_bytes: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            cache_bytes: 40 * 1024 * 1024,
            request_timeout: Duration::from_secs(10),
            body_limit: 2 * 1024 * 1024,
            concurrency_limit: 512,
            cors_origins: Vec::new(),
            frame_ancestors: "'none'".into(),
            max_steps: 100_000,
            body_timeout: Duration::from_secs(5),
            max_header_bytes: 16 * 1024,
            batch_max_items: 100_000,
            fleet_max_bytes: 64 * 1024 * 1024,
            fleet_max_rows: 200_000,
            memory_budget_bytes: 96 * 1024 * 1024,
            memory_wait: Duration::from_secs(2),
            batch_spool_bytes: 256 * 1024 * 1024,
        }
    }
}

/// A computed response body, shared between requests that ask the same.
#[derive(Debug)]
pub struct Cached {
    /// The body.
    pub body: Bytes,
    /// Its media type.
    pub content_type: &'static str,
    /// Its entity tag (quoted).
    pub etag: HeaderValue,
    /// Bytes it holds: its buffer's capacity (the body is not copied to trim it).
    pub held: usize,
}

/// Bodies up to this size are cached at their first computation; larger ones at their
/// second (the cache admits them once the same request was seen before).
pub const ADMIT_AT_ONCE_BYTES: usize = 16 * 1024;

/// What an entry costs beyond its key and body bytes: the cache's own bookkeeping (its
/// hash table slot, access-order node and entry record, the key's and value's reference
/// counts), the [`Cached`] record and the allocator's rounding. Measured: 23 237 equilibrium
/// answers (336 B bodies) raised the resident memory by 1 265 B each, 600 B more than their
/// key and body; weighed so that many small answers hold no more memory than the capacity
/// says (docs/performance.md).
const ENTRY_OVERHEAD_BYTES: usize = 640;

/// Computations in progress by key: concurrent misses of one key wait for one computation.
pub type InFlight =
    std::sync::Mutex<std::collections::HashMap<String, Arc<tokio::sync::OnceCell<Arc<Cached>>>>>;

/// What every handler shares: the catalogue, the response cache, the settings. One
/// reference-counted pointer (every request clones it: one count, not one per field), and
/// the cancellation token that the scenarios it resolves carry ([`AppState::with_cancel`]:
/// a computation's own copy; never cancelled otherwise).
#[derive(Clone)]
pub struct AppState {
    shared: Arc<Shared>,
    cancel: Cancel,
}

impl std::ops::Deref for AppState {
    type Target = Shared;

    fn deref(&self) -> &Shared {
        &self.shared
    }
}

/// The fields of [`AppState`].
pub struct Shared {
    /// The vehicles, loaded and validated once.
    pub catalogue: Arc<Catalogue>,
    /// Computed responses by canonical request.
    pub cache: moka::sync::Cache<String, Arc<Cached>>,
    /// The settings.
    pub settings: Arc<Settings>,
    /// Cleared when shutdown begins: `/readyz` then answers 503.
    pub ready: Arc<AtomicBool>,
    /// The Prometheus recorder's handle.
    pub metrics: metrics_exporter_prometheus::PrometheusHandle,
    /// Permits for computations running at once (twice the cores).
    pub compute: Arc<tokio::sync::Semaphore>,
    /// Computations in progress (single flight).
    pub in_flight: Arc<InFlight>,
    /// The memory budget of bodies and spooled answers.
    pub budget: Arc<crate::http::budget::Budget>,
    /// Hashes of keys seen recently, for admitting large bodies on their second request.
    pub seen: moka::sync::Cache<u64, ()>,
}

impl AppState {
    /// State over `catalogue` with `settings`.
    pub fn new(catalogue: Catalogue, settings: Settings) -> Self {
        let cache = moka::sync::Cache::builder()
            .weigher(|k: &String, v: &Arc<Cached>| {
                u32::try_from(k.len() + v.held + ENTRY_OVERHEAD_BYTES).unwrap_or(u32::MAX)
            })
            .max_capacity(settings.cache_bytes)
            .build();
        let budget = Arc::new(crate::http::budget::Budget::new(
            settings.memory_budget_bytes,
            settings.memory_wait,
        ));
        let shared = Arc::new(Shared {
            catalogue: Arc::new(catalogue),
            cache,
            settings: Arc::new(settings),
            ready: Arc::new(AtomicBool::new(true)),
            metrics: metrics_handle(),
            compute: Arc::new(tokio::sync::Semaphore::new(
                2 * std::thread::available_parallelism().map_or(2, std::num::NonZeroUsize::get),
            )),
            in_flight: Arc::default(),
            budget,
            seen: moka::sync::Cache::new(16_384),
        });
        Self {
            shared,
            cancel: Cancel::never(),
        }
    }

    /// The state for one computation, whose runs stop once `cancel` is set.
    pub fn with_cancel(&self, cancel: Cancel) -> Self {
        Self {
            shared: self.shared.clone(),
            cancel,
        }
    }

    /// Limits put on scenarios, with this state's cancellation token.
    pub fn limits(&self) -> Limits {
        Limits {
            max_steps: self.settings.max_steps,
            cancel: self.cancel.clone(),
        }
    }

    /// Marks the service as shutting down.
    pub fn begin_shutdown(&self) {
        self.ready.store(false, Ordering::SeqCst);
    }
}
