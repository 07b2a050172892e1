//! `POST /v1/platoons`: a leader and followers on one lane, each follower under the paper's
//! car following with the dynamics cap (Eq 1–4, 30–33).

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::cache::{cached_request, Hand};
use crate::http::encode::arrow::{self, Column};
use crate::http::error::{check_at, invalid, ApiError};
use crate::http::extract::{ApiJson, NoQuery};
use crate::http::media::{to_json, Format, ARROW_STREAM};
use crate::http::responses::BodyErrors;
use crate::http::responses::VehicleRef;
use crate::http::scenario::following::{
    car_following, dynamics_of, follower, CarFollowingRequest, CarFollowingUsed,
};
pub use crate::http::scenario::leader::LeaderRequest;
use crate::http::scenario::{DriverRequest, RoadRequest, VehicleRequest};
use crate::http::state::AppState;
use accel_model::dynamics::driver::PAPER_DT_S;
use accel_model::following::{run_platoon, ConstraintCounts, Leader, Until};
use accel_model::rules;
use accel_model::units::{kmh_to_mps, mps_to_kmh};
use accel_model::vocabulary::Words;

/// Most followers in one platoon.
pub const MAX_FOLLOWERS: usize = 100;

/// A follower.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FollowerRequest {
    /// The vehicle, as in every scenario.
    pub vehicle: VehicleRequest,
    /// The driver: γ of Eq 33 scales the dynamics cap.
    #[serde(default)]
    pub driver: DriverRequest,
    /// Car-following rule and timing (defaults in the schema).
    #[serde(default)]
    pub car_following: CarFollowingRequest,
    /// Spacing behind the vehicle ahead at the start, m, front to front (default: the jam
    /// spacing), at least the jam spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_spacing_m: Option<f64>,
    /// Speed at the start, km/h (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_speed_kmh: Option<f64>,
}

/// A platoon.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({
    "leader": { "kind": "stopped", "until_s": 2, "vehicle": { "id": "honda-accord-1998" }, "desired_speed_kmh": 50 },
    "followers": [ { "vehicle": { "id": "geo-metro-1996" } }, { "vehicle": { "id": "dodge-intrepid-1995" } } ],
    "road": { "grade": { "kind": "constant", "grade_percent": 3 } },
    "duration_s": 30
}))]
pub struct PlatoonRequest {
    /// The leader.
    pub leader: LeaderRequest,
    /// The followers, in order behind the leader (1 to 100).
    pub followers: Vec<FollowerRequest>,
    /// The road, every grade kind; positions are the leader's front from 0 m.
    #[serde(default)]
    pub road: RoadRequest,
    /// Duration, s, in (0, 3600].
    pub duration_s: f64,
    /// Step, s, in [0.01, 1] (default 0.1, the paper's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
}

/// Steps by the constraint that set the speed.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ConstraintSteps {
    /// Steps set by the steady-state rule (Eq 1).
    pub car_following: usize,
    /// Steps set by the dynamics cap (Eq 2).
    pub dynamics: usize,
    /// Steps set by collision avoidance (Eq 3–4, the jam spacing).
    pub collision: usize,
}

impl From<ConstraintCounts> for ConstraintSteps {
    fn from(c: ConstraintCounts) -> Self {
        Self {
            car_following: c.car_following,
            dynamics: c.dynamics,
            collision: c.collision,
        }
    }
}

/// One vehicle of the platoon.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PlatoonVehicle {
    /// `leader` or `follower`.
    pub role: String,
    /// The vehicle (none for a speed-profile leader).
    pub vehicle: Option<VehicleRef>,
    /// Car-following parameters used (followers).
    pub car_following: Option<CarFollowingUsed>,
    /// Front position, m, per step.
    pub x_m: Vec<f64>,
    /// Speed, km/h.
    pub speed_kmh: Vec<f64>,
    /// Acceleration applied from this step to the next, m/s².
    pub accel_mps2: Vec<f64>,
    /// What set the next speed: `leader`, `car_following`, `dynamics` or `collision`.
    pub constraint: Vec<String>,
    /// Least spacing to the vehicle ahead, m (followers).
    pub min_spacing_m: Option<f64>,
    /// Strongest deceleration, m/s² (positive).
    pub peak_decel_mps2: f64,
    /// Steps by constraint (followers).
    pub steps_by_constraint: Option<ConstraintSteps>,
}

/// A platoon's run: one time column, then each vehicle's columns.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PlatoonResponse {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// The leader, then the followers in order.
    pub vehicles: Vec<PlatoonVehicle>,
}

