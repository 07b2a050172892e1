//! Any bytes as the NDJSON body of `/v1/batch`: each line an item, whether or not it is one,
//! through the production router; the items the batch answers itself (equilibria, summary
//! views) and the ones it routes alike. Never a 5xx for the batch, never a panic, and every
//! answer line JSON with its item's status below 500, a refused item's body a problem.
#![no_main]

use axum::body::Body;
use axum::http::Request;
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let req = Request::post("/v1/batch")
        .header("content-type", "application/x-ndjson")
        .body(Body::from(data.to_vec()))
        .unwrap();
    common::check(req);
});
