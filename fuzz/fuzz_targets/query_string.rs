//! Any bytes as the query string of the GET endpoints (percent-encoded as a client would
//! send them), through the production router: never a 5xx or a panic.
#![no_main]

use axum::body::Body;
use axum::http::Request;
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Some((&which, query)) = data.split_first() else {
        return;
    };
    // Bytes a URI may hold as they are; every other byte percent-encoded.
    let mut q = String::with_capacity(query.len());
    for &b in query {
        if b.is_ascii_alphanumeric() || b"=&,.-_~%+".contains(&b) {
            q.push(char::from(b));
        } else {
            q.push_str(&format!("%{b:02X}"));
        }
    }
    let path = match which % 3 {
        0 => "/v1/vehicles/geo-metro-1996/trajectory",
        1 => "/v1/vehicles/dodge-intrepid-1995/sumo-vtype",
        _ => "/v1/vehicles",
    };
    let Ok(req) = Request::get(format!("{path}?{q}")).body(Body::empty()) else {
        return;
    };
    common::check(req);
});
