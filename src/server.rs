//! The connection layer under the router: accepts TCP connections and serves HTTP/1.1 on
//! each with the bounds a public deployment needs, which `axum::serve` does not expose.
//!
//! - **Header timeout**: the request head (start line and headers) must arrive within
//!   [`ConnectionLimits::header_timeout`], counted from when the server starts waiting for
//!   it: a client that sends half a head and then a line now and then is dropped at the
//!   deadline (hyper's `header_read_timeout`).
//! - **Keep-alive idle timeout**: a connection with no request in flight and no byte read or
//!   written for [`ConnectionLimits::idle_timeout`] is closed (between requests hyper waits
//!   for the next head, so the header timeout bounds that wait too; the shorter one applies).
//! - **Header size**: heads over [`ConnectionLimits::max_header_bytes`] are refused with 431
//!   by hyper (an empty body: hyper answers before any handler runs; the router answers 431
//!   as problem+json for heads between the router's limit and this one, see `http::guard`).
//! - **Connection cap**: at most [`ConnectionLimits::max_connections`] open; one more is
//!   answered with a canned 503 problem+json and closed at once, without reading it, so a
//!   flood costs a write.
//! - **Graceful shutdown**: on the signal, stop accepting, let each connection finish the
//!   request it is on, then return.
//! - **Streamed answers** (marked [`Streamed`]) go out with TCP_NODELAY, each write at once;
//!   other answers, written whole, keep Nagle's algorithm (measured in docs/performance.md).

use std::future::Future;
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use axum::Router;
use hyper::body::Incoming;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::Semaphore;

use crate::http::responses::Streamed;

/// Bounds on connections; every one configurable (see `config`).
#[derive(Debug, Clone)]
pub struct ConnectionLimits {
    /// Time allowed for a request head to arrive.
    pub header_timeout: Duration,
    /// Time a connection may sit with no request in flight and no traffic.
    pub idle_timeout: Duration,
    /// Largest request head hyper reads (start line and headers), bytes; at least 8 KiB.
    pub max_header_bytes: usize,
    /// Connections open at once.
    pub max_connections: usize,
}

/// The answer to a connection over the cap: written once, without reading the request.
fn over_capacity() -> Vec<u8> {
    let body = r#"{"type":"/problems/overloaded","title":"Overloaded","status":503,"detail":"too many open connections; retry after 1 s"}"#;
    format!(
        "HTTP/1.1 503 Service Unavailable\r\ncontent-type: application/problem+json\r\n\
         retry-after: 1\r\nconnection: close\r\ncontent-length: {}\r\n\r\n{body}",
        body.len()
    )
    .into_bytes()
}

