//! Every error response is `application/problem+json` (RFC 9457).

use axum::extract::{FromRequest, FromRequestParts, Request};
use axum::http::{header, request::Parts, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::model::ModelError;

/// The media type of every error body.
pub const PROBLEM_JSON: &str = "application/problem+json";

/// One offending field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct FieldError {
    /// JSON pointer (RFC 6901) to the field in the request body, or to the parameter in the
    /// flat object of the query string (`/mass_kg`).
    #[schema(example = "/vehicle/mass_kg")]
    pub pointer: String,
    /// The rule it breaks.
    #[schema(example = "must be a finite number in [10, 100000] (got -5)")]
    pub detail: String,
}

impl FieldError {
    /// A field error at `pointer`.
    pub fn new(pointer: &str, detail: &str) -> Self {
        Self {
            pointer: pointer.to_owned(),
            detail: detail.to_owned(),
        }
    }

    /// A model error, its field path put below `base`.
    pub fn from_model(base: &str, e: &ModelError) -> Self {
        let field = e.field();
        let pointer = if field.is_empty() {
            base.to_owned()
        } else {
            format!("{base}/{field}")
        };
        let detail = match e {
            ModelError::Invalid { rule, .. } => rule.clone(),
            ModelError::Unreachable { reason, .. } => reason.clone(),
            other => other.to_string(),
        };
        Self { pointer, detail }
    }
}

/// A problem details body (RFC 9457).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "type": "/problems/invalid-input", "title": "Invalid input", "status": 422,
    "detail": "1 field is invalid",
    "errors": [{ "pointer": "/vehicle/mass_kg", "detail": "must be a finite number in [10, 100000] (got -5)" }]
}))]
pub struct Problem {
    /// A URI reference naming the problem type (`/problems/invalid-input`, …).
    #[serde(rename = "type")]
    pub type_: String,
    /// Short summary of the problem type.
    pub title: String,
    /// The HTTP status code.
    pub status: u16,
    /// What went wrong in this request.
    pub detail: String,
    /// The offending fields, for invalid input.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub errors: Vec<FieldError>,
}

/// Everything the HTTP layer answers with an error.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum ApiError {
    /// The body is not JSON at all (400).
    #[error("malformed JSON: {0}")]
    MalformedJson(String),
    /// Fields with wrong types, missing, unknown or out of range (422).
    #[error("invalid input")]
    Invalid(Vec<FieldError>),
    /// No catalogue vehicle has this id (404).
    #[error("unknown vehicle {0}")]
    UnknownVehicle(String),
    /// The scenario asks for something the vehicle cannot do (422).
    #[error("unreachable")]
    Unreachable(Vec<FieldError>),
    /// The run would exceed the step limit (422), with the field that sets the step count.
    #[error("{detail}")]
    TooManySteps {
        /// What was asked and the limit.
        detail: String,
        /// JSON pointer to the field that sets the step count.
        pointer: String,
    },
    /// No such route (404).
    #[error("not found")]
    NotFound(String),
    /// The route does not take this method (405).
    #[error("method not allowed")]
    MethodNotAllowed,
    /// The body is larger than the limit (413).
    #[error("payload too large")]
    PayloadTooLarge(usize),
    /// The body is not `application/json` (415).
    #[error("unsupported media type")]
    UnsupportedMediaType(String),
    /// The request took longer than the timeout (503).
    #[error("timeout")]
    Timeout,
    /// Too many requests in flight (503, with `Retry-After`).
    #[error("overloaded")]
    Overloaded,
    /// A fault of the service; the cause is logged, never shown (500).
    #[error("internal: {0}")]
    Internal(String),
}

impl From<ModelError> for ApiError {
    fn from(e: ModelError) -> Self {
        match &e {
            ModelError::Invalid { .. } => Self::Invalid(vec![FieldError::from_model("", &e)]),
            ModelError::Unreachable { .. } => {
                Self::Unreachable(vec![FieldError::from_model("", &e)])
            }
            ModelError::StepLimit { .. } => Self::TooManySteps {
                detail: e.to_string(),
                pointer: "/simulation".into(),
            },
        }
    }
}

impl ApiError {
    /// The same error with every field pointer passed through `f`.
    #[must_use]
    pub fn map_pointers(self, f: impl Fn(&str) -> String) -> Self {
        let fix = |errors: Vec<FieldError>| {
            errors
                .into_iter()
                .map(|e| FieldError {
                    pointer: f(&e.pointer),
                    detail: e.detail,
                })
                .collect()
        };
        match self {
            Self::Invalid(e) => Self::Invalid(fix(e)),
            Self::Unreachable(e) => Self::Unreachable(fix(e)),
            Self::TooManySteps { detail, pointer } => Self::TooManySteps {
                detail,
                pointer: f(&pointer),
            },
            other => other,
        }
    }

