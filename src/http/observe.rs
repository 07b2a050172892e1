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
    };
    let res = next.run(req).await;
    pending.answered = true;
    pending.record(res.status().as_u16(), "request");
    res
}

/// The request in flight: logged and counted once, when answered or, if never, when dropped.
struct Pending {
    start: Instant,
    method: axum::http::Method,
    route: RouteSlot,
    id: String,
    answered: bool,
}

impl Pending {
    fn record(&self, status: u16, message: &'static str) {
        let latency = self.start.elapsed();
        let route = self.route.0.get().map_or("unmatched", MatchedPath::as_str);
        let (method, id) = (&self.method, &self.id);
        metrics::counter!("http_requests_total", "route" => route.to_owned(), "method" => method.to_string(), "status" => status.to_string()).increment(1);
        if status != 499 {
            metrics::histogram!("http_request_duration_seconds", "route" => route.to_owned())
                .record(latency.as_secs_f64());
        }
        tracing::info!(request_id = %id, method = %method, route = %route, status, latency_us = latency.as_micros() as u64, "{message}");
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if !self.answered {
            self.record(499, "request: the client went away");
        }
    }
}
