//! The dual-regime model (Eq 5; Bham & Benekohal): constant `a1` up to a breakpoint speed,
//! constant `a2` above it, up to a final speed, then constant speed.

use super::ClosedForm;
use crate::error::{check_range, ModelError};
use crate::numeric::golden_section_min;

/// A dual-regime model, from its four parameters and the initial speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DualRegime {
    /// Initial speed, m/s.
    pub u0_mps: f64,
    /// Breakpoint speed `u_b`, m/s.
    pub breakpoint_speed_mps: f64,
    /// Time to the breakpoint `t_b`, s.
    pub breakpoint_time_s: f64,
    /// Final speed `u_f`, m/s.
    pub final_speed_mps: f64,
    /// Total acceleration time, s.
    pub total_time_s: f64,
}

impl DualRegime {
    /// Checks `0 < t_b < t_total ≤ 1e5 s` and finite speeds in [0, 500] km/h.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the field.
    pub fn new(
        u0_mps: f64,
        breakpoint_speed_mps: f64,
        breakpoint_time_s: f64,
        final_speed_mps: f64,
        total_time_s: f64,
    ) -> Result<Self, ModelError> {
        check_range("u0_kmh", u0_mps * 3.6, 0.0, false, 500.0, false)?;
        check_range(
            "breakpoint_speed_kmh",
            breakpoint_speed_mps * 3.6,
            0.0,
            false,
            500.0,
            false,
        )?;
        check_range(
            "final_speed_kmh",
            final_speed_mps * 3.6,
            0.0,
            false,
            500.0,
            false,
        )?;
        check_range("total_time_s", total_time_s, 0.0, true, 1.0e5, false)?;
        check_range(
            "breakpoint_time_s",
            breakpoint_time_s,
            0.0,
            true,
            total_time_s,
            true,
        )?;
        Ok(Self {
            u0_mps,
            breakpoint_speed_mps,
            breakpoint_time_s,
            final_speed_mps,
            total_time_s,
        })
    }

    /// `a1 = (u_b − u_0)/t_b`, m/s².
    pub fn a1_mps2(&self) -> f64 {
        (self.breakpoint_speed_mps - self.u0_mps) / self.breakpoint_time_s
    }

    /// `a2 = (u_f − u_b)/(t_total − t_b)`, m/s².
    pub fn a2_mps2(&self) -> f64 {
        (self.final_speed_mps - self.breakpoint_speed_mps)
            / (self.total_time_s - self.breakpoint_time_s)
    }

    /// Distance, speed and acceleration at `t_s` (piecewise constant acceleration).
    ///
    /// ```
    /// use accel_model::comparison::dual_regime::DualRegime;
    /// let m = DualRegime::new(0.0, 13.0, 5.0, 30.0, 20.0).unwrap();
    /// assert_eq!(m.at(5.0).1, 13.0);
    /// assert_eq!(m.at(25.0), (0.5 * 13.0 * 5.0 + 0.5 * (13.0 + 30.0) * 15.0 + 30.0 * 5.0, 30.0, 0.0));
    /// ```
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let (u0, ub, tb, uf, tt) = (
            self.u0_mps,
            self.breakpoint_speed_mps,
            self.breakpoint_time_s,
            self.final_speed_mps,
            self.total_time_s,
        );
        let (a1, a2) = (self.a1_mps2(), self.a2_mps2());
        if t_s <= tb {
            (u0 * t_s + 0.5 * a1 * t_s * t_s, u0 + a1 * t_s, a1)
        } else if t_s <= tt {
            let s = t_s - tb;
            (
                0.5 * (u0 + ub) * tb + ub * s + 0.5 * a2 * s * s,
                ub + a2 * s,
                a2,
            )
        } else {
            let xt = 0.5 * (u0 + ub) * tb + 0.5 * (ub + uf) * (tt - tb);
            (xt + uf * (t_s - tt), uf, 0.0)
        }
    }

    /// Least squares in the speed–time domain over the four parameters (§6). For fixed
    /// breakpoint times the model is linear in `(a1, a2)`, so the sum of squares is exact
    /// from prefix sums in O(log n); the two breakpoint times are searched on a grid and
    /// refined by coordinate-wise golden-section search.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] (field `reference`) with fewer than 4 samples.
    pub fn fit(t_s: &[f64], speed_mps: &[f64], u0_mps: f64) -> Result<Self, ModelError> {
        if t_s.len() < 4 {
            return Err(ModelError::invalid(
                "reference",
                "needs at least 4 samples to fit the dual-regime model",
            ));
        }
        let ls = LeastSquares::new(t_s, speed_mps, u0_mps);
        let (t0, t_end) = (t_s[0].max(0.0), t_s[t_s.len() - 1]);
        let span = t_end - t0;
        const GRID: usize = 120;
        let at = |i: usize| t0 + span * i as f64 / GRID as f64;
        let mut best = (f64::INFINITY, at(1), t_end);
        for i in 1..GRID {
            for j in i + 1..=GRID {
                let (tb, tt) = (at(i), at(j));
                let (sse, _, _) = ls.solve(tb, tt);
                if sse < best.0 {
                    best = (sse, tb, tt);
                }
            }
        }
        let cell = span / GRID as f64;
        let (mut tb, mut tt) = (best.1, best.2);
        for _ in 0..4 {
            tb = golden_section_min(
                |x| ls.solve(x, tt).0,
                (tb - cell).max(t0 + 1e-9),
                (tb + cell).min(tt - 1e-9),
                60,
            );
            tt = golden_section_min(
                |x| ls.solve(tb, x).0,
                (tt - cell).max(tb + 1e-9),
                (tt + cell).min(t_end),
                60,
            );
        }
        let (_, a1, a2) = ls.solve(tb, tt);
        let ub = u0_mps + a1 * tb;
        let uf = ub + a2 * (tt - tb);
        Self::new(u0_mps, ub.max(0.0), tb, uf.max(0.0), tt).map_err(|e| e.within("reference"))
    }
}