    /// The model error with its field put below `base` (a JSON pointer prefix).
    pub fn from_model_at(base: &str, e: ModelError) -> Self {
        match e {
            ModelError::Invalid { .. } => Self::Invalid(vec![FieldError::from_model(base, &e)]),
            ModelError::Unreachable { .. } => {
                Self::Unreachable(vec![FieldError::from_model(base, &e)])
            }
            other => Self::from(other),
        }
    }

    /// The problem body and status.
    pub fn problem(&self) -> Problem {
        let (status, slug, title, detail, errors) = match self {
            Self::MalformedJson(d) => (400, "malformed-json", "Malformed JSON", d.clone(), vec![]),
            Self::Invalid(errors) => (
                422,
                "invalid-input",
                "Invalid input",
                match errors.len() {
                    1 => format!("{}: {}", errors[0].pointer, errors[0].detail),
                    n => format!("{n} fields are invalid"),
                },
                errors.clone(),
            ),
            Self::UnknownVehicle(id) => (
                404,
                "unknown-vehicle",
                "Unknown vehicle",
                format!("no catalogue vehicle has the id {id:?}; GET /v1/vehicles lists them"),
                vec![],
            ),
            Self::Unreachable(errors) => (
                422,
                "unreachable",
                "Not reachable by this vehicle",
                errors.first().map(|e| e.detail.clone()).unwrap_or_default(),
                errors.clone(),
            ),
            Self::TooManySteps { detail, pointer } => (
                422,
                "too-many-steps",
                "Too many steps",
                format!("{detail}; raise dt_s or ask for a shorter run"),
                vec![FieldError::new(pointer, detail)],
            ),
            Self::NotFound(path) => (
                404,
                "not-found",
                "Not found",
                format!("no route {path}; GET /openapi.json lists them"),
                vec![],
            ),
            Self::MethodNotAllowed => (
                405,
                "method-not-allowed",
                "Method not allowed",
                "this route does not take that method".into(),
                vec![],
            ),
            Self::PayloadTooLarge(limit) => (
                413,
                "payload-too-large",
                "Payload too large",
                format!("the body exceeds the limit of {limit} bytes"),
                vec![],
            ),
            Self::UnsupportedMediaType(got) => (
                415,
                "unsupported-media-type",
                "Unsupported media type",
                format!("the body must be application/json (got {got:?})"),
                vec![],
            ),
            Self::Timeout => (
                503,
                "timeout",
                "Timeout",
                "the request took longer than the server's timeout".into(),
                vec![],
            ),
            Self::Overloaded => (
                503,
                "overloaded",
                "Overloaded",
                "too many requests in flight; retry after the delay given".into(),
                vec![],
            ),
            Self::Internal(_) => (
                500,
                "internal",
                "Internal error",
                "the service failed; the request id names it in the logs".into(),
                vec![],
            ),
        };
        Problem {
            type_: format!("/problems/{slug}"),
            title: title.into(),
            status,
            detail,
            errors,
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        if let Self::Internal(cause) = &self {
            tracing::error!(%cause, "internal error");
        }
        let problem = self.problem();
        let status =
            StatusCode::from_u16(problem.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
        let body = serde_json::to_vec(&problem).unwrap_or_default();
        let mut res = (
            status,
            [(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON))],
            body,
        )
            .into_response();
        if matches!(self, Self::Overloaded | Self::Timeout) {
            res.headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
        }
        res
    }
}

/// Turns a serde error with its path into a field error at a JSON pointer below `base`.
fn pointer_of(path: &serde_path_to_error::Path, base: &str) -> String {
    use serde_path_to_error::Segment;
    let mut p = base.to_owned();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => p.push_str(&format!("/{index}")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                p.push('/');
                p.push_str(&key.replace('~', "~0").replace('/', "~1"));
            }
            Segment::Unknown => {}
        }
    }
    p
}

/// A serde message, with the unknown field named in the pointer.
fn data_error(e: &serde_path_to_error::Error<serde_json::Error>, base: &str) -> FieldError {
    let msg = e.inner().to_string();
    let msg = msg.split(" at line ").next().unwrap_or(&msg).to_owned();
    let mut pointer = pointer_of(e.path(), base);
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        if let Some(name) = rest.split('`').next() {
            if !pointer.ends_with(&format!("/{name}")) {
                pointer.push('/');
                pointer.push_str(name);
            }
        }
    }
    FieldError {
        pointer,
        detail: msg,
    }
}

