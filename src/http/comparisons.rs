//! `POST /v1/comparisons`: the five models on one scenario, fitted as the paper fits them,
//! with the goodness of fit in its five domains (the paper's Figure 3).

use std::collections::BTreeMap;

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::error::{ApiError, ApiJson, BodyErrors, FieldError};
use super::output::{cached_request, to_json};
use super::polynomial::KinematicsColumns;
use super::scenario::{
    DriverRequest, RoadRequest, ScenarioRequest, SimulationRequest, UntilRequest, VehicleRequest,
};
use super::trajectories::VehicleRef;
use super::AppState;
use crate::model::calibration::{
    domain_errors, fit_all, reference_from_observations, DomainErrors,
};
use crate::model::dynamics::{simulate, Scenario, StopCondition};
use crate::model::polynomial::{Polynomial, PolynomialInputs};
use crate::model::{Kinematics, ModelError};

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

/// RMSE of a model against the reference in the paper's five domains (`null` where no
/// reference sample gave the model a finite value).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct DomainFit {
    /// Speed–distance, km/h.
    pub speed_distance_kmh: Option<f64>,
    /// Speed–time, km/h.
    pub speed_time_kmh: Option<f64>,
    /// Acceleration–speed, m/s².
    pub accel_speed_mps2: Option<f64>,
    /// Acceleration–time, m/s².
    pub accel_time_mps2: Option<f64>,
    /// Acceleration–distance, m/s².
    pub accel_distance_mps2: Option<f64>,
    /// Reference samples used (those where the model's values are finite).
    pub points: usize,
}

