//! `POST /v1/equilibrium`: the equilibrium speed and the time and distance to reach it.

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
use crate::http::responses::BodyErrors;
use crate::http::responses::VehicleRef;
use crate::http::scenario::{Resolved, ScenarioRequest};
use crate::http::state::AppState;
use accel_model::dynamics::{equilibrium, Equilibrium, EquilibriumCriterion};
use accel_model::specs::Physics;
use accel_model::units::mps_to_kmh;

/// The stopping criterion used for `t_f` and `x_f`.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct CriterionUsed {
    /// `accel_below_mps2`, `within_kmh` or `fraction`.
    #[schema(example = "accel_below_mps2")]
    pub kind: String,
    /// Its number (m/s², km/h, or a fraction).
    #[schema(example = 0.005)]
    pub value: f64,
    /// For people.
    pub description: String,
}

impl From<EquilibriumCriterion> for CriterionUsed {
    fn from(c: EquilibriumCriterion) -> Self {
        let (kind, value) = match c {
            EquilibriumCriterion::AccelBelow { accel_mps2 } => ("accel_below_mps2", accel_mps2),
            EquilibriumCriterion::WithinKmh { speed_kmh } => ("within_kmh", speed_kmh),
            EquilibriumCriterion::FractionOfSpeed { fraction } => ("fraction", fraction),
        };
        Self {
            kind: kind.into(),
            value,
            description: c.describe(),
        }
    }
}

/// The equilibrium of a scenario.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct EquilibriumResponse {
    /// The vehicle.
    pub vehicle: VehicleRef,
    /// `u_f`: where `F(u) = R(u)` on the grade where the road's profile ends, km/h (root
    /// finding, not simulation).
    #[schema(example = 192.8)]
    pub equilibrium_speed_kmh: f64,
    /// The grade `u_f` refers to, percent.
    pub grade_percent: f64,
    /// `t_f`: time of the first step meeting the criterion, s.
    pub time_s: f64,
    /// `x_f`: distance at that step, m.
    pub distance_m: f64,
    /// Speed at that step, km/h.
    pub reached_speed_kmh: f64,
    /// The criterion used.
    pub criterion: CriterionUsed,
}

/// Its path (as the operation's below; a batch reaches its code through it).
pub const PATH: &str = "/v1/equilibrium";

/// The equilibrium speed, and the time and distance to reach it.
///
/// The equilibrium (top, or crawl) speed `u_f` where tractive force equals resistance, by
/// root finding on the grade where the road's profile ends (§3), and the time `t_f` and
/// distance `x_f` to reach it under the `until.equilibrium` criterion (default: the first
/// step with |acceleration| below 0.005 m/s²). A grade the vehicle cannot climb is 422
/// `unreachable`.
#[utoipa::path(post, path = "/v1/equilibrium", tag = "models",
    request_body(content = ScenarioRequest, content_type = "application/json"),
    responses((status = 200, description = "The equilibrium", body = EquilibriumResponse,
        headers(("ETag" = String, description = "Entity tag of the body"))), BodyErrors))]
async fn post_equilibrium(
    _: NoQuery,
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<ScenarioRequest>,
) -> Result<Response, ApiError> {
    cached_request(
        &state,
        "equilibrium",
        req,
        &headers,
        Hand::ShortInline,
        answer,
    )
    .await
}

/// The body of the answer to `req` (what a miss computes).
pub(crate) fn answer(
    state: &AppState,
    req: &ScenarioRequest,
) -> Result<(Vec<u8>, &'static str), ApiError> {
    let (resolved, criterion) = prepare(state, req)?;
    let e =
        equilibrium(&resolved.scenario, criterion).map_err(|e| ApiError::from_model_at("", e))?;
    render(&resolved, &e)
}

/// The scenario of `req` and its criterion, checked: what [`answer`] runs (`/v1/batch` runs
/// many side by side, then renders each with [`render`]).
pub(crate) fn prepare(
    state: &AppState,
    req: &ScenarioRequest,
) -> Result<(Resolved, EquilibriumCriterion), ApiError> {
    let resolved = req.resolve(&state.catalogue, state.limits(), "")?;
    let criterion = resolved.equilibrium_criterion()?;
    Ok((resolved, criterion))
}

/// The body of the answer for the equilibrium `e` of `resolved`.
pub(crate) fn render(
    resolved: &Resolved,
    e: &Equilibrium,
) -> Result<(Vec<u8>, &'static str), ApiError> {
    Renderer::default().render(resolved, e)
}

/// [`EquilibriumResponse`] as it is written, its vehicle and criterion borrowed.
#[derive(Serialize)]
struct ResponseView<'a> {
    vehicle: &'a VehicleRef,
    equilibrium_speed_kmh: f64,
    grade_percent: f64,
    time_s: f64,
    distance_m: f64,
    reached_speed_kmh: f64,
    criterion: &'a CriterionUsed,
}

/// Writes answers one after the other ([`render`] each), the vehicle and criterion of an
/// answer kept for the next while they are the same: a batch's equilibria are mostly of one
/// vehicle under one criterion, and those parts cost more to build than the numbers.
#[derive(Default)]
pub(crate) struct Renderer {
    last: Option<(VehicleRef, EquilibriumCriterion, CriterionUsed)>,
}

impl Renderer {
    /// [`render`], with the parts of the previous answer when they are this one's.
    pub(crate) fn render(
        &mut self,
        resolved: &Resolved,
        e: &Equilibrium,
    ) -> Result<(Vec<u8>, &'static str), ApiError> {
        // What `VehicleRef::from` reads, and the criterion.
        let same = self.last.as_ref().is_some_and(|(v, c, _)| {
            *c == e.criterion
                && v.id == resolved.vehicle_id
                && v.name == resolved.vehicle_name
                && v.physics.is_some() == (resolved.physics == Physics::Extended)
                // A vehicle with estimates (published specs) is written anew.
                && v.estimated.is_none()
                && resolved.estimated.is_empty()
        });
        if !same {
            self.last = None;
        }
        let (vehicle, _, criterion) = self
            .last
            .get_or_insert_with(|| (VehicleRef::from(resolved), e.criterion, e.criterion.into()));
        to_json(&ResponseView {
            vehicle: &*vehicle,
            equilibrium_speed_kmh: mps_to_kmh(e.speed_mps),
            grade_percent: e.grade * 100.0,
            time_s: e.time_s,
            distance_m: e.distance_m,
            reached_speed_kmh: mps_to_kmh(e.reached_speed_mps),
            criterion: &*criterion,
        })
    }
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_equilibrium))
}
