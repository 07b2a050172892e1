//! `POST /v1/batch`: many calls of the other endpoints in one request, in the shape JSON
//! batch APIs use (Microsoft Graph's `$batch`), answered as NDJSON in input order.
//!
//! The body is `{"requests": [item, …]}` (`application/json`, within the body limit) or one
//! item per line (`application/x-ndjson`, streamed: any number of lines up to the item
//! limit). An item is `{"id": "1", "method": "POST", "url": "/v1/equilibrium", "body": {…}}`;
//! its answer line `{"id": "1", "status": 200, "body": {…}}` carries the endpoint's own
//! answer, a failing item its own problem+json: one bad item never spoils the others. Items
//! run through the same router as single requests (same validation, cache and ETags), a few
//! at a time, but for calls of `POST /v1/equilibrium` and of a trajectory's summary view,
//! answered by the endpoint's code without the router (the same bytes); the answer streams
//! with backpressure, so memory stays bounded however many items come, and a client that goes
//! away stops the work (its computations are cancelled).

use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue, Method, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::{Extension, Router};
use bytes::{Bytes, BytesMut};
use futures_util::stream::{self, Stream, StreamExt};
use http_body_util::BodyExt;
use serde::{Deserialize, Serialize};
use tower::ServiceExt;
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use crate::http::calls::direct::Direct;
use crate::http::calls::lines::{ndjson_lines, parse_item, Call};
pub use crate::http::calls::lines::{BatchAnswerLine, BatchItem};
use crate::http::endpoints::equilibrium;
use crate::http::error::{ApiError, FieldError};
use crate::http::extract::{parse_json, NoQuery};
use crate::http::responses::Streamed;
use crate::http::state::AppState;
use accel_model::cancel::Cancel;
use accel_model::dynamics::equilibria;

/// The router items are sent to: every endpoint but this one.
#[derive(Clone)]
pub struct Inner(pub Router);

/// Many calls.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"requests": [
    {"id": "light", "method": "POST", "url": "/v1/equilibrium", "body": {"vehicle": {"id": "geo-metro-1996", "mass_kg": 900}}},
    {"id": "heavy", "method": "POST", "url": "/v1/trajectories?view=summary", "body": {"vehicle": {"id": "geo-metro-1996", "mass_kg": 1400}}}
]}))]
pub struct BatchRequest {
    /// The calls, answered in this order.
    pub requests: Vec<BatchItem>,
}

/// Chunks of items answered at once (each item's computation also waits for the compute
/// permits when it goes to the pool).
const IN_FLIGHT: usize = 8;

/// Most items of a chunk: those already read, up to this many, are answered by one task and
/// sent as one piece (one task and one write per item measured at half the rate).
const CHUNK: usize = 64;
/// Bytes of a batch's answer that wait in memory while its client is still sending (more go
/// to the spool's file).
const SPOOL_MEMORY_BYTES: usize = 1 << 20;

/// A spawned item, aborted when dropped unfinished.
struct AbortOnDrop(tokio::task::JoinHandle<Bytes>);

impl std::future::Future for AbortOnDrop {
    type Output = Bytes;

    fn poll(
        mut self: std::pin::Pin<&mut Self>,
        cx: &mut std::task::Context<'_>,
    ) -> std::task::Poll<Bytes> {
        std::pin::Pin::new(&mut self.0)
            .poll(cx)
            .map(|r| r.unwrap_or_else(|e| problem_line("", &ApiError::Internal(e.to_string()))))
    }
}

impl Drop for AbortOnDrop {
    fn drop(&mut self) {
        self.0.abort();
    }
}

/// The line for an item that never reached an endpoint.
fn problem_line(id: &str, e: &ApiError) -> Bytes {
    let p = e.problem();
    let body = serde_json::to_string(&p).unwrap_or_default();
    line(id, p.status, "application/problem+json", body.as_bytes())
}

/// `{"id":…,"status":…,"body":…}\n`: a JSON body as it is (no parse), any other as a string.
fn line(id: &str, status: u16, content_type: &str, body: &[u8]) -> Bytes {
    let mut out = BytesMut::with_capacity(body.len() + id.len() + 48);
    write_line(&mut out, id, status, content_type, body);
    out.freeze()
}

