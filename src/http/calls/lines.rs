//! The items of a batch (`POST /v1/batch`): an NDJSON body read line by line as it streams
//! in, up to the item limit, and each line read as its item. The lines are parsed where they
//! are answered (a chunk's task): the memory of a parsed item is then taken and given back
//! by one thread.

use axum::http::Method;
use bytes::{Bytes, BytesMut};
use futures_util::stream::{self, Stream, StreamExt};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::http::error::{ApiError, FieldError};
use crate::http::extract::{misplaced_array_in, parse_json};

/// One call.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct BatchItem {
    /// Echoed on the answer line (default: the item's position from 1).
    #[serde(default)]
    pub id: Option<String>,
    /// `GET` or `POST` (default `POST`).
    #[serde(default)]
    pub method: Option<String>,
    /// The path, with its query string (`/v1/trajectories/summary?speeds_kmh=100`).
    pub url: String,
    /// The JSON body of a POST: an object, as every endpoint takes.
    #[serde(default, deserialize_with = "object_or_null")]
    #[schema(value_type = Option<std::collections::HashMap<String, Value>>)]
    pub body: Option<serde_json::Value>,
}

/// Longest NDJSON line, bytes.
const MAX_LINE: usize = 1 << 20;

/// The NDJSON lines of a streamed body (trimmed, the empty ones skipped); a line over
/// [`MAX_LINE`] or past the item limit is an error item (and the last).
pub(crate) fn ndjson_lines(
    first: BytesMut,
    body: axum::body::BodyDataStream,
    max_items: usize,
) -> impl Stream<Item = Result<Bytes, ApiError>> + Send {
    struct Lines {
        body: axum::body::BodyDataStream,
        buf: BytesMut,
        done: bool,
        seen: usize,
    }
    let state = Lines {
        body,
        buf: first,
        done: false,
        seen: 0,
    };
    stream::unfold(state, move |mut s| async move {
        loop {
            if s.seen > max_items {
                return None;
            }
            if let Some(pos) = s.buf.iter().position(|&b| b == b'\n') {
                let raw = s.buf.split_to(pos + 1).freeze();
                let text = raw.slice_ref(raw[..pos].trim_ascii());
                if text.is_empty() {
                    continue;
                }
                s.seen += 1;
                if s.seen > max_items {
                    return Some((Err(limit_error(max_items)), s));
                }
                return Some((Ok(text), s));
            }
            if s.buf.len() > MAX_LINE {
                s.seen = max_items + 1; // the rest of an endless line is not read
                let e = ApiError::Invalid(vec![FieldError::new(
                    "",
                    &format!("a line is longer than {MAX_LINE} bytes"),
                )]);
                return Some((Err(e), s));
            }
            if s.done {
                let raw = s.buf.split().freeze();
                let text = raw.slice_ref(raw.trim_ascii());
                if text.is_empty() {
                    return None;
                }
                s.seen += 1;
                return Some((Ok(text), s));
            }
            match s.body.next().await {
                Some(Ok(chunk)) => s.buf.extend_from_slice(&chunk),
                Some(Err(e)) => {
                    s.done = true;
                    s.seen = max_items + 1;
                    return Some((
                        Err(ApiError::MalformedJson(format!(
                            "the body could not be read: {e}"
                        ))),
                        s,
                    ));
                }
                None => s.done = true,
            }
        }
    })
}

/// An NDJSON line's item, as [`parse_json`] reads it, at less cost: a line that is an object
/// is read as the item at once (no tree of the whole line, no path tracking), then its body
/// is checked for arrays where the document has objects, as `parse_json` checks the whole
/// line (the item's other members are strings: only the body can hold an array). A line
/// read that way has no duplicate member and the types of the item, so `parse_json` would
/// read the same item from it; any line it refuses is read by `parse_json`, for the same
/// problem as before.
pub(crate) fn parse_item(text: &[u8]) -> Result<BatchItem, ApiError> {
    // serde reads a struct from an array of its fields too; `parse_json` refuses that.
    if text.first() == Some(&b'{') {
        if let Ok(item) = serde_json::from_slice::<BatchItem>(text) {
            return match item
                .body
                .as_ref()
                .and_then(|b| misplaced_array_in(b, "body"))
            {
                Some(e) => Err(ApiError::Invalid(vec![e])),
                None => Ok(item),
            };
        }
    }
    parse_json(text)
}

fn limit_error(max_items: usize) -> ApiError {
    ApiError::Invalid(vec![FieldError::new(
        "",
        &format!("more than {max_items} items: the batch limit (ACCEL_BATCH_MAX_ITEMS); the rest was not read"),
    )])
}

/// An item's body: a JSON object, or `null` (none). Anything else is refused where it is read,
/// as the document's schema says, not sent on to fail at its endpoint.
fn object_or_null<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Option<serde_json::Value>, D::Error> {
    use serde::Deserialize as _;
    Ok(
        Option::<serde_json::Map<String, serde_json::Value>>::deserialize(d)?
            .map(serde_json::Value::Object),
    )
}

/// One line of a batch's answer (for the document: the lines are written as they come).
#[derive(Serialize, ToSchema)]
#[allow(dead_code)]
pub struct BatchAnswerLine {
    /// The item's `id` (default: its position, from 1).
    pub id: String,
    /// The status the endpoint answered the item with.
    pub status: u16,
    /// The endpoint's answer: its JSON, a problem+json for a failing item, any other body as
    /// a string (CSV, XML), `null` for an empty one.
    pub body: serde_json::Value,
}

/// An item checked: its id, method and path; its body as sent.
pub struct Call {
    /// The item's id.
    pub id: String,
    /// Its method.
    pub method: Method,
    /// Its path and query.
    pub url: String,
    /// Its body.
    pub body: Option<serde_json::Value>,
    /// The length of the item's text, when it came as a line of its own.
    pub sent: Option<usize>,
}
