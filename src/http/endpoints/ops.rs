//! Operations: `/healthz`, `/readyz`, `/metrics`, `/openapi.json`, `/docs`.

use std::sync::atomic::Ordering;

use axum::extract::State;
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Router;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};
use utoipa_swagger_ui::{Config, SwaggerUi};

use bytes::Bytes;

use crate::http::error::{ApiError, Problem};
use crate::http::extract::NoQuery;
use crate::http::state::AppState;

/// The OpenAPI document, serialised once by `app` and handed to the handler.
#[derive(Debug, Clone)]
pub struct OpenApiJson(pub Bytes);

/// Liveness and readiness.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct Health {
    /// `ok`, or `shutting_down` for readiness during shutdown.
    pub status: String,
    /// Vehicles in the catalogue.
    pub vehicles: usize,
    /// The service's version.
    pub version: String,
}

/// Liveness: the process answers.
#[utoipa::path(get, path = "/healthz", tag = "operations", responses((status = 200, description = "Alive", body = Health), crate::http::responses::HeadErrors))]
async fn healthz(_: NoQuery, State(state): State<AppState>) -> axum::Json<Health> {
    axum::Json(Health {
        status: "ok".into(),
        vehicles: state.catalogue.entries().len(),
        version: env!("CARGO_PKG_VERSION").into(),
    })
}

/// Readiness: the catalogue is loaded and the service is not shutting down.
#[utoipa::path(get, path = "/readyz", tag = "operations", responses(
    (status = 200, description = "Ready", body = Health),
    (status = 503, description = "Shutting down", body = Health),
    crate::http::responses::HeadErrors))]
async fn readyz(_: NoQuery, State(state): State<AppState>) -> Response {
    let ready = state.ready.load(Ordering::SeqCst);
    let body = axum::Json(Health {
        status: if ready { "ok" } else { "shutting_down" }.into(),
        vehicles: state.catalogue.entries().len(),
        version: env!("CARGO_PKG_VERSION").into(),
    });
    if ready {
        body.into_response()
    } else {
        (StatusCode::SERVICE_UNAVAILABLE, body).into_response()
    }
}

/// Metrics in Prometheus text format: `http_requests_total{route,method,status}`,
/// `http_request_duration_seconds` (histogram by route), `cache_hits_total`,
/// `cache_misses_total`, `cache_entries`, `cache_weighted_bytes`, `memory_budget_in_use_bytes`,
/// `memory_budget_waits_total`, `memory_budget_refusals_total`.
#[utoipa::path(get, path = "/metrics", tag = "operations", responses(
    (status = 200, description = "Prometheus text format", body = crate::http::responses::PrometheusText, content_type = "text/plain; version=0.0.4"),
    crate::http::responses::HeadErrors))]
async fn metrics_text(_: NoQuery, State(state): State<AppState>) -> Response {
    state.cache.run_pending_tasks();
    metrics::gauge!("cache_entries").set(state.cache.entry_count() as f64);
    metrics::gauge!("cache_weighted_bytes").set(state.cache.weighted_size() as f64);
    metrics::gauge!("memory_budget_in_use_bytes").set(state.budget.in_use() as f64);
    (
        [(
            header::CONTENT_TYPE,
            "text/plain; version=0.0.4; charset=utf-8",
        )],
        state.metrics.render(),
    )
        .into_response()
}

/// This OpenAPI 3.1 document.
#[utoipa::path(get, path = "/openapi.json", tag = "operations", responses(
    (status = 200, description = "The OpenAPI document", body = std::collections::HashMap<String, Value>, content_type = "application/json"),
    (status = 500, description = "Never: listed for completeness", body = Problem, content_type = "application/problem+json"),
    crate::http::responses::HeadErrors))]
async fn openapi_json(
    _: NoQuery,
    axum::Extension(document): axum::Extension<OpenApiJson>,
) -> Result<Response, ApiError> {
    Ok(([(header::CONTENT_TYPE, "application/json")], document.0).into_response())
}

/// The router of the documented operational endpoints.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(healthz))
        .routes(routes!(readyz))
        .routes(routes!(metrics_text))
        .routes(routes!(openapi_json))
}

/// Interactive documentation at `/docs`, assets built in (works offline), reading
/// `/openapi.json`.
pub fn docs_router() -> Router<AppState> {
    Router::from(SwaggerUi::new("/docs").config(Config::from("/openapi.json")))
}
