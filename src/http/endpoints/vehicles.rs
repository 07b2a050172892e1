//! `GET /v1/vehicles` and `GET /v1/vehicles/{id}`: the catalogue.

use axum::extract::State;
use axum::Json;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::catalogue::Entry;
use crate::http::error::{ApiError, Problem};
use crate::http::extract::{ApiPath, NoQuery};
use crate::http::state::AppState;
use accel_model::dynamics::equilibrium_speed_mps;
use accel_model::dynamics::road::Road;
use accel_model::units::mps_to_kmh;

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
    /// Equilibrium (top) speed on a flat road at sea level with the paper's defaults, km/h.
    pub flat_road_equilibrium_speed_kmh: f64,
}

/// The catalogue.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VehicleList {
    /// Number of vehicles.
    pub count: usize,
    /// The vehicles, in Table 1's order.
    pub vehicles: Vec<VehicleSummary>,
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
    /// Where the values come from.
    pub source: String,
    /// Known faults of the source and other remarks.
    pub notes: Vec<String>,
}

fn flat_uf_kmh(e: &Entry) -> f64 {
    // Every catalogue vehicle moves on a flat road (validated ranges guarantee F > R at rest).
    equilibrium_speed_mps(&e.vehicle, &Road::flat(), 0.0).map_or(0.0, mps_to_kmh)
}

/// The catalogue: the 13 test vehicles of Rakha, Snare & Dion (2004), Table 1.
#[utoipa::path(get, path = "/v1/vehicles", tag = "vehicles",
    responses((status = 200, description = "The catalogue", body = VehicleList),
        crate::http::responses::HeadErrors))]
async fn list(_: NoQuery, State(state): State<AppState>) -> Json<VehicleList> {
    let vehicles: Vec<VehicleSummary> = state
        .catalogue
        .entries()
        .iter()
        .map(|e| VehicleSummary {
            id: e.file.id.clone(),
            name: e.file.name.clone(),
            epa_class: e.file.epa_class.clone(),
            power_kw: e.file.power_kw,
            mass_kg: e.file.mass_kg,
            power_to_mass_kw_per_t: e.file.power_kw / e.file.mass_kg * 1000.0,
            flat_road_equilibrium_speed_kmh: flat_uf_kmh(e),
        })
        .collect();
    Json(VehicleList {
        count: vehicles.len(),
        vehicles,
    })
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
        flat_road_equilibrium_speed_kmh: flat_uf_kmh(e),
        source: f.source.clone(),
        notes: f.notes.clone(),
    }))
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list))
        .routes(routes!(detail))
}