/// [`line`], written at the end of `out`.
fn write_line(out: &mut BytesMut, id: &str, status: u16, content_type: &str, body: &[u8]) {
    use std::fmt::Write as _;
    out.reserve(body.len() + id.len() + 48);
    out.extend_from_slice(b"{\"id\":");
    // A string serialises without fail.
    let _ = serde_json::to_writer(bytes::BufMut::writer(&mut *out), id);
    let _ = write!(out, ",\"status\":{status},\"body\":");
    if content_type.contains("json") && !body.is_empty() {
        out.extend_from_slice(body);
    } else if body.is_empty() {
        out.extend_from_slice(b"null");
    } else {
        let text = String::from_utf8_lossy(body);
        let _ = serde_json::to_writer(bytes::BufMut::writer(&mut *out), &text);
    }
    out.extend_from_slice(b"}\n");
}

/// An item as read: an NDJSON line, parsed where it is answered, or an item of a JSON body.
enum Read {
    Line(Bytes),
    Item(BatchItem),
}

/// The item's call, or the line that answers a bad method or path.
fn check(n: usize, item: Result<BatchItem, ApiError>, sent: Option<usize>) -> Result<Call, Bytes> {
    let default_id = n.to_string();
    let item = match item {
        Ok(i) => i,
        Err(e) => return Err(problem_line(&default_id, &e)),
    };
    let id = item.id.unwrap_or(default_id);
    let method = match item.method.as_deref().unwrap_or("POST") {
        "POST" => Method::POST,
        "GET" => Method::GET,
        other => {
            return Err(problem_line(
                &id,
                &ApiError::Invalid(vec![FieldError::new(
                    "/method",
                    &format!("must be GET or POST (got {other:?})"),
                )]),
            ))
        }
    };
    if !item.url.starts_with('/') || item.url.starts_with("/v1/batch") {
        return Err(problem_line(
            &id,
            &ApiError::Invalid(vec![FieldError::new(
                "/url",
                "must be a path of this service other than /v1/batch",
            )]),
        ));
    }
    Ok(Call {
        id,
        method,
        url: item.url,
        body: item.body,
        sent,
    })
}

/// One call through the router.
async fn route(router: Router, call: Call) -> Bytes {
    let Call {
        id,
        method,
        url,
        body,
        ..
    } = call;
    // The answers of one-off items are not stored: a batch of 100 000 would push out the
    // answers that are asked for again (an answer already stored is still served).
    let mut req = Request::builder()
        .method(method)
        .uri(url.as_str())
        .header(header::CACHE_CONTROL, "no-store");
    let body = match body {
        Some(v) => {
            req = req.header(header::CONTENT_TYPE, "application/json");
            Body::from(serde_json::to_vec(&v).unwrap_or_default())
        }
        None => Body::empty(),
    };
    let Ok(req) = req.body(body) else {
        return problem_line(
            &id,
            &ApiError::Invalid(vec![FieldError::new(
                "/url",
                "is not a valid path and query",
            )]),
        );
    };
    let res = match router.oneshot(req).await {
        Ok(r) => r,
        Err(e) => match e {},
    };
    let status = res.status().as_u16();
    let ctype = res
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_owned();
    match res.into_body().collect().await {
        Ok(b) => line(&id, status, &ctype, &b.to_bytes()),
        Err(e) => problem_line(&id, &ApiError::Internal(e.to_string())),
    }
}

