//! `GET /v1/vehicles/{id}/sumo-vtype` and `POST /v1/sumo/vtype`: the dynamics model's
//! maximum acceleration against speed as an Eclipse SUMO `<vType>` (`speedTable`,
//! `maxAccelProfile`, `desAccelProfile`, SUMO ≥ 1.23).

use std::collections::BTreeMap;

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::export::sumo::{
    is_attribute_name, is_vtype_id, is_xml_char, write_vtypes, VType, VTypeOptions,
    CAR_FOLLOW_MODELS, RESERVED, RESERVED_ELECTRIC,
};
use crate::http::cache::{cached_request, Hand};
use crate::http::error::{invalid, ApiError, FieldError};
use crate::http::extract::{ApiJson, ApiPath, ApiQuery, NoQuery};
use crate::http::responses::{BodyErrors, QueryErrors};
use crate::http::scenario::physics::PhysicsRequest;
use crate::http::scenario::{
    DriverRequest, GradeRequest, QueryPointers, RoadRequest, ScenarioRequest, VehicleRequest,
};
use crate::http::state::AppState;
use accel_model::dynamics::extended::DrivenAxle;
use accel_model::dynamics::road::Surface;
use accel_model::energy_model::electric_vtype;
use accel_model::profile::{accel_profile, SPEED_STEP_MPS};
use accel_model::specs::Physics;

/// The media type of the answers.
pub const APPLICATION_XML: &str = "application/xml; charset=utf-8";
/// A vType attribute value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(untagged)]
pub enum AttributeValue {
    /// A number.
    Number(f64),
    /// A string.
    Text(String),
}

/// A vehicle, road and driver, and how to write the vType.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({ "vehicle": { "id": "dodge-intrepid-1995" }, "grades_percent": [0, 3], "attributes": { "sigma": 0 } }))]
pub struct SumoRequest {
    /// The vehicle.
    pub vehicle: VehicleRequest,
    /// The road: a constant grade (SUMO's Krauss and IDM add nothing for slope, so a profile
    /// is for the grade it was computed on), friction, rolling coefficients, altitude.
    #[serde(default)]
    pub road: RoadRequest,
    /// The driver: `acceleration_factor` γ scales `desAccelProfile` (a "typical" rather than
    /// maximum driver); smoothing has no meaning for a speed profile and is refused.
    #[serde(default)]
    pub driver: DriverRequest,
    /// Several grades, percent: an `<additional>` file with one vType per grade (ids ending
    /// `_grade{g}`). Not with a `road.grade`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1, max_items = 20)]
    pub grades_percent: Option<Vec<f64>>,
    /// Step of `speedTable`, m/s, in [0.01, 10] (default 0.5: within 0.01 km/h of the model in
    /// a SUMO run); the friction–power crossover and the equilibrium speed are always points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_step_mps: Option<f64>,
    /// The vType id (default: the catalogue id, or `vehicle`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(max_length = 64)]
    pub vtype_id: Option<String>,
    /// `carFollowModel` (default `Krauss`). Krauss and IDM follow the profile exactly;
    /// KraussPS subtracts g·sin θ itself (give it the 0 % profile); EIDM's own terms make it
    /// deviate unless they are switched off.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub car_follow_model: Option<String>,
    /// Other vType attributes (e.g. `sigma`, `length`, `minGap`, `decel`, `speedFactor`,
    /// `color`), at most 50.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attributes: Option<BTreeMap<String, AttributeValue>>,
}

