//! The trajectory's columns, named once: the table [`TRAJECTORY_COLUMNS`] drives the JSON
//! writer ([`json`]), the CSV writer ([`csv`]) and the CSV example of the OpenAPI document;
//! [`trajectory`] holds the typed document whose schema the JSON body follows.

pub mod csv;
pub mod json;
pub mod trajectory;

use crate::model::dynamics::{Limit, Trajectory};

/// The values of one column of a run.
#[derive(Debug, Clone, Copy)]
pub enum Values<'a> {
    /// Numbers, each multiplied by `scale` on output (m/s → km/h: 3.6; fraction → %: 100).
    Numbers {
        /// The run's values, SI.
        values: &'a [f64],
        /// The factor to the column's unit.
        scale: f64,
    },
    /// The active limit of the tractive force, by name.
    Limits(&'a [Limit]),
}

/// One column of a trajectory answer.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// The name, units in it, as in the JSON body and the CSV header.
    pub name: &'static str,
    /// At most this many decimals in JSON whatever `decimals` asks (times are whole
    /// nanoseconds), if set.
    pub max_decimals: Option<u8>,
    /// The run's values of this column.
    pub values: for<'a> fn(&'a Trajectory) -> Values<'a>,
}

fn numbers(values: &[f64], scale: f64) -> Values<'_> {
    Values::Numbers { values, scale }
}

/// The columns of a dynamics-model run, in the order of the answer.
pub const TRAJECTORY_COLUMNS: [Column; 10] = [
    Column {
        name: "t_s",
        max_decimals: Some(9),
        values: |t| numbers(&t.t_s, 1.0),
    },
    Column {
        name: "x_m",
        max_decimals: None,
        values: |t| numbers(&t.x_m, 1.0),
    },
    Column {
        name: "speed_kmh",
        max_decimals: None,
        values: |t| numbers(&t.speed_mps, 3.6),
    },
    Column {
        name: "accel_mps2",
        max_decimals: None,
        values: |t| numbers(&t.accel_mps2, 1.0),
    },
    Column {
        name: "grade_percent",
        max_decimals: None,
        values: |t| numbers(&t.grade, 100.0),
    },
    Column {
        name: "tractive_force_n",
        max_decimals: None,
        values: |t| numbers(&t.tractive_force_n, 1.0),
    },
    Column {
        name: "aero_resistance_n",
        max_decimals: None,
        values: |t| numbers(&t.aero_resistance_n, 1.0),
    },
    Column {
        name: "rolling_resistance_n",
        max_decimals: None,
        values: |t| numbers(&t.rolling_resistance_n, 1.0),
    },
    Column {
        name: "grade_resistance_n",
        max_decimals: None,
        values: |t| numbers(&t.grade_resistance_n, 1.0),
    },
    Column {
        name: "limit",
        max_decimals: None,
        values: |t| Values::Limits(&t.limit),
    },
];

/// The name of a limit as the answers write it.
pub fn limit_name(l: Limit) -> &'static str {
    match l {
        Limit::Power => "power",
        Limit::Friction => "friction",
    }
}