/// An item of a chunk on its way to its line.
enum Slot {
    /// Its line.
    Line(Bytes),
    /// Its body, computed directly.
    Body(String, (Vec<u8>, &'static str)),
    /// The `n`-th equilibrium of the chunk, to be run side by side with the others.
    Equilibrium(Call, usize),
    /// Through the router.
    Route(Call),
}

/// The lines of a chunk of items, in order. A call of `POST /v1/equilibrium` or of
/// `POST /v1/trajectories?view=summary` is answered here by the endpoint's own code
/// ([`Direct`], under the same checks: the same bytes, a test holds them equal) without the
/// router's request, response and cache key, the chunk's equilibria stepped side by side
/// ([`equilibria`]); a call that fails there, or whose run is long, goes through the router as
/// every other call does (so its error, or its run on the blocking pool, is the endpoint's).
async fn answer_chunk(
    state: AppState,
    router: Router,
    chunk: Vec<(usize, Result<Read, ApiError>)>,
) -> Bytes {
    let limit = state.settings.body_limit;
    // Short runs only, as a single request answers them on its worker: a long one stops at
    // its first check, and the call is routed (to the blocking pool).
    let short = state.with_cancel(Cancel::at_first_check());
    let mut slots = Vec::with_capacity(chunk.len());
    let mut runs = Vec::new();
    for (i, item) in chunk {
        let sent = match &item {
            Ok(Read::Line(text)) => Some(text.len()),
            _ => None,
        };
        let item = item.and_then(|r| match r {
            Read::Line(text) => parse_item(&text),
            Read::Item(item) => Ok(item),
        });
        let call = match check(i + 1, item, sent) {
            Ok(call) => call,
            Err(l) => {
                slots.push(Slot::Line(l));
                continue;
            }
        };
        let slot = match Direct::of(&call, limit) {
            Some(Direct::Equilibrium(req)) => match equilibrium::prepare(&short, &req) {
                Ok(run) => {
                    runs.push(run);
                    Slot::Equilibrium(call, runs.len() - 1)
                }
                Err(_) => Slot::Route(call),
            },
            Some(Direct::Summary(req, speeds, decimals)) => {
                match Direct::summary(&state, &req, &speeds, decimals) {
                    Ok(body) => Slot::Body(call.id, body),
                    Err(_) => Slot::Route(call),
                }
            }
            None => Slot::Route(call),
        };
        slots.push(slot);
    }
    let scenarios: Vec<_> = runs.iter().map(|(r, c)| (&r.scenario, *c)).collect();
    let equilibria = equilibria(&scenarios);
    let mut out = BytesMut::new();
    let mut direct = 0;
    let mut renderer = equilibrium::Renderer::default();
    for slot in slots {
        let (id, (body, ctype)) = match slot {
            Slot::Body(id, body) => (id, body),
            Slot::Equilibrium(call, n) => {
                let body = match (equilibria.get(n), runs.get(n)) {
                    (Some(Ok(e)), Some((resolved, _))) => renderer.render(resolved, e).ok(),
                    _ => None,
                };
                match body {
                    Some(body) => (call.id, body),
                    None => {
                        out.extend_from_slice(&route(router.clone(), call).await);
                        continue;
                    }
                }
            }
            Slot::Route(call) => {
                out.extend_from_slice(&route(router.clone(), call).await);
                continue;
            }
            Slot::Line(l) => {
                out.extend_from_slice(&l);
                continue;
            }
        };
        direct += 1;
        write_line(&mut out, &id, 200, ctype, &body);
    }
    metrics::counter!("batch_items_direct_total").increment(direct);
    out.freeze()
}

/// Many calls of the other endpoints in one request; answered as NDJSON
/// (`application/x-ndjson`), one line per item in input order, `{"id", "status", "body"}`,
/// each body the endpoint's own answer (a problem+json for a failing item). The body is
/// `{"requests": [...]}` as JSON (within the body limit), or one item per line as NDJSON
/// (streamed, up to the item limit, 100 000 by default). Items run through the same router
/// (validation, cache, ETags; a call of `POST /v1/equilibrium` or of a trajectory's summary
/// view by the endpoint's own code directly, the same bytes), in chunks of 64, eight at a
/// time; the answer streams with backpressure.
#[utoipa::path(post, path = "/v1/batch", tag = "models",
    request_body(content(
        (BatchRequest = "application/json"),
        (crate::http::responses::BatchNdjsonIn = "application/x-ndjson", example = json!("{\"id\":\"1\",\"url\":\"/v1/equilibrium\",\"body\":{\"vehicle\":{\"id\":\"geo-metro-1996\"}}}\n"))
    )),
    responses(
        (status = 200, description = "One NDJSON line per item, in order", content_type = "application/x-ndjson", body = crate::http::responses::BatchNdjsonOut),
        crate::http::responses::BodyErrors,
    ))]
