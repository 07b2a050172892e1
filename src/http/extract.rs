//! Extractors: the JSON body and the query string, every failure a problem naming the
//! field by JSON pointer; unknown fields and parameters are errors.

use std::time::Duration;

use axum::body::Body;
use axum::extract::{FromRequest, FromRequestParts, Request};
use axum::http::{header, request::Parts};
use bytes::{Bytes, BytesMut};
use http_body_util::BodyExt;
use serde::de::DeserializeOwned;

use super::budget::{Held, UNCOUNTED_BYTES};
use super::error::{ApiError, FieldError};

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

/// The request fields that hold arrays: of numbers (or names) in these, of objects in
/// [`OBJECT_ARRAYS`].
const NUMBER_ARRAYS: [&str; 7] = [
    "gear_ratios",
    "parameters",
    "coefficients",
    "t_s",
    "speed_kmh",
    "distance_m",
    "grades_percent",
];

/// The request fields that hold arrays of objects.
const OBJECT_ARRAYS: [&str; 4] = ["stations", "followers", "vehicles", "requests"];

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
            let objects_here = key.is_some_and(|k| OBJECT_ARRAYS.contains(&k));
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
                // RFC 6901 escapes, for the rare key that needs them.
                if k.contains(['~', '/']) {
                    pointer.push_str(&k.replace('~', "~0").replace('/', "~1"));
                } else {
                    pointer.push_str(k);
                }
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
    // The path tracked only when the reading fails (from_value).
    from_value(&value)
}

/// The first array where the document has an object, in `value` read as the member `key`
/// of a document's root object: what [`parse_json`] finds there, its pointer below `/key`.
pub fn misplaced_array_in(value: &serde_json::Value, key: &str) -> Option<FieldError> {
    let mut pointer = format!("/{key}");
    misplaced_array(value, Some(key), &mut pointer)
}

/// `T` read from a parsed document, as [`parse_json`] reads it once its arrays are checked
/// ([`misplaced_array_in`]; `/v1/batch` sends an item that fails here through the router):
/// at once, and only when that fails once more with its path tracked, to name the field in
/// the refusal (the tracking is most of the reading's cost; the reading is deterministic, so
/// a value that fits gives the same `T` either way).
///
/// # Errors
/// [`ApiError::Invalid`] naming the field for data that does not fit `T`.
pub fn from_value<T: DeserializeOwned>(value: &serde_json::Value) -> Result<T, ApiError> {
    T::deserialize(value).or_else(|_| {
        serde_path_to_error::deserialize(value)
            .map_err(|e| ApiError::Invalid(vec![data_error(&e, "")]))
    })
}

/// A JSON body extractor that checks the content type and answers in problem+json.
#[derive(Debug, Clone)]
pub struct ApiJson<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, _state: &S) -> Result<Self, ApiError> {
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
        let policy = req
            .extensions()
            .get::<BodyPolicy>()
            .cloned()
            .unwrap_or(BodyPolicy {
                limit: 0,
                timeout: Duration::from_secs(5),
                budget: None,
            });
        // The body's bytes stay held against the budget while it is parsed.
        let (body, _held) = read_body(req, policy).await?;
        parse_json(&body).map(ApiJson)
    }
}

/// The request's media type without parameters, lower-case (`""` if none).
pub fn media_type(headers: &axum::http::HeaderMap) -> String {
    headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase()
}

/// Refuses (415) a request whose body is not `text/csv`: the fleet endpoints take nothing else.
///
/// # Errors
/// [`ApiError::UnsupportedMediaType`] naming the media type sent.
pub fn require_csv(headers: &axum::http::HeaderMap) -> Result<(), ApiError> {
    let ctype = media_type(headers);
    if ctype == "text/csv" {
        Ok(())
    } else {
        Err(ApiError::UnsupportedMediaType(format!(
            "{ctype} (this endpoint takes text/csv)"
        )))
    }
}

