//! `POST /v1/comparisons`: the five models on one scenario, fitted as the paper fits them,
//! with the goodness of fit in its five domains (the paper's Figure 3).

use std::collections::BTreeMap;

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::cache::{cached_request, Hand};
use crate::http::error::ApiError;
use crate::http::extract::{ApiJson, NoQuery};
use crate::http::media::to_json;
use crate::http::responses::{BodyErrors, DomainFit};
use crate::http::responses::{KinematicsColumns, VehicleRef};
use crate::http::scenario::{
    DriverRequest, RoadRequest, ScenarioRequest, SimulationRequest, VehicleRequest,
};
use crate::http::state::AppState;
use accel_model::comparison::compare::{compare, ModelFit, Observed, ReferenceKind};
use accel_model::units::kmh_to_mps;

/// Observed samples to compare the models against (time and speed, optionally distance).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Observations {
    /// Times, s, strictly increasing, 3 to 100 000 of them.
    #[schema(min_items = 3, max_items = 100000)]
    pub t_s: Vec<f64>,
    /// Speeds, km/h, one per time.
    #[schema(min_items = 3, max_items = 100000)]
    pub speed_kmh: Vec<f64>,
    /// Distances, m, one per time (default: integrated from the speeds, trapezoidal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance_m: Option<Vec<f64>>,
}

/// A scenario, and optionally observed samples to use as the reference instead of the
/// dynamics model's own run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({ "vehicle": { "id": "dodge-intrepid-1995" }, "road": { "grade": { "kind": "smart_road" }, "altitude_coefficient": 0.95 }, "simulation": { "until": { "distance_m": 1500 } } }))]
pub struct ComparisonRequest {
    /// The vehicle.
    pub vehicle: VehicleRequest,
    /// The road.
    #[serde(default)]
    pub road: RoadRequest,
    /// The driver.
    #[serde(default)]
    pub driver: DriverRequest,
    /// The simulation: its `until` bounds the reference run (ignored with observations,
    /// where the run lasts as long as they do); an `until.equilibrium` criterion also sets
    /// `(u_f, x_f, t_f)` for the polynomial.
    #[serde(default)]
    pub simulation: SimulationRequest,
    /// Observed samples (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observations: Option<Observations>,
}

/// One model of the comparison.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ModelResult {
    /// `dynamics`, `polynomial`, `dual_regime`, `linear_decay` or `searle`.
    pub model: String,
    /// How it was calibrated.
    pub calibration: String,
    /// Its parameters, units in the names.
    pub parameters: BTreeMap<String, f64>,
    /// Whether the calibration lies in the model's domain (false: the polynomial with
    /// m ≤ −0.5, or a model that could not be fitted).
    pub valid: bool,
    /// Why not, when not valid.
    pub note: Option<String>,
    /// The fit against the reference; `null` if the model could not be fitted.
    pub fit: Option<DomainFit>,
    /// The model on the comparison's time grid; `null` if it has none.
    pub trajectory: Option<KinematicsColumns>,
}

/// The five models on one scenario.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ComparisonResponse {
    /// The vehicle.
    pub vehicle: VehicleRef,
    /// `dynamics_model` or `observations`.
    pub reference: String,
    /// Samples in the reference.
    pub reference_points: usize,
    /// The reference itself.
    pub reference_trajectory: KinematicsColumns,
    /// The models: dynamics, polynomial, dual_regime, linear_decay, searle.
    pub models: Vec<ModelResult>,
}

impl From<&ModelFit> for ModelResult {
    fn from(m: &ModelFit) -> Self {
        Self {
            model: m.model.into(),
            calibration: m.calibration.clone(),
            // JSON has no NaN: parameters a model does not have are left out.
            parameters: m
                .parameters
                .iter()
                .filter(|(_, v)| v.is_finite())
                .map(|(k, v)| ((*k).to_owned(), *v))
                .collect(),
            valid: m.valid,
            note: m.note.clone(),
            fit: m.fit.map(Into::into),
            trajectory: m.trajectory.as_ref().map(Into::into),
        }
    }
}

/// Resolves the scenario and its criterion, compares the models, encodes the result.
fn comparison(state: &AppState, req: &ComparisonRequest) -> Result<ComparisonResponse, ApiError> {
    let resolved = ScenarioRequest {
        vehicle: req.vehicle.clone(),
        road: req.road.clone(),
        driver: req.driver.clone(),
        simulation: req.simulation.clone(),
    }
    .resolve(&state.catalogue, state.limits(), "")?;
    let speeds: Option<Vec<f64>> = req
        .observations
        .as_ref()
        .map(|o| o.speed_kmh.iter().map(|&v| kmh_to_mps(v)).collect());
    let observed = req.observations.as_ref().map(|o| Observed {
        t_s: &o.t_s,
        speed_mps: speeds.as_deref().unwrap_or_default(),
        distance_m: o.distance_m.as_deref(),
    });
    let c = compare(
        &resolved.scenario,
        resolved.criterion_or_default(),
        observed,
    )
    .map_err(|e| ApiError::from_model_at("", e))?;
    Ok(ComparisonResponse {
        vehicle: VehicleRef::from(&resolved),
        reference: match c.reference_kind {
            ReferenceKind::DynamicsModel => "dynamics_model",
            ReferenceKind::Observations => "observations",
        }
        .into(),
        reference_points: c.reference.len(),
        reference_trajectory: (&c.reference).into(),
        models: c.models.iter().map(Into::into).collect(),
    })
}

/// All five models on one scenario (the paper's Figure 3): the dynamics model; the
/// polynomial calibrated by the dynamics model's `(u_f, x_f, t_f)`; dual regime (least
/// squares, speed–time), linear decay (regression of acceleration on speed) and Searle
/// (least squares, speed–time) fitted to the reference. The reference is the dynamics
/// model's run, or the `observations` posted with the scenario. Each model's RMSE in the
/// five domains is computed at the reference's samples.
#[utoipa::path(post, path = "/v1/comparisons", tag = "models",
    request_body(content = ComparisonRequest, content_type = "application/json"),
    responses((status = 200, description = "The comparison", body = ComparisonResponse,
        headers(("ETag" = String, description = "Entity tag of the body"))), BodyErrors))]
async fn post_comparison(
    _: NoQuery,
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<ComparisonRequest>,
) -> Result<Response, ApiError> {
    cached_request(
        &state,
        "comparison",
        req,
        &headers,
        Hand::Pool,
        |state, req| to_json(&comparison(state, req)?),
    )
    .await
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_comparison))
}
