//! Any bytes as the JSON body of each scenario-taking POST endpoint: parse, resolve, run,
//! encode, through the production router. Never a 5xx, a panic, or an answer that is not
//! JSON (or problem+json for an error).
#![no_main]

use axum::body::Body;
use axum::http::Request;
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

const ROUTES: [&str; 8] = [
    "/v1/trajectories",
    "/v1/equilibrium",
    "/v1/polynomial/calibration",
    "/v1/comparisons",
    "/v1/sumo/vtype",
    "/v1/platoons",
    "/v1/queue-discharge",
    "/v1/calibrations",
];

fuzz_target!(|data: &[u8]| {
    let Some((&which, body)) = data.split_first() else {
        return;
    };
    let route = ROUTES[usize::from(which) % ROUTES.len()];
    let req = Request::post(route)
        .header("content-type", "application/json")
        .body(Body::from(body.to_vec()))
        .unwrap();
    common::check(req);
});