/// The GET form: a catalogue vehicle, the scenario flat in the query string.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct SumoQuery {
    /// One constant grade, percent (default 0).
    pub grade_percent: Option<f64>,
    /// Several grades, percent, comma-separated (`0,3,6`): one vType per grade (not with
    /// `grade_percent`).
    pub grades_percent: Option<String>,
    /// Step of `speedTable`, m/s (default 0.5).
    pub speed_step_mps: Option<f64>,
    /// γ, scaling `desAccelProfile` (default 1).
    pub acceleration_factor: Option<f64>,
    /// Altitude, m.
    pub altitude_m: Option<f64>,
    /// Altitude coefficient `C_h` (not with `altitude_m`).
    pub altitude_coefficient: Option<f64>,
    /// Friction coefficient μ.
    pub friction_coefficient: Option<f64>,
    /// Override: mass, kg.
    pub mass_kg: Option<f64>,
    /// Override: engine power, kW.
    pub power_kw: Option<f64>,
    /// The maker's top-speed limit, km/h, in [10, 500], held by the drive (extended physics).
    pub top_speed_limit_kmh: Option<f64>,
    /// The vType id.
    pub vtype_id: Option<String>,
    /// `carFollowModel` (default Krauss).
    pub car_follow_model: Option<String>,
    /// `paper` (default: the paper's model, bit for bit) or `extended` (docs/model.md §10,
    /// with the defaults of §11).
    #[param(inline)]
    pub physics: Option<Physics>,
    /// The driven wheels, for the extended physics: `front`, `rear` or `all` (default: all
    /// when `tractive_axle_fraction` is 1, else front).
    #[param(inline)]
    pub driven_wheels: Option<DrivenAxle>,
    /// The road surface, for μ (not with `friction_coefficient`): `paper` 0.6, `dry` 1.1,
    /// `wet` 0.6, `snow` 0.2, `ice` 0.1 (default `paper`, or `dry` with the extended physics).
    #[param(inline)]
    pub surface: Option<Surface>,
}

impl SumoQuery {
    /// The query parameter of each field of the request it stands for.
    pub const POINTERS: QueryPointers = QueryPointers(&[
        ("/vehicle/mass_kg", "/mass_kg"),
        ("/vehicle/power_kw", "/power_kw"),
        ("/vehicle/top_speed_limit_kmh", "/top_speed_limit_kmh"),
        ("/vehicle/physics", "/physics"),
        ("/vehicle/driven_wheels", "/driven_wheels"),
        ("/road/surface", "/surface"),
        ("/road/grade", "/grade_percent"),
        ("/road/friction_coefficient", "/friction_coefficient"),
        ("/road/altitude_m", "/altitude_m"),
        ("/road/altitude_coefficient", "/altitude_coefficient"),
        ("/driver/acceleration_factor", "/acceleration_factor"),
        ("/grades_percent", "/grades_percent"),
    ]);
}

