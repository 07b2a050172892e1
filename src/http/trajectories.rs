//! `POST /v1/trajectories` and `GET /v1/vehicles/{id}/trajectory`: the dynamics model's
//! maximum-acceleration run, columnar JSON or CSV.

use std::fmt::Write as _;

use axum::extract::{Path, State};
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::error::{ApiError, ApiJson, ApiQuery, BodyErrors, QueryErrors};
use super::output::{
    cached_request, check_decimals, round, Format, OutputQuery, APPLICATION_JSON, TEXT_CSV,
};
use super::scenario::{Resolved, ScenarioQuery, ScenarioRequest};
use super::AppState;
use crate::model::dynamics::{simulate, Limit, StopReason, Trajectory};
use crate::model::equilibrium::equilibrium_speed_mps;

/// Which limit sets the tractive force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum LimitName {
    /// Engine power.
    Power,
    /// Tyre–pavement friction.
    Friction,
}

impl From<Limit> for LimitName {
    fn from(l: Limit) -> Self {
        match l {
            Limit::Power => Self::Power,
            Limit::Friction => Self::Friction,
        }
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum StopName {
    /// `until.time_s` reached.
    Time,
    /// `until.distance_m` reached.
    Distance,
    /// `until.speed_kmh` reached.
    Speed,
    /// The equilibrium criterion met.
    Equilibrium,
    /// At rest with F ≤ R: the vehicle cannot move here and stays at rest.
    CannotMove,
}

impl From<StopReason> for StopName {
    fn from(s: StopReason) -> Self {
        match s {
            StopReason::Time => Self::Time,
            StopReason::Distance => Self::Distance,
            StopReason::Speed => Self::Speed,
            StopReason::Equilibrium => Self::Equilibrium,
            StopReason::CannotMove => Self::CannotMove,
        }
    }
}

/// The vehicle a response is about.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VehicleRef {
    /// Catalogue id, if from the catalogue.
    pub id: Option<String>,
    /// Name, if known.
    pub name: Option<String>,
}

/// What the run amounts to.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TrajectorySummary {
    /// Why the run stopped.
    pub stop_reason: StopName,
    /// Why, for people (e.g. why the vehicle cannot move).
    pub stop_detail: String,
    /// Rows in each column (steps + 1).
    pub rows: usize,
    /// Time of the last row, s.
    pub duration_s: f64,
    /// Distance of the last row, m.
    pub distance_m: f64,
    /// Speed of the last row, km/h.
    pub final_speed_kmh: f64,
    /// Highest speed, km/h.
    pub top_speed_kmh: f64,
    /// Highest acceleration, m/s².
    pub peak_accel_mps2: f64,
    /// Time to 60 km/h, s (linear between steps), if reached.
    pub time_to_60_kmh_s: Option<f64>,
    /// Distance to 60 km/h, m, if reached.
    pub distance_to_60_kmh_m: Option<f64>,
    /// Time to 100 km/h, s, if reached.
    pub time_to_100_kmh_s: Option<f64>,
    /// Distance to 100 km/h, m, if reached.
    pub distance_to_100_kmh_m: Option<f64>,
    /// Speed above which traction is power-limited, km/h (none if friction-limited to 500 km/h).
    pub crossover_speed_kmh: Option<f64>,
    /// Equilibrium speed on the grade where the road's profile ends, km/h (none if the
    /// vehicle cannot climb it).
    pub equilibrium_speed_kmh: Option<f64>,
}

/// A dynamics-model run: one value per step in each column (row k is the state at
/// `t_s[k]`, with the forces there and the acceleration they give), and a summary.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TrajectoryResponse {
    /// The vehicle.
    pub vehicle: VehicleRef,
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Distance, m.
    pub x_m: Vec<f64>,
    /// Speed, km/h.
    pub speed_kmh: Vec<f64>,
    /// Acceleration applied from this state on, m/s² (smoothed when `smoothing_alpha` is set).
    pub accel_mps2: Vec<f64>,
    /// Grade at this position, percent.
    pub grade_percent: Vec<f64>,
    /// Tractive force `min(power limit, friction limit)`, N (Eq 26).
    pub tractive_force_n: Vec<f64>,
    /// Aerodynamic resistance, N (Eq 29).
    pub aero_resistance_n: Vec<f64>,
    /// Rolling resistance, N (Eq 29).
    pub rolling_resistance_n: Vec<f64>,
    /// Grade resistance, N (Eq 29).
    pub grade_resistance_n: Vec<f64>,
    /// The active limit of the tractive force.
    pub limit: Vec<LimitName>,
    /// The summary.
    pub summary: TrajectorySummary,
}

