//! `POST /v1/trajectories` and `GET /v1/vehicles/{id}/trajectory`: the dynamics model's
//! maximum-acceleration run, columnar JSON or CSV.

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::cache::{cached_request, Hand};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::catalogue::Catalogue;
use crate::http::encode::trajectory::{summary_from, TrajectoryResponse, TrajectorySummary};
use crate::http::encode::{arrow, csv, json};
use crate::http::error::{invalid, ApiError};
use crate::http::extract::{parse_query, ApiJson, ApiPath, ApiQuery};
use crate::http::media::{to_json, Format, APPLICATION_JSON, ARROW_STREAM, TEXT_CSV};
use crate::http::output::{check_decimals, round, OutputQuery, SummaryQuery, View};
use crate::http::responses::VehicleRef;
use crate::http::responses::{BodyErrors, QueryErrors};
use crate::http::scenario::{Limits, Resolved};
use crate::http::scenario::{QueryPointers, ScenarioQuery, ScenarioRequest};
use crate::http::state::AppState;
use accel_model::dynamics::{simulate, simulate_summary, Run, Summary};
use accel_model::intervals::{self, Intervals};
use accel_model::units::{kmh_to_mps, mps_to_kmh};

/// Resolves the scenario, runs it, encodes the run as `Accept` asks; errors of a GET are
/// named by the query parameters (`pointers`).
async fn answer(
    state: &AppState,
    req: ScenarioRequest,
    decimals: Option<u8>,
    headers: &HeaderMap,
    pointers: Option<QueryPointers>,
    summary_of: Option<Vec<f64>>,
) -> Result<Response, ApiError> {
    let decimals = check_decimals(decimals)?;
    let format = Format::negotiate(headers);
    let kind = format!("trajectory|{format:?}|{decimals:?}|{summary_of:?}");
    // A summary is small: computed inline when its run is short. A full run's columns are
    // hundreds of kB to encode: on the pool (measured both ways in docs/performance.md).
    let hand = if summary_of.is_some() {
        Hand::ShortInline
    } else {
        Hand::Pool
    };
    cached_request(state, &kind, req, headers, hand, move |state, req| {
        let body = (|| {
            if let Some(speeds) = &summary_of {
                return summary_answer(state, req, speeds, decimals);
            }
            let (resolved, run, within) = resolved_run(&state.catalogue, state.limits(), req)?;
            Ok(match format {
                Format::Json => (
                    json::json_body(&VehicleRef::from(&resolved), &run, decimals, within)?,
                    APPLICATION_JSON,
                ),
                Format::Csv => (csv::to_csv(&run.trajectory, decimals), TEXT_CSV),
                Format::Arrow => (
                    arrow::arrow_body(&VehicleRef::from(&resolved), &run, decimals, within)?,
                    ARROW_STREAM,
                ),
            })
        })();
        body.map_err(|e| match pointers {
            Some(p) => p.apply(e),
            None => e,
        })
    })
    .await
}

/// A scenario resolved against `catalogue`, its run and the run's 80 % intervals.
fn resolved_run(
    catalogue: &Catalogue,
    limits: Limits,
    req: &ScenarioRequest,
) -> Result<(Resolved, Run, Option<Intervals>), ApiError> {
    let resolved = req.resolve(catalogue, limits, "")?;
    let run = simulate(&resolved.scenario).map_err(|e| ApiError::from_model_at("", e))?;
    let within = intervals_of(&resolved, &run.summary);
    Ok((resolved, run, within))
}

/// The Arrow IPC stream of a scenario's run, the very bytes `POST /v1/trajectories` answers
/// with `Accept: application/vnd.apache.arrow.stream` (the Python package reads them).
///
/// # Errors
/// As the endpoint: a bad `decimals`, a scenario that does not resolve or run.
pub fn arrow_run(
    catalogue: &Catalogue,
    limits: Limits,
    req: &ScenarioRequest,
    decimals: Option<u8>,
) -> Result<Vec<u8>, ApiError> {
    let decimals = check_decimals(decimals)?;
    let (resolved, run, within) = resolved_run(catalogue, limits, req)?;
    arrow::arrow_body(&VehicleRef::from(&resolved), &run, decimals, within)
}

