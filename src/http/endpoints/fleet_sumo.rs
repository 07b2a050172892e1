//! `POST /v1/fleet/sumo-vtypes`: a fleet table (`text/csv`, the columns of
//! `/v1/fleet/predictions` and an optional `weight`) in, one SUMO `<vTypeDistribution>` out,
//! a `<vType>` per row with its weight as its probability (docs/api.md, "Fleets into SUMO").
//!
//! Each vType is the row's acceleration profile under the extended physics on the asked
//! grade, as `/v1/sumo/vtype` writes it, with the gear shifts carried on average: a
//! speed-indexed profile has no room for the time a shift takes (the engine off, the car
//! slowed by its resistance), so every acceleration is multiplied by one factor per row,
//! chosen so that the profile stepped from rest on the flat reaches 100 km/h in the row's
//! predicted `t0_100_s` (`AccelProfile::factor_for_time`). The equilibrium speed, where the
//! acceleration is 0, is unchanged.

use axum::extract::{Request, State};
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use serde::Deserialize;
use std::collections::HashSet;
use utoipa::IntoParams;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::sumo::APPLICATION_XML;
use crate::export::sumo::{is_vtype_id, write_distribution, Member, VType, VTypeOptions};
use crate::http::error::{check_at, invalid, ApiError, FieldError};
use crate::http::extract::{read_body, require_csv, ApiQuery, BodyPolicy};
use crate::http::state::AppState;
use crate::table::{self, not_csv, parse_row, read_header, BadCell, BadCells, FleetRow};
use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{Road, RoadSpec};
use accel_model::energy_model::{electric_vtype, EnergyModel};
use accel_model::fleet::predict;
use accel_model::profile::{accel_profile, AccelProfile, SIM_STEP_S, SPEED_STEP_MPS};
use accel_model::rules;
use accel_model::specs::{default_surface, Physics};

/// Most rows (vTypes) of one distribution.
pub const MAX_TYPES: usize = 1000;

/// The query of `POST /v1/fleet/sumo-vtypes`.
#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct FleetSumoQuery {
    /// The road's constant grade, percent, in [−30, 30] (default 0).
    pub grade_percent: Option<f64>,
    /// The `<vTypeDistribution>`'s id (default `fleet`): 1–64 characters without spaces or
    /// XML markup.
    #[param(pattern = r#"^[^\s<>&"']{1,64}$"#)]
    pub distribution_id: Option<String>,
    /// Krauss's driver imperfection σ in [0, 1], written into every vType (default: SUMO's
    /// own, 0.5; 0 for a driver who always takes the profile's acceleration).
    pub sigma: Option<f64>,
}

/// A fleet table as one SUMO vTypeDistribution.
///
/// One `<vType>` per row of a fleet table (the columns of `/v1/fleet/predictions`; an
/// optional `weight` column, a number > 0, default 1), inside one
/// `<vTypeDistribution id="…">` whose members' `probability` are the weights: a SUMO
/// vehicle of that type draws its vType in proportion. Each vType is the row's acceleration
/// profile under the extended physics on the constant `grade_percent`, as `/v1/sumo/vtype`
/// writes it (Krauss; `speedTable` every 0.5 m/s), with the gear shifts carried on
/// average: every acceleration times one factor per row, chosen so that the profile stepped
/// from rest at 0.1 s on the flat reaches 100 km/h in the row's predicted `t0_100_s` (the
/// factor is in each vType's comment). The row's id is the vType's id (unique, 1–64
/// characters without spaces or markup). At most 1 000 rows.
#[utoipa::path(post, path = "/v1/fleet/sumo-vtypes", tag = "models",
    params(FleetSumoQuery),
    request_body(content = crate::http::responses::FleetCsvIn, content_type = "text/csv",
        example = json!("id,weight,fuel,power_kw,rpm_at_pmax,wheel_drive,transmission,carbody,width_m,height_m,empty_mass_kg,final_drive,gear_ratios,r_dyn_mm\nhatch,3,petrol,74,6000,front,manual,hatchback,1.76,1.51,1225,4.06,[3.55- 1.9- 1.31- 0.97- 0.82],306.7\n")),
    responses(
        (status = 200, description = "An `<additional>` with one `<vTypeDistribution>`, one `<vType>` per row in order",
            content((crate::http::responses::SumoXml = "application/xml"))),
        crate::http::responses::BodyErrors,
    ))]
