//! Observability: one log line and the metrics for each request, and the Prometheus recorder.

use std::sync::{Arc, OnceLock};
use std::time::Instant;

use axum::extract::{MatchedPath, Request};
use axum::middleware::Next;
use axum::response::Response;
use metrics_exporter_prometheus::{Matcher, PrometheusBuilder, PrometheusHandle};

/// The process-wide Prometheus recorder (installed once; every `AppState` shares it).
pub fn metrics_handle() -> PrometheusHandle {
    static HANDLE: OnceLock<PrometheusHandle> = OnceLock::new();
    HANDLE
        .get_or_init(|| {
            let recorder = PrometheusBuilder::new()
                .set_buckets_for_metric(
                    Matcher::Full("http_request_duration_seconds".into()),
                    &[
                        0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                        0.25, 0.5, 1.0, 2.5, 10.0,
                    ],
                )
                .expect("buckets are not empty")
                .build_recorder();
            let handle = recorder.handle();
            // Another recorder may be installed already (e.g. by a test harness): then this
            // handle renders nothing but the service still runs.
            let _ = metrics::set_global_recorder(recorder);
            handle
        })
        .clone()
}

/// Where the router notes the route it matched ([`note_route`]), for [`observe`], which
/// runs outside the router.
#[derive(Clone, Default)]
pub struct RouteSlot(Arc<OnceLock<MatchedPath>>);

/// Inside the router (a route layer): notes the matched route in the request's
/// [`RouteSlot`].
pub async fn note_route(req: Request, next: Next) -> Response {
    if let (Some(slot), Some(path)) = (
        req.extensions().get::<RouteSlot>(),
        req.extensions().get::<MatchedPath>(),
    ) {
        let _ = slot.0.set(path.clone());
    }
    next.run(req).await
}

/// One log line and the metrics for each request: method, matched route, status, latency.
pub async fn observe(mut req: Request, next: Next) -> Response {
    let start = Instant::now();
    let method = req.method().clone();
    let route = RouteSlot::default();
    req.extensions_mut().insert(route.clone());
    let id = req
        .headers()
        .get("x-request-id")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_owned();
    // A request whose client goes away is dropped mid-way; it is still logged (status 499,
    // nginx's "client closed request") and counted.
    let mut pending = Pending {
        start,
        method,
        route,
        id,
        answered: false,
        status: 0,
    };
    let res = next.run(req).await;
    pending.answered = true;
    let status = res.status().as_u16();
    // An answer of known length is logged now; a streamed one when its last byte has gone
    // (or its client went away), with its whole duration and its bytes.
    if let Some(n) = http_body::Body::size_hint(res.body()).exact() {
        pending.record(status, Some(n), "request");
        return res;
    }
    pending.status = status;
    res.map(|body| {
        axum::body::Body::new(Logged {
            inner: body,
            pending: Some(pending),
            bytes: 0,
        })
    })
}

/// A streamed answer's body, counting its bytes; logs the request at its end or its drop.
struct Logged {
    inner: axum::body::Body,
    pending: Option<Pending>,
    bytes: u64,
}

impl http_body::Body for Logged {
    type Data = bytes::Bytes;
    type Error = axum::Error;

    fn poll_frame(
        mut self: std::pin::Pin<&mut Self>,
        cx: &mut std::task::Context<'_>,
    ) -> std::task::Poll<Option<Result<http_body::Frame<Self::Data>, Self::Error>>> {
        let polled = std::pin::Pin::new(&mut self.inner).poll_frame(cx);
        match &polled {
            std::task::Poll::Ready(Some(Ok(frame))) => {
                if let Some(data) = frame.data_ref() {
                    self.bytes += data.len() as u64;
                }
            }
            std::task::Poll::Ready(None) => {
                if let Some(p) = self.pending.take() {
                    p.record(p.status, Some(self.bytes), "request: streamed answer ended");
                }
            }
            std::task::Poll::Ready(Some(Err(_))) => {
                if let Some(p) = self.pending.take() {
                    p.record(
                        p.status,
                        Some(self.bytes),
                        "request: streamed answer failed",
                    );
                }
            }
            std::task::Poll::Pending => {}
        }
        polled
    }

    fn is_end_stream(&self) -> bool {
        self.inner.is_end_stream()
    }

    fn size_hint(&self) -> http_body::SizeHint {
        self.inner.size_hint()
    }
}

impl Drop for Logged {
    fn drop(&mut self) {
        if let Some(p) = self.pending.take() {
            // Its status was sent; the client left before the end (nginx's 499 is only for
            // a request never answered, so the line says so instead).
            p.record(
                p.status,
                Some(self.bytes),
                "request: the client went away during the streamed answer",
            );
        }
    }
}

/// The request in flight: logged and counted once, when answered or, if never, when dropped.
struct Pending {
    start: Instant,
    method: axum::http::Method,
    route: RouteSlot,
    id: String,
    answered: bool,
    /// The status sent, for a streamed answer logged at its end.
    status: u16,
}

impl Pending {
    fn record(&self, status: u16, bytes: Option<u64>, message: &'static str) {
        let latency = self.start.elapsed();
        let route = self.route.0.get().map_or("unmatched", MatchedPath::as_str);
        let (method, id) = (&self.method, &self.id);
        metrics::counter!("http_requests_total", "route" => route.to_owned(), "method" => method.to_string(), "status" => status.to_string()).increment(1);
        if status != 499 {
            metrics::histogram!("http_request_duration_seconds", "route" => route.to_owned())
                .record(latency.as_secs_f64());
        }
        match bytes {
            Some(bytes) => {
                tracing::info!(request_id = %id, method = %method, route = %route, status, latency_us = latency.as_micros() as u64, bytes, "{message}")
            }
            None => {
                tracing::info!(request_id = %id, method = %method, route = %route, status, latency_us = latency.as_micros() as u64, "{message}")
            }
        }
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if !self.answered {
            self.record(499, None, "request: the client went away");
        }
    }
}
