//! The HTTP layer: translates requests to model calls and model results to responses.
//! `app(state)` builds the exact production router, used by `main` and by the tests.
//!
//! - [`endpoints`]: one file per endpoint group, each read top to bottom, and nothing else;
//! - [`calls`]: what the batch endpoint is made of (its lines, its direct calls);
//! - [`scenario`]: the request types of a scenario and their translation to the model's;
//! - [`bounds`]: where each bound of the model's rule table stands in the document;
//! - [`encode`]: the trajectory's column table and its JSON, CSV and Arrow writers;
//! - [`media`], [`output`], [`cache`]: content negotiation and media types, the output
//!   options and rounding, the response cache and ETags;
//! - [`state`], [`extract`], [`guard`], [`error`], [`responses`], [`observe`]: the shared
//!   state, the extractors (bodies read within a size and a time), the checks of every
//!   request's head and id, the problem+json errors and their OpenAPI responses, logs and
//!   metrics.

pub mod bounds;
pub mod budget;
pub mod cache;
pub mod calls;
pub mod document;
pub mod encode;
pub mod endpoints;
pub mod error;
pub mod extract;
pub mod guard;
pub mod media;
pub mod observe;
pub mod output;
pub mod responses;
pub mod scenario;
pub mod spool;
pub mod state;

use axum::error_handling::HandleErrorLayer;
use axum::extract::Request;
use axum::http::{header, HeaderName, HeaderValue, Method, Uri};
use axum::middleware::{self, Next};
use axum::response::IntoResponse;
use axum::{BoxError, Extension, Router};
use bytes::Bytes;
use tower::util::option_layer;
use tower::ServiceBuilder;
use tower_http::compression::CompressionLayer;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;

use endpoints::{
    batch, calibrations, comparisons, dashboard, equilibrium, fleet, fleet_sumo, ops, platoons,
    polynomial, queue_discharge, sumo, trajectories, vehicles,
};
use error::ApiError;
use extract::BodyPolicy;
pub use state::{AppState, Cached, Settings};

/// The document's top level; the paths come from the routers.
#[derive(OpenApi)]
#[openapi(
    info(
        title = "accel-profiles",
        description = "Maximum light-duty vehicle acceleration after Rakha, Snare & Dion (2004): the Rakha–Lucic vehicle dynamics model, its equilibrium speed, and the polynomial, dual-regime, linear-decay and Searle models it is compared with.\n\nUnits are in every field name: SI inside (m, s, m/s², N, kW), km/h where the paper uses km/h. Every error is `application/problem+json` (RFC 9457); invalid input lists each offending field by JSON pointer. Unknown fields and query parameters are errors.",
        license(name = "MIT OR Apache-2.0", identifier = "MIT OR Apache-2.0"),
        contact(name = "The accel-profiles maintainers"),
    ),
    servers(
        (url = "http://127.0.0.1:8080", description = "The service as `cargo run --release` starts it (`--bind`, default 127.0.0.1:8080)"),
    ),
    tags(
        (name = "vehicles", description = "The 13 test vehicles of the paper's Table 1"),
        (name = "models", description = "The dynamics model and the models it is compared with"),
        (name = "operations", description = "Health, readiness, metrics, the API document"),
    )
)]
struct ApiDoc;

/// Every endpoint but `/v1/batch`, which sends its items to these.
fn item_routes() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .merge(vehicles::router())
        .merge(trajectories::router())
        .merge(equilibrium::router())
        .merge(fleet::router())
        .merge(fleet_sumo::router())
        .merge(calibrations::router())
        .merge(polynomial::router())
        .merge(comparisons::router())
        .merge(sumo::router())
        .merge(platoons::router())
        .merge(queue_discharge::router())
        .merge(ops::router())
        .merge(dashboard::router())
}

fn routes() -> OpenApiRouter<AppState> {
    item_routes().merge(batch::router())
}

/// The OpenAPI 3.1 document of the service, as typed values ([`document`] adds what the
/// served text says beyond them).
pub fn openapi() -> utoipa::openapi::OpenApi {
    let mut doc = routes().split_for_parts().1;
    utoipa::Modify::modify(&document::Public, &mut doc);
    doc
}

/// The OpenAPI 3.1 document as it is served and committed (`openapi/openapi.json`).
pub fn openapi_json() -> String {
    document::finish(openapi())
}

/// The production router with every layer.
pub fn app(state: AppState) -> Router {
    let (router, mut doc) = routes().split_for_parts();
    utoipa::Modify::modify(&document::Public, &mut doc);
    let document = Bytes::from(document::finish(doc));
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
    let body = BodyPolicy {
        limit: settings.body_limit,
        timeout: settings.body_timeout,
        budget: Some(state.budget.clone()),
    };
    let max_head = settings.max_header_bytes;
    let body_limit = body.limit;
    // The items of /v1/batch go through the same endpoints, without the outer layers (the
    // batch request itself was counted, timed and logged once).
    let items = item_routes()
        .split_for_parts()
        .0
        .fallback(|uri: Uri| async move { ApiError::NotFound(uri.path().to_owned()) })
        .method_not_allowed_fallback(|| async { ApiError::MethodNotAllowed })
        .layer(middleware::from_fn({
            let body = body.clone();
            move |mut req: Request, next: Next| {
                req.extensions_mut().insert(body.clone());
                next.run(req)
            }
        }))
        .with_state(state.clone());
    let routes = router
        .merge(ops::docs_router())
        .merge(dashboard::assets_router())
        .route_layer(middleware::from_fn(observe::note_route))
        .fallback(|uri: Uri| async move { ApiError::NotFound(uri.path().to_owned()) })
        .method_not_allowed_fallback(|| async { ApiError::MethodNotAllowed })
        .with_state(state);
    // The layers wrap the routes once, outermost first: `Router::layer` would wrap each
    // route on its own and clone every layer's service at each request (measured in
    // docs/performance.md).
    let stack = ServiceBuilder::new()
        // Outermost: every answer carries these, a CORS preflight's and a 503's too.
        .layer(middleware::from_fn({
            let policy = std::sync::Arc::new(guard::page_policy(&settings.frame_ancestors));
            move |req: Request, next: Next| guard::security_headers(policy.clone(), req, next)
        }))
        .layer(option_layer(cors))
        .layer(middleware::from_fn(guard::sanitize_request_id))
        .layer(SetRequestIdLayer::new(request_id.clone(), MakeRequestUuid))
        .layer(PropagateRequestIdLayer::new(request_id))
        .layer(tower_http::catch_panic::CatchPanicLayer::custom(|_| {
            ApiError::Internal("a handler panicked".into()).into_response()
        }))
        .layer(middleware::from_fn(observe::observe))
        .layer(middleware::from_fn(move |req: Request, next: Next| {
            guard::limit_head(max_head, req, next)
        }))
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
        .timeout(settings.request_timeout)
        .layer(CompressionLayer::new())
        .layer(middleware::from_fn(move |mut req: Request, next: Next| {
            req.extensions_mut().insert(body.clone());
            next.run(req)
        }))
        .layer(axum::extract::DefaultBodyLimit::max(body_limit))
        .layer(Extension(batch::Inner(items)))
        .layer(Extension(ops::OpenApiJson(document)))
        .service(routes);
    Router::new().fallback_service(stack)
}
