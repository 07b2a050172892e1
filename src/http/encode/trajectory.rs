//! The trajectory answer as a typed document: the schema of the JSON body, and the summary.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::http::output::round;
use crate::http::responses::VehicleRef;
use accel_model::dynamics::{Limit, StopReason};
use accel_model::dynamics::{Run, Summary};
use accel_model::intervals::Intervals;
use accel_model::units::mps_to_kmh;

/// What the run amounts to.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TrajectorySummary {
    /// Why the run stopped.
    pub stop_reason: StopReason,
    /// Why, for people (e.g. why the vehicle cannot move).
    pub stop_detail: String,
    /// Rows in each column (steps + 1).
    pub rows: usize,
    /// Time of the last row, s.
    pub duration_s: f64,
    /// Distance of the last row, m.
    pub distance_m: f64,
    /// Speed of the last row, km/h.
    pub final_speed_kmh: f64,
    /// Highest speed, km/h.
    pub top_speed_kmh: f64,
    /// Highest acceleration, m/s².
    pub peak_accel_mps2: f64,
    /// Time to 60 km/h, s (linear between steps), if reached.
    pub time_to_60_kmh_s: Option<f64>,
    /// Distance to 60 km/h, m, if reached.
    pub distance_to_60_kmh_m: Option<f64>,
    /// Time to 100 km/h, s, if reached.
    pub time_to_100_kmh_s: Option<f64>,
    /// Distance to 100 km/h, m, if reached.
    pub distance_to_100_kmh_m: Option<f64>,
    /// Speed above which traction is power-limited, km/h (none if friction-limited to 500 km/h).
    pub crossover_speed_kmh: Option<f64>,
    /// Equilibrium speed on the grade where the road's profile ends, km/h (none if the
    /// vehicle cannot climb it).
    pub equilibrium_speed_kmh: Option<f64>,
    /// The 80 % prediction interval of the published 0–100 km/h time, s, its low end: for a
    /// vehicle from published specifications under the extended physics only (the fleet
    /// table's `t0_100_s_low`; docs/model.md §11.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_to_100_kmh_s_low: Option<f64>,
    /// Its high end (`t0_100_s_high`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_to_100_kmh_s_high: Option<f64>,
    /// The 80 % prediction interval of the published top speed, km/h, its low end (the
    /// fleet table's `vmax_kmh_low`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equilibrium_speed_kmh_low: Option<f64>,
    /// Its high end (`vmax_kmh_high`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equilibrium_speed_kmh_high: Option<f64>,
}

impl TrajectorySummary {
    /// With the 80 % intervals of `within` (none: as it is), rounded to `d` decimals.
    pub fn with_intervals(mut self, within: Option<Intervals>, d: Option<u8>) -> Self {
        if let Some(i) = within {
            self.time_to_100_kmh_s_low = i.t0_100_s.map(|(lo, _)| round(lo, d));
            self.time_to_100_kmh_s_high = i.t0_100_s.map(|(_, hi)| round(hi, d));
            self.equilibrium_speed_kmh_low = Some(round(i.vmax_kmh.0, d));
            self.equilibrium_speed_kmh_high = Some(round(i.vmax_kmh.1, d));
        }
        self
    }
}

/// A dynamics-model run: one value per step in each column (row k is the state at
/// `t_s[k]`, with the forces there and the acceleration they give), and a summary.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TrajectoryResponse {
    /// The vehicle.
    pub vehicle: VehicleRef,
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Distance, m.
    pub x_m: Vec<f64>,
    /// Speed, km/h.
    pub speed_kmh: Vec<f64>,
    /// Acceleration applied from this state on, m/s² (smoothed when `smoothing_alpha` is set).
    pub accel_mps2: Vec<f64>,
    /// Grade at this position, percent.
    pub grade_percent: Vec<f64>,
    /// Tractive force `min(power limit, friction limit)`, N (Eq 26).
    pub tractive_force_n: Vec<f64>,
    /// Aerodynamic resistance, N (Eq 29).
    pub aero_resistance_n: Vec<f64>,
    /// Rolling resistance, N (Eq 29).
    pub rolling_resistance_n: Vec<f64>,
    /// Grade resistance, N (Eq 29).
    pub grade_resistance_n: Vec<f64>,
    /// The active limit of the tractive force.
    pub limit: Vec<Limit>,
    /// The summary.
    pub summary: TrajectorySummary,
}