/// The CSV header, the same names as the JSON columns.
pub const CSV_HEADER: &str =
    "t_s,x_m,speed_kmh,accel_mps2,grade_percent,tractive_force_n,aero_resistance_n,rolling_resistance_n,grade_resistance_n,limit";

fn stop_detail(reason: StopReason) -> &'static str {
    match reason {
        StopReason::Time => "the requested time was reached",
        StopReason::Distance => "the requested distance was reached",
        StopReason::Speed => "the requested speed was reached",
        StopReason::Equilibrium => "the equilibrium criterion was met",
        StopReason::CannotMove => {
            "the vehicle is at rest and its tractive force does not exceed the resistance (the grade is beyond its friction or power limit): it cannot move"
        }
    }
}

/// Runs the scenario's dynamics model.
///
/// # Errors
/// 422 for an unreachable target or too many steps.
pub fn run(resolved: &Resolved) -> Result<Trajectory, ApiError> {
    simulate(&resolved.scenario).map_err(|e| ApiError::from_model_at("/simulation", e).relocate())
}

/// The response for a run, as a value (for CSV and for checking [`json_body`]).
pub fn respond(resolved: &Resolved, run: &Trajectory, d: Option<u8>) -> TrajectoryResponse {
    let col = |c: &[f64], k: f64| c.iter().map(|v| round(v * k, d)).collect::<Vec<f64>>();
    TrajectoryResponse {
        vehicle: VehicleRef {
            id: resolved.vehicle_id.clone(),
            name: resolved.vehicle_name.clone(),
        },
        t_s: col(&run.t_s, 1.0),
        x_m: col(&run.x_m, 1.0),
        speed_kmh: col(&run.speed_mps, 3.6),
        accel_mps2: col(&run.accel_mps2, 1.0),
        grade_percent: col(&run.grade, 100.0),
        tractive_force_n: col(&run.tractive_force_n, 1.0),
        aero_resistance_n: col(&run.aero_resistance_n, 1.0),
        rolling_resistance_n: col(&run.rolling_resistance_n, 1.0),
        grade_resistance_n: col(&run.grade_resistance_n, 1.0),
        limit: run.limit.iter().map(|&l| l.into()).collect(),
        summary: summary(resolved, run, d),
    }
}

fn summary(resolved: &Resolved, run: &Trajectory, d: Option<u8>) -> TrajectorySummary {
    let s = &resolved.scenario;
    let sum = run.summary();
    let mu = s.road.spec().friction_coefficient;
    TrajectorySummary {
        stop_reason: sum.stop.into(),
        stop_detail: stop_detail(sum.stop).to_owned(),
        rows: sum.rows,
        duration_s: round(sum.duration_s, d),
        distance_m: round(sum.distance_m, d),
        final_speed_kmh: round(sum.final_speed_mps * 3.6, d),
        top_speed_kmh: round(sum.top_speed_mps * 3.6, d),
        peak_accel_mps2: round(sum.peak_accel_mps2, d),
        time_to_60_kmh_s: sum.to_60_kmh.map(|p| round(p.0, d)),
        distance_to_60_kmh_m: sum.to_60_kmh.map(|p| round(p.1, d)),
        time_to_100_kmh_s: sum.to_100_kmh.map(|p| round(p.0, d)),
        distance_to_100_kmh_m: sum.to_100_kmh.map(|p| round(p.1, d)),
        crossover_speed_kmh: s.vehicle.crossover_speed_mps(mu).map(|v| round(v * 3.6, d)),
        equilibrium_speed_kmh: equilibrium_speed_mps(
            &s.vehicle,
            &s.road,
            s.road.grade().end_grade(),
        )
        .ok()
        .map(|v| round(v * 3.6, d)),
    }
}