/// The request fields that hold arrays: of numbers in these, of objects in `stations`.
const NUMBER_ARRAYS: [&str; 5] = [
    "coefficients",
    "t_s",
    "speed_kmh",
    "distance_m",
    "grades_percent",
];

/// serde lets a struct be written as a JSON array of its fields in order (`"driver": [1,
/// null]`); the API's objects are objects. Finds the first array where the document has an
/// object.
fn misplaced_array(
    v: &serde_json::Value,
    key: Option<&str>,
    pointer: &mut String,
) -> Option<FieldError> {
    use serde_json::Value;
    match v {
        Value::Array(items) => {
            let objects_here = key == Some("stations");
            if !objects_here && !key.is_some_and(|k| NUMBER_ARRAYS.contains(&k)) {
                return Some(FieldError::new(
                    pointer,
                    "must be a JSON object, not an array",
                ));
            }
            for (i, item) in items.iter().enumerate() {
                let len = pointer.len();
                pointer.push_str(&format!("/{i}"));
                let found = match item {
                    Value::Array(_) if objects_here => Some(FieldError::new(
                        pointer,
                        "must be a JSON object, not an array",
                    )),
                    Value::Object(_) | Value::Array(_) => misplaced_array(item, None, pointer),
                    _ => None,
                };
                pointer.truncate(len);
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        Value::Object(map) => {
            for (k, item) in map {
                let len = pointer.len();
                pointer.push('/');
                pointer.push_str(&k.replace('~', "~0").replace('/', "~1"));
                let found = misplaced_array(item, Some(k), pointer);
                pointer.truncate(len);
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        _ => None,
    }
}

/// Parses a JSON body into `T`, every failure a problem with the field's pointer.
///
/// # Errors
/// 400 for a body that is not JSON; 422 for wrong types, missing and unknown fields, and
/// arrays where the document has objects.
pub fn parse_json<T: DeserializeOwned>(body: &[u8]) -> Result<T, ApiError> {
    let value: serde_json::Value =
        serde_json::from_slice(body).map_err(|e| ApiError::MalformedJson(e.to_string()))?;
    if let Some(e) = misplaced_array(&value, None, &mut String::new()) {
        return Err(ApiError::Invalid(vec![e]));
    }
    serde_path_to_error::deserialize(value).map_err(|e| ApiError::Invalid(vec![data_error(&e, "")]))
}

/// A JSON body extractor that checks the content type and answers in problem+json.
#[derive(Debug, Clone)]
pub struct ApiJson<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, ApiError> {
        let ct = req
            .headers()
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_owned();
        let essence = ct
            .split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase();
        if essence != "application/json"
            && !(essence.starts_with("application/") && essence.ends_with("+json"))
        {
            return Err(ApiError::UnsupportedMediaType(ct));
        }
        let limit = req.extensions().get::<BodyLimit>().map_or(0, |l| l.0);
        let body = Bytes::from_request(req, state).await.map_err(|e| {
            if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
                ApiError::PayloadTooLarge(limit)
            } else {
                ApiError::MalformedJson(e.body_text())
            }
        })?;
        parse_json(&body).map(ApiJson)
    }
}

/// The configured body limit, put in each request's extensions for the error message.
#[derive(Debug, Clone, Copy)]
pub struct BodyLimit(pub usize);

/// A query-string extractor that refuses unknown parameters and answers in problem+json.
#[derive(Debug, Clone)]
pub struct ApiQuery<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequestParts<S> for ApiQuery<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, ApiError> {
        let q = parts.uri.query().unwrap_or("");
        let de = serde_urlencoded::Deserializer::new(form_urlencoded_parse(q));
        serde_path_to_error::deserialize(de)
            .map(ApiQuery)
            .map_err(|e| {
                let msg = e.inner().to_string();
                let mut pointer = pointer_of(e.path(), "");
                if let Some(name) = msg
                    .strip_prefix("unknown field `")
                    .and_then(|r| r.split('`').next())
                {
                    pointer = format!("/{name}");
                }
                ApiError::Invalid(vec![FieldError {
                    pointer,
                    detail: msg,
                }])
            })
    }
}

fn form_urlencoded_parse(q: &str) -> form_urlencoded::Parse<'_> {
    form_urlencoded::parse(q.as_bytes())
}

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
