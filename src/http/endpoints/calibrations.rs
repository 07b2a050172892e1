//! `POST /v1/calibrations`: fit parameters of a scenario to an observed run (docs/model.md
//! §12).

use std::collections::BTreeMap;

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::cache::{cached_request, Hand};
use crate::http::error::{ApiError, FieldError};
use crate::http::extract::{ApiJson, NoQuery};
use crate::http::media::to_json;
use crate::http::responses::BodyErrors;
use crate::http::responses::DomainFit;
use crate::http::responses::VehicleRef;
use crate::http::scenario::{
    DriverRequest, RoadRequest, ScenarioRequest, SimulationRequest, VehicleRequest,
};
use crate::http::state::AppState;
use accel_model::calibration::{calibrate, CalibrationError, Observed, Parameter};
use accel_model::comparison::fit::reference_from_observations;
use accel_model::kinematics::central_speeds;
use accel_model::units::kmh_to_mps;
use accel_model::vocabulary::Words;

/// An observed run: times with speeds, or times with distances, any sampling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RunObservations {
    /// Times, s, strictly increasing, 3 to 100 000 of them (the first is the run's start).
    #[schema(min_items = 3, max_items = 100000)]
    pub t_s: Vec<f64>,
    /// Speeds, km/h, one per time (fitted when given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_kmh: Option<Vec<f64>>,
    /// Distances, m, one per time (fitted when no speeds are given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance_m: Option<Vec<f64>>,
}

/// A scenario, an observed run and the parameters to fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({
    "vehicle": { "id": "dodge-intrepid-1995" },
    "observations": { "t_s": [0, 2, 4, 6, 8, 10], "speed_kmh": [0, 22.5, 41.9, 57.2, 69.8, 80.6] },
    "parameters": ["efficiency"]
}))]
pub struct CalibrationRequest {
    /// The vehicle (its values are the fit's starting point).
    pub vehicle: VehicleRequest,
    /// The road.
    #[serde(default)]
    pub road: RoadRequest,
    /// The driver.
    #[serde(default)]
    pub driver: DriverRequest,
    /// The integration: `dt_s`, and `initial_speed_kmh` (default: the first observed speed,
    /// or 0 with distances); no `until` (the run lasts as long as the observations).
    #[serde(default)]
    pub simulation: SimulationRequest,
    /// The observed run.
    pub observations: RunObservations,
    /// The parameters to fit, 1 to 4, each once.
    #[schema(min_items = 1, max_items = 4)]
    pub parameters: Vec<Parameter>,
}

/// The five-domain RMSE and the residuals, before and after the fit.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct FitQuality {
    /// RMSE of the fitted residuals (`residual_unit`).
    pub residual_rmse: f64,
    /// The paper's five domains against the observations.
    pub domains: DomainFit,
}

/// A calibration.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct CalibrationResponse {
    /// The vehicle.
    pub vehicle: VehicleRef,
    /// The fitted values, by input name.
    pub fitted: BTreeMap<String, f64>,
    /// One standard uncertainty of each (Gauss–Newton at the optimum).
    pub uncertainty: BTreeMap<String, f64>,
    /// The starting values (the scenario's).
    pub initial: BTreeMap<String, f64>,
    /// `speed_kmh` or `distance_m`: what was fitted.
    pub fitted_to: String,
    /// `km/h` or `m`.
    pub residual_unit: String,
    /// Before the fit.
    pub before: FitQuality,
    /// After the fit.
    pub after: FitQuality,
    /// Model runs done.
    pub evaluations: usize,
}