/// The body of `view=summary`: the run without columns, its summary and the first time at
/// each of `speeds` (km/h). What a miss computes; `/v1/batch` calls it directly.
pub(crate) fn summary_answer(
    state: &AppState,
    req: &ScenarioRequest,
    speeds: &[f64],
    decimals: Option<u8>,
) -> Result<(Vec<u8>, &'static str), ApiError> {
    let resolved = req.resolve(&state.catalogue, state.limits(), "")?;
    // No columns: the run's summary kept step by step.
    let targets: Vec<f64> = speeds.iter().map(|&v| kmh_to_mps(v)).collect();
    let (sum, tally) = simulate_summary(&resolved.scenario, &targets)
        .map_err(|e| ApiError::from_model_at("", e))?;
    let to_speeds = speeds
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let at = tally.reached(i);
            SpeedReached {
                speed_kmh: v,
                time_s: at.map(|a| round(a.0, decimals)),
                distance_m: at.map(|a| round(a.1, decimals)),
            }
        })
        .collect();
    to_json(&SummaryView {
        vehicle: VehicleRef::from(&resolved),
        summary: summary_from(&sum, decimals)
            .with_intervals(intervals_of(&resolved, &sum), decimals),
        to_speeds,
    })
}

/// The 80 % prediction intervals (docs/model.md §11.5) of a run's 0–100 km/h time and top
/// speed, for a vehicle from published specifications under the extended physics (what
/// they are calibrated for, as the fleet table's); none for any other vehicle.
fn intervals_of(resolved: &Resolved, sum: &Summary) -> Option<Intervals> {
    if !resolved.from_specs {
        return None;
    }
    let ext = resolved.scenario.vehicle.extension()?;
    let vmax_kmh = mps_to_kmh(sum.equilibrium_speed_mps?);
    Some(intervals::of(ext, sum.to_100_kmh.map(|(t, _)| t), vmax_kmh))
}

/// The speeds and decimals of a `POST /v1/trajectories` query that asks for `view=summary`,
/// checked as the endpoint checks them; none for any other query or a bad one.
pub(crate) fn summary_query(query: &str) -> Option<(Vec<f64>, Option<u8>)> {
    let q: OutputQuery = parse_query(query).ok()?;
    if q.view != Some(View::Summary) {
        return None;
    }
    checked(q.speeds_kmh.as_deref(), q.decimals)
}

/// The speeds and decimals of a `POST /v1/trajectories/summary` query (none: no query),
/// checked as the endpoint checks them; none for a bad one.
pub(crate) fn summary_operation_query(query: Option<&str>) -> Option<(Vec<f64>, Option<u8>)> {
    let q: SummaryQuery = parse_query(query.unwrap_or("")).ok()?;
    checked(q.speeds_kmh.as_deref(), q.decimals)
}

/// A summary's speeds and decimals as its endpoint checks them; none if either is refused.
fn checked(speeds_kmh: Option<&str>, decimals: Option<u8>) -> Option<(Vec<f64>, Option<u8>)> {
    Some((speeds_of(speeds_kmh).ok()?, check_decimals(decimals).ok()?))
}

/// Its path (as the operation's below; a batch reaches its code through it).
pub const PATH: &str = "/v1/trajectories";

/// The summary operation's path (as below; a batch reaches its code through it).
pub const SUMMARY_PATH: &str = "/v1/trajectories/summary";