/// The JSON body of a run, written straight into one pre-sized buffer: the same document as
/// `serde_json::to_vec(&respond(..))` (a test holds them equal), without building the
/// intermediate columns. This is the service's hot path.
pub fn json_body(
    resolved: &Resolved,
    run: &Trajectory,
    d: Option<u8>,
) -> Result<Vec<u8>, ApiError> {
    let mut out = Vec::with_capacity(256 + run.len() * 10 * 19);
    let mut num = zmij::Buffer::new();
    let mut column = |out: &mut Vec<u8>, name: &str, values: &[f64], k: f64, digits: Option<u8>| {
        out.extend_from_slice(b"\"");
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(b"\":[");
        let scale = digits.map(|d| 10f64.powi(i32::from(d)));
        // Formatting a float is the cost here: a value equal to the one before it (a
        // constant grade, the friction limit) reuses the bytes already written.
        let mut previous: Option<(u64, usize, usize)> = None;
        for (i, &v) in values.iter().enumerate() {
            if i > 0 {
                out.push(b',');
            }
            let v = v * k;
            let start = out.len();
            match (digits, scale) {
                (Some(d), Some(scale)) if (v * scale).abs() < 1e15 => {
                    let scaled = (v * scale).round();
                    match previous {
                        Some((p, a, b)) if p == scaled.to_bits() => out.extend_from_within(a..b),
                        _ => write_fixed(out, scaled, d),
                    }
                    previous = Some((scaled.to_bits(), start, out.len()));
                }
                _ => {
                    let v = round(v, digits);
                    match previous {
                        Some((p, a, b)) if p == v.to_bits() => out.extend_from_within(a..b),
                        _ if v.is_finite() => {
                            out.extend_from_slice(num.format_finite(v).as_bytes())
                        }
                        _ => out.extend_from_slice(b"null"),
                    }
                    previous = Some((v.to_bits(), start, out.len()));
                }
            }
        }
        out.extend_from_slice(b"],");
    };
    out.extend_from_slice(b"{\"vehicle\":");
    let vehicle = VehicleRef {
        id: resolved.vehicle_id.clone(),
        name: resolved.vehicle_name.clone(),
    };
    serde_json::to_writer(&mut out, &vehicle).map_err(|e| ApiError::Internal(e.to_string()))?;
    out.push(b',');
    column(&mut out, "t_s", &run.t_s, 1.0, Some(d.unwrap_or(9).min(9)));
    column(&mut out, "x_m", &run.x_m, 1.0, d);
    column(&mut out, "speed_kmh", &run.speed_mps, 3.6, d);
    column(&mut out, "accel_mps2", &run.accel_mps2, 1.0, d);
    column(&mut out, "grade_percent", &run.grade, 100.0, d);
    column(&mut out, "tractive_force_n", &run.tractive_force_n, 1.0, d);
    column(
        &mut out,
        "aero_resistance_n",
        &run.aero_resistance_n,
        1.0,
        d,
    );
    column(
        &mut out,
        "rolling_resistance_n",
        &run.rolling_resistance_n,
        1.0,
        d,
    );
    column(
        &mut out,
        "grade_resistance_n",
        &run.grade_resistance_n,
        1.0,
        d,
    );
    out.extend_from_slice(b"\"limit\":[");
    for (i, l) in run.limit.iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        out.extend_from_slice(match l {
            Limit::Power => b"\"power\"".as_slice(),
            Limit::Friction => b"\"friction\"".as_slice(),
        });
    }
    out.extend_from_slice(b"],\"summary\":");
    serde_json::to_writer(&mut out, &summary(resolved, run, d))
        .map_err(|e| ApiError::Internal(e.to_string()))?;
    out.push(b'}');
    Ok(out)
}

