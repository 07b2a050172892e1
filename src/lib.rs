//! accel-profiles: maximum light-duty vehicle acceleration after Rakha, Snare & Dion (2004).
//!
//! The physics (the Rakha–Lucic vehicle dynamics model, equilibrium speed, the polynomial,
//! dual-regime, linear-decay and Searle models, calibration and comparison, the a(v) profile)
//! is its own crate, [`accel_model`], knowing nothing of HTTP, async or JSON. On top of it:
//!
//! - [`catalogue`]: the 13 vehicles of the paper's Table 1, built into the binary;
//! - [`export`]: the acceleration profile for other tools (SUMO's vType);
//! - [`table`]: the fleet table (its columns, rows, bad cells and answer rows), without HTTP;
//! - [`http`]: the REST API over them; [`server`]: the connections under it (timeouts, caps);
//!   [`config`]: the server's flags.
//!
//! Imports only go down: `main → config → server → http → table → export → catalogue →
//! accel_model`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod catalogue;
pub mod config;
pub mod export;
pub mod http;
pub mod server;
pub mod table;