async fn post_fleet_sumo_vtypes(
    State(state): State<AppState>,
    ApiQuery(query): ApiQuery<FleetSumoQuery>,
    req: Request,
) -> Result<Response, ApiError> {
    require_csv(req.headers())?;
    let grade_percent = check_at(
        "/grade_percent",
        &rules::FLEET_GRADE_PERCENT,
        query.grade_percent.unwrap_or(0.0),
    )?;
    let distribution_id = query.distribution_id.unwrap_or_else(|| "fleet".into());
    if !is_vtype_id(&distribution_id) {
        return Err(invalid(
            "/distribution_id",
            "must be 1–64 characters without spaces or XML markup",
        ));
    }
    let sigma = query
        .sigma
        .map(|s| check_at("/sigma", &rules::SIGMA, s))
        .transpose()?;
    let policy = BodyPolicy {
        limit: state.settings.body_limit,
        timeout: state.settings.body_timeout,
        budget: Some(state.budget.clone()),
    };
    let (body, _held) = read_body(req, policy).await?;
    let max_steps = state.settings.max_steps;
    let xml = tokio::task::spawn_blocking(move || {
        distribution(&body, grade_percent, &distribution_id, sigma, max_steps)
    })
    .await
    .map_err(|e| ApiError::Internal(e.to_string()))??;
    let mut res = xml.into_response();
    let h = res.headers_mut();
    h.insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(APPLICATION_XML),
    );
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    Ok(res)
}

/// A checked row, its weight and its line.
struct Row {
    row: FleetRow,
    weight: f64,
    line: u64,
}

/// Reads and checks every row: the vehicle's cells as `/v1/fleet/predictions` does, the
/// weight, the id as a vType id, unique.
fn rows(body: &Bytes) -> Result<Vec<Row>, ApiError> {
    let mut reader = table::reader(body.clone());
    let (header, cols, _ignored) = read_header(&mut reader, &["weight"])?;
    let cols = std::sync::Arc::new(cols);
    let id_column = header.get(0).unwrap_or("").to_owned();
    let mut bad = BadCells::default();
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    let mut rows = 0;
    for record in reader.records() {
        let record = record.map_err(|e| ApiError::from(vec![not_csv(&e)]))?;
        rows += 1;
        if rows > MAX_TYPES {
            return Err(invalid(
                "",
                &format!("more than {MAX_TYPES} rows: one distribution's limit"),
            ));
        }
        let line = record.position().map_or(0, csv::Position::line);
        let weight = match cols.get(&record, "weight") {
            None => Some(1.0),
            Some(s) => match s.parse::<f64>() {
                Ok(w) if w.is_finite() && w > 0.0 && w <= 1e9 => Some(w),
                _ => {
                    bad.push(BadCell::at(
                        line,
                        "weight",
                        &format!("must be a number in (0, 1e9] (got {s:?})"),
                    ));
                    None
                }
            },
        };
        let id = record.get(0).unwrap_or("");
        if !is_vtype_id(id) {
            bad.push(BadCell::at(
                line,
                &id_column,
                "the id is the vType's: 1–64 characters without spaces or XML markup",
            ));
        } else if !seen.insert(id.to_owned()) {
            bad.push(BadCell::at(
                line,
                &id_column,
                "the id is given twice (each is a vType of the distribution)",
            ));
        }
        match (parse_row(&record, &cols, line, Physics::Extended), weight) {
            (Ok(row), Some(weight)) => out.push(Row { row, weight, line }),
            (Err(errs), _) => errs.into_iter().for_each(|e| bad.push(e)),
            _ => {}
        }
    }
    bad.verdict(rows)?;
    Ok(out)
}