/// The XML for a request.
fn vtypes(state: &AppState, req: &SumoRequest) -> Result<Vec<u8>, ApiError> {
    if req.driver.smoothing_alpha.is_some() {
        return Err(invalid(
            "/driver/smoothing_alpha",
            "a speed-dependent profile cannot carry time smoothing; leave it out",
        ));
    }
    let grades: Vec<f64> = match (&req.grades_percent, &req.road.grade) {
        // Any profile but the default flat one is a second grade (a profile of stations or a
        // polynomial beside grades_percent was once answered, unread and so unchecked).
        (Some(_), grade) if *grade != GradeRequest::default() => {
            return Err(invalid("/grades_percent", "give grades_percent or road.grade, not both"))
        }
        (Some(g), _) => {
            if g.is_empty() || g.len() > 20 {
                return Err(invalid("/grades_percent", "needs between 1 and 20 grades"));
            }
            g.clone()
        }
        (None, GradeRequest::Constant { grade_percent }) => vec![*grade_percent],
        (None, _) => {
            return Err(invalid(
                "/road/grade",
                "must be a constant grade: SUMO applies a speed profile on any slope, so a profile is computed per grade (use grades_percent for several)",
            ))
        }
    };
    let model = req
        .car_follow_model
        .clone()
        .unwrap_or_else(|| "Krauss".into());
    if !CAR_FOLLOW_MODELS.contains(&model.as_str()) {
        return Err(invalid(
            "/car_follow_model",
            &format!("must be one of {}", CAR_FOLLOW_MODELS.join(", ")),
        ));
    }
    let attributes = req.attributes.clone().unwrap_or_default();
    if attributes.len() > 50 {
        return Err(invalid("/attributes", "at most 50 attributes"));
    }
    for (name, value) in &attributes {
        let pointer = format!("/attributes/{name}");
        if !is_attribute_name(name) {
            return Err(invalid(
                "/attributes",
                &format!("{name:?} is not an XML attribute name"),
            ));
        }
        if RESERVED.contains(&name.as_str()) {
            return Err(invalid(&pointer, "is set by the service from the model"));
        }
        match value {
            AttributeValue::Number(v) if !v.is_finite() => {
                return Err(invalid(&pointer, "must be finite"))
            }
            AttributeValue::Text(t) if t.chars().count() > 200 => {
                return Err(invalid(&pointer, "at most 200 characters"))
            }
            AttributeValue::Text(t) if !t.chars().all(is_xml_char) => {
                return Err(invalid(
                    &pointer,
                    "must not contain control characters other than tab, line feed and carriage return (XML cannot carry them)",
                ))
            }
            _ => {}
        }
    }
    let step = req.speed_step_mps.unwrap_or(SPEED_STEP_MPS);
    let mut results = Vec::with_capacity(grades.len());
    for (i, &g) in grades.iter().enumerate() {
        let scenario = ScenarioRequest {
            vehicle: req.vehicle.clone(),
            road: RoadRequest {
                grade: GradeRequest::Constant { grade_percent: g },
                ..req.road.clone()
            },
            driver: req.driver.clone(),
            simulation: Default::default(),
        };
        let resolved = scenario
            .resolve(&state.catalogue, state.limits(), "")
            .map_err(|e| {
                if req.grades_percent.is_some() {
                    e.map_pointers(|p| {
                        if p == "/road/grade/grade_percent" {
                            format!("/grades_percent/{i}")
                        } else {
                            p.to_owned()
                        }
                    })
                } else {
                    e
                }
            })?;
        let s = &resolved.scenario;
        let grade_pointer = if req.grades_percent.is_some() {
            format!("/grades_percent/{i}")
        } else {
            "/road/grade".into()
        };
        let profile =
            accel_profile(&s.vehicle, &s.road, g / 100.0, step).map_err(|e| match e.field() {
                "speed_step_mps" => ApiError::from_model_at("", e),
                _ => ApiError::Unreachable(vec![FieldError::new(&grade_pointer, &e.to_string())]),
            })?;
        let (profile, energy) = match electric_vtype(&s.vehicle, &s.road, g / 100.0, &profile) {
            Some((stepped, energy)) => (stepped, Some(energy)),
            None => (profile, None),
        };
        if energy.is_some() {
            if let Some(name) = RESERVED_ELECTRIC
                .iter()
                .find(|n| attributes.contains_key(**n))
            {
                return Err(invalid(
                    &format!("/attributes/{name}"),
                    "is set by the service for an electric car (SUMO's energy model)",
                ));
            }
        }
        results.push((g, resolved, profile, energy));
    }
    let base_id = req
        .vtype_id
        .clone()
        .or_else(|| req.vehicle.id.clone())
        .unwrap_or_else(|| "vehicle".into());
    if !is_vtype_id(&base_id) {
        return Err(invalid(
            "/vtype_id",
            "must be 1–64 characters without spaces or XML markup",
        ));
    }
    let attributes: Vec<(String, String)> = attributes
        .into_iter()
        .map(|(k, v)| {
            let v = match v {
                AttributeValue::Number(n) => format!("{n}"),
                AttributeValue::Text(t) => t,
            };
            (k, v)
        })
        .collect();
    let vtypes: Vec<VType<'_>> = results
        .iter()
        .map(|(g, resolved, profile, energy)| VType {
            grade_percent: *g,
            vehicle_id: resolved.vehicle_id.as_deref(),
            vehicle_name: resolved.vehicle_name.as_deref(),
            friction_coefficient: resolved.scenario.road.spec().friction_coefficient,
            altitude_coefficient: resolved.scenario.road.spec().altitude_coefficient,
            acceleration_factor: resolved.scenario.driver.acceleration_factor(),
            profile,
            note: None,
            energy: energy.as_ref(),
        })
        .collect();
    let options = VTypeOptions {
        base_id: &base_id,
        car_follow_model: &model,
        speed_step_mps: step,
        attributes: &attributes,
        several: req.grades_percent.is_some(),
    };
    Ok(write_vtypes(&options, &vtypes).into_bytes())
}

async fn answer(
    state: &AppState,
    req: SumoRequest,
    headers: &HeaderMap,
) -> Result<Response, ApiError> {
    cached_request(state, "sumo", req, headers, Hand::Pool, |state, req| {
        Ok((vtypes(state, req)?, APPLICATION_XML))
    })
    .await
}