impl From<DomainErrors> for DomainFit {
    fn from(e: DomainErrors) -> Self {
        let fin = |v: f64| v.is_finite().then_some(v);
        Self {
            speed_distance_kmh: fin(e.speed_distance_kmh),
            speed_time_kmh: fin(e.speed_time_kmh),
            accel_speed_mps2: fin(e.accel_speed_mps2),
            accel_time_mps2: fin(e.accel_time_mps2),
            accel_distance_mps2: fin(e.accel_distance_mps2),
            points: e.points,
        }
    }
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

/// A model fitted to the reference: its parameters, its trajectory and its fit.
fn fitted(
    model: &str,
    calibration: &str,
    parameters: &[(&str, f64)],
    k: &Kinematics,
    reference: &Kinematics,
) -> ModelResult {
    ModelResult {
        model: model.into(),
        calibration: calibration.into(),
        parameters: params(parameters),
        valid: true,
        note: None,
        fit: Some(domain_errors(k, reference).into()),
        trajectory: Some(k.into()),
    }
}

fn params(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
    pairs
        .iter()
        .filter(|(_, v)| v.is_finite())
        .map(|(k, v)| ((*k).to_owned(), *v))
        .collect()
}

fn compare(state: &AppState, req: &ComparisonRequest) -> Result<ComparisonResponse, ApiError> {
    let resolved = ScenarioRequest {
        vehicle: req.vehicle.clone(),
        road: req.road.clone(),
        driver: req.driver.clone(),
        simulation: req.simulation.clone(),
    }
    .resolve(&state.catalogue, state.limits(), "")?;
    // The polynomial's criterion: the run's own if it stops at the equilibrium, else the default.
    let criterion_until = match &req.simulation.until {
        until @ Some(UntilRequest::Equilibrium(_)) => until.as_ref(),
        _ => None,
    };
    let s = &resolved.scenario;
    // The polynomial: (u_f, x_f, t_f) from the dynamics model (the paper's calibration).
    let (eq, criterion) = super::equilibrium::compute(criterion_until, &resolved)?;
    let poly = Polynomial::calibrate(PolynomialInputs {
        uf_mps: eq.speed_mps,
        xf_m: eq.distance_m,
        tf_s: eq.time_s,
        u0_mps: s.simulation.initial_speed_mps(),
    })
    .map_err(|e| ApiError::from_model_at("", e))?;

    let (reference, run, reference_name) = match &req.observations {
        Some(o) => {
            let speeds: Vec<f64> = o.speed_kmh.iter().map(|v| v / 3.6).collect();
            let r = reference_from_observations(&o.t_s, &speeds, o.distance_m.as_deref())
                .map_err(|e| ApiError::from_model_at("", e))?;
            let t_end = *r.t_s.last().unwrap_or(&0.0);
            let sim = s
                .simulation
                .with_until(StopCondition::Time {
                    t_s: t_end.max(s.simulation.dt_s()),
                })
                .map_err(|e| ApiError::from_model_at("/simulation", e))?;
            let run = simulate(&Scenario {
                simulation: sim,
                ..s.clone()
            })
            .map_err(|e| ApiError::from_model_at("/simulation", e).relocate())?;
            (r, run, "observations")
        }
        None => {
            let run =
                simulate(s).map_err(|e| ApiError::from_model_at("/simulation", e).relocate())?;
            (Kinematics::from_trajectory(&run), run, "dynamics_model")
        }
    };
    if reference.len() < 4 {
        return Err(ApiError::Invalid(vec![FieldError::new(
            "/simulation/until",
            "the reference run has fewer than 4 steps: nothing to fit (ask for a longer run)",
        )]));
    }
    let dt = s.simulation.dt_s();
    let t_end = *reference.t_s.last().unwrap_or(&0.0);
    let fits = fit_all(&reference);
    let dynamics = Kinematics::from_trajectory(&run);
    let v = s.vehicle.spec();
    let mut models = vec![ModelResult {
        model: "dynamics".into(),
        calibration: "the vehicle's own parameters (Rakha–Lucic, Eq 20–35)".into(),
        parameters: params(&[
            ("power_kw", v.power_kw),
            ("efficiency", v.efficiency),
            ("mass_kg", v.mass_kg),
            ("equilibrium_speed_kmh", eq.speed_mps * 3.6),
        ]),
        valid: true,
        note: None,
        fit: Some(domain_errors(&dynamics, &reference).into()),
        trajectory: Some((&dynamics).into()),
    }];
    let poly_traj = poly.trajectory(dt, t_end);
    models.push(ModelResult {
        model: "polynomial".into(),
        calibration: format!(
            "(u_f, x_f, t_f) of the dynamics model, {}",
            criterion.describe()
        ),
        parameters: params(&[
            ("uf_kmh", poly.inputs.uf_mps * 3.6),
            ("xf_m", poly.inputs.xf_m),
            ("tf_s", poly.inputs.tf_s),
            ("rho", poly.rho),
            ("m", poly.m),
            ("b_mps2", poly.b_mps2.unwrap_or(f64::NAN)),
            ("theta_m", poly.theta_m.unwrap_or(f64::NAN)),
        ]),
        valid: poly.valid,
        note: poly.invalid_reason.clone(),
        fit: poly_traj
            .as_ref()
            .map(|k| domain_errors(k, &reference).into()),
        trajectory: poly_traj.as_ref().map(Into::into),
    });
    let failed = |model: &str, calibration: &str, e: &ModelError| ModelResult {
        model: model.into(),
        calibration: calibration.into(),
        parameters: BTreeMap::new(),
        valid: false,
        note: Some(e.to_string()),
        fit: None,
        trajectory: None,
    };
    let dual_cal = "least squares in speed–time over its four parameters";
    models.push(match &fits.dual_regime {
        Ok(m) => fitted(
            "dual_regime",
            dual_cal,
            &[
                ("breakpoint_speed_kmh", m.breakpoint_speed_mps * 3.6),
                ("breakpoint_time_s", m.breakpoint_time_s),
                ("final_speed_kmh", m.final_speed_mps * 3.6),
                ("total_time_s", m.total_time_s),
                ("a1_mps2", m.a1_mps2()),
                ("a2_mps2", m.a2_mps2()),
            ],
            &m.trajectory(dt, t_end),
            &reference,
        ),
        Err(e) => failed("dual_regime", dual_cal, e),
    });
    let ld_cal = "linear regression of acceleration on speed";
    models.push(match &fits.linear_decay {
        Ok(m) => fitted(
            "linear_decay",
            ld_cal,
            &[("am_mps2", m.am_mps2), ("ue_kmh", m.ue_mps * 3.6)],
            &m.trajectory(dt, t_end),
            &reference,
        ),
        Err(e) => failed("linear_decay", ld_cal, e),
    });
    let searle_cal = "least squares in speed–time (closed form from rest)";
    models.push(match &fits.searle {
        Ok(m) => fitted(
            "searle",
            searle_cal,
            &[
                ("k_m2ps3", m.k_m2ps3),
                ("eta_a", m.k_m2ps3 * v.mass_kg / (v.power_kw * 1000.0)),
            ],
            &m.trajectory(dt, t_end),
            &reference,
        ),
        Err(e) => failed("searle", searle_cal, e),
    });
    Ok(ComparisonResponse {
        vehicle: VehicleRef {
            id: resolved.vehicle_id.clone(),
            name: resolved.vehicle_name.clone(),
        },
        reference: reference_name.into(),
        reference_points: reference.len(),
        reference_trajectory: (&reference).into(),
        models,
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
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<ComparisonRequest>,
) -> Result<Response, ApiError> {
    cached_request(&state, "comparison", req, &headers, |state, req| {
        to_json(&compare(state, req)?)
    })
    .await
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_comparison))
}
