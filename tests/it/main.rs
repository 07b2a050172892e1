//! The service's integration tests, one binary (one link of the crate): each module a
//! subject. The tests that must run alone are binaries of their own: `tests/shutdown.rs`
//! (the real binary's graceful stop) and `tests/metrics.rs` (the process-wide recorder).

mod support;

mod api;
mod batch;
mod catalogue;
mod docs;
mod electric_api;
mod errors;
mod extended_api;
mod fleet_sumo;
mod governed;
mod headers;
mod limits;
mod outputs;
mod rule_table;
mod server;