/// The maximum-acceleration trajectory of a scenario.
///
/// The maximum-acceleration trajectory of the dynamics model (Rakha–Lucic, Eq 20–35) for a
/// scenario. Columnar JSON, or CSV with `Accept: text/csv` (a header row of the same names),
/// or an Apache Arrow IPC stream with `Accept: application/vnd.apache.arrow.stream` (one
/// record batch, the same values, the summary and units as schema metadata).
///
/// The integration is the paper's: forces at the previous speed and position,
/// `v_n = v_{n−1} + a_n·Δt`, `x_n = x_{n−1} + v_n·Δt`. A run takes at most the server's step
/// limit (default 100 000 steps); beyond it the answer is 422 `too-many-steps`. Responses
/// carry an `ETag`; repeated scenarios are answered from a cache.
///
/// The summary alone is `POST /v1/trajectories/summary`. Clients written before it had its
/// own operation may still send `?view=summary` (with `speeds_kmh`) here: the answer is that
/// operation's, byte for byte.
#[utoipa::path(post, path = "/v1/trajectories", tag = "models",
    params(OutputQuery),
    request_body(content = ScenarioRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The run",
            content(
                (TrajectoryResponse = "application/json"),
                (crate::http::responses::TrajectoryCsv = "text/csv", example = json!(csv::example())),
                (crate::http::responses::TrajectoryArrow = "application/vnd.apache.arrow.stream")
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
    let summary_of = match q.view.unwrap_or_default() {
        View::Full => {
            if q.speeds_kmh.is_some() {
                return Err(invalid("/speeds_kmh", "goes with view=summary"));
            }
            None
        }
        View::Summary => Some(speeds_of(q.speeds_kmh.as_deref())?),
    };
    answer(&state, req, q.decimals, &headers, None, summary_of).await
}

/// The summary of a scenario's maximum-acceleration run.
///
/// The run of `POST /v1/trajectories` without its columns: the vehicle, the summary (with its
/// 80 % intervals for a vehicle from published specifications) and the first time and
/// distance at each of `speeds_kmh`. A few hundred bytes instead of hundreds of kB, for
/// fleets of 0–100 km/h times. Responses carry an `ETag`; repeated scenarios are answered
/// from a cache.
#[utoipa::path(post, path = "/v1/trajectories/summary", tag = "models",
    params(SummaryQuery),
    request_body(content = ScenarioRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The run's summary",
            content((SummaryView = "application/json")),
            headers(("ETag" = String, description = "Entity tag of the body"))),
        BodyErrors,
    ))]
async fn post_summary(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<SummaryQuery>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<ScenarioRequest>,
) -> Result<Response, ApiError> {
    let speeds = speeds_of(q.speeds_kmh.as_deref())?;
    answer(&state, req, q.decimals, &headers, None, Some(speeds)).await
}

/// A speed's first time and distance in a run.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct SpeedReached {
    /// The speed, km/h.
    pub speed_kmh: f64,
    /// First time at it, s (none if never reached).
    pub time_s: Option<f64>,
    /// Distance then, m.
    pub distance_m: Option<f64>,
}

/// A trajectory's summary without its columns (`view=summary`).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SummaryView {
    /// The vehicle.
    pub vehicle: VehicleRef,
    /// The run's summary.
    pub summary: TrajectorySummary,
    /// The speeds of `speeds_kmh`, in order.
    pub to_speeds: Vec<SpeedReached>,
}

/// `speeds_kmh`: at most 20 finite speeds in (0, 400].
fn speeds_of(q: Option<&str>) -> Result<Vec<f64>, ApiError> {
    let Some(q) = q.filter(|q| !q.is_empty()) else {
        return Ok(Vec::new());
    };
    let speeds: Vec<f64> = q
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0 && *v <= 400.0)
        })
        .collect::<Option<_>>()
        .ok_or_else(|| {
            invalid(
                "/speeds_kmh",
                "must be comma-separated speeds in (0, 400] km/h",
            )
        })?;
    if speeds.len() > 20 {
        return Err(invalid("/speeds_kmh", "at most 20 speeds"));
    }
    Ok(speeds)
}