/// The distribution's document.
fn distribution(
    body: &Bytes,
    grade_percent: f64,
    distribution_id: &str,
    sigma: Option<f64>,
    max_steps: usize,
) -> Result<Vec<u8>, ApiError> {
    let rows = rows(body)?;
    let road = |grade_percent: f64| {
        Road::new(RoadSpec {
            friction_coefficient: default_surface(Physics::Extended).friction_coefficient(),
            ..RoadSpec::with_grade(GradeProfile::Constant(grade_percent / 100.0))
        })
        .map_err(|e| ApiError::Internal(e.to_string()))
    };
    let (flat, graded) = (road(0.0)?, road(grade_percent)?);
    let unreachable = |line: u64, reason: String| {
        ApiError::Unreachable(vec![FieldError::at_cell(line, "", &reason)])
    };
    let mut profiles: Vec<(AccelProfile, String, Option<EnergyModel>)> =
        Vec::with_capacity(rows.len());
    for r in &rows {
        let vehicle = r.row.vehicle();
        let on_flat = accel_profile(vehicle, &flat, 0.0, SPEED_STEP_MPS)
            .map_err(|e| unreachable(r.line, e.to_string()))?;
        let profile = if grade_percent == 0.0 {
            on_flat.clone()
        } else {
            accel_profile(vehicle, &graded, grade_percent / 100.0, SPEED_STEP_MPS)
                .map_err(|e| unreachable(r.line, format!("on the {grade_percent} % grade: {e}")))?
        };
        // An electric car: no shifts, its profile stepped for SUMO's energy model.
        if let Some((stepped, energy)) =
            electric_vtype(vehicle, &graded, grade_percent / 100.0, &profile)
        {
            let note = format!(
                "Fleet row {}: published specifications under the extended physics.",
                r.row.id()
            );
            profiles.push((stepped, note, Some(energy)));
            continue;
        }
        // The shifts on average: the factor that gives the predicted 0–100 km/h time.
        let prediction =
            predict(vehicle, &flat, max_steps).map_err(|e| unreachable(r.line, e.to_string()))?;
        let factor = on_flat.shift_factor(prediction.t0_100_s);
        let note = match (factor, prediction.t0_100_s) {
            (Some(k), Some(t)) => format!(
                "Fleet row {}: published specifications under the extended physics; gear shifts carried on average, every acceleration times {k:.6}, so that a run from rest on the flat stepped at {SIM_STEP_S} s reaches 100 km/h in the predicted {t:.4} s.",
                r.row.id()
            ),
            _ => format!(
                "Fleet row {}: published specifications under the extended physics; no shift factor (100 km/h is not reached on the flat).",
                r.row.id()
            ),
        };
        profiles.push((profile.scaled(factor.unwrap_or(1.0)), note, None));
    }
    let members: Vec<Member<'_>> = rows
        .iter()
        .zip(&profiles)
        .map(|(r, (profile, note, energy))| Member {
            id: r.row.id(),
            probability: r.weight,
            vtype: VType {
                grade_percent,
                vehicle_id: Some(r.row.id()),
                vehicle_name: Some("published specifications"),
                friction_coefficient: flat.spec().friction_coefficient,
                altitude_coefficient: flat.spec().altitude_coefficient,
                acceleration_factor: 1.0,
                profile,
                note: Some(note),
                energy: energy.as_ref(),
            },
        })
        .collect();
    let attributes: Vec<(String, String)> = sigma
        .map(|s| ("sigma".into(), format!("{s}")))
        .into_iter()
        .collect();
    let options = VTypeOptions {
        base_id: distribution_id,
        car_follow_model: "Krauss",
        speed_step_mps: SPEED_STEP_MPS,
        attributes: &attributes,
        several: true,
    };
    Ok(write_distribution(&options, distribution_id, &members).into_bytes())
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_fleet_sumo_vtypes))
}