/// Serves `app` on `listener` until `shutdown` resolves, then finishes the requests in
/// flight and returns.
///
/// # Errors
/// Never for a client's doing: a failed accept (e.g. out of file descriptors) is logged and
/// retried after a pause.
pub async fn serve(
    listener: TcpListener,
    app: Router,
    limits: ConnectionLimits,
    shutdown: impl Future<Output = ()>,
) -> std::io::Result<()> {
    let max = limits.max_connections.clamp(1, 1 << 20);
    let permits = Arc::new(Semaphore::new(max));
    // Told to every connection at shutdown; each then ends after the request it is on.
    let (stopping, stop) = tokio::sync::watch::channel(false);
    let mut shutdown = std::pin::pin!(shutdown);
    let start = Instant::now();
    let refusal = over_capacity();
    loop {
        let (stream, _peer) = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok(c) => c,
                Err(e) => {
                    tracing::warn!(error = %e, "accept failed");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            () = &mut shutdown => break,
        };
        let Ok(permit) = permits.clone().try_acquire_owned() else {
            metrics::counter!("connections_refused_total").increment(1);
            // Best effort, never waits: a full socket buffer just loses the courtesy.
            let _ = stream.try_write(&refusal);
            drop(stream);
            continue;
        };
        metrics::gauge!("connections_open").increment(1.0);
        let activity = Arc::new(Activity {
            start,
            last_ms: AtomicU64::new(0),
            in_flight: AtomicUsize::new(0),
            nodelay: AtomicBool::new(false),
        });
        activity.touch();
        let io = TokioIo::new(Watched {
            inner: stream,
            activity: activity.clone(),
            nodelay: false,
        });
        let service = TowerToHyperService::new(InFlight {
            inner: app.clone(),
            activity: activity.clone(),
        });
        let mut builder = hyper::server::conn::http1::Builder::new();
        builder
            .timer(TokioTimer::new())
            .header_read_timeout(limits.header_timeout)
            .max_buf_size(limits.max_header_bytes.max(8192))
            .max_header_size(limits.max_header_bytes.max(8192));
        let conn = builder.serve_connection(io, service);
        let idle = limits.idle_timeout;
        let mut stop = stop.clone();
        tokio::spawn(async move {
            let mut conn = std::pin::pin!(conn);
            let mut closing = false;
            loop {
                let deadline = activity.idle_deadline(idle);
                tokio::select! {
                    res = conn.as_mut() => {
                        if let Err(e) = res {
                            tracing::debug!(error = %e, "connection ended with an error");
                        }
                        break;
                    }
                    // Nothing moved for `idle` with no request being computed: an idle
                    // connection, or a client that stopped reading its answer (hyper's own
                    // graceful close would wait for that answer to drain). Dropped.
                    () = tokio::time::sleep_until(deadline.into()) => {
                        if activity.idle_for(idle) {
                            metrics::counter!("connections_idle_closed_total").increment(1);
                            break;
                        }
                    }
                    _ = stop.changed(), if !closing => {
                        conn.as_mut().graceful_shutdown();
                        closing = true;
                    }
                }
            }
            metrics::gauge!("connections_open").decrement(1.0);
            drop(permit);
        });
    }
    drop(listener);
    let _ = stopping.send(true);
    // Every connection has ended when every permit is back.
    let _ = permits
        .acquire_many(u32::try_from(max).unwrap_or(u32::MAX))
        .await;
    Ok(())
}

/// What a connection did last: bytes moved (milliseconds since `start`) and requests open.
struct Activity {
    start: Instant,
    last_ms: AtomicU64,
    in_flight: AtomicUsize,
    /// Whether the answer being written is [`Streamed`] (TCP_NODELAY wanted).
    nodelay: AtomicBool,
}

impl Activity {
    fn touch(&self) {
        let ms = u64::try_from(self.start.elapsed().as_millis()).unwrap_or(u64::MAX);
        self.last_ms.store(ms, Ordering::Relaxed);
    }

    fn last(&self) -> Instant {
        self.start + Duration::from_millis(self.last_ms.load(Ordering::Relaxed))
    }

    fn idle_deadline(&self, idle: Duration) -> Instant {
        self.last() + idle
    }

    /// No request in flight, and nothing moved for `idle`.
    fn idle_for(&self, idle: Duration) -> bool {
        self.in_flight.load(Ordering::Relaxed) == 0 && self.last().elapsed() >= idle
    }
}

/// The socket, noting each read and write in its [`Activity`], and setting TCP_NODELAY as the
/// answer being written wants it.
struct Watched {
    inner: TcpStream,
    activity: Arc<Activity>,
    /// TCP_NODELAY as last set.
    nodelay: bool,
}

impl Watched {
    /// TCP_NODELAY as the activity wants it (a system call only when that changes).
    fn sync_nodelay(&mut self) {
        let wanted = self.activity.nodelay.load(Ordering::Relaxed);
        if wanted != self.nodelay {
            // A socket that refuses keeps its setting: only the timing of writes is at stake.
            if let Err(e) = self.inner.set_nodelay(wanted) {
                tracing::debug!(error = %e, "TCP_NODELAY not changed");
            }
            self.nodelay = wanted;
        }
    }
}

