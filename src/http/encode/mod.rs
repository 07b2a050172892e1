//! The trajectory's columns, named once: the table [`TRAJECTORY_COLUMNS`] drives the JSON
//! writer ([`json`]), the CSV writer ([`csv`]), the Arrow IPC writer ([`arrow`]) and the CSV
//! example of the OpenAPI document;
//! [`trajectory`] holds the typed document whose schema the JSON body follows.

pub mod arrow;
pub mod csv;
pub mod ipc;
pub mod json;
pub mod trajectory;

#[cfg(test)]
pub(crate) mod testing {
    //! Runs for the writers' tests.

    use crate::catalogue::Catalogue;
    use crate::http::responses::VehicleRef;
    use crate::http::scenario::{
        GradeRequest, Limits, RoadRequest, ScenarioRequest, VehicleRequest,
    };
    use accel_model::dynamics::{simulate, Run};

    /// The run of the catalogue's vehicle `id` on `grade` (the scenario's defaults otherwise)
    /// and the answer's vehicle.
    pub(crate) fn run_of(id: &str, grade: GradeRequest) -> (VehicleRef, Run) {
        let req = ScenarioRequest {
            vehicle: VehicleRequest {
                id: Some(id.into()),
                ..VehicleRequest::default()
            },
            road: RoadRequest {
                grade,
                ..RoadRequest::default()
            },
            ..ScenarioRequest::default()
        };
        let resolved = req
            .resolve(&Catalogue::builtin(), Limits::new(100_000), "")
            .unwrap();
        (
            VehicleRef::from(&resolved),
            simulate(&resolved.scenario).unwrap(),
        )
    }
}

use accel_model::dynamics::{Limit, Trajectory};
use accel_model::units::KMH_PER_MPS;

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

/// Where a column's values come from.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// A column of numbers of the run, and the factor to the column's unit.
    Numbers(for<'a> fn(&'a Trajectory) -> &'a [f64], f64),
    /// The active limit of each step.
    Limits,
}

/// One column of a trajectory answer.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// The name, units in it, as in the JSON body and the CSV header.
    pub name: &'static str,
    /// At most this many decimals in JSON whatever `decimals` asks (times are whole
    /// nanoseconds), if set.
    pub max_decimals: Option<u8>,
    source: Source,
}

impl Column {
    const fn numbers(
        name: &'static str,
        values: for<'a> fn(&'a Trajectory) -> &'a [f64],
        scale: f64,
    ) -> Self {
        Self {
            name,
            max_decimals: None,
            source: Source::Numbers(values, scale),
        }
    }

    /// The run's values of this column.
    pub fn values<'a>(&self, run: &'a Trajectory) -> Values<'a> {
        match self.source {
            Source::Numbers(values, scale) => Values::Numbers {
                values: values(run),
                scale,
            },
            Source::Limits => Values::Limits(&run.limit),
        }
    }
}

/// The columns of a dynamics-model run, in the order of the answer, with the factor from the
/// run's SI values to the column's unit.
pub const TRAJECTORY_COLUMNS: [Column; 10] = [
    Column {
        max_decimals: Some(9),
        ..Column::numbers("t_s", |t| &t.t_s, 1.0)
    },
    Column::numbers("x_m", |t| &t.x_m, 1.0),
    Column::numbers("speed_kmh", |t| &t.speed_mps, KMH_PER_MPS),
    Column::numbers("accel_mps2", |t| &t.accel_mps2, 1.0),
    Column::numbers("grade_percent", |t| &t.grade, 100.0),
    Column::numbers("tractive_force_n", |t| &t.tractive_force_n, 1.0),
    Column::numbers("aero_resistance_n", |t| &t.aero_resistance_n, 1.0),
    Column::numbers("rolling_resistance_n", |t| &t.rolling_resistance_n, 1.0),
    Column::numbers("grade_resistance_n", |t| &t.grade_resistance_n, 1.0),
    Column {
        name: "limit",
        max_decimals: None,
        source: Source::Limits,
    },
];
