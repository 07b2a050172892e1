//! `GET /v1/vehicles` and `GET /v1/vehicles/{id}`: the catalogue.

use axum::extract::State;
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::catalogue::Entry;
use crate::http::cache::{etag_of_body, not_modified};
use crate::http::error::{invalid, ApiError, Problem};
use crate::http::extract::{ApiPath, ApiQuery, NoQuery};
use crate::http::state::AppState;
use accel_model::dynamics::extended::DrivenAxle;
use accel_model::specs::{Body, Powertrain};
use accel_model::units::mps_to_kmh;

/// The most vehicles of one page, and the default.
pub const MAX_LIMIT: usize = 1000;
/// The page's length when none is given.
pub const DEFAULT_LIMIT: usize = 500;
/// The longest free-text search.
pub const MAX_Q_CHARS: usize = 100;

/// The query of `GET /v1/vehicles`: filters (all must hold) and the page.
#[derive(Debug, Default, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct ListQuery {
    /// Only this powertrain (`ice`, `bev`).
    #[param(inline)]
    pub powertrain: Option<Powertrain>,
    /// Only these driven wheels (`front`, `rear`, `all`); Table 1's cars have none listed.
    #[param(inline)]
    pub wheel_drive: Option<DrivenAxle>,
    /// Only this body, in the words of the fleet table's `carbody` (`suv`, `crossover` and
    /// `suv/crossover` are `suv_crossover`; `estate` and `wagon` are `stationwagon`); Table 1's
    /// cars have none listed.
    #[param(inline)]
    pub body: Option<Body>,
    /// Free text: every word must occur in the make, model or name (case-insensitive; at
    /// most 100 characters).
    pub q: Option<String>,
    /// Vehicles in the page, 1 to 1000 (default 500).
    pub limit: Option<usize>,
    /// Where the page starts: the `next_cursor` of the page before.
    pub cursor: Option<String>,
}

/// A catalogue vehicle's key specifications.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VehicleSummary {
    /// Identifier.
    #[schema(example = "dodge-intrepid-1995")]
    pub id: String,
    /// Name as printed in Table 1.
    #[schema(example = "1995 Dodge Intrepid")]
    pub name: String,
    /// EPA class (inferred: Table 1's class cells are merged in the extraction).
    #[schema(example = "large")]
    pub epa_class: String,
    /// Engine power, kW.
    #[schema(example = 120.1)]
    pub power_kw: f64,
    /// Mass, kg.
    #[schema(example = 2040.0)]
    pub mass_kg: f64,
    /// Power-to-mass ratio, kW/t.
    pub power_to_mass_kw_per_t: f64,
    /// Equilibrium (top) speed on a flat road at sea level with the paper's defaults, km/h
    /// (a table's car: with its own physics, on dry asphalt).
    pub flat_road_equilibrium_speed_kmh: f64,
    /// Powertrain, drive, body, physics, published figures, source and licence.
    #[serde(flatten)]
    pub listed: Listed,
}

/// What the list shows and filters a catalogue vehicle by.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct Listed {
    /// What drives it.
    pub powertrain: Powertrain,
    /// The driven wheels, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_drive: Option<DrivenAxle>,
    /// The body, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<String>,
    /// `paper` (Table 1 and vehicle files) or `extended` (a table's car, from its specs).
    pub physics: accel_model::specs::Physics,
    /// The published 0–100 km/h time, s, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub published_t0_100_s: Option<f64>,
    /// The published top speed, km/h, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub published_vmax_kmh: Option<f64>,
    /// Where the values come from.
    pub source: String,
    /// The SPDX licence of the data.
    #[schema(example = "MIT OR Apache-2.0")]
    pub license: String,
}

/// The catalogue, or a page of it.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VehicleList {
    /// Number of vehicles that pass the filters (in every page).
    pub count: usize,
    /// This page's vehicles, in the catalogue's order (Table 1's first).
    pub vehicles: Vec<VehicleSummary>,
    /// The `cursor` of the next page; absent on the last.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub next_cursor: Option<String>,
}

/// One vehicle with every parameter, its source and its notes.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VehicleDetail {
    /// Identifier.
    pub id: String,
    /// Name as printed.
    pub name: String,
    /// Make.
    pub make: String,
    /// Model.
    pub model: String,
    /// Model year.
    pub year: u16,
    /// EPA class.
    pub epa_class: String,
    /// Whether the class was inferred.
    pub epa_class_inferred: bool,
    /// Engine power as printed, hp.
    pub power_hp: f64,
    /// Engine power, kW (the model input).
    pub power_kw: f64,
    /// Efficiency η.
    pub efficiency: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Fraction of the mass on the tractive axle.
    pub tractive_axle_fraction: f64,
    /// Frontal area, m².
    pub frontal_area_m2: f64,
    /// Drag coefficient.
    pub drag_coefficient: f64,
    /// Speed above which the tractive force is power-limited (μ = 0.6), km/h.
    pub crossover_speed_kmh: Option<f64>,
    /// Equilibrium speed, flat road, sea level, paper defaults, km/h.
    pub flat_road_equilibrium_speed_kmh: f64,
    /// Known faults of the source and other remarks.
    pub notes: Vec<String>,
    /// Powertrain, drive, body, physics, published figures and licence.
    #[serde(flatten)]
    pub listed: Listed,
}

/// The list's line of a catalogue vehicle (also the Python package's `catalogue()` row).
pub fn summary(e: &Entry) -> VehicleSummary {
    VehicleSummary {
        id: e.file.id.clone(),
        name: e.file.name.clone(),
        epa_class: e.file.epa_class.clone(),
        power_kw: e.file.power_kw,
        mass_kg: e.file.mass_kg,
        power_to_mass_kw_per_t: e.file.power_kw / e.file.mass_kg * 1000.0,
        flat_road_equilibrium_speed_kmh: e.listing.flat_road_equilibrium_speed_kmh,
        listed: listed(e),
    }
}

