//! The HTTP layer: translates requests to model calls and model results to responses.
//! `app(state)` builds the exact production router, used by `main` and by the tests.

pub mod comparisons;
pub mod dashboard;
pub mod equilibrium;
pub mod error;
pub mod ops;
pub mod output;
pub mod polynomial;
pub mod scenario;
pub mod sumo;
pub mod trajectories;
pub mod vehicles;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::error_handling::HandleErrorLayer;
use axum::extract::{MatchedPath, Request};
use axum::http::{header, HeaderName, HeaderValue, Method, Uri};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::{BoxError, Router};
use bytes::Bytes;
use tower::ServiceBuilder;
use tower_http::compression::CompressionLayer;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;

use crate::catalogue::Catalogue;
use error::{ApiError, BodyLimit};
use scenario::Limits;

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
    /// Most integration steps of one run.
    pub max_steps: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            cache_bytes: 48 * 1024 * 1024,
            request_timeout: Duration::from_secs(10),
            body_limit: 2 * 1024 * 1024,
            concurrency_limit: 512,
            cors_origins: Vec::new(),
            max_steps: 100_000,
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
}

/// What every handler shares: the catalogue, the response cache, the settings.
#[derive(Clone)]
pub struct AppState {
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
    /// The OpenAPI document, serialised once.
    pub openapi_json: Bytes,
    /// Permits for computations running at once (twice the cores).
    pub compute: Arc<tokio::sync::Semaphore>,
}

impl AppState {
    /// State over `catalogue` with `settings`.
    pub fn new(catalogue: Catalogue, settings: Settings) -> Self {
        let cache = moka::sync::Cache::builder()
            .weigher(|k: &String, v: &Arc<Cached>| {
                u32::try_from(k.len() + v.body.len() + 64).unwrap_or(u32::MAX)
            })
            .max_capacity(settings.cache_bytes)
            .build();
        let openapi_json = Bytes::from(
            openapi()
                .to_pretty_json()
                .expect("the OpenAPI document serialises"),
        );
        Self {
            catalogue: Arc::new(catalogue),
            cache,
            settings: Arc::new(settings),
            ready: Arc::new(AtomicBool::new(true)),
            metrics: ops::metrics_handle(),
            openapi_json,
            compute: Arc::new(tokio::sync::Semaphore::new(
                2 * std::thread::available_parallelism().map_or(2, std::num::NonZeroUsize::get),
            )),
        }
    }

    /// Limits put on scenarios.
    pub fn limits(&self) -> Limits {
        Limits {
            max_steps: self.settings.max_steps,
        }
    }

    /// Marks the service as shutting down.
    pub fn begin_shutdown(&self) {
        self.ready.store(false, Ordering::SeqCst);
    }
}

/// The document's top level; the paths come from the routers.
#[derive(OpenApi)]
#[openapi(
    info(
        title = "accel-profiles",
        description = "Maximum light-duty vehicle acceleration after Rakha, Snare & Dion (2004): the Rakha–Lucic vehicle dynamics model, its equilibrium speed, and the polynomial, dual-regime, linear-decay and Searle models it is compared with.\n\nUnits are in every field name: SI inside (m, s, m/s², N, kW), km/h where the paper uses km/h. Every error is `application/problem+json` (RFC 9457); invalid input lists each offending field by JSON pointer. Unknown fields and query parameters are errors.",
        license(name = "MIT OR Apache-2.0"),
    ),
    tags(
        (name = "vehicles", description = "The 13 test vehicles of the paper's Table 1"),
        (name = "models", description = "The dynamics model and the models it is compared with"),
        (name = "operations", description = "Health, readiness, metrics, the API document"),
    )
)]
struct ApiDoc;

fn routes() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .merge(vehicles::router())
        .merge(trajectories::router())
        .merge(equilibrium::router())
        .merge(polynomial::router())
        .merge(comparisons::router())
        .merge(sumo::router())
        .merge(ops::router())
        .merge(dashboard::router())
}

