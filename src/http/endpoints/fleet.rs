//! `POST /v1/fleet/predictions`: a table of vehicles by their published specifications in,
//! one prediction per row out, both `text/csv` (docs/api.md, "Fleet predictions").
//!
//! The whole table is checked before the answer starts: a bad cell refuses the request with
//! every bad cell listed (line and column). A good table is answered as a stream, computed a
//! chunk of rows at a time off the async workers, so 100 000 rows neither time out nor hold
//! more than the body and one chunk; a client that goes away stops the work.

use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use futures_util::stream::{self, StreamExt};
use serde::Deserialize;
use std::time::Duration;
use utoipa::IntoParams;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::encode::arrow::{fleet_columns, TableStream};
use crate::http::error::{ApiError, FieldError};
use crate::http::extract::{read_body, BodyPolicy};
use crate::http::media::{Format, ARROW_STREAM};
use crate::http::state::AppState;
use crate::table::{self, not_csv, parse_row, read_header, BadCells, PredictionRow};
use accel_model::dynamics::road::Surface;
use accel_model::specs::Physics;

/// Rows computed per chunk of the answer.
const CHUNK_ROWS: usize = 256;

/// The query of `POST /v1/fleet/predictions`.
#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct FleetQuery {
    /// `extended` (default) or `paper` (the paper's model with the baseline mapping).
    #[param(inline)]
    pub physics: Option<Physics>,
    /// Road surface (default: `dry` with the extended physics, `paper` with the paper's).
    #[param(inline)]
    pub surface: Option<Surface>,
}

/// Predicts every row of a CSV table of published specifications. Columns by header name
/// (other columns are ignored and named in `X-Ignored-Columns`): the first column is an id,
/// echoed; required `power_kw`, `empty_mass_kg`, `wheel_drive` (`front`, `rear`,
/// `front+rear`/`all`), `carbody`, `width_m`, `height_m`; optional `fuel`, `transmission`,
/// `turbo` (`yes`/`no`), `gear_ratios` (`[4.1- 2.16- …]` or space-separated), `final_drive`
/// (or `rpm_at_120kmh` to derive it), `r_dyn_mm`, `rpm_at_pmax`, `max_torque_nm`. The answer has one row per
/// input row, in order: `id,t0_100_s,vmax_kmh` and the time to 60 mph, the distance to
/// 100 km/h, the speed where the engine takes over from friction, and every estimated input.
#[utoipa::path(post, path = "/v1/fleet/predictions", tag = "models",
    params(FleetQuery),
    request_body(content = crate::http::responses::FleetCsvIn, content_type = "text/csv",
        example = json!("db_id,fuel,power_kw,rpm_at_pmax,wheel_drive,transmission,carbody,width_m,height_m,empty_mass_kg,final_drive,gear_ratios,r_dyn_mm\n1,petrol,74,6000,front,manual,hatchback,1.76,1.51,1225,4.06,[3.55- 1.9- 1.31- 0.97- 0.82],306.7\n")),
    responses(
        (status = 200, description = "One row per input row, in order (CSV, or with `Accept: application/vnd.apache.arrow.stream` an Arrow IPC stream of the same columns, a record batch per chunk of rows)",
            content(
                (crate::http::responses::FleetCsvOut = "text/csv"),
                (crate::http::responses::FleetArrow = "application/vnd.apache.arrow.stream")
            )),
        crate::http::responses::BodyErrors,
    ))]
