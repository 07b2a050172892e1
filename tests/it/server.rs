//! The connection layer (`server::serve`) on a real socket with small limits: the cap answers
//! a connection over it with a 503 problem+json and serves again once one closes; a head that
//! does not arrive in time is dropped at the header timeout; a client that stops reading is
//! dropped at the idle timeout; shutdown lets the request in flight finish.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

use accel_profiles::server::{serve, ConnectionLimits};
use axum::routing::get;
use axum::Router;

fn app() -> Router {
    Router::new()
        .route("/hello", get(|| async { "hello" }))
        .route(
            "/slow",
            get(|| async {
                tokio::time::sleep(Duration::from_millis(400)).await;
                "slow"
            }),
        )
        .route("/big", get(|| async { vec![b'x'; 32 << 20] }))
}

async fn start(
    limits: ConnectionLimits,
) -> (
    SocketAddr,
    tokio::sync::oneshot::Sender<()>,
    tokio::task::JoinHandle<()>,
) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (tx, rx) = tokio::sync::oneshot::channel::<()>();
    let task = tokio::spawn(async move {
        serve(listener, app(), limits, async {
            let _ = rx.await;
        })
        .await
        .unwrap();
    });
    (addr, tx, task)
}

fn limits() -> ConnectionLimits {
    ConnectionLimits {
        header_timeout: Duration::from_millis(300),
        idle_timeout: Duration::from_millis(600),
        max_header_bytes: 8192,
        max_connections: 2,
    }
}

/// Sends `req`, reads to the end (the server closes) or for at most `wait`.
fn exchange(addr: SocketAddr, req: &[u8], wait: Duration) -> (String, Duration) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(wait)).unwrap();
    let t = Instant::now();
    s.write_all(req).unwrap();
    let mut out = Vec::new();
    let _ = s.read_to_end(&mut out);
    (String::from_utf8_lossy(&out).into_owned(), t.elapsed())
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn over_the_cap_a_connection_gets_503_then_is_served_again() {
    let (addr, _stop, _task) = start(ConnectionLimits {
        header_timeout: Duration::from_secs(5),
        ..limits()
    })
    .await;
    tokio::task::spawn_blocking(move || {
        let a = TcpStream::connect(addr).unwrap();
        let b = TcpStream::connect(addr).unwrap();
        std::thread::sleep(Duration::from_millis(100));
        let (third, _) = exchange(
            addr,
            b"GET /hello HTTP/1.1\r\nHost: x\r\n\r\n",
            Duration::from_secs(2),
        );
        assert!(third.starts_with("HTTP/1.1 503 "), "{third}");
        assert!(
            third.contains("content-type: application/problem+json"),
            "{third}"
        );
        let body = third.split("\r\n\r\n").nth(1).unwrap();
        let len: usize = third
            .lines()
            .find_map(|l| l.strip_prefix("content-length: "))
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(body.len(), len, "content-length is the body's");
        let p: serde_json::Value = serde_json::from_str(body).unwrap();
        assert_eq!(p["type"], "/problems/overloaded");
        drop(a);
        std::thread::sleep(Duration::from_millis(100));
        let (again, _) = exchange(
            addr,
            b"GET /hello HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
            Duration::from_secs(2),
        );
        assert!(
            again.starts_with("HTTP/1.1 200 ") && again.ends_with("hello"),
            "{again}"
        );
        drop(b);
    })
    .await
    .unwrap();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_head_that_does_not_arrive_in_time_is_dropped() {
    let (addr, _stop, _task) = start(limits()).await;
    tokio::task::spawn_blocking(move || {
        let (out, took) = exchange(
            addr,
            b"GET /hello HTTP/1.1\r\nHost: x\r\n",
            Duration::from_secs(5),
        );
        // hyper answers 408 or just closes; either way within the timeout, not at 5 s.
        assert!(!out.contains("hello"), "{out}");
        assert!(
            took >= Duration::from_millis(250) && took < Duration::from_millis(1500),
            "{took:?}"
        );
        // An idle keep-alive connection is closed too (the wait for the next head).
        let (out, took) = exchange(
            addr,
            b"GET /hello HTTP/1.1\r\nHost: x\r\n\r\n",
            Duration::from_secs(5),
        );
        assert!(out.ends_with("hello"), "{out}");
        assert!(took < Duration::from_millis(1500), "{took:?}");
        // A whole head in time is served.
        let (out, _) = exchange(
            addr,
            b"GET /hello HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
            Duration::from_secs(2),
        );
        assert!(out.starts_with("HTTP/1.1 200 "), "{out}");
    })
    .await
    .unwrap();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_stops_reading_is_dropped_at_the_idle_timeout() {
    let (addr, _stop, _task) = start(limits()).await;
    tokio::task::spawn_blocking(move || {
        let mut s = TcpStream::connect(addr).unwrap();
        s.write_all(b"GET /big HTTP/1.1\r\nHost: x\r\n\r\n")
            .unwrap();
        std::thread::sleep(Duration::from_millis(1500)); // past the idle timeout, unread
        s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let mut got = 0usize;
        let mut buf = vec![0u8; 1 << 20];
        while let Ok(n) = s.read(&mut buf) {
            if n == 0 {
                break;
            }
            got += n;
        }
        assert!(
            got > 0 && got < 32 << 20,
            "read {got} bytes: the 32 MiB answer was cut"
        );
    })
    .await
    .unwrap();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn shutdown_lets_the_request_in_flight_finish() {
    let (addr, stop, task) = start(ConnectionLimits {
        header_timeout: Duration::from_secs(5),
        ..limits()
    })
    .await;
    let client = tokio::task::spawn_blocking(move || {
        exchange(
            addr,
            b"GET /slow HTTP/1.1\r\nHost: x\r\n\r\n",
            Duration::from_secs(5),
        )
        .0
    });
    tokio::time::sleep(Duration::from_millis(100)).await;
    stop.send(()).unwrap();
    let out = client.await.unwrap();
    assert!(
        out.starts_with("HTTP/1.1 200 ") && out.ends_with("slow"),
        "{out}"
    );
    tokio::time::timeout(Duration::from_secs(3), task)
        .await
        .expect("serve returns once the connection ended")
        .unwrap();
    assert!(TcpStream::connect(addr).is_err(), "no longer listening");
}
