//! What the API tests share: the production router over the built-in catalogue, one request
//! through it, and its reply.
#![allow(dead_code)] // each test module uses some of these

use accel_profiles::catalogue::Catalogue;
use accel_profiles::http::{app, AppState, Settings};
use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use axum::Router;
use http_body_util::BodyExt;
use serde_json::Value;
use tower::ServiceExt;

// The physics tests' helpers, shared (one file).
#[path = "../../../crates/accel-model/tests/physics/support/cars.rs"]
pub mod cars;

pub fn service() -> Router {
    app(AppState::new(
        Catalogue::builtin(),
        Settings {
            body_limit: 64 * 1024,
            ..Settings::default()
        },
    ))
}

/// The built-in catalogue and the development tables' cars of `vehicles/`, loaded once.
pub fn catalogue_with_tables() -> Catalogue {
    static CATALOGUE: std::sync::OnceLock<Catalogue> = std::sync::OnceLock::new();
    CATALOGUE
        .get_or_init(|| {
            accel_profiles::table::catalogue::with_tables(
                Catalogue::builtin(),
                std::path::Path::new("vehicles"),
            )
            .expect("the development tables load")
        })
        .clone()
}

/// The production router over [`catalogue_with_tables`].
pub fn service_with_tables() -> Router {
    app(AppState::new(catalogue_with_tables(), Settings::default()))
}

/// One request through [`service_with_tables`].
pub async fn send_with_tables(req: Request<Body>) -> Reply {
    reply(service_with_tables().oneshot(req).await.unwrap()).await
}

pub struct Reply {
    pub status: StatusCode,
    pub content_type: String,
    pub headers: axum::http::HeaderMap,
    pub body: Vec<u8>,
}

impl Reply {
    pub fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&self.body)))
    }
    pub fn problem(&self, status: u16, type_: &str) -> Value {
        assert_eq!(
            self.status.as_u16(),
            status,
            "{}",
            String::from_utf8_lossy(&self.body)
        );
        assert_eq!(self.content_type, "application/problem+json");
        let p = self.json();
        assert_eq!(p["status"], status);
        assert_eq!(p["type"], format!("/problems/{type_}"));
        assert!(p["title"].is_string() && p["detail"].is_string());
        p
    }

    /// The first row of a CSV answer, by column name.
    pub fn first_row(&self) -> std::collections::HashMap<String, String> {
        let mut rows = csv::Reader::from_reader(self.body.as_slice());
        let header = rows.headers().unwrap().clone();
        let row = rows.records().next().unwrap().unwrap();
        header
            .iter()
            .zip(row.iter())
            .map(|(h, c)| (h.to_owned(), c.to_owned()))
            .collect()
    }
}

pub async fn send(req: Request<Body>) -> Reply {
    reply(service().oneshot(req).await.unwrap()).await
}

async fn reply(res: axum::response::Response) -> Reply {
    let status = res.status();
    let headers = res.headers().clone();
    let content_type = headers
        .get(header::CONTENT_TYPE)
        .map(|v| v.to_str().unwrap().to_owned())
        .unwrap_or_default();
    let body = res.into_body().collect().await.unwrap().to_bytes().to_vec();
    Reply {
        status,
        content_type,
        headers,
        body,
    }
}

pub async fn get(uri: &str) -> Reply {
    send(Request::get(uri).body(Body::empty()).unwrap()).await
}

pub async fn post(uri: &str, body: &Value) -> Reply {
    send(
        Request::post(uri)
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from(body.to_string()))
            .unwrap(),
    )
    .await
}

pub fn pointers(p: &Value) -> Vec<String> {
    p["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap().to_owned())
        .collect()
}

pub fn body_request(uri: &str, content_type: &str, body: String) -> Request<Body> {
    Request::post(uri)
        .header(header::CONTENT_TYPE, content_type)
        .body(Body::from(body))
        .unwrap()
}

/// `n` chunks of `size` spaces, as a body stream with no length.
pub fn futures_chunks(
    n: usize,
    size: usize,
) -> impl futures_core::Stream<Item = Result<bytes::Bytes, std::io::Error>> {
    tokio_stream::iter((0..n).map(move |_| Ok(bytes::Bytes::from(vec![b' '; size]))))
}