/// How a request body is read: at most `limit` bytes, within `timeout`, its bytes held
/// against the memory budget (set on each request by `app()` from the settings).
#[derive(Debug, Clone)]
pub struct BodyPolicy {
    /// Largest body, bytes.
    pub limit: usize,
    /// Longest the whole body may take to arrive.
    pub timeout: Duration,
    /// The budget the bytes are held against (none: not counted).
    pub budget: Option<std::sync::Arc<crate::http::budget::Budget>>,
}

/// Most bytes read and dropped from an oversized body so that a client which sends all of
/// it before reading (Python's urllib) receives the 413 instead of a reset: at least 16 MiB,
/// and eight times the limit.
fn drain_cap(limit: usize) -> u64 {
    (16 << 20).max(8 * limit as u64)
}

/// Reads the body within the policy; its bytes (from [`UNCOUNTED_BYTES`] on) are held
/// against the memory budget until the [`Held`] is dropped: the whole declared length before
/// the first byte is read, or each piece of a body of unknown length as it comes.
///
/// # Errors
/// 413 when it is over the limit (after draining a bounded amount, like a lingering close:
/// the answer then keeps the connection if the whole body was read, and closes it if not);
/// 408 when it does not arrive in time; 400 when the connection fails mid-body; 503 when its
/// bytes do not fit in the memory budget in time (after the same bounded drain, so that a
/// client sending all before it reads gets the answer).
pub async fn read_body(req: Request, policy: BodyPolicy) -> Result<(Bytes, Held), ApiError> {
    let headers = req.headers();
    let declared = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<u64>().ok());
    // A client that waits for `100 Continue` has sent nothing yet: refuse before it does.
    let expects = headers.contains_key(header::EXPECT);
    let mut body = req.into_body();
    let limit = policy.limit;
    let too_large = |drained: bool| ApiError::PayloadTooLarge {
        limit,
        keep_alive: drained,
    };
    if declared.is_some_and(|n| n > limit as u64) {
        if expects || declared.is_some_and(|n| n > drain_cap(limit)) {
            return Err(too_large(false));
        }
        let drained = tokio::time::timeout(policy.timeout, drain(&mut body, drain_cap(limit)))
            .await
            .unwrap_or(false);
        return Err(too_large(drained));
    }
    let budget = policy.budget.as_deref();
    let mut held = Held::none();
    if let (Some(b), Some(n)) = (budget, declared) {
        // Within the limit, so it fits in a usize.
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        if n >= UNCOUNTED_BYTES {
            match b.take(n).await {
                Ok(h) => held = h,
                Err(e) => {
                    if !expects {
                        let _ = tokio::time::timeout(
                            policy.timeout,
                            drain(&mut body, drain_cap(limit)),
                        )
                        .await;
                    }
                    return Err(e);
                }
            }
        }
    }
    let counted = declared.is_none();
    let read = async {
        let mut buf = BytesMut::with_capacity(declared.map_or(8192, |n| n as usize));
        while let Some(frame) = body.frame().await {
            let frame = frame
                .map_err(|e| ApiError::MalformedJson(format!("the body could not be read: {e}")))?;
            if let Ok(data) = frame.into_data() {
                if buf.len() + data.len() > limit {
                    let drained = drain(&mut body, drain_cap(limit)).await;
                    return Err(too_large(drained));
                }
                // A body of unknown length: each piece past the uncounted bytes as it comes.
                if let (true, Some(b)) = (counted, budget) {
                    let before = buf.len().max(UNCOUNTED_BYTES);
                    let after = (buf.len() + data.len()).max(UNCOUNTED_BYTES);
                    if after > before {
                        match b.take(after - before).await {
                            Ok(h) => held.merge(h),
                            Err(e) => {
                                drain(&mut body, drain_cap(limit)).await;
                                return Err(e);
                            }
                        }
                    }
                }
                buf.extend_from_slice(&data);
            }
        }
        Ok(buf.freeze())
    };
    let bytes = tokio::time::timeout(policy.timeout, read)
        .await
        .map_err(|_| ApiError::BodyTimeout(policy.timeout))??;
    Ok((bytes, held))
}

