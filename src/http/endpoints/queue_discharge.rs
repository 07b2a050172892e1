//! `POST /v1/queue-discharge`: a queue released at a signal, per grade: headways by queue
//! position, saturation headway and flow, start-up lost time (measured as the HCM does),
//! next to the HCM's grade factor for passenger cars.

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::cache::{cached_request, Hand};
use crate::http::error::{check_at, invalid, ApiError};
use crate::http::extract::{ApiJson, NoQuery};
use crate::http::media::to_json;
use crate::http::responses::BodyErrors;
use crate::http::responses::VehicleRef;
use crate::http::scenario::following::{
    car_following, dynamics_of, follower, CarFollowingRequest, CarFollowingUsed,
};
use crate::http::scenario::{DriverRequest, GradeRequest, RoadRequest, VehicleRequest};
use crate::http::state::AppState;
use accel_model::dynamics::driver::PAPER_DT_S;
use accel_model::following::discharge;
use accel_model::rules;
use accel_model::units::mps_to_kmh;

/// A queue at a signal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({ "vehicle": { "id": "honda-accord-1998" }, "count": 12, "grades_percent": [0, 3, 6] }))]
pub struct QueueDischargeRequest {
    /// The vehicle of every queue position (with `count`); or give `vehicles`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleRequest>,
    /// Queue length with `vehicle`, 6 to 200.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 6, maximum = 200)]
    pub count: Option<usize>,
    /// A mixed queue, position 1 (at the stop line) first, 6 to 200; instead of `vehicle`
    /// and `count`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 6, max_items = 200)]
    pub vehicles: Option<Vec<VehicleRequest>>,
    /// Grades, percent, in [−20, 20]: one result each (1 to 20).
    pub grades_percent: Vec<f64>,
    /// Car-following rule and timing for every driver.
    #[serde(default)]
    pub car_following: CarFollowingRequest,
    /// The driver (γ) of every vehicle.
    #[serde(default)]
    pub driver: DriverRequest,
    /// The road but its grade: friction, rolling coefficients, altitude.
    #[serde(default)]
    pub road: RoadRequest,
    /// Distance of position 1's front behind the stop line at red, m, in [0, 10] (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setback_m: Option<f64>,
    /// Step, s, in [0.01, 1] (default 0.1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
}

/// The discharge on one grade.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct QueueResult {
    /// The grade, percent.
    pub grade_percent: f64,
    /// Headway of each queue position, s: position 1's is its crossing time after green.
    pub headways_s: Vec<f64>,
    /// Time each position's front crosses the stop line, s after green.
    pub crossing_times_s: Vec<f64>,
    /// Speed of each position at the line, km/h.
    pub crossing_speeds_kmh: Vec<f64>,
    /// Mean headway from position 5 on, s.
    pub saturation_headway_s: f64,
    /// `3600 / saturation_headway_s`, veh/h.
    pub saturation_flow_veh_per_h: f64,
    /// `Σ (h_i − h_s)` over positions 1–4, s.
    pub start_up_lost_time_s: f64,
    /// This grade's saturation flow over the level road's (1 when no 0 % result is asked
    /// for: then over the first grade's).
    pub flow_ratio: f64,
    /// The HCM's grade factor for passenger cars, `1 − G/200`, for comparison.
    pub hcm_grade_factor: f64,
}

/// The discharges.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct QueueDischargeResponse {
    /// The vehicle of each position.
    pub vehicles: Vec<VehicleRef>,
    /// The car-following parameters used.
    pub car_following: CarFollowingUsed,
    /// One per grade, in the order asked.
    pub results: Vec<QueueResult>,
}