fn listed(e: &Entry) -> Listed {
    Listed {
        powertrain: e.listing.powertrain,
        wheel_drive: e.listing.wheel_drive,
        body: e.listing.body.clone(),
        physics: e.listing.physics,
        published_t0_100_s: e.listing.published_t0_100_s,
        published_vmax_kmh: e.listing.published_vmax_kmh,
        source: e.file.source.clone(),
        license: e.listing.license.into(),
    }
}

/// Whether `e` passes every filter of `q` (the words of `q.q` already lowercased).
fn passes(e: &Entry, q: &ListQuery, words: &[String]) -> bool {
    let text = format!("{} {} {}", e.file.make, e.file.model, e.file.name).to_lowercase();
    q.powertrain.is_none_or(|p| p == e.listing.powertrain)
        && q.wheel_drive
            .is_none_or(|w| Some(w) == e.listing.wheel_drive)
        && q.body.is_none_or(|b| e.listing.body_kind == Some(b))
        && words.iter().all(|w| text.contains(w.as_str()))
}

/// The catalogue: the 13 test vehicles of Rakha, Snare & Dion (2004), Table 1, then the cars
/// of the development tables (combustion and electric, from their published specifications),
/// filtered and paged. The answer has an `ETag`; `If-None-Match` with it answers 304.
#[utoipa::path(get, path = "/v1/vehicles", tag = "vehicles",
    params(ListQuery),
    responses((status = 200, description = "The catalogue, or the page asked for", body = VehicleList),
        (status = 304, description = "Not modified (`If-None-Match` holds the answer's ETag)"),
        crate::http::responses::QueryErrors,
        crate::http::responses::HeadErrors))]
async fn list(
    ApiQuery(q): ApiQuery<ListQuery>,
    headers: HeaderMap,
    State(state): State<AppState>,
) -> Result<Response, ApiError> {
    let limit = q.limit.unwrap_or(DEFAULT_LIMIT);
    if !(1..=MAX_LIMIT).contains(&limit) {
        return Err(invalid("/limit", &format!("must be 1 to {MAX_LIMIT}")));
    }
    let text = q.q.as_deref().unwrap_or("");
    if text.chars().count() > MAX_Q_CHARS {
        return Err(invalid("/q", &format!("at most {MAX_Q_CHARS} characters")));
    }
    let words: Vec<String> = text.split_whitespace().map(str::to_lowercase).collect();
    let matching: Vec<&Entry> = state
        .catalogue
        .entries()
        .iter()
        .filter(|e| passes(e, &q, &words))
        .collect();
    let start = match q.cursor.as_deref() {
        None => 0,
        Some(c) => c
            .parse::<usize>()
            .ok()
            .filter(|&n| n > 0 && n < matching.len())
            .ok_or_else(|| invalid("/cursor", "is not a next_cursor of this list"))?,
    };
    let end = (start + limit).min(matching.len());
    let body = VehicleList {
        count: matching.len(),
        vehicles: matching[start..end].iter().map(|e| summary(e)).collect(),
        next_cursor: (end < matching.len()).then(|| end.to_string()),
    };
    let bytes = serde_json::to_vec(&body).map_err(|e| ApiError::Internal(e.to_string()))?;
    let etag = etag_of_body(&bytes);
    let mut res = if not_modified(&headers, &etag) {
        StatusCode::NOT_MODIFIED.into_response()
    } else {
        (
            [(
                header::CONTENT_TYPE,
                HeaderValue::from_static("application/json"),
            )],
            bytes,
        )
            .into_response()
    };
    res.headers_mut().insert(header::ETAG, etag);
    Ok(res)
}

/// One catalogue vehicle: every parameter as printed, its source and the notes on Table 1's
/// known faults.
#[utoipa::path(get, path = "/v1/vehicles/{id}", tag = "vehicles",
    params(("id" = String, Path, description = "Vehicle id, e.g. `dodge-intrepid-1995`")),
    responses(
        (status = 200, description = "The vehicle", body = VehicleDetail),
        (status = 404, description = "No such vehicle", body = Problem, content_type = "application/problem+json"),
    ))]
async fn detail(
    _: NoQuery,
    State(state): State<AppState>,
    ApiPath(id): ApiPath<String>,
) -> Result<Json<VehicleDetail>, ApiError> {
    let e = state
        .catalogue
        .vehicle(&id)
        .ok_or_else(|| ApiError::UnknownVehicle(id.clone()))?;
    let f = &e.file;
    Ok(Json(VehicleDetail {
        id: f.id.clone(),
        name: f.name.clone(),
        make: f.make.clone(),
        model: f.model.clone(),
        year: f.year,
        epa_class: f.epa_class.clone(),
        epa_class_inferred: f.epa_class_inferred,
        power_hp: f.power_hp,
        power_kw: f.power_kw,
        efficiency: f.efficiency,
        mass_kg: f.mass_kg,
        tractive_axle_fraction: f.tractive_axle_fraction,
        frontal_area_m2: f.frontal_area_m2,
        drag_coefficient: f.drag_coefficient,
        crossover_speed_kmh: e.vehicle.crossover_speed_mps(0.6).map(mps_to_kmh),
        flat_road_equilibrium_speed_kmh: e.listing.flat_road_equilibrium_speed_kmh,
        notes: f.notes.clone(),
        listed: listed(e),
    }))
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list))
        .routes(routes!(detail))
}
