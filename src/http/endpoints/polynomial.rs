//! `POST /v1/polynomial/calibration`: the Akçelik–Biggs polynomial model (Eq 9–15).

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::cache::{cached_request, Hand};
use crate::http::error::{check_at, ApiError, FieldError};
use crate::http::extract::{ApiJson, NoQuery};
use crate::http::media::to_json;
use crate::http::responses::BodyErrors;
use crate::http::responses::KinematicsColumns;
use crate::http::scenario::{
    DriverRequest, RoadRequest, ScenarioRequest, SimulationRequest, VehicleRequest,
};
use crate::http::state::AppState;
use accel_model::comparison::polynomial::{Polynomial, PolynomialInputs};
use accel_model::dynamics::driver::PAPER_DT_S;
use accel_model::dynamics::equilibrium;
use accel_model::rules;
use accel_model::units::{kmh_to_mps, mps_to_kmh};

/// Either a scenario (`vehicle`, optional `road`, `driver`, `simulation`: `(u_f, x_f, t_f)`
/// come from the dynamics model), or `(uf_kmh, xf_m, tf_s)` given directly with optional
/// `u0_kmh` — not both.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({ "uf_kmh": 169.0, "xf_m": 5994.0, "tf_s": 152.0 }))]
pub struct PolynomialRequest {
    /// The scenario's vehicle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleRequest>,
    /// The scenario's road.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub road: Option<RoadRequest>,
    /// The scenario's driver.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub driver: Option<DriverRequest>,
    /// The scenario's simulation (its `until`, if given, must be the equilibrium criterion).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simulation: Option<SimulationRequest>,
    /// `u_f`, km/h, in [0.1, 500], at least 0.1 km/h above `u0_kmh`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uf_kmh: Option<f64>,
    /// `x_f`, m, in (0, 1e7].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub xf_m: Option<f64>,
    /// `t_f`, s, in [0.1, 1e5].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tf_s: Option<f64>,
    /// `u_0`, km/h (default 0, or the scenario's initial speed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub u0_kmh: Option<f64>,
    /// Step of the returned trajectory, s, in [0.01, 10] (default 0.1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
}

/// The calibrated polynomial model.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PolynomialResponse {
    /// `dynamics_model` or `given`.
    pub source: String,
    /// `u_f`, km/h.
    pub uf_kmh: f64,
    /// `x_f`, m.
    pub xf_m: f64,
    /// `t_f`, s.
    pub tf_s: f64,
    /// `u_0`, km/h.
    pub u0_kmh: f64,
    /// `ρ = (u_avg − u_0)/(u_f − u_0)` (Eq 12).
    pub rho: f64,
    /// `m` (Eq 11, with its square root); `null` where infinite (ρ = 1/3).
    pub m: Option<f64>,
    /// `b`, m/s² (Eq 10); `null` where infinite (m = 0).
    pub b_mps2: Option<f64>,
    /// `θ_m`, the relative time of peak acceleration (Eq 13); `null` outside the domain.
    pub theta_m: Option<f64>,
    /// Whether `m > −0.5` (⇔ 1/3 < ρ < 0.8), the model's domain.
    pub valid: bool,
    /// Why not, when not valid.
    pub invalid_reason: Option<String>,
    /// The model from 0 to `t_f` (Eq 9, 14, 15); `null` where its speeds are unbounded
    /// (m ≤ −1).
    pub trajectory: Option<KinematicsColumns>,
}

/// The polynomial of a calibration and its response.
pub fn respond(p: &Polynomial, source: &str, dt_s: f64) -> PolynomialResponse {
    let i = p.inputs;
    PolynomialResponse {
        source: source.into(),
        uf_kmh: mps_to_kmh(i.uf_mps),
        xf_m: i.xf_m,
        tf_s: i.tf_s,
        u0_kmh: mps_to_kmh(i.u0_mps),
        rho: p.rho,
        m: p.m.is_finite().then_some(p.m),
        b_mps2: p.b_mps2,
        theta_m: p.theta_m,
        valid: p.valid,
        invalid_reason: p.invalid_reason.clone(),
        trajectory: p
            .trajectory(dt_s, i.tf_s)
            .as_ref()
            .map(KinematicsColumns::from),
    }
}