/// A catalogue vehicle's maximum-acceleration trajectory.
///
/// The run of `POST /v1/trajectories` for a catalogue vehicle, the scenario flat in the query string
/// (`grade_percent`, `altitude_m`, overrides such as `mass_kg`, `until_time_s`, …; default:
/// flat road to the equilibrium criterion). Cacheable: a second call with `If-None-Match`
/// and the `ETag` gets 304 Not Modified.
#[utoipa::path(get, path = "/v1/vehicles/{id}/trajectory", tag = "models",
    params(("id" = String, Path, description = "Catalogue vehicle id"), ScenarioQuery),
    responses(
        (status = 200, description = "The run",
            content(
                (TrajectoryResponse = "application/json"),
                (crate::http::responses::TrajectoryCsv = "text/csv"),
                (crate::http::responses::TrajectoryArrow = "application/vnd.apache.arrow.stream")
            ),
            headers(("ETag" = String, description = "Entity tag of the body"))),
        (status = 304, description = "Not modified (the `If-None-Match` tag matches)"),
        QueryErrors,
    ))]
async fn get_trajectory(
    State(state): State<AppState>,
    ApiPath(id): ApiPath<String>,
    ApiQuery(q): ApiQuery<ScenarioQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let req = q.to_request(&id)?;
    answer(
        &state,
        req,
        q.decimals,
        &headers,
        Some(ScenarioQuery::POINTERS),
        None,
    )
    .await
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(post_trajectory))
        .routes(routes!(post_summary))
        .routes(routes!(get_trajectory))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalogue::Catalogue;
    use crate::http::encode::json::write_fixed;
    use crate::http::encode::testing::run_of;
    use crate::http::encode::trajectory::respond;
    use crate::http::encode::TRAJECTORY_COLUMNS;
    use crate::http::output::round;
    use crate::http::scenario::{GradeRequest, Limits, VehicleRequest};
    use accel_model::dynamics::extended::{DrivenAxle, Extension, ExtensionSpec};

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
            let (vehicle, run) = run_of("geo-metro-1996", grade);
            // With and without the intervals of a vehicle from published specs.
            let within = Some(intervals::of(
                &Extension::new(ExtensionSpec::neutral(DrivenAxle::Rear)).unwrap(),
                Some(8.0),
                200.0,
            ));
            for within in [None, within] {
                let fast = json::json_body(&vehicle, &run, decimals, within).unwrap();
                let typed = serde_json::to_vec(&respond(&vehicle, &run, decimals, within)).unwrap();
                assert!(
                    fast == typed,
                    "the hand-written body differs from the serde one"
                );
            }
            let fast = json::json_body(&vehicle, &run, decimals, None).unwrap();
            let typed = serde_json::to_vec(&respond(&vehicle, &run, decimals, None)).unwrap();
            assert!(
                fast == typed,
                "the hand-written body differs from the serde one"
            );
            // And it parses as the schema's type.
            let _: TrajectoryResponse = serde_json::from_slice(&fast).unwrap();
        }
    }

    #[test]
    fn the_column_table_names_the_documents_columns_in_order() {
        let resolved = ScenarioRequest {
            vehicle: VehicleRequest {
                id: Some("geo-metro-1996".into()),
                ..VehicleRequest::default()
            },
            ..ScenarioRequest::default()
        }
        .resolve(&Catalogue::builtin(), Limits::new(100_000), "")
        .unwrap();
        let run = simulate(&resolved.scenario).unwrap();
        let typed = respond(&VehicleRef::from(&resolved), &run, None, None);
        let text = serde_json::to_string(&typed).unwrap();
        let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
        let mut want = vec!["vehicle"];
        want.extend(TRAJECTORY_COLUMNS.iter().map(|c| c.name));
        want.push("summary");
        // The document's top-level keys are exactly these, in this order.
        assert_eq!(doc.as_object().unwrap().len(), want.len());
        let at: Vec<usize> = want
            .iter()
            .map(|k| text.find(&format!("\"{k}\":")).unwrap())
            .collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{at:?}");
        // The CSV header is the same names, and its rows parse back to the JSON's numbers.
        let text = String::from_utf8(csv::to_csv(&run.trajectory, None)).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), want[1..=10].join(","));
        let first: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(
            first[2].parse::<f64>().unwrap(),
            doc["speed_kmh"][0].as_f64().unwrap()
        );
        assert_eq!(first[9], "friction");
        assert_eq!(text.lines().count(), run.trajectory.len() + 1);
    }
}