async fn post_batch(
    _: NoQuery,
    State(state): State<AppState>,
    Extension(Inner(router)): Extension<Inner>,
    req: Request,
) -> Result<Response, ApiError> {
    let ctype = crate::http::extract::media_type(req.headers());
    let max_items = state.settings.batch_max_items;
    let items: std::pin::Pin<Box<dyn Stream<Item = Result<Read, ApiError>> + Send>> =
        match ctype.as_str() {
            "application/x-ndjson" | "application/jsonl" => {
                // Read the first chunk before answering: a client that sent `Expect:
                // 100-continue` (curl does above 1 MB) gets its 100 now, not after its 1 s
                // wait (measured: 10 000 cached items took 1.15 s, 0.1 s of it work).
                let mut data = req.into_body().into_data_stream();
                let mut first = BytesMut::new();
                match data.next().await {
                    Some(Ok(chunk)) => first.extend_from_slice(&chunk),
                    Some(Err(e)) => {
                        return Err(ApiError::MalformedJson(format!(
                            "the body could not be read: {e}"
                        )))
                    }
                    None => {}
                }
                Box::pin(ndjson_lines(first, data, max_items).map(|l| l.map(Read::Line)))
            }
            "application/json" => {
                let policy = req
                    .extensions()
                    .get::<crate::http::extract::BodyPolicy>()
                    .cloned()
                    .ok_or_else(|| ApiError::Internal("no body policy".into()))?;
                let (bytes, _held) = crate::http::extract::read_body(req, policy).await?;
                let batch: BatchRequest = parse_json(&bytes)?;
                if batch.requests.len() > max_items {
                    return Err(ApiError::Invalid(vec![FieldError::new(
                        "/requests",
                        &format!(
                            "more than {max_items} items: the batch limit (ACCEL_BATCH_MAX_ITEMS)"
                        ),
                    )]));
                }
                Box::pin(stream::iter(
                    batch.requests.into_iter().map(|i| Ok(Read::Item(i))),
                ))
            }
            other => return Err(ApiError::UnsupportedMediaType(other.to_owned())),
        };
    // The answer waits in a spool while the client still sends (a client that sends all
    // before it reads gets every line): in memory held against the budget or, with the budget
    // taken, in the spool's file from the first line; with the file full, in memory against
    // the budget. Its head waits for the body's end: a batch whose answer finds no room
    // before that is refused before its answer starts, never cut off in the middle.
    let held = state.budget.try_take(SPOOL_MEMORY_BYTES);
    let room = crate::http::spool::Room {
        memory: if held.is_some() {
            SPOOL_MEMORY_BYTES
        } else {
            0
        },
        file: state.settings.batch_spool_bytes,
        budget: Some(state.budget.clone()),
        make_file: tempfile::tempfile,
    };
    let held = held.unwrap_or_else(crate::http::budget::Held::none);
    let wait = state.settings.request_timeout / 2;
    let spooled = crate::http::spool::spool(
        move |body_read| {
            let (read, end) = (body_read.clone(), body_read);
            // The items (none once the answer is refused: the body is then read to its end
            // and dropped), then the word that the body is all read.
            let items = items
                .filter(move |_| std::future::ready(!read.refused()))
                .chain(stream::poll_fn(move |_| {
                    end.done();
                    std::task::Poll::Ready(None)
                }));
            items
                .enumerate()
                .ready_chunks(CHUNK)
                .map(move |chunk| {
                    // Each chunk on a task of its own, so that both workers share the
                    // parsing, routing and computing; its items one after the other, their
                    // lines sent as one piece. Aborted if the batch is dropped (the client
                    // went away).
                    AbortOnDrop(tokio::spawn(answer_chunk(
                        state.clone(),
                        router.clone(),
                        chunk,
                    )))
                })
                .buffered(IN_FLIGHT)
        },
        room,
        held,
    );
    // The head waits for the body's end, but not past half the request timeout: a batch whose
    // body takes longer to be read (its items computed) starts its answer then, and from there
    // waits for its client to read.
    use crate::http::spool::Head;
    let mut ready = spooled.ready.clone();
    let verdict = match tokio::time::timeout(wait, ready.wait_for(|h| *h != Head::Waiting)).await {
        Ok(Ok(h)) => *h,
        Ok(Err(_)) => Head::Refuse,
        Err(_) => spooled.start(),
    };
    if verdict != Head::Go {
        return Err(ApiError::SpoolFull);
    }
    let lines = spooled.body;
    metrics::counter!("batch_requests_total").increment(1);
    let mut res = (StatusCode::OK, Body::from_stream(lines)).into_response();
    res.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/x-ndjson"),
    );
    // Many one-off answers: no shared cache keeps them.
    res.headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    res.extensions_mut().insert(Streamed);
    Ok(res)
}

/// The router of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(post_batch))
}