/// The trajectory's grid must stay within the step limit like any run.
fn check_grid(state: &AppState, tf_s: f64, dt_s: f64) -> Result<(), ApiError> {
    let points = (tf_s / dt_s).ceil();
    if points > state.settings.max_steps as f64 {
        return Err(ApiError::TooManySteps {
            detail: format!(
                "the trajectory from 0 to t_f = {tf_s} s every {dt_s} s would be {points} steps, more than the limit of {}",
                state.settings.max_steps
            ),
            pointer: "/dt_s".into(),
        });
    }
    Ok(())
}

fn calibrate(state: &AppState, req: &PolynomialRequest) -> Result<PolynomialResponse, ApiError> {
    let dt = req.dt_s.unwrap_or(PAPER_DT_S);
    check_at("/dt_s", &rules::CURVE_DT_S, dt)?;
    let direct = [
        ("uf_kmh", req.uf_kmh),
        ("xf_m", req.xf_m),
        ("tf_s", req.tf_s),
        ("u0_kmh", req.u0_kmh),
    ];
    if let Some(vehicle) = &req.vehicle {
        if let Some((name, _)) = direct.iter().find(|(_, v)| v.is_some()) {
            return Err(ApiError::Invalid(vec![FieldError::new(
                &format!("/{name}"),
                "give a scenario (vehicle, ...) or uf_kmh, xf_m, tf_s, not both",
            )]));
        }
        let scenario = ScenarioRequest {
            vehicle: vehicle.clone(),
            road: req.road.clone().unwrap_or_default(),
            driver: req.driver.clone().unwrap_or_default(),
            simulation: req.simulation.clone().unwrap_or_default(),
        };
        let resolved = scenario.resolve(&state.catalogue, state.limits(), "")?;
        let criterion = resolved.equilibrium_criterion()?;
        let e = equilibrium(&resolved.scenario, criterion)
            .map_err(|e| ApiError::from_model_at("", e))?;
        let p = Polynomial::calibrate(PolynomialInputs {
            uf_mps: e.speed_mps,
            xf_m: e.distance_m,
            tf_s: e.time_s,
            u0_mps: resolved.scenario.simulation.initial_speed_mps(),
        })
        .map_err(|e| ApiError::from_model_at("", e))?;
        check_grid(state, p.inputs.tf_s, dt)?;
        return Ok(respond(&p, "dynamics_model", dt));
    }
    if let Some(name) = ["road", "driver", "simulation"]
        .iter()
        .zip([
            req.road.is_some(),
            req.driver.is_some(),
            req.simulation.is_some(),
        ])
        .find_map(|(n, given)| given.then_some(*n))
    {
        return Err(ApiError::Invalid(vec![FieldError::new(
            &format!("/{name}"),
            "a scenario needs a vehicle",
        )]));
    }
    let missing: Vec<FieldError> = direct[..3]
        .iter()
        .filter(|(_, v)| v.is_none())
        .map(|(n, _)| {
            FieldError::new(
                &format!("/{n}"),
                "is required (or give a scenario with a vehicle)",
            )
        })
        .collect();
    if !missing.is_empty() {
        return Err(ApiError::Invalid(missing));
    }
    let p = Polynomial::calibrate(PolynomialInputs {
        uf_mps: kmh_to_mps(req.uf_kmh.unwrap_or_default()),
        xf_m: req.xf_m.unwrap_or_default(),
        tf_s: req.tf_s.unwrap_or_default(),
        u0_mps: kmh_to_mps(req.u0_kmh.unwrap_or(0.0)),
    })
    .map_err(|e| ApiError::from_model_at("", e))?;
    check_grid(state, p.inputs.tf_s, dt)?;
    Ok(respond(&p, "given", dt))
}

/// The polynomial acceleration model of Akçelik & Biggs (Eq 9–15), calibrated by
/// `(u_f, x_f, t_f)`: computed by the dynamics model for a scenario (as the paper does), or
/// given directly. Outside its domain (`m ≤ −0.5`; the paper's own Intrepid inputs
/// (169 km/h, 5994 m, 152 s) give m = −0.643) the numbers are still reported, with
/// `valid: false` and the reason.
#[utoipa::path(post, path = "/v1/polynomial/calibration", tag = "models",
    request_body(content = PolynomialRequest, content_type = "application/json"),
    responses((status = 200, description = "The calibrated model", body = PolynomialResponse,
        headers(("ETag" = String, description = "Entity tag of the body"))), BodyErrors))]
async fn post_calibration(
    _: NoQuery,
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<PolynomialRequest>,
) -> Result<Response, ApiError> {
    cached_request(
        &state,
        "polynomial",
        req,
        &headers,
        Hand::Pool,
        |state, req| to_json(&calibrate(state, req)?),
    )
    .await
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_calibration))
}
