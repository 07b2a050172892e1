//! The error responses of the OpenAPI document, shared by the endpoints.

use super::error::Problem;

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