async fn post_fleet_predictions(
    State(state): State<AppState>,
    crate::http::extract::ApiQuery(query): crate::http::extract::ApiQuery<FleetQuery>,
    req: Request,
) -> Result<Response, ApiError> {
    crate::http::extract::require_csv(req.headers())?;
    let arrow = Format::negotiate(req.headers()) == Format::Arrow;
    let settings = state.settings.clone();
    let policy = BodyPolicy {
        limit: settings.fleet_max_bytes,
        timeout: settings.body_timeout.max(Duration::from_secs(30)),
        budget: Some(state.budget.clone()),
    };
    // The table's bytes stay held against the memory budget until its answer has gone.
    let (body, held) = read_body(req, policy).await?;
    let physics = query.physics.unwrap_or(Physics::Extended);
    let road =
        table::road(physics, query.surface).map_err(|e| ApiError::Internal(e.to_string()))?;
    // Pass 1, off the async workers: check every row, keep nothing but the verdict.
    let max_rows = settings.fleet_max_rows;
    let checked = {
        let body = body.clone();
        tokio::task::spawn_blocking(move || check_table(&body, physics, max_rows))
            .await
            .map_err(|e| ApiError::Internal(e.to_string()))??
    };
    // Pass 2: read the rows again and answer them a chunk at a time.
    let max_steps = settings.max_steps;
    let reader = table::reader(body);
    let (encoder, head) = if arrow {
        let (stream, head) = TableStream::new(&fleet_columns(&[]), Vec::new())?;
        (Encoder::Arrow(Box::new(stream)), head)
    } else {
        (Encoder::Csv, format!("{}\n", table::header()).into_bytes())
    };
    let state0 = Some((
        reader,
        checked.columns.clone(),
        Some(Bytes::from(head)),
        encoder,
    ));
    let chunks = stream::unfold(state0, move |st| {
        let road = road.clone();
        async move {
            let (mut reader, cols, head, mut encoder) = st?;
            if let Some(h) = head {
                return Some((
                    Ok::<_, std::io::Error>(h),
                    Some((reader, cols, None, encoder)),
                ));
            }
            let job = tokio::task::spawn_blocking(move || {
                let mut record = csv::StringRecord::new();
                let mut rows = Vec::with_capacity(CHUNK_ROWS);
                let mut n = 0;
                while n < CHUNK_ROWS && reader.read_record(&mut record).unwrap_or(false) {
                    let line = record.position().map_or(0, csv::Position::line);
                    if let Ok(row) = parse_row(&record, &cols, line, physics) {
                        rows.push(row);
                    }
                    n += 1;
                }
                let predicted: Vec<_> = rows.iter().map(|r| r.predict(&road, max_steps)).collect();
                let out = encoder.rows(&predicted);
                (reader, cols, encoder, out, n)
            });
            let (reader, cols, encoder, out, n) = job.await.ok()?;
            if n == 0 {
                // The end: Arrow's end-of-stream marker, then nothing.
                return match encoder {
                    Encoder::Arrow(stream) => {
                        Some((stream.finish().map(Bytes::from).map_err(io), None))
                    }
                    Encoder::Csv => None,
                };
            }
            metrics::counter!("fleet_rows_total").increment(n as u64);
            Some((
                out.map(Bytes::from).map_err(io),
                Some((reader, cols, None, encoder)),
            ))
        }
    });
    // The budget's share goes back when the answer ends or the client goes away.
    let chunks = chunks.map(move |c| {
        let _held = &held;
        c
    });
    // Fused: the compression layer polls once more after the end.
    let mut res = (StatusCode::OK, Body::from_stream(chunks.fuse())).into_response();
    let h = res.headers_mut();
    // One table's answer, never asked for again: no shared cache keeps it.
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    h.insert(
        header::CONTENT_TYPE,
        if arrow {
            HeaderValue::from_static(ARROW_STREAM)
        } else {
            HeaderValue::from_static("text/csv; charset=utf-8; header=present")
        },
    );
    if !checked.ignored.is_empty() {
        if let Ok(v) = HeaderValue::from_str(&checked.ignored.join(",")) {
            h.insert("x-ignored-columns", v);
        }
    }
    if let Ok(v) = HeaderValue::from_str(&checked.rows.to_string()) {
        h.insert("x-fleet-rows", v);
    }
    Ok(res)
}

/// How answer rows are written: CSV lines, or Arrow record batches of one stream.
enum Encoder {
    Csv,
    Arrow(Box<TableStream>),
}

impl Encoder {
    /// The bytes of a chunk of answer rows.
    fn rows(&mut self, rows: &[PredictionRow<'_>]) -> Result<Vec<u8>, ApiError> {
        match self {
            Self::Csv => table::lines(rows).map_err(|e| ApiError::Internal(e.to_string())),
            Self::Arrow(stream) => {
                let cells: Vec<_> = rows.iter().map(PredictionRow::cells).collect();
                stream.batch(fleet_columns(&cells))
            }
        }
    }
}

fn io(e: ApiError) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// What the first pass learnt of a good table.
struct Checked {
    columns: std::sync::Arc<table::Columns>,
    ignored: Vec<String>,
    rows: usize,
}

/// Checks every row: the table's header, each cell's rule, the row limit.
fn check_table(body: &Bytes, physics: Physics, max_rows: usize) -> Result<Checked, ApiError> {
    let mut reader = table::reader(body.clone());
    let (_, cols, ignored) = read_header(&mut reader, &[])?;
    let cols = std::sync::Arc::new(cols);
    let mut bad = BadCells::default();
    let mut rows = 0usize;
    let mut record = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                bad.push(not_csv(&e));
                break;
            }
        }
        rows += 1;
        if rows > max_rows {
            return Err(ApiError::Invalid(vec![FieldError::new(
                "",
                &format!("more than {max_rows} rows: the fleet limit (ACCEL_FLEET_MAX_ROWS)"),
            )]));
        }
        let line = record.position().map_or(0, csv::Position::line);
        if let Err(errs) = parse_row(&record, &cols, line, physics) {
            errs.into_iter().for_each(|e| bad.push(e));
        }
    }
    bad.verdict(rows)?;
    Ok(Checked {
        columns: cols,
        ignored,
        rows,
    })
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_fleet_predictions))
}
