//! What the endpoints share in the OpenAPI document: the error responses, the answers that
//! are not JSON, and the parts of answers that more than one endpoint gives (`DomainFit`, the
//! vehicle a response is about, a trajectory of any model as columns); and the mark of an
//! answer that is streamed.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::error::Problem;
use super::scenario::Resolved;
use accel_model::comparison::fit::DomainErrors;
use accel_model::units::mps_to_kmh;
use accel_model::Kinematics;

/// The error responses of the endpoints that take a scenario in a JSON body.
#[derive(utoipa::IntoResponses)]
#[allow(dead_code)]
pub enum BodyErrors {
    /// The body is not JSON.
    #[response(
        status = 400,
        description = "Malformed JSON",
        content_type = "application/problem+json"
    )]
    Malformed(Problem),
    /// No catalogue vehicle has the id.
    #[response(
        status = 404,
        description = "Unknown vehicle",
        content_type = "application/problem+json"
    )]
    Unknown(Problem),
    /// The body did not arrive within the body timeout (the connection is closed).
    #[response(
        status = 408,
        description = "Body not received in time",
        content_type = "application/problem+json"
    )]
    BodyTimeout(Problem),
    /// The body exceeds the limit.
    #[response(
        status = 413,
        description = "Body too large",
        content_type = "application/problem+json"
    )]
    TooLarge(Problem),
    /// The body is not `application/json`.
    #[response(
        status = 415,
        description = "Not application/json",
        content_type = "application/problem+json"
    )]
    MediaType(Problem),
    /// Wrong types, missing, unknown or out-of-range fields (each by JSON pointer); a speed or
    /// grade out of the vehicle's reach; more steps than the limit.
    #[response(
        status = 422,
        description = "Invalid input, unreachable target, or too many steps",
        content_type = "application/problem+json"
    )]
    Invalid(Problem),
    /// Overloaded or timed out: retry after `Retry-After` seconds.
    #[response(status = 503, description = "Overloaded or timed out", content_type = "application/problem+json",
        headers(("Retry-After" = u32, description = "Seconds to wait before retrying")))]
    Unavailable(Problem),
}

/// The error responses of the endpoints that take a scenario in the query string.
#[derive(utoipa::IntoResponses)]
#[allow(dead_code)]
pub enum QueryErrors {
    /// No catalogue vehicle has the id.
    #[response(
        status = 404,
        description = "Unknown vehicle",
        content_type = "application/problem+json"
    )]
    Unknown(Problem),
    /// Unknown, malformed or out-of-range parameters (each by JSON pointer into the flat
    /// query object); a speed or grade out of reach; more steps than the limit.
    #[response(
        status = 422,
        description = "Invalid input, unreachable target, or too many steps",
        content_type = "application/problem+json"
    )]
    Invalid(Problem),
    /// Overloaded or timed out: retry after `Retry-After` seconds.
    #[response(status = 503, description = "Overloaded or timed out", content_type = "application/problem+json",
        headers(("Retry-After" = u32, description = "Seconds to wait before retrying")))]
    Unavailable(Problem),
}

/// The error every route may give before its handler runs: the request head over the limit
/// (the endpoints that take no input have no other).
#[derive(utoipa::IntoResponses)]
#[allow(dead_code)]
pub enum HeadErrors {
    /// The start line and headers exceed the head limit (`--max-header-bytes`).
    #[response(
        status = 431,
        description = "Request head too large",
        content_type = "application/problem+json"
    )]
    TooLarge(Problem),
}

/// A schema for a body that is not JSON: a string of `media_type`, described.
fn text_schema(
    media_type: &str,
    description: &str,
    binary: bool,
) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
    use utoipa::openapi::schema::{ObjectBuilder, SchemaFormat, Type};
    let mut schema = ObjectBuilder::new()
        .schema_type(Type::String)
        .content_media_type(media_type)
        .description(Some(description));
    if binary {
        schema = schema.format(Some(SchemaFormat::Custom("binary".into())));
    }
    schema.build().into()
}