/// Writes the number `scaled·10^−d` (`scaled` an integer below 1e15 in magnitude) from its
/// digits: exact, and it reads back as the f64 nearest to that decimal, which is what
/// `round(v, d)` is. Much cheaper than a shortest-form search.
fn write_fixed(out: &mut Vec<u8>, scaled: f64, d: u8) {
    if scaled < 0.0 || (scaled == 0.0 && scaled.is_sign_negative()) {
        out.push(b'-');
    }
    // Exact: |scaled| < 1e15 < 2^53.
    let n = scaled.abs() as u64;
    let mut ibuf = itoa::Buffer::new();
    let digits = ibuf.format(n).as_bytes();
    let d = usize::from(d);
    let (int, frac): (&[u8], &[u8]) = if digits.len() > d {
        digits.split_at(digits.len() - d)
    } else {
        (b"0", digits)
    };
    out.extend_from_slice(int);
    out.push(b'.');
    let lead = d.saturating_sub(frac.len());
    let frac_trimmed = match frac.iter().rposition(|&c| c != b'0') {
        Some(last) => &frac[..=last],
        None => {
            out.push(b'0');
            return;
        }
    };
    out.extend(std::iter::repeat_n(b'0', lead));
    out.extend_from_slice(frac_trimmed);
}

/// The response as CSV, a header row and one row per step.
pub fn to_csv(t: &TrajectoryResponse) -> Vec<u8> {
    let mut out = String::with_capacity(64 + t.t_s.len() * 120);
    out.push_str(CSV_HEADER);
    out.push('\n');
    for i in 0..t.t_s.len() {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{}",
            t.t_s[i],
            t.x_m[i],
            t.speed_kmh[i],
            t.accel_mps2[i],
            t.grade_percent[i],
            t.tractive_force_n[i],
            t.aero_resistance_n[i],
            t.rolling_resistance_n[i],
            t.grade_resistance_n[i],
            match t.limit[i] {
                LimitName::Power => "power",
                LimitName::Friction => "friction",
            }
        );
    }
    out.into_bytes()
}

async fn answer(
    state: &AppState,
    req: ScenarioRequest,
    decimals: Option<u8>,
    headers: &HeaderMap,
    flat: bool,
) -> Result<Response, ApiError> {
    let decimals = check_decimals(decimals)?;
    let format = Format::negotiate(headers);
    let kind = format!("trajectory|{format:?}|{decimals:?}");
    cached_request(state, &kind, req, headers, move |state, req| {
        let resolved = req
            .resolve(&state.catalogue, state.limits(), "")
            .map_err(|e| if flat { e.flatten_pointers() } else { e })?;
        let t = run(&resolved).map_err(|e| if flat { e.flatten_pointers() } else { e })?;
        match format {
            Format::Json => Ok((json_body(&resolved, &t, decimals)?, APPLICATION_JSON)),
            Format::Csv => Ok((to_csv(&respond(&resolved, &t, decimals)), TEXT_CSV)),
        }
    })
    .await
}

/// The maximum-acceleration trajectory of the dynamics model (Rakha–Lucic, Eq 20–35) for a
/// scenario. Columnar JSON, or CSV with `Accept: text/csv` (a header row of the same names).
///
/// The integration is the paper's: forces at the previous speed and position,
/// `v_n = v_{n−1} + a_n·Δt`, `x_n = x_{n−1} + v_n·Δt`. A run takes at most the server's step
/// limit (default 100 000 steps); beyond it the answer is 422 `too-many-steps`. Responses
/// carry an `ETag`; repeated scenarios are answered from a cache.
#[utoipa::path(post, path = "/v1/trajectories", tag = "models",
    params(OutputQuery),
    request_body(content = ScenarioRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The run", body = TrajectoryResponse,
            content(
                (TrajectoryResponse = "application/json"),
                (String = "text/csv", example = json!("t_s,x_m,speed_kmh,accel_mps2,grade_percent,tractive_force_n,aero_resistance_n,rolling_resistance_n,grade_resistance_n,limit\n0,0,0,3.09,0,6421.75,0,114.4,0,friction\n"))
            ),
            headers(("ETag" = String, description = "Entity tag of the body"))),
        BodyErrors,
    ))]
async fn post_trajectory(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<OutputQuery>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<ScenarioRequest>,
) -> Result<Response, ApiError> {
    answer(&state, req, q.decimals, &headers, false).await
}

/// The same run for a catalogue vehicle, the scenario flat in the query string
/// (`grade_percent`, `altitude_m`, overrides such as `mass_kg`, `until_time_s`, …; default:
/// flat road to the equilibrium criterion). Cacheable: a second call with `If-None-Match`
/// and the `ETag` gets 304 Not Modified.
#[utoipa::path(get, path = "/v1/vehicles/{id}/trajectory", tag = "models",
    params(("id" = String, Path, description = "Catalogue vehicle id"), ScenarioQuery),
    responses(
        (status = 200, description = "The run",
            content(
                (TrajectoryResponse = "application/json"),
                (String = "text/csv")
            ),
            headers(("ETag" = String, description = "Entity tag of the body"))),
        (status = 304, description = "Not modified (the `If-None-Match` tag matches)"),
        QueryErrors,
    ))]
