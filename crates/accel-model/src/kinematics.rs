//! A trajectory of any model as four columns on a common time base.

use super::dynamics::Trajectory;

/// A trajectory of any model as four columns on a common time base: what the comparison
/// models give and what the five-domain fit compares (§6).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Kinematics {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Distance, m.
    pub x_m: Vec<f64>,
    /// Speed, m/s.
    pub speed_mps: Vec<f64>,
    /// Acceleration, m/s².
    pub accel_mps2: Vec<f64>,
}

impl Kinematics {
    /// `f(t) = (x, u, a)` on the grid `0, dt, 2dt, …` up to and including `t_end_s`.
    pub fn sample(dt_s: f64, t_end_s: f64, f: impl Fn(f64) -> (f64, f64, f64)) -> Self {
        let n = (t_end_s / dt_s).ceil().max(0.0) as usize;
        let mut k = Self {
            t_s: Vec::with_capacity(n + 1),
            x_m: Vec::with_capacity(n + 1),
            speed_mps: Vec::with_capacity(n + 1),
            accel_mps2: Vec::with_capacity(n + 1),
        };
        for i in 0..=n {
            let t = ((i as f64 * dt_s * 1e9).round() / 1e9).min(t_end_s);
            let (x, u, a) = f(t);
            k.t_s.push(t);
            k.x_m.push(x);
            k.speed_mps.push(u);
            k.accel_mps2.push(a);
        }
        k
    }

    /// The time, distance, speed and acceleration columns of a dynamics-model run.
    pub fn from_trajectory(run: &Trajectory) -> Self {
        Self {
            t_s: run.t_s.clone(),
            x_m: run.x_m.clone(),
            speed_mps: run.speed_mps.clone(),
            accel_mps2: run.accel_mps2.clone(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// Speeds of an observed run from its distances, m/s: central differences
/// `u_i = (x_{i+1} − x_{i−1}) / (t_{i+1} − t_{i−1})`, one-sided at the ends, never below 0
/// (a run sampled at any times: the differences are taken over the samples' own spacing).
///
/// ```
/// use accel_model::kinematics::central_speeds;
/// // x = t² sampled at t = 0, 1, 3: the centre's (9 − 0)/(3 − 0) = 3, the ends' (1 − 0)/1 and
/// // (9 − 1)/2 = 4.
/// assert_eq!(central_speeds(&[0.0, 1.0, 3.0], &[0.0, 1.0, 9.0]), [1.0, 3.0, 4.0]);
/// // A distance that falls back gives 0, not a negative speed.
/// assert_eq!(central_speeds(&[0.0, 1.0], &[5.0, 4.0]), [0.0, 0.0]);
/// ```
pub fn central_speeds(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = t.len().min(x.len());
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if b > a && t[b] > t[a] {
                ((x[b] - x[a]) / (t[b] - t[a])).max(0.0)
            } else {
                0.0
            }
        })
        .collect()
}