fn platoon(state: &AppState, req: &PlatoonRequest) -> Result<PlatoonResponse, ApiError> {
    let dt = check_at(
        "/dt_s",
        &rules::FOLLOWING_DT_S,
        req.dt_s.unwrap_or(PAPER_DT_S),
    )?;
    let duration = check_at("/duration_s", &rules::DURATION_S, req.duration_s)?;
    if req.followers.is_empty() || req.followers.len() > MAX_FOLLOWERS {
        return Err(invalid(
            "/followers",
            &format!("must hold 1 to {MAX_FOLLOWERS} vehicles"),
        ));
    }
    let steps = (duration / dt).round() as usize;
    let vehicles = req.followers.len() + 1;
    // Vehicles × steps is bounded as one trajectory's steps are, ten times over.
    let bound = state.settings.max_steps.saturating_mul(10);
    if steps.saturating_mul(vehicles) > bound {
        return Err(ApiError::TooManySteps {
            detail: format!(
                "{vehicles} vehicles × {steps} steps exceed the bound of {bound} vehicle-steps"
            ),
            pointer: "/duration_s".into(),
        });
    }
    let (catalogue, limits) = (&state.catalogue, state.limits());
    let desired = |p: &str, v: Option<f64>| -> Result<f64, ApiError> {
        v.map_or(Ok(f64::INFINITY), |v| {
            check_at(p, &rules::LEADER_DESIRED_SPEED_KMH, v).map(kmh_to_mps)
        })
    };
    let (leader, leader_ref) = match &req.leader {
        LeaderRequest::MaxAcceleration {
            vehicle,
            driver,
            desired_speed_kmh,
        } => {
            let (d, r) = dynamics_of(
                catalogue, &limits, vehicle, &req.road, None, driver, "/leader",
            )?;
            let u = desired("/leader/desired_speed_kmh", *desired_speed_kmh)?;
            (
                Leader::MaxAcceleration {
                    dynamics: d,
                    desired_speed_mps: u,
                },
                Some(VehicleRef::from(&r)),
            )
        }
        LeaderRequest::Stopped {
            until_s,
            vehicle,
            desired_speed_kmh,
        } => match (until_s, vehicle) {
            (Some(t), Some(v)) => {
                let t = check_at("/leader/until_s", &rules::LEADER_UNTIL_S, *t)?;
                let (d, r) = dynamics_of(
                    catalogue,
                    &limits,
                    v,
                    &req.road,
                    None,
                    &DriverRequest::default(),
                    "/leader",
                )?;
                let u = desired("/leader/desired_speed_kmh", *desired_speed_kmh)?;
                (
                    Leader::Stopped {
                        release: Some((d, u)),
                        until_s: t,
                    },
                    Some(VehicleRef::from(&r)),
                )
            }
            (Some(_), None) => {
                return Err(invalid("/leader/vehicle", "is needed to start at until_s"))
            }
            (None, _) => (
                Leader::Stopped {
                    release: None,
                    until_s: f64::INFINITY,
                },
                None,
            ),
        },
        LeaderRequest::SpeedProfile { t_s, speed_kmh } => {
            if t_s.is_empty() || t_s.len() > 10_000 || t_s.len() != speed_kmh.len() {
                return Err(invalid(
                    "/leader",
                    "t_s and speed_kmh must hold the same number of points, 1 to 10 000",
                ));
            }
            if t_s[0] != 0.0 || t_s.windows(2).any(|w| w[1] <= w[0] || !w[1].is_finite()) {
                return Err(invalid(
                    "/leader/t_s",
                    "must start at 0 and increase strictly",
                ));
            }
            for (i, &v) in speed_kmh.iter().enumerate() {
                check_at(
                    &format!("/leader/speed_kmh/{i}"),
                    &rules::PROFILE_SPEED_KMH,
                    v,
                )?;
            }
            (
                Leader::Profile {
                    t_s: t_s.clone(),
                    speed_mps: speed_kmh.iter().map(|&v| kmh_to_mps(v)).collect(),
                },
                None,
            )
        }
    };
    let mut followers = Vec::with_capacity(req.followers.len());
    let mut refs = Vec::with_capacity(req.followers.len());
    for (i, f) in req.followers.iter().enumerate() {
        let base = format!("/followers/{i}");
        let (d, r) = dynamics_of(
            catalogue, &limits, &f.vehicle, &req.road, None, &f.driver, &base,
        )?;
        let (rule, reaction, braking, used) =
            car_following(&f.car_following, &format!("{base}/car_following"))?;
        let spacing = f.initial_spacing_m.unwrap_or(rule.jam_spacing_m());
        let at_least_jam = rules::Bound {
            low: rule.jam_spacing_m(),
            ..rules::INITIAL_SPACING_M
        };
        check_at(&format!("{base}/initial_spacing_m"), &at_least_jam, spacing)?;
        let speed = check_at(
            &format!("{base}/initial_speed_kmh"),
            &rules::INITIAL_SPEED_KMH,
            f.initial_speed_kmh.unwrap_or(0.0),
        )?;
        followers.push(follower(
            d,
            rule,
            reaction,
            braking,
            spacing,
            kmh_to_mps(speed),
        ));
        refs.push((VehicleRef::from(&r), used));
    }
    let run = run_platoon(
        &leader,
        0.0,
        &followers,
        dt,
        Until::Steps(steps),
        &limits.cancel,
    )?;
    let mut out = Vec::with_capacity(vehicles);
    for (j, track) in run.tracks.iter().enumerate() {
        let (vehicle, car_following, by) = if j == 0 {
            (leader_ref.clone(), None, None)
        } else {
            let (r, used) = refs[j - 1].clone();
            (
                Some(r),
                Some(used),
                Some(track.steps_by_constraint().into()),
            )
        };
        out.push(PlatoonVehicle {
            role: if j == 0 { "leader" } else { "follower" }.into(),
            vehicle,
            car_following,
            x_m: track.x_m.clone(),
            speed_kmh: track.speed_mps.iter().map(|&v| mps_to_kmh(v)).collect(),
            accel_mps2: track.accel_mps2.clone(),
            constraint: track
                .constraint
                .iter()
                .map(|c| c.word().to_owned())
                .collect(),
            min_spacing_m: run.min_spacing_m(j),
            peak_decel_mps2: track.peak_decel_mps2(),
            steps_by_constraint: by,
        });
    }
    Ok(PlatoonResponse {
        t_s: run.t_s,
        vehicles: out,
    })
}

