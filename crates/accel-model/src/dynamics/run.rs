//! What a run produces: the columns of each step, why it stopped, and its summary.

use super::forces::{Forces, Limit};
use crate::numeric::round_half_away;

crate::vocabulary::words! {
    /// Why a run stopped.
    #[schema = "StopName"]
    pub enum StopReason {
        /// The time of the stop condition was reached.
        Time = "time",
        /// The distance of the stop condition was reached.
        Distance = "distance",
        /// The speed of the stop condition was reached.
        Speed = "speed",
        /// The equilibrium criterion was met.
        Equilibrium = "equilibrium",
        /// At rest with `F ≤ R`: the vehicle cannot move here (too steep for its friction or
        /// power), and stays at rest.
        CannotMove = "cannot_move",
    }
}

/// A run of the dynamics model, one value per step in each column. Row `k` is the state at
/// `t_k = k·Δt`, with the forces at that state and the acceleration they give, which carries
/// the state to row `k + 1` (Eq 24–25).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Distance, m.
    pub x_m: Vec<f64>,
    /// Speed, m/s.
    pub speed_mps: Vec<f64>,
    /// Acceleration applied from this state on, m/s² (`γ(F − R)/M`, or its smoothed value
    /// with Eq 35).
    pub accel_mps2: Vec<f64>,
    /// Grade at this position, fraction.
    pub grade: Vec<f64>,
    /// Tractive force, N.
    pub tractive_force_n: Vec<f64>,
    /// Aerodynamic resistance, N.
    pub aero_resistance_n: Vec<f64>,
    /// Rolling resistance, N.
    pub rolling_resistance_n: Vec<f64>,
    /// Grade resistance, N.
    pub grade_resistance_n: Vec<f64>,
    /// The active limit of the tractive force.
    pub limit: Vec<Limit>,
}

impl Trajectory {
    pub(super) fn with_capacity(n: usize) -> Self {
        Self {
            t_s: Vec::with_capacity(n),
            x_m: Vec::with_capacity(n),
            speed_mps: Vec::with_capacity(n),
            accel_mps2: Vec::with_capacity(n),
            grade: Vec::with_capacity(n),
            tractive_force_n: Vec::with_capacity(n),
            aero_resistance_n: Vec::with_capacity(n),
            rolling_resistance_n: Vec::with_capacity(n),
            grade_resistance_n: Vec::with_capacity(n),
            limit: Vec::with_capacity(n),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are no rows (never, for a run of [`simulate`](super::simulate)).
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    #[inline]
    pub(super) fn push(&mut self, t: f64, x: f64, v: f64, a: f64, grade: f64, f: &Forces) {
        self.t_s.push(t);
        self.x_m.push(x);
        self.speed_mps.push(v);
        self.accel_mps2.push(a);
        self.grade.push(grade);
        self.tractive_force_n.push(f.tractive_n);
        self.aero_resistance_n.push(f.aero_n);
        self.rolling_resistance_n.push(f.rolling_n);
        self.grade_resistance_n.push(f.grade_n);
        self.limit.push(f.limit);
    }
}

/// Where a run's rows go: every column ([`Trajectory`]) or only what its summary needs
/// ([`super::tally::Tally`]).
pub(super) trait Record {
    /// Whether each row's time is wanted as it is pushed (else only its index is read).
    const TIMES: bool;
    /// A run of about `rows` rows at a step of `dt` s begins; `track_limits`: the turn from
    /// the friction limit to the engine's is wanted.
    fn start(&mut self, rows: usize, dt: f64, track_limits: bool);
    /// Row `k`: its time (if [`Record::TIMES`]), the state, its acceleration and grade, the
    /// forces at it.
    #[allow(clippy::too_many_arguments)]
    fn push(&mut self, k: usize, t: f64, x: f64, v: f64, a: f64, grade: f64, f: &Forces);
    /// The speed of the first row whose limit turned from friction to the engine's.
    fn friction_to_power_mps(&self) -> Option<f64>;
    /// The summary of the rows given, for a run that stopped for `stop`.
    fn summary(
        &self,
        stop: StopReason,
        crossover_speed_mps: Option<f64>,
        equilibrium_speed_mps: Option<f64>,
    ) -> Summary;
}

/// The time of row `k` of a run at a step of `dt_s`, s: `k·Δt` rounded to the nanosecond, so
/// that 3·0.1 s reads 0.3 s, not 0.30000000000000004 s.
#[inline]
pub(super) fn step_time(k: usize, dt_s: f64) -> f64 {
    if k == 0 {
        0.0
    } else {
        round_half_away(k as f64 * dt_s * 1e9) / 1e9
    }
}

/// What a run amounts to: top speed, time and distance to 60 and 100 km/h, peak
/// acceleration, why it stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Why the run stopped.
    pub stop: StopReason,
    /// Number of rows (steps + 1).
    pub rows: usize,
    /// Time of the last row, s.
    pub duration_s: f64,
    /// Distance of the last row, m.
    pub distance_m: f64,
    /// Speed of the last row, m/s.
    pub final_speed_mps: f64,
    /// Highest speed, m/s.
    pub top_speed_mps: f64,
    /// Highest acceleration, m/s².
    pub peak_accel_mps2: f64,
    /// Time and distance at which 60 km/h is first reached (linear between steps).
    pub to_60_kmh: Option<(f64, f64)>,
    /// Time and distance at which 100 km/h is first reached (linear between steps).
    pub to_100_kmh: Option<(f64, f64)>,
    /// Speed above which the tractive force is power-limited, m/s (Eq 26; none if it is
    /// friction-limited to 500 km/h).
    pub crossover_speed_mps: Option<f64>,
    /// Equilibrium speed `u_f` on the grade where the road's profile ends, m/s (§3; none if
    /// the vehicle cannot climb that grade).
    pub equilibrium_speed_mps: Option<f64>,
}

/// A complete run: the trajectory and what it amounts to.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// One row per step.
    pub trajectory: Trajectory,
    /// The summary.
    pub summary: Summary,
}

impl Trajectory {
    /// `(t, x)` where the speed first reaches `v` (m/s), interpolated linearly between rows.
    pub fn first_reaching(&self, v: f64) -> Option<(f64, f64)> {
        if self.speed_mps.first().is_some_and(|&s| s >= v) {
            return Some((self.t_s[0], self.x_m[0]));
        }
        let i = self
            .speed_mps
            .windows(2)
            .position(|w| w[0] < v && w[1] >= v)?;
        let w = (v - self.speed_mps[i]) / (self.speed_mps[i + 1] - self.speed_mps[i]);
        Some((
            self.t_s[i] + w * (self.t_s[i + 1] - self.t_s[i]),
            self.x_m[i] + w * (self.x_m[i + 1] - self.x_m[i]),
        ))
    }
}
