//! Any bytes as the `text/csv` table of `POST /v1/fleet/predictions`, through the production
//! router: never a 5xx or a panic; an error is problem+json; a table is answered whole.
#![no_main]

use axum::body::Body;
use axum::http::Request;
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Some((&which, body)) = data.split_first() else {
        return;
    };
    let uri = match which % 3 {
        0 => "/v1/fleet/predictions",
        1 => "/v1/fleet/predictions?physics=paper",
        _ => "/v1/fleet/predictions?surface=snow",
    };
    let req = Request::post(uri)
        .header("content-type", "text/csv")
        .body(Body::from(body.to_vec()))
        .unwrap();
    common::check(req);
});