/// A platoon as one Arrow table in long form, a row per vehicle and step: `vehicle` (0 the
/// leader, then the followers in order), `t_s`, `x_m`, `speed_kmh`, `accel_mps2`,
/// `constraint`, the JSON answer's values; each vehicle's other fields (role, vehicle,
/// car-following parameters, least spacing, strongest deceleration, steps by constraint) as
/// the JSON array `vehicles` in the schema's metadata.
fn platoon_arrow(p: &PlatoonResponse) -> Result<Vec<u8>, ApiError> {
    let n = p.t_s.len() * p.vehicles.len();
    let (mut index, mut t) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let (mut x, mut speed, mut accel) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    let mut constraint = Vec::with_capacity(n);
    let mut others = Vec::with_capacity(p.vehicles.len());
    for (j, v) in p.vehicles.iter().enumerate() {
        let j = u32::try_from(j).map_err(|e| ApiError::Internal(e.to_string()))?;
        index.extend(std::iter::repeat_n(j, p.t_s.len()));
        t.extend_from_slice(&p.t_s);
        x.extend_from_slice(&v.x_m);
        speed.extend_from_slice(&v.speed_kmh);
        accel.extend_from_slice(&v.accel_mps2);
        constraint.extend(v.constraint.iter().map(String::as_str));
        let mut o = serde_json::to_value(v).map_err(|e| ApiError::Internal(e.to_string()))?;
        if let Some(o) = o.as_object_mut() {
            for column in ["x_m", "speed_kmh", "accel_mps2", "constraint"] {
                o.remove(column);
            }
        }
        others.push(o);
    }
    arrow::table_body(
        vec![
            Column::Index("vehicle", index),
            Column::Numbers("t_s", t),
            Column::Numbers("x_m", x),
            Column::Numbers("speed_kmh", speed),
            Column::Numbers("accel_mps2", accel),
            Column::Text("constraint", constraint),
        ],
        vec![("vehicles", serde_json::Value::Array(others).to_string())],
    )
}

/// A platoon on one lane: the leader moves as given (its maximum acceleration, stopped
/// until a time, or a speed profile); each follower's speed is the least of the
/// steady-state car-following speed at its predicted headway a reaction time ago (Eq 1,
/// Pipes or Van Aerde), the most its dynamics allow in a step on that grade (Eq 2 with
/// Eq 30–33), and the collision-avoidance speed behind a slower leader (Eq 3–4, never
/// closer than the jam spacing). Per vehicle: columns of position, speed, acceleration and
/// the constraint that set each step. Vehicles × steps is bounded (10 × the step limit).
/// With `Accept: application/vnd.apache.arrow.stream`, one Arrow table in long form (a row
/// per vehicle and step, `vehicle` 0 the leader; the other fields as schema metadata).
#[utoipa::path(post, path = "/v1/platoons", tag = "models",
    request_body(content = PlatoonRequest, content_type = "application/json"),
    responses((status = 200, description = "The platoon's run", body = PlatoonResponse,
        content(
            (PlatoonResponse = "application/json"),
            (crate::http::responses::PlatoonArrow = "application/vnd.apache.arrow.stream")
        ),
        headers(("ETag" = String, description = "Entity tag of the body"))), BodyErrors))]
async fn post_platoon(
    _: NoQuery,
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<PlatoonRequest>,
) -> Result<Response, ApiError> {
    let arrow = Format::negotiate(&headers) == Format::Arrow;
    let kind = if arrow { "platoon|Arrow" } else { "platoon" };
    cached_request(
        &state,
        kind,
        req,
        &headers,
        Hand::Pool,
        move |state, req| {
            let p = platoon(state, req)?;
            if arrow {
                Ok((platoon_arrow(&p)?, ARROW_STREAM))
            } else {
                to_json(&p)
            }
        },
    )
    .await
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_platoon))
}