async fn get_trajectory(
    State(state): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<ScenarioQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let req = q.to_request(&id)?;
    answer(&state, req, q.decimals, &headers, true).await
}

impl ApiError {
    /// Model errors of a run carry paths relative to the scenario (`until/speed_kmh`,
    /// `road/grade`); put them at their place in the request body.
    pub fn relocate(self) -> Self {
        self.map_pointers(|p| p.replace("/simulation/road", "/road"))
    }

    /// Pointers into the nested scenario, turned into the flat query object's parameters
    /// (`/vehicle/mass_kg` → `/mass_kg`, `/simulation/until/time_s` → `/until_time_s`).
    pub fn flatten_pointers(self) -> Self {
        self.map_pointers(|p| {
            let last = p.rsplit('/').next().unwrap_or("");
            if p.starts_with("/grades_percent") {
                "/grades_percent".to_owned()
            } else if p == "/simulation" {
                "/dt_s".to_owned()
            } else if p.contains("/until/") {
                format!("/until_{last}")
            } else if last == "grade" || p.contains("/grade/") {
                "/grade_percent".to_owned()
            } else {
                format!("/{last}")
            }
        })
    }
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(post_trajectory))
        .routes(routes!(get_trajectory))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalogue::Catalogue;
    use crate::http::scenario::{
        GradeRequest, Limits, RoadRequest, ScenarioRequest, VehicleRequest,
    };

    proptest::proptest! {
        /// For any finite value and any `decimals`, the integer-digit writer gives a number
        /// that reads back as exactly the rounded value.
        #[test]
        fn fixed_decimals_read_back_exactly(v in -1.0e7..1.0e7f64, d in 0u8..=12) {
            let r = round(v, Some(d));
            let mut out = Vec::new();
            write_fixed(&mut out, (v * 10f64.powi(i32::from(d))).round(), d);
            let text = std::str::from_utf8(&out).unwrap();
            proptest::prop_assert_eq!(text.parse::<f64>().unwrap(), r, "{}", text);
        }
    }

    #[test]
    fn fixed_decimals_edge_cases() {
        for (v, d, want) in [
            (0.0, 3, "0.0"),
            (-0.0, 2, "-0.0"),
            (1.0, 3, "1.0"),
            (0.03, 2, "0.03"),
            (-2.5, 1, "-2.5"),
            (6421.753944, 3, "6421.754"),
            (1e-7, 12, "0.0000001"),
            (0.30000000000000004, 9, "0.3"),
        ] {
            let mut out = Vec::new();
            write_fixed(&mut out, (v * 10f64.powi(i32::from(d))).round(), d);
            assert_eq!(std::str::from_utf8(&out).unwrap(), want);
        }
    }

    #[test]
    fn the_hand_written_body_is_the_documented_document() {
        for (grade, decimals) in [
            (GradeRequest::SmartRoad {}, None),
            (
                GradeRequest::Constant {
                    grade_percent: -2.0,
                },
                Some(3),
            ),
        ] {
            let req = ScenarioRequest {
                vehicle: VehicleRequest {
                    id: Some("geo-metro-1996".into()),
                    ..VehicleRequest::default()
                },
                road: RoadRequest {
                    grade,
                    ..RoadRequest::default()
                },
                ..ScenarioRequest::default()
            };
            let resolved = req
                .resolve(&Catalogue::builtin(), Limits { max_steps: 100_000 }, "")
                .unwrap();
            let t = run(&resolved).unwrap();
            let fast = json_body(&resolved, &t, decimals).unwrap();
            let typed = serde_json::to_vec(&respond(&resolved, &t, decimals)).unwrap();
            assert!(
                fast == typed,
                "the hand-written body differs from the serde one"
            );
            // And it parses as the schema's type.
            let _: TrajectoryResponse = serde_json::from_slice(&fast).unwrap();
        }
    }
}