fn queue(
    state: &AppState,
    req: &QueueDischargeRequest,
) -> Result<(Vec<u8>, &'static str), ApiError> {
    let (list, list_base): (Vec<VehicleRequest>, Vec<String>) =
        match (&req.vehicle, req.count, &req.vehicles) {
            (Some(v), Some(n), None) => {
                if !(6..=200).contains(&n) {
                    return Err(invalid(
                        "/count",
                        "must be 6 to 200: the saturation headway is measured from position 5 on",
                    ));
                }
                (vec![v.clone(); n], vec![String::new(); n])
            }
            (None, None, Some(vs)) => {
                if !(6..=200).contains(&vs.len()) {
                    return Err(invalid("/vehicles", "must hold 6 to 200 vehicles"));
                }
                (
                    vs.clone(),
                    (0..vs.len()).map(|i| format!("/vehicles/{i}")).collect(),
                )
            }
            (Some(_), None, None) => return Err(invalid("/count", "is needed with vehicle")),
            _ => return Err(invalid("/vehicle", "give vehicle and count, or vehicles")),
        };
    if req.grades_percent.is_empty() || req.grades_percent.len() > 20 {
        return Err(invalid("/grades_percent", "must hold 1 to 20 grades"));
    }
    if req.road.grade != GradeRequest::default() {
        return Err(invalid(
            "/road/grade",
            "the grades are grades_percent; one result each",
        ));
    }
    let dt = check_at(
        "/dt_s",
        &rules::FOLLOWING_DT_S,
        req.dt_s.unwrap_or(PAPER_DT_S),
    )?;
    let setback = check_at(
        "/setback_m",
        &rules::SETBACK_M,
        req.setback_m.unwrap_or(1.0),
    )?;
    let (rule, reaction, braking, used) = car_following(&req.car_following, "/car_following")?;
    let bound = state.settings.max_steps.saturating_mul(10);
    let max_steps = bound / list.len();
    let limits = state.limits();
    let mut results = Vec::with_capacity(req.grades_percent.len());
    let mut refs = Vec::new();
    for (gi, &g) in req.grades_percent.iter().enumerate() {
        check_at(
            &format!("/grades_percent/{gi}"),
            &rules::QUEUE_GRADE_PERCENT,
            g,
        )?;
        let grade = GradeRequest::Constant { grade_percent: g };
        let mut queue = Vec::with_capacity(list.len());
        for (i, v) in list.iter().enumerate() {
            // A vehicle's pointer: /vehicle for the identical queue, /vehicles/i for a mixed one.
            let (d, r) = dynamics_of(
                &state.catalogue,
                &limits,
                v,
                &req.road,
                Some(grade.clone()),
                &req.driver,
                "",
            )
            .map_err(|e| {
                e.map_pointers(|p| match p.strip_prefix("/vehicle") {
                    Some(rest) if !list_base[i].is_empty() => format!("{}{rest}", list_base[i]),
                    _ => p.to_owned(),
                })
            })?;
            if gi == 0 {
                refs.push(VehicleRef::from(&r));
            }
            queue.push(follower(
                d,
                rule,
                reaction,
                braking,
                rule.jam_spacing_m(),
                0.0,
            ));
        }
        let d = discharge(&queue, setback, dt, max_steps, &limits.cancel).map_err(|e| match e {
            accel_model::ModelError::StepLimit { .. } => ApiError::TooManySteps {
                detail: format!("{e} (on {g} %: a vehicle that cannot climb it never crosses)"),
                pointer: format!("/grades_percent/{gi}"),
            },
            other => ApiError::from_model_at("", other),
        })?;
        results.push(QueueResult {
            grade_percent: g,
            crossing_speeds_kmh: d
                .crossing_speed_mps
                .iter()
                .map(|&v| mps_to_kmh(v))
                .collect(),
            headways_s: d.headways_s,
            crossing_times_s: d.crossing_s,
            saturation_headway_s: d.saturation_headway_s,
            saturation_flow_veh_per_h: d.saturation_flow_veh_per_h,
            start_up_lost_time_s: d.start_up_lost_time_s,
            flow_ratio: 1.0,
            hcm_grade_factor: 1.0 - g / 200.0,
        });
    }
    let level = results
        .iter()
        .find(|r| r.grade_percent == 0.0)
        .unwrap_or(&results[0])
        .saturation_flow_veh_per_h;
    for r in &mut results {
        r.flow_ratio = r.saturation_flow_veh_per_h / level;
    }
    to_json(&QueueDischargeResponse {
        vehicles: refs,
        car_following: used,
        results,
    })
}

/// Queue discharge at a signal, per grade.
///
/// A queue stopped at a signal at jam spacing (position 1 `setback_m` behind the line),
/// released at `t = 0` and run with the car following of `/v1/platoons` (Eq 1–4 with the
/// dynamics cap) until every vehicle has crossed. Per grade: each position's headway at
/// the stop line, the saturation headway (mean from position 5 on), saturation flow and
/// start-up lost time as the HCM measures them, and the HCM's `1 − G/200` for comparison.
#[utoipa::path(post, path = "/v1/queue-discharge", tag = "models",
    request_body(content = QueueDischargeRequest, content_type = "application/json"),
    responses((status = 200, description = "The discharge per grade", body = QueueDischargeResponse,
        headers(("ETag" = String, description = "Entity tag of the body"))), BodyErrors))]
async fn post_queue_discharge(
    _: NoQuery,
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<QueueDischargeRequest>,
) -> Result<Response, ApiError> {
    cached_request(&state, "queue", req, &headers, Hand::Pool, |state, req| {
        queue(state, req)
    })
    .await
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_queue_discharge))
}
