//! The errors the HTTP layer answers with: every one an `application/problem+json` body
//! (RFC 9457), invalid input naming each field by JSON pointer.

use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::table::BadCell;
use accel_model::ModelError;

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

impl From<BadCell> for FieldError {
    fn from(c: BadCell) -> Self {
        match c.line {
            Some(line) => Self::at_cell(line, &c.column, &c.rule),
            None => Self::new("", &c.rule),
        }
    }
}

impl From<Vec<BadCell>> for ApiError {
    /// A table's bad cells: 422 listing them.
    fn from(cells: Vec<BadCell>) -> Self {
        Self::Invalid(cells.into_iter().map(FieldError::from).collect())
    }
}

impl FieldError {
    /// A field error at `pointer`.
    pub fn new(pointer: &str, detail: &str) -> Self {
        Self {
            pointer: pointer.to_owned(),
            detail: detail.to_owned(),
        }
    }

    /// A bad cell of a CSV table: `/lines/<line>/<column>` (line 1 is the header), and the
    /// rule prefixed with `line <line>, column <column>: `. An empty column names the row.
    pub fn at_cell(line: u64, column: &str, detail: &str) -> Self {
        if column.is_empty() {
            Self {
                pointer: format!("/lines/{line}"),
                detail: format!("line {line}: {detail}"),
            }
        } else {
            Self {
                pointer: format!("/lines/{line}/{column}"),
                detail: format!("line {line}, column {column}: {detail}"),
            }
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
    /// The body is larger than the limit (413); `keep_alive` when all of it was read (else
    /// the connection is closed after the answer).
    #[error("payload too large")]
    PayloadTooLarge {
        /// The limit, bytes.
        limit: usize,
        /// Whether the whole body was read, so that the connection can serve another request.
        keep_alive: bool,
    },
    /// The body did not arrive within the body timeout (408; the connection is closed).
    #[error("body timeout")]
    BodyTimeout(std::time::Duration),
    /// The request head is larger than the limit (431).
    #[error("headers too large")]
    HeadersTooLarge(usize),
    /// The body is not `application/json` (415).
    #[error("unsupported media type")]
    UnsupportedMediaType(String),
    /// The request took longer than the timeout (503).
    #[error("timeout")]
    Timeout,
    /// Too many requests in flight (503, with `Retry-After`).
    #[error("overloaded")]
    Overloaded,
    /// The bytes a request would hold do not fit in the memory budget now (503, with
    /// `Retry-After`).
    #[error("memory budget: {bytes} bytes do not fit in {budget} now")]
    MemoryBusy {
        /// The bytes asked for.
        bytes: usize,
        /// The whole budget.
        budget: usize,
    },
    /// A batch's answer found no room (the spool's file full or failing, the memory budget
    /// in use) while its client was still sending: refused before the answer starts (503,
    /// `memory-busy`, with `Retry-After`).
    #[error("the batch's answer has no room")]
    SpoolFull,
    /// The client went away before the answer was ready and the computation stopped (499,
    /// nginx's "client closed request": logged, never received).
    #[error("cancelled")]
    Cancelled,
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
            ModelError::Cancelled => Self::Cancelled,
        }
    }
}

/// 422 for one field breaking one rule.
pub fn invalid(pointer: &str, rule: &str) -> ApiError {
    ApiError::Invalid(vec![FieldError::new(pointer, rule)])
}

/// `v` when the rule table's `bound` holds it.
///
/// # Errors
/// 422 naming `pointer`, with the bound's interval and the value.
pub fn check_at(pointer: &str, bound: &accel_model::rules::Bound, v: f64) -> Result<f64, ApiError> {
    bound.check(v).map_err(|e| match e {
        ModelError::Invalid { rule, .. } => invalid(pointer, &rule),
        other => ApiError::from(other),
    })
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
            Self::PayloadTooLarge { limit, .. } => (
                413,
                "payload-too-large",
                "Payload too large",
                format!("the body exceeds the limit of {limit} bytes"),
                vec![],
            ),
            Self::BodyTimeout(t) => (
                408,
                "body-timeout",
                "Request timeout",
                format!("the body did not arrive within {} ms", t.as_millis()),
                vec![],
            ),
            Self::HeadersTooLarge(limit) => (
                431,
                "headers-too-large",
                "Request header fields too large",
                format!("the request's headers exceed the limit of {limit} bytes"),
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
            Self::MemoryBusy { bytes, budget } => (
                503,
                "memory-busy",
                "Memory budget in use",
                format!("the {bytes} bytes this request holds do not fit in the memory budget ({budget} bytes, --memory-budget-bytes) while other requests hold it; retry after the delay given"),
                vec![],
            ),
            Self::SpoolFull => (
                503,
                "memory-busy",
                "Memory budget in use",
                "the batch's answer found no room while its body was still coming: the spool's file (in TMPDIR) is full or at --batch-spool-bytes, and the memory budget is in use; retry after the delay given, or send the batch in parts".into(),
                vec![],
            ),
            Self::Cancelled => (
                499,
                "cancelled",
                "Client closed request",
                "the client went away before the answer was ready".into(),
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
        if matches!(
            self,
            Self::Overloaded | Self::Timeout | Self::MemoryBusy { .. } | Self::SpoolFull
        ) {
            res.headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
        }
        if matches!(
            self,
            Self::BodyTimeout(_)
                | Self::HeadersTooLarge(_)
                | Self::PayloadTooLarge {
                    keep_alive: false,
                    ..
                }
        ) {
            res.headers_mut()
                .insert(header::CONNECTION, HeaderValue::from_static("close"));
        }
        res
    }
}
