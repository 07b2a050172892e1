//! A run's summary, kept step by step: the one summary of every run, with its columns
//! (`WithColumns`) or without them (the equilibrium's `t_f`, a summary view, a fleet row:
//! the same run at none of the columns' memory).

use super::forces::{Forces, Limit};
use super::run::{step_time, Record, StopReason, Summary, Trajectory};
use crate::units::kmh_to_mps;

/// The running summary of a run: row count, the last row, the highest speed and
/// acceleration, where given speeds were first reached, the first turn from the friction
/// limit to the engine's. Its first times at each speed are those of
/// [`Trajectory::first_reaching`] on the same rows (a test holds them equal).
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    rows: usize,
    /// The step, s: a row's time is worked out from its index only where it is needed.
    dt: f64,
    /// The last row: its index, distance and speed.
    last: (usize, f64, f64),
    top: f64,
    peak: f64,
    /// Whether the turn from the friction limit to the engine's is wanted.
    track_limits: bool,
    previous_limit: Option<Limit>,
    friction_to_power_mps: Option<f64>,
    /// Speeds (m/s): 60 and 100 km/h, then the caller's.
    speeds: Vec<f64>,
    reached: Vec<Option<(f64, f64)>>,
    /// The least speed not reached yet (∞ when all are): every such speed is above every
    /// speed of the rows so far, so a row below it reaches none.
    next: f64,
}

impl Tally {
    /// A tally that also notes where each of `speeds_mps` is first reached.
    pub fn new(speeds_mps: &[f64]) -> Self {
        let mut speeds = vec![kmh_to_mps(60.0), kmh_to_mps(100.0)];
        speeds.extend_from_slice(speeds_mps);
        Self {
            rows: 0,
            dt: 0.0,
            last: (0, 0.0, 0.0),
            top: 0.0,
            peak: f64::NEG_INFINITY,
            track_limits: true,
            previous_limit: None,
            friction_to_power_mps: None,
            reached: vec![None; speeds.len()],
            next: f64::NEG_INFINITY,
            speeds,
        }
    }

    /// The least of the speeds not reached yet (∞ if none is left).
    fn least_unreached(&self) -> f64 {
        self.speeds
            .iter()
            .zip(&self.reached)
            .filter(|(_, r)| r.is_none())
            .map(|(s, _)| *s)
            .fold(f64::INFINITY, f64::min)
    }

    /// Notes the speeds that row `k` (at `x`, `v`) reaches first.
    #[cold]
    fn reach(&mut self, k: usize, x: f64, v: f64) {
        let (k0, x0, v0) = self.last;
        let (t, t0) = (step_time(k, self.dt), step_time(k0, self.dt));
        for (target, reached) in self.speeds.iter().zip(self.reached.iter_mut()) {
            if reached.is_some() {
                continue;
            }
            let target = *target;
            if self.rows == 0 {
                if v >= target {
                    *reached = Some((t, x));
                }
            } else if v0 < target && v >= target {
                let w = (target - v0) / (v - v0);
                *reached = Some((t0 + w * (t - t0), x0 + w * (x - x0)));
            }
        }
        self.next = self.least_unreached();
    }

    /// `(t, x)` where the speed first reached the `i`-th of the caller's speeds, interpolated
    /// linearly between rows as [`Trajectory::first_reaching`] does.
    pub fn reached(&self, i: usize) -> Option<(f64, f64)> {
        self.reached.get(i + 2).copied().flatten()
    }

    /// The summary of a run that stopped for `stop`, with the vehicle's crossover and
    /// equilibrium speeds on this road (known before the run).
    pub(super) fn summarise(
        &self,
        stop: StopReason,
        crossover_speed_mps: Option<f64>,
        equilibrium_speed_mps: Option<f64>,
    ) -> Summary {
        let (k, x, v) = self.last;
        Summary {
            stop,
            rows: self.rows,
            duration_s: step_time(k, self.dt),
            distance_m: x,
            final_speed_mps: v,
            top_speed_mps: self.top,
            peak_accel_mps2: self.peak,
            to_60_kmh: self.reached[0],
            to_100_kmh: self.reached[1],
            crossover_speed_mps,
            equilibrium_speed_mps,
        }
    }
}

impl Record for Tally {
    const TIMES: bool = false;

    fn start(&mut self, _rows: usize, dt: f64, track_limits: bool) {
        self.dt = dt;
        self.track_limits = track_limits;
    }

    #[inline]
    fn push(&mut self, k: usize, _t: f64, x: f64, v: f64, a: f64, _grade: f64, f: &Forces) {
        // Every speed not reached yet is above the rows so far (a row at or above it reaches
        // it, the first row included); only a row at or above the least can reach one.
        if v >= self.next {
            self.reach(k, x, v);
        }
        if self.track_limits {
            if self.friction_to_power_mps.is_none()
                && self.previous_limit == Some(Limit::Friction)
                && f.limit == Limit::Power
            {
                self.friction_to_power_mps = Some(v);
            }
            self.previous_limit = Some(f.limit);
        }
        self.top = self.top.max(v);
        self.peak = self.peak.max(a);
        self.last = (k, x, v);
        self.rows += 1;
    }

    fn friction_to_power_mps(&self) -> Option<f64> {
        self.friction_to_power_mps
    }

    fn summary(&self, stop: StopReason, crossover: Option<f64>, uf: Option<f64>) -> Summary {
        self.summarise(stop, crossover, uf)
    }
}

/// A run's columns and its tally: every row kept, and the summary made by the tally, the
/// same one a run without columns makes.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct WithColumns {
    /// The rows.
    pub trajectory: Trajectory,
    /// What the summary reads.
    pub tally: Tally,
}

impl WithColumns {
    /// Nothing recorded yet.
    pub fn new() -> Self {
        Self {
            trajectory: Trajectory::default(),
            tally: Tally::new(&[]),
        }
    }
}

impl Record for WithColumns {
    const TIMES: bool = true;

    fn start(&mut self, rows: usize, dt: f64, track_limits: bool) {
        self.trajectory = Trajectory::with_capacity(rows);
        self.tally.start(rows, dt, track_limits);
    }

    #[inline]
    fn push(&mut self, k: usize, t: f64, x: f64, v: f64, a: f64, grade: f64, f: &Forces) {
        self.trajectory.push(t, x, v, a, grade, f);
        self.tally.push(k, t, x, v, a, grade, f);
    }

    fn friction_to_power_mps(&self) -> Option<f64> {
        self.tally.friction_to_power_mps()
    }

    fn summary(&self, stop: StopReason, crossover: Option<f64>, uf: Option<f64>) -> Summary {
        self.tally.summarise(stop, crossover, uf)
    }
}