/// Document-only types, one per body that is not JSON, each with its own schema.
macro_rules! text_bodies {
    ($($(#[$doc:meta])* $name:ident = $media:literal, $binary:literal, $text:literal;)*) => {$(
        $(#[$doc])*
        pub struct $name;

        impl utoipa::PartialSchema for $name {
            fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
                text_schema($media, $text, $binary)
            }
        }

        impl utoipa::ToSchema for $name {}
    )*};
}

text_bodies! {
    /// A trajectory as CSV.
    TrajectoryCsv = "text/csv", false,
        "CSV (RFC 4180): a header row of the JSON answer's column names (`t_s`, `x_m`, `speed_kmh`, `accel_mps2`, the force terms, `grade_percent`, `limit`), then one row per step";
    /// A trajectory as Arrow.
    TrajectoryArrow = "application/vnd.apache.arrow.stream", true,
        "An Apache Arrow IPC stream: the schema (the summary and units as metadata), then one record batch of the JSON answer's columns";
    /// A platoon as Arrow.
    PlatoonArrow = "application/vnd.apache.arrow.stream", true,
        "An Apache Arrow IPC stream: one table in long form, a row per vehicle and step (`vehicle` 0 the leader), the other fields as schema metadata";
    /// A fleet table in.
    FleetCsvIn = "text/csv", false,
        "CSV (RFC 4180) with a header row: the first column an id, then the columns of published specifications the operation names; one vehicle per row";
    /// A fleet table out.
    FleetCsvOut = "text/csv", false,
        "CSV (RFC 4180): a header row, then one row per input row in order: `id,t0_100_s,vmax_kmh`, the time to 60 mph, the distance to 100 km/h, the crossover speed, the 80 % prediction intervals of the 0–100 km/h time and the top speed (`t0_100_s_low`, `t0_100_s_high`, `vmax_kmh_low`, `vmax_kmh_high`; extended physics) and every estimated input";
    /// A fleet table out as Arrow.
    FleetArrow = "application/vnd.apache.arrow.stream", true,
        "An Apache Arrow IPC stream of the CSV answer's columns, one record batch per chunk of rows";
    /// Batch items in.
    BatchNdjsonIn = "application/x-ndjson", false,
        "Newline-delimited JSON: one `BatchItem` object per line (`id`, `method`, `url`, `body`)";
    /// Batch answers out.
    BatchNdjsonOut = "application/x-ndjson", false,
        "Newline-delimited JSON: one `BatchAnswerLine` object per item, in input order (`id`, `status`, `body`: the endpoint's own answer, or its problem+json)";
    /// A SUMO vType.
    SumoXml = "application/xml", false,
        "Eclipse SUMO XML: one `<vType>` with `speedTable`, `maxAccelProfile`, `desAccelProfile`, `accel` and `maxSpeed`, or an `<additional>` holding one `<vType>` per grade";
    /// The dashboard.
    HtmlPage = "text/html", false,
        "The dashboard: one HTML page with its scripts, working offline";
    /// Prometheus metrics.
    PrometheusText = "text/plain", false,
        "Prometheus text exposition format 0.0.4";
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

/// The vehicle a response is about.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VehicleRef {
    /// Catalogue id, if from the catalogue.
    pub id: Option<String>,
    /// Name, if known.
    pub name: Option<String>,
    /// `extended` when the vehicle runs the extended physics (absent: the paper's model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physics: Option<String>,
    /// Every value the service estimated (from published specs, or an extended-physics
    /// default), by input name, with its rule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimated: Option<std::collections::BTreeMap<String, EstimatedValue>>,
}

/// An estimated input.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct EstimatedValue {
    /// The value used.
    pub value: f64,
    /// How it was estimated.
    pub rule: String,
}

impl From<&Resolved> for VehicleRef {
    /// Read from `vehicle_id`, `vehicle_name`, `physics` and `estimated` only: the equilibrium
    /// `Renderer` reuses one while those are equal (a field read here is compared there).
    fn from(r: &Resolved) -> Self {
        Self {
            id: r.vehicle_id.clone(),
            name: r.vehicle_name.clone(),
            physics: (r.physics == accel_model::specs::Physics::Extended)
                .then(|| "extended".to_owned()),
            estimated: (!r.estimated.is_empty()).then(|| {
                r.estimated
                    .iter()
                    .map(|e| {
                        (
                            e.field.to_owned(),
                            EstimatedValue {
                                value: e.value,
                                rule: e.rule.to_owned(),
                            },
                        )
                    })
                    .collect()
            }),
        }
    }
}

/// A model trajectory on a time grid.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct KinematicsColumns {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Distance, m.
    pub x_m: Vec<f64>,
    /// Speed, km/h.
    pub speed_kmh: Vec<f64>,
    /// Acceleration, m/s² (`null` where infinite: Searle's and an out-of-domain
    /// polynomial's at rest).
    pub accel_mps2: Vec<Option<f64>>,
}

impl From<&Kinematics> for KinematicsColumns {
    fn from(k: &Kinematics) -> Self {
        let fin = |v: f64| v.is_finite().then_some(v);
        Self {
            t_s: k.t_s.clone(),
            x_m: k.x_m.clone(),
            speed_kmh: k.speed_mps.iter().map(|&v| mps_to_kmh(v)).collect(),
            accel_mps2: k.accel_mps2.iter().map(|&v| fin(v)).collect(),
        }
    }
}

/// Marks an answer streamed as it is computed (`/v1/batch`): the connection then sends each
/// write at once (TCP_NODELAY, see `server`). With Nagle's algorithm a write shorter than a
/// segment waits for the client's acknowledgement of the one before, which a client may delay
/// (tens of milliseconds); a whole answer written at once loses nothing to it and gains full
/// segments, so the others keep the algorithm.
#[derive(Debug, Clone, Copy)]
pub struct Streamed;
