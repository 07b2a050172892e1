//! A run as CSV: a header row of the column names, then one row per step.

use std::fmt::Write as _;

use super::{Values, TRAJECTORY_COLUMNS};
use crate::http::output::round;
use accel_model::dynamics::Trajectory;
use accel_model::vocabulary::Words;

/// The header row, the same names as the JSON columns (no line end).
pub fn header() -> String {
    TRAJECTORY_COLUMNS.map(|c| c.name).join(",")
}

/// The CSV example of the OpenAPI document: the header and a first row.
pub fn example() -> String {
    format!("{}\n0,0,0,3.09,0,6421.75,0,114.4,0,friction\n", header())
}

/// The run as CSV, each number rounded to `d` decimals (none: as computed) and written in
/// its shortest round-trip form.
pub fn to_csv(run: &Trajectory, d: Option<u8>) -> Vec<u8> {
    let columns = TRAJECTORY_COLUMNS.map(|c| c.values(run));
    let mut out = String::with_capacity(64 + run.len() * 120);
    out.push_str(&header());
    out.push('\n');
    for i in 0..run.len() {
        for (j, column) in columns.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            let _ = match *column {
                Values::Numbers { values, scale } => write!(out, "{}", round(values[i] * scale, d)),
                Values::Limits(limits) => write!(out, "{}", limits[i].word()),
            };
        }
        out.push('\n');
    }
    out.into_bytes()
}