impl AsyncRead for Watched {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<std::io::Result<()>> {
        let before = buf.filled().len();
        let res = Pin::new(&mut self.inner).poll_read(cx, buf);
        if buf.filled().len() > before {
            self.activity.touch();
        }
        res
    }
}

impl AsyncWrite for Watched {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<std::io::Result<usize>> {
        self.sync_nodelay();
        let res = Pin::new(&mut self.inner).poll_write(cx, buf);
        if matches!(res, Poll::Ready(Ok(n)) if n > 0) {
            self.activity.touch();
        }
        res
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[std::io::IoSlice<'_>],
    ) -> Poll<std::io::Result<usize>> {
        self.sync_nodelay();
        let res = Pin::new(&mut self.inner).poll_write_vectored(cx, bufs);
        if matches!(res, Poll::Ready(Ok(n)) if n > 0) {
            self.activity.touch();
        }
        res
    }

    fn is_write_vectored(&self) -> bool {
        self.inner.is_write_vectored()
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.inner).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }
}

/// The router, counting the connection's requests in flight (a long computation sends no
/// byte, and must not count as idle).
#[derive(Clone)]
struct InFlight {
    inner: Router,
    activity: Arc<Activity>,
}

impl tower::Service<hyper::Request<Incoming>> for InFlight {
    type Response = axum::response::Response;
    type Error = std::convert::Infallible;
    type Future = Pin<Box<dyn Future<Output = Result<Self::Response, Self::Error>> + Send>>;

    fn poll_ready(&mut self, cx: &mut Context<'_>) -> Poll<Result<(), Self::Error>> {
        tower::Service::<hyper::Request<Incoming>>::poll_ready(&mut self.inner, cx)
    }

    fn call(&mut self, req: hyper::Request<Incoming>) -> Self::Future {
        let guard = InFlightGuard::new(self.activity.clone());
        let fut = tower::Service::call(&mut self.inner, req.map(axum::body::Body::new));
        Box::pin(async move {
            let res = fut.await;
            // Before hyper writes the answer: HTTP/1.1 writes one answer at a time.
            if let Ok(r) = &res {
                let streamed = r.extensions().get::<Streamed>().is_some();
                guard.0.nodelay.store(streamed, Ordering::Relaxed);
            }
            drop(guard);
            res
        })
    }
}

/// One request in flight; counted down however the request ends (answered or dropped).
struct InFlightGuard(Arc<Activity>);

impl InFlightGuard {
    fn new(activity: Arc<Activity>) -> Self {
        activity.in_flight.fetch_add(1, Ordering::Relaxed);
        Self(activity)
    }
}

impl Drop for InFlightGuard {
    fn drop(&mut self) {
        self.0.in_flight.fetch_sub(1, Ordering::Relaxed);
        self.0.touch();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A connection's TCP_NODELAY follows the answer being written: set for a streamed one,
    /// cleared for the next answer written whole.
    #[tokio::test]
    async fn tcp_nodelay_follows_the_answer_being_written() {
        let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
        let client = TcpStream::connect(listener.local_addr().unwrap());
        let ((server, _), _client) =
            tokio::join!(async { listener.accept().await.unwrap() }, async {
                client.await.unwrap()
            });
        let activity = Arc::new(Activity {
            start: Instant::now(),
            last_ms: AtomicU64::new(0),
            in_flight: AtomicUsize::new(0),
            nodelay: AtomicBool::new(false),
        });
        let mut w = Watched {
            inner: server,
            activity: activity.clone(),
            nodelay: false,
        };
        assert!(!w.inner.nodelay().unwrap());
        for streamed in [true, true, false] {
            activity.nodelay.store(streamed, Ordering::Relaxed);
            let n = std::future::poll_fn(|cx| Pin::new(&mut w).poll_write(cx, b"x")).await;
            assert_eq!(n.unwrap(), 1);
            assert_eq!(w.inner.nodelay().unwrap(), streamed);
        }
    }
}