/// Why a run stopped, for people.
pub fn stop_detail(reason: StopReason) -> &'static str {
    match reason {
        StopReason::Time => "the requested time was reached",
        StopReason::Distance => "the requested distance was reached",
        StopReason::Speed => "the requested speed was reached",
        StopReason::Equilibrium => "the equilibrium criterion was met",
        StopReason::CannotMove => {
            "the vehicle is at rest and its tractive force does not exceed the resistance (the grade is beyond its friction or power limit): it cannot move"
        }
    }
}

/// The summary of a run, rounded to `d` decimals.
pub fn summary(run: &Run, d: Option<u8>) -> TrajectorySummary {
    summary_from(&run.summary, d)
}

/// The summary of a run's [`Summary`], rounded to `d` decimals.
pub fn summary_from(sum: &Summary, d: Option<u8>) -> TrajectorySummary {
    TrajectorySummary {
        stop_reason: sum.stop,
        stop_detail: stop_detail(sum.stop).to_owned(),
        rows: sum.rows,
        duration_s: round(sum.duration_s, d),
        distance_m: round(sum.distance_m, d),
        final_speed_kmh: round(mps_to_kmh(sum.final_speed_mps), d),
        top_speed_kmh: round(mps_to_kmh(sum.top_speed_mps), d),
        peak_accel_mps2: round(sum.peak_accel_mps2, d),
        time_to_60_kmh_s: sum.to_60_kmh.map(|p| round(p.0, d)),
        distance_to_60_kmh_m: sum.to_60_kmh.map(|p| round(p.1, d)),
        time_to_100_kmh_s: sum.to_100_kmh.map(|p| round(p.0, d)),
        distance_to_100_kmh_m: sum.to_100_kmh.map(|p| round(p.1, d)),
        crossover_speed_kmh: sum.crossover_speed_mps.map(|v| round(mps_to_kmh(v), d)),
        equilibrium_speed_kmh: sum.equilibrium_speed_mps.map(|v| round(mps_to_kmh(v), d)),
        time_to_100_kmh_s_low: None,
        time_to_100_kmh_s_high: None,
        equilibrium_speed_kmh_low: None,
        equilibrium_speed_kmh_high: None,
    }
}

/// The response for a run as a value, every column rounded to `d` decimals: the document
/// [`super::json::json_body`] writes (a test holds them equal).
pub fn respond(
    vehicle: &VehicleRef,
    run: &Run,
    d: Option<u8>,
    within: Option<Intervals>,
) -> TrajectoryResponse {
    let t = &run.trajectory;
    let col = |c: &[f64], k: f64| c.iter().map(|v| round(v * k, d)).collect::<Vec<f64>>();
    TrajectoryResponse {
        vehicle: vehicle.clone(),
        t_s: col(&t.t_s, 1.0),
        x_m: col(&t.x_m, 1.0),
        speed_kmh: col(&t.speed_mps, 3.6),
        accel_mps2: col(&t.accel_mps2, 1.0),
        grade_percent: col(&t.grade, 100.0),
        tractive_force_n: col(&t.tractive_force_n, 1.0),
        aero_resistance_n: col(&t.aero_resistance_n, 1.0),
        rolling_resistance_n: col(&t.rolling_resistance_n, 1.0),
        grade_resistance_n: col(&t.grade_resistance_n, 1.0),
        limit: t.limit.clone(),
        summary: summary(run, d).with_intervals(within, d),
    }
}