fn calibration(
    state: &AppState,
    req: &CalibrationRequest,
) -> Result<CalibrationResponse, ApiError> {
    let o = &req.observations;
    let bad = |p: &str, r: &str| ApiError::Invalid(vec![FieldError::new(p, r)]);
    if req.simulation.until.is_some() {
        return Err(bad(
            "/simulation/until",
            "not here: the run lasts as long as the observations",
        ));
    }
    if !(1..=4).contains(&req.parameters.len()) {
        return Err(bad("/parameters", "list 1 to 4 parameters"));
    }
    for (i, p) in req.parameters.iter().enumerate() {
        if req.parameters[..i].contains(p) {
            return Err(bad(&format!("/parameters/{i}"), "is listed twice"));
        }
    }
    let speeds: Option<Vec<f64>> = o
        .speed_kmh
        .as_ref()
        .map(|v| v.iter().map(|&u| kmh_to_mps(u)).collect());
    // The reference for the five domains (speeds from distances by central differences).
    let speed_for_reference = match (&speeds, &o.distance_m) {
        (Some(s), _) => s.clone(),
        (None, Some(x)) => central_speeds(&o.t_s, x),
        (None, None) => {
            return Err(bad(
                "/observations",
                "give speed_kmh or distance_m with the times",
            ))
        }
    };
    let reference =
        reference_from_observations(&o.t_s, &speed_for_reference, o.distance_m.as_deref())
            .map_err(|e| ApiError::from_model_at("", e))?;
    let mut simulation = req.simulation.clone();
    if simulation.initial_speed_kmh.is_none() {
        simulation.initial_speed_kmh = o.speed_kmh.as_ref().and_then(|s| s.first().copied());
    }
    simulation.until = Some(crate::http::scenario::UntilRequest::TimeS(
        reference.t_s[reference.len() - 1],
    ));
    let resolved = ScenarioRequest {
        vehicle: req.vehicle.clone(),
        road: req.road.clone(),
        driver: req.driver.clone(),
        simulation,
    }
    .resolve(&state.catalogue, state.limits(), "")?;
    let (observed, fitted_to, unit) = match speeds {
        Some(_) => (
            Observed::Speed(reference.speed_mps.clone()),
            "speed_kmh",
            "km/h",
        ),
        None => (Observed::Distance(reference.x_m.clone()), "distance_m", "m"),
    };
    let c = calibrate(
        &resolved.scenario,
        &req.parameters,
        &reference.t_s,
        &observed,
        &reference,
    )
    .map_err(|e| match e {
        CalibrationError::Model(m) => ApiError::from_model_at("", m),
        CalibrationError::Unidentifiable { index, reason } => {
            ApiError::Invalid(vec![FieldError::new(
                &format!("/parameters/{index}"),
                &reason,
            )])
        }
    })?;
    let by = |f: &dyn Fn(&accel_model::calibration::Fitted) -> f64| {
        c.fitted
            .iter()
            .map(|x| (x.parameter.word().to_owned(), f(x)))
            .collect::<BTreeMap<_, _>>()
    };
    Ok(CalibrationResponse {
        vehicle: VehicleRef::from(&resolved),
        fitted: by(&|x| x.value),
        uncertainty: by(&|x| x.uncertainty),
        initial: by(&|x| x.initial),
        fitted_to: fitted_to.into(),
        residual_unit: unit.into(),
        before: FitQuality {
            residual_rmse: c.residual_rmse_before,
            domains: c.domains_before.into(),
        },
        after: FitQuality {
            residual_rmse: c.residual_rmse_after,
            domains: c.domains_after.into(),
        },
        evaluations: c.evaluations,
    })
}

/// Calibrates a scenario's parameters to an observed run.
///
/// Fits `parameters` (efficiency, friction_coefficient, mass_factor, acceleration_factor)
/// of a scenario to an observed run (speeds or distances against time, any sampling, from
/// rest or rolling) by least squares, within each parameter's physical range. Answers the
/// fitted values keyed by input name, their uncertainty, and the residual and five-domain
/// RMSE before and after; a parameter the observations cannot identify (friction in a run
/// that is power-limited throughout) or two they cannot tell apart: 422 naming it.
#[utoipa::path(post, path = "/v1/calibrations", tag = "models",
    request_body(content = CalibrationRequest, content_type = "application/json"),
    responses((status = 200, description = "The fit", body = CalibrationResponse,
        headers(("ETag" = String, description = "Entity tag of the body"))), BodyErrors))]
async fn post_run_calibration(
    _: NoQuery,
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<CalibrationRequest>,
) -> Result<Response, ApiError> {
    cached_request(
        &state,
        "calibration",
        req,
        &headers,
        Hand::Pool,
        |state, req| to_json(&calibration(state, req)?),
    )
    .await
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_run_calibration))
}