/// The OpenAPI 3.1 document of the service.
pub fn openapi() -> utoipa::openapi::OpenApi {
    routes().split_for_parts().1
}

/// The production router with every layer.
pub fn app(state: AppState) -> Router {
    let (router, _) = routes().split_for_parts();
    let settings = state.settings.clone();
    let request_id = HeaderName::from_static("x-request-id");
    let cors = if settings.cors_origins.is_empty() {
        None
    } else {
        let origins = if settings.cors_origins.iter().any(|o| o == "*") {
            AllowOrigin::any()
        } else {
            AllowOrigin::list(
                settings
                    .cors_origins
                    .iter()
                    .filter_map(|o| HeaderValue::from_str(o).ok()),
            )
        };
        Some(
            CorsLayer::new()
                .allow_origin(origins)
                .allow_methods([Method::GET, Method::POST, Method::OPTIONS])
                .allow_headers([
                    header::CONTENT_TYPE,
                    header::ACCEPT,
                    header::IF_NONE_MATCH,
                    request_id.clone(),
                ])
                .expose_headers([header::ETAG, request_id.clone()]),
        )
    };
    let body_limit = settings.body_limit;
    router
        .merge(ops::docs_router())
        .merge(dashboard::assets_router())
        .fallback(|uri: Uri| async move { ApiError::NotFound(uri.path().to_owned()) })
        .method_not_allowed_fallback(|| async { ApiError::MethodNotAllowed })
        .layer(axum::extract::DefaultBodyLimit::max(body_limit))
        .layer(middleware::from_fn(move |mut req: Request, next: Next| {
            req.extensions_mut().insert(BodyLimit(body_limit));
            next.run(req)
        }))
        .layer(CompressionLayer::new())
        .layer(
            ServiceBuilder::new()
                .layer(HandleErrorLayer::new(|e: BoxError| async move {
                    if e.is::<tower::timeout::error::Elapsed>() {
                        ApiError::Timeout
                    } else if e.is::<tower::load_shed::error::Overloaded>() {
                        ApiError::Overloaded
                    } else {
                        ApiError::Internal(e.to_string())
                    }
                }))
                .load_shed()
                .layer(tower::limit::GlobalConcurrencyLimitLayer::new(
                    settings.concurrency_limit,
                ))
                .timeout(settings.request_timeout),
        )
        .layer(middleware::from_fn(observe))
        .layer(tower_http::catch_panic::CatchPanicLayer::custom(|_| {
            ApiError::Internal("a handler panicked".into()).into_response()
        }))
        .layer(PropagateRequestIdLayer::new(request_id.clone()))
        .layer(SetRequestIdLayer::new(request_id, MakeRequestUuid))
        .layer(option_layer(cors))
        .with_state(state)
}

fn option_layer<L>(l: Option<L>) -> tower::util::Either<L, tower::layer::util::Identity> {
    match l {
        Some(l) => tower::util::Either::Left(l),
        None => tower::util::Either::Right(tower::layer::util::Identity::new()),
    }
}

/// One log line and the metrics for each request: method, matched route, status, latency.
async fn observe(req: Request, next: Next) -> Response {
    let start = Instant::now();
    let method = req.method().clone();
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map_or_else(|| "unmatched".to_owned(), |p| p.as_str().to_owned());
    let id = req
        .headers()
        .get("x-request-id")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_owned();
    let res = next.run(req).await;
    let latency = start.elapsed();
    let status = res.status().as_u16();
    metrics::counter!("http_requests_total", "route" => route.clone(), "method" => method.to_string(), "status" => status.to_string()).increment(1);
    metrics::histogram!("http_request_duration_seconds", "route" => route.clone())
        .record(latency.as_secs_f64());
    tracing::info!(request_id = %id, method = %method, route = %route, status, latency_us = latency.as_micros() as u64, "request");
    res
}