impl ClosedForm for DualRegime {
    fn at(&self, t_s: f64) -> (f64, f64, f64) {
        Self::at(self, t_s)
    }
}

/// Prefix sums of `1, t, t², y, t·y, y²` over the samples, `y = u − u_0`.
struct LeastSquares<'a> {
    t: &'a [f64],
    p: Vec<[f64; 6]>,
}

impl<'a> LeastSquares<'a> {
    fn new(t: &'a [f64], u: &[f64], u0: f64) -> Self {
        let mut p = Vec::with_capacity(t.len() + 1);
        let mut acc = [0.0; 6];
        p.push(acc);
        for (&ti, &ui) in t.iter().zip(u) {
            let y = ui - u0;
            for (a, v) in acc.iter_mut().zip([1.0, ti, ti * ti, y, ti * y, y * y]) {
                *a += v;
            }
            p.push(acc);
        }
        Self { t, p }
    }

    fn range(&self, i: usize, j: usize) -> [f64; 6] {
        let mut r = [0.0; 6];
        for (k, rk) in r.iter_mut().enumerate() {
            *rk = self.p[j][k] - self.p[i][k];
        }
        r
    }

    /// `(sse, a1, a2)` of the best `u = u_0 + a1·min(t, t_b) + a2·clamp(t − t_b, 0, t_t − t_b)`.
    fn solve(&self, tb: f64, tt: f64) -> (f64, f64, f64) {
        let n = self.t.len();
        let ia = self.t.partition_point(|&t| t <= tb);
        let ib = self.t.partition_point(|&t| t <= tt);
        let [_, _, ptt_a, _, pty_a, _] = self.range(0, ia);
        let [nb, pt_b, ptt_b, py_b, pty_b, _] = self.range(ia, ib);
        let [nc, _, _, py_c, _, _] = self.range(ib, n);
        let syy = self.p[n][5];
        let w = tt - tb;
        let s11 = ptt_a + tb * tb * (nb + nc);
        let s12 = tb * (pt_b - tb * nb) + tb * w * nc;
        let s22 = ptt_b - 2.0 * tb * pt_b + tb * tb * nb + w * w * nc;
        let s1y = pty_a + tb * (py_b + py_c);
        let s2y = pty_b - tb * py_b + w * py_c;
        let det = s11 * s22 - s12 * s12;
        if det.abs() <= 1e-12 * (s11 * s22).abs() || !det.is_finite() {
            let a1 = if s11 > 0.0 { s1y / s11 } else { 0.0 };
            return (syy - a1 * s1y, a1, 0.0);
        }
        let a1 = (s1y * s22 - s2y * s12) / det;
        let a2 = (s2y * s11 - s1y * s12) / det;
        ((syy - a1 * s1y - a2 * s2y).max(0.0), a1, a2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn piecewise_law_integrates_to_its_distance() {
        // Trapezoidal sums of the speed converge to the closed-form distance.
        let m = DualRegime::new(1.0, 13.0, 6.0, 36.0, 40.0).unwrap();
        let h = 1e-4;
        let mut x = 0.0;
        for k in 0..500_000 {
            let t = f64::from(k) * h;
            x += 0.5 * h * (m.at(t).1 + m.at(t + h).1);
        }
        assert_relative_eq!(x, m.at(50.0).0, max_relative = 1e-9);
        assert_relative_eq!(m.a1_mps2(), 2.0);
        assert_relative_eq!(m.a2_mps2(), 23.0 / 34.0);
    }

    #[test]
    fn fit_recovers_its_own_samples() {
        let truth = DualRegime::new(0.0, 13.0, 5.3, 33.0, 37.7).unwrap();
        let t: Vec<f64> = (0..=600).map(|i| f64::from(i) * 0.1).collect();
        let u: Vec<f64> = t.iter().map(|&t| truth.at(t).1).collect();
        let fit = DualRegime::fit(&t, &u, 0.0).unwrap();
        assert_relative_eq!(fit.breakpoint_time_s, 5.3, max_relative = 1e-4);
        assert_relative_eq!(fit.total_time_s, 37.7, max_relative = 1e-4);
        assert_relative_eq!(fit.breakpoint_speed_mps, 13.0, max_relative = 1e-4);
        assert_relative_eq!(fit.final_speed_mps, 33.0, max_relative = 1e-4);
    }
}
