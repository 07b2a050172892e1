//! `GET /`: the dashboard page, its assets built into the binary (plain HTML, CSS and
//! JavaScript, uPlot vendored with its licence). It calls only the public API.

use crate::http::extract::ApiPath;
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::error::ApiError;
use crate::http::state::AppState;

const ASSETS: [(&str, &str, &[u8]); 6] = [
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../../static/app.js"),
    ),
    (
        "fleet.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../../static/fleet.js"),
    ),
    (
        "style.css",
        "text/css; charset=utf-8",
        include_bytes!("../../../static/style.css"),
    ),
    (
        "vendor/uplot/uPlot.iife.min.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../../static/vendor/uplot/uPlot.iife.min.js"),
    ),
    (
        "vendor/uplot/uPlot.min.css",
        "text/css; charset=utf-8",
        include_bytes!("../../../static/vendor/uplot/uPlot.min.css"),
    ),
    (
        "vendor/uplot/LICENSE",
        "text/plain; charset=utf-8",
        include_bytes!("../../../static/vendor/uplot/LICENSE"),
    ),
];

/// The dashboard: the five panels of the paper's Figure 2 for any vehicle and road, the
/// five-model comparison of its Figure 3, overlays, CSV download. Works with no internet.
#[utoipa::path(get, path = "/", tag = "operations",
    responses((status = 200, description = "The dashboard page", body = crate::http::responses::HtmlPage, content_type = "text/html"),
        crate::http::responses::HeadErrors))]
async fn index() -> Response {
    (
        [
            (
                header::CONTENT_TYPE,
                HeaderValue::from_static("text/html; charset=utf-8"),
            ),
            (header::CACHE_CONTROL, HeaderValue::from_static("no-cache")),
        ],
        include_str!("../../../static/index.html"),
    )
        .into_response()
}

async fn asset(ApiPath(path): ApiPath<String>) -> Result<Response, ApiError> {
    let (_, content_type, body) = ASSETS
        .iter()
        .find(|(name, _, _)| *name == path)
        .ok_or_else(|| ApiError::NotFound(format!("/static/{path}")))?;
    Ok((
        [
            (header::CONTENT_TYPE, HeaderValue::from_static(content_type)),
            (
                header::CACHE_CONTROL,
                HeaderValue::from_static("public, max-age=300"),
            ),
        ],
        *body,
    )
        .into_response())
}

/// The documented page.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(index))
}

/// The page's assets (not part of the API document).
pub fn assets_router() -> Router<AppState> {
    Router::new().route("/static/{*path}", get(asset))
}