/// A vehicle's acceleration limit as a SUMO vType.
///
/// The vehicle's physical acceleration limit as an Eclipse SUMO vType (SUMO ≥ 1.23):
/// `speedTable` (m/s), `maxAccelProfile` (the dynamics model's maximum acceleration
/// against speed on the given constant grade, m/s², clipped at 0 and ending at the
/// equilibrium speed), `desAccelProfile` (the same times the driver factor γ), `accel` the
/// profile's maximum (SUMO uses the least of `accel` and the profiles), `maxSpeed` the
/// equilibrium speed. With `grades_percent`, an `<additional>` file with one vType per grade.
///
/// **Per grade**: Krauss (the default) and IDM follow the profile exactly and add nothing
/// for the road's slope, so use each vType on roads of its grade. KraussPS subtracts
/// g·sin θ itself (a per-grade profile would count the grade twice: give it the 0 %
/// profile); EIDM's own terms make it deviate unless they are switched off.
///
/// Use: `sumo -n net.net.xml -r routes.rou.xml --additional-files vtype.xml`, with
/// `<vehicle type="…">` in the routes.
#[utoipa::path(post, path = "/v1/sumo/vtype", tag = "models",
    request_body(content = SumoRequest, content_type = "application/json"),
    responses((status = 200, description = "A `<vType>`, or an `<additional>` of several", body = crate::http::responses::SumoXml, content_type = "application/xml",
        headers(("ETag" = String, description = "Entity tag of the body"))), BodyErrors))]
async fn post_vtype(
    _: NoQuery,
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<SumoRequest>,
) -> Result<Response, ApiError> {
    answer(&state, req, &headers).await
}

/// A grade of `grades_percent`: `-?digits(.digits)?` between spaces, as the document's
/// pattern for the parameter says (so that what it calls valid and this reads agree).
fn decimal(text: &str) -> Option<f64> {
    let t = text.trim_matches(' ');
    let digits = t.strip_prefix('-').unwrap_or(t);
    let (whole, frac) = digits.split_once('.').unwrap_or((digits, "1"));
    let all_digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    (all_digits(whole) && all_digits(frac))
        .then(|| t.parse().ok())
        .flatten()
}

/// A catalogue vehicle's acceleration limit as a SUMO vType.
///
/// The answer of `POST /v1/sumo/vtype` for a catalogue vehicle, the scenario flat in the query string
/// (`grade_percent` or `grades_percent=0,3,6`, `speed_step_mps`, `acceleration_factor`, …).
#[utoipa::path(get, path = "/v1/vehicles/{id}/sumo-vtype", tag = "models",
    params(("id" = String, Path, description = "Catalogue vehicle id"), SumoQuery),
    responses((status = 200, description = "A `<vType>`, or an `<additional>` of several", body = crate::http::responses::SumoXml, content_type = "application/xml",
        headers(("ETag" = String, description = "Entity tag of the body"))),
        (status = 304, description = "Not modified"), QueryErrors))]
async fn get_vtype(
    State(state): State<AppState>,
    ApiPath(id): ApiPath<String>,
    ApiQuery(q): ApiQuery<SumoQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let grades = match &q.grades_percent {
        None => None,
        Some(list) => Some(
            list.split(',')
                .enumerate()
                .map(|(i, g)| {
                    decimal(g).ok_or_else(|| {
                        invalid(
                            "/grades_percent",
                            &format!("item {i} ({g:?}) is not a decimal number such as -2.5"),
                        )
                    })
                })
                .collect::<Result<Vec<f64>, ApiError>>()?,
        ),
    };
    if grades.is_some() && q.grade_percent.is_some() {
        return Err(invalid(
            "/grades_percent",
            "give grades_percent or grade_percent, not both",
        ));
    }
    let req = SumoRequest {
        vehicle: VehicleRequest {
            id: Some(id),
            mass_kg: q.mass_kg,
            power_kw: q.power_kw,
            physics: q.physics.map(PhysicsRequest::of),
            driven_wheels: q.driven_wheels,
            top_speed_limit_kmh: q.top_speed_limit_kmh,
            ..VehicleRequest::default()
        },
        road: RoadRequest {
            grade: GradeRequest::Constant {
                grade_percent: q.grade_percent.unwrap_or(0.0),
            },
            friction_coefficient: q.friction_coefficient,
            altitude_m: q.altitude_m,
            altitude_coefficient: q.altitude_coefficient,
            surface: q.surface,
            ..RoadRequest::default()
        },
        driver: DriverRequest {
            acceleration_factor: q.acceleration_factor,
            smoothing_alpha: None,
        },
        grades_percent: grades,
        speed_step_mps: q.speed_step_mps,
        vtype_id: q.vtype_id,
        car_follow_model: q.car_follow_model,
        attributes: None,
    };
    answer(&state, req, &headers)
        .await
        .map_err(|e| SumoQuery::POINTERS.apply(e))
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(post_vtype))
        .routes(routes!(get_vtype))
}