/// Reads and drops up to `cap` bytes; true if the body ended within them.
async fn drain(body: &mut Body, cap: u64) -> bool {
    let mut seen = 0u64;
    while let Some(frame) = body.frame().await {
        let Ok(frame) = frame else { return false };
        if let Ok(data) = frame.into_data() {
            seen += data.len() as u64;
            if seen > cap {
                return false;
            }
        }
    }
    true
}

/// A query-string extractor that refuses unknown parameters and answers in problem+json.
#[derive(Debug, Clone)]
pub struct ApiQuery<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequestParts<S> for ApiQuery<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, ApiError> {
        parse_query(parts.uri.query().unwrap_or("")).map(ApiQuery)
    }
}

/// The query of an endpoint that takes none: any parameter is refused, named, as
/// [`ApiQuery`] refuses an unknown one.
#[derive(Debug, Clone, Copy)]
pub struct NoQuery;

/// No parameter at all.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Nothing {}

impl<S: Send + Sync> FromRequestParts<S> for NoQuery {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, ApiError> {
        parse_query::<Nothing>(parts.uri.query().unwrap_or("")).map(|_| NoQuery)
    }
}

/// Parses a query string into `T` as [`ApiQuery`] does: unknown parameters refused, every
/// failure a problem with the parameter's pointer.
///
/// # Errors
/// 422 naming the parameter.
pub fn parse_query<T: DeserializeOwned>(q: &str) -> Result<T, ApiError> {
    let de = serde_urlencoded::Deserializer::new(form_urlencoded_parse(q));
    serde_path_to_error::deserialize(de).map_err(|e| {
        let msg = e.inner().to_string();
        let mut pointer = pointer_of(e.path(), "");
        let mut detail = msg.clone();
        let named = |prefix: &str| {
            msg.strip_prefix(prefix)
                .and_then(|r| r.split('`').next())
                .map(str::to_owned)
        };
        if let Some(name) = named("unknown field `") {
            pointer = format!("/{name}");
        } else if let Some(name) = named("duplicate field `") {
            pointer = format!("/{name}");
            detail = "is given twice: give each parameter once".into();
        } else if let Some(rule) = number_rule(&msg) {
            // The standard library's words for a number that does not parse, in the
            // service's: the rule and the value given.
            let name = pointer.trim_start_matches('/');
            let got = form_urlencoded_parse(q)
                .find(|(k, _)| k == name)
                .map(|(_, v)| v.into_owned())
                .unwrap_or_default();
            detail = format!("{rule} (got {got:?})");
        }
        ApiError::Invalid(vec![FieldError { pointer, detail }])
    })
}

/// The rule a query value broke, for the standard library's parse errors of numbers.
fn number_rule(msg: &str) -> Option<&'static str> {
    match msg {
        "invalid digit found in string"
        | "cannot parse integer from empty string"
        | "number too large to fit in target type"
        | "number too small to fit in target type" => Some("must be a whole number, 0 or more"),
        "invalid float literal" => Some("must be a number"),
        _ => None,
    }
}

fn form_urlencoded_parse(q: &str) -> form_urlencoded::Parse<'_> {
    form_urlencoded::parse(q.as_bytes())
}

/// A path-parameter extractor whose refusal is problem+json (axum's own is plain text): a
/// path whose parameter does not decode (`%99` is not UTF-8) names nothing here, 404.
#[derive(Debug, Clone)]
pub struct ApiPath<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned + Send> FromRequestParts<S> for ApiPath<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, ApiError> {
        axum::extract::Path::<T>::from_request_parts(parts, state)
            .await
            .map(|axum::extract::Path(v)| ApiPath(v))
            .map_err(|_| ApiError::NotFound(parts.uri.path().to_owned()))
    }
}
