//! A not-a-knot cubic spline through surveyed stations (§2): it passes through every
//! station and reproduces any cubic exactly, so a surveyed road that is a cubic is not bent.

use crate::error::ModelError;

/// Most stations accepted in one profile.
pub const MAX_STATIONS: usize = 10_000;

/// A cubic spline `y(x)` in Hermite form: station abscissae, ordinates and slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    slope: Vec<f64>,
}

impl CubicSpline {
    /// The not-a-knot spline through `(x[i], y[i])`. Two points give a line, three a
    /// parabola, four or more a cubic spline with continuous third derivative at the
    /// second and second-to-last stations (de Boor's not-a-knot end conditions).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] when there are fewer than 2 or more than [`MAX_STATIONS`]
    /// points, a value is not finite, or `x` is not strictly increasing. Fields are named
    /// `stations`, `stations/{i}/distance_m` and `stations/{i}/elevation_m`.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, ModelError> {
        let n = x.len();
        if !(2..=MAX_STATIONS).contains(&n) || y.len() != n {
            return Err(ModelError::invalid(
                "stations",
                format!("needs between 2 and {MAX_STATIONS} stations (got {n})"),
            ));
        }
        for i in 0..n {
            if !x[i].is_finite() {
                return Err(ModelError::invalid(
                    format!("stations/{i}/distance_m"),
                    "must be a finite number",
                ));
            }
            if !y[i].is_finite() {
                return Err(ModelError::invalid(
                    format!("stations/{i}/elevation_m"),
                    "must be a finite number",
                ));
            }
            if i > 0 && x[i] <= x[i - 1] {
                return Err(ModelError::invalid(
                    format!("stations/{i}/distance_m"),
                    format!(
                        "distances must increase strictly ({} after {})",
                        x[i],
                        x[i - 1]
                    ),
                ));
            }
        }
        let slope = not_a_knot_slopes(&x, &y);
        Ok(Self { x, y, slope })
    }

    /// Index of the interval holding `x`, clamped to the valid intervals.
    #[inline]
    fn interval(&self, x: f64) -> usize {
        let i = self.x.partition_point(|&xi| xi <= x);
        i.clamp(1, self.x.len() - 1) - 1
    }

    /// Cubic coefficients `(y_i, s_i, c2, c3)` of interval `i` in `t = x − x_i`.
    #[inline]
    fn coefficients(&self, i: usize) -> (f64, f64, f64, f64) {
        let h = self.x[i + 1] - self.x[i];
        let delta = (self.y[i + 1] - self.y[i]) / h;
        let (s0, s1) = (self.slope[i], self.slope[i + 1]);
        let c2 = (3.0 * delta - 2.0 * s0 - s1) / h;
        let c3 = (s0 + s1 - 2.0 * delta) / (h * h);
        (self.y[i], s0, c2, c3)
    }

    /// The spline's value at `x`, within the stations.
    pub fn value(&self, x: f64) -> f64 {
        let i = self.interval(x);
        let (y0, s0, c2, c3) = self.coefficients(i);
        let t = x - self.x[i];
        y0 + t * (s0 + t * (c2 + t * c3))
    }

    /// The slope `dy/dx` at `x`; outside the stations, the slope at the nearer end (held).
    #[inline]
    pub fn slope(&self, x: f64) -> f64 {
        let n = self.x.len();
        if x <= self.x[0] {
            return self.slope[0];
        }
        if x >= self.x[n - 1] {
            return self.slope[n - 1];
        }
        let i = self.interval(x);
        let (_, s0, c2, c3) = self.coefficients(i);
        let t = x - self.x[i];
        s0 + t * (2.0 * c2 + 3.0 * t * c3)
    }

    /// The least and greatest slope over the whole line (exact: the slope is a quadratic on
    /// each interval and constant beyond the ends).
    pub fn slope_range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for i in 0..self.x.len() - 1 {
            let h = self.x[i + 1] - self.x[i];
            let (_, s0, c2, c3) = self.coefficients(i);
            let mut consider = |s: f64| {
                lo = lo.min(s);
                hi = hi.max(s);
            };
            consider(self.slope[i]);
            consider(self.slope[i + 1]);
            if c3 != 0.0 {
                let t = -c2 / (3.0 * c3);
                if t > 0.0 && t < h {
                    consider(s0 + t * (2.0 * c2 + 3.0 * t * c3));
                }
            }
        }
        (lo, hi)
    }

    /// The last station's distance.
    pub fn x_max(&self) -> f64 {
        self.x[self.x.len() - 1]
    }
}

/// Slopes of the not-a-knot spline (the end conditions of de Boor, as MATLAB's `spline`).
fn not_a_knot_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    match n {
        2 => vec![d[0], d[0]],
        3 => {
            // The parabola through three points.
            let c = (d[1] - d[0]) / (x[2] - x[0]);
            vec![d[0] - c * h[0], d[0] + c * h[0], d[1] + c * h[1]]
        }
        _ => {
            // Tridiagonal system: sub[i]·s[i−1] + diag[i]·s[i] + sup[i]·s[i+1] = rhs[i].
            let mut sub = vec![0.0; n];
            let mut diag = vec![0.0; n];
            let mut sup = vec![0.0; n];
            let mut rhs = vec![0.0; n];
            diag[0] = h[1];
            sup[0] = h[0] + h[1];
            rhs[0] = ((h[0] + 2.0 * sup[0]) * h[1] * d[0] + h[0] * h[0] * d[1]) / sup[0];
            for i in 1..n - 1 {
                sub[i] = h[i];
                diag[i] = 2.0 * (h[i - 1] + h[i]);
                sup[i] = h[i - 1];
                rhs[i] = 3.0 * (h[i] * d[i - 1] + h[i - 1] * d[i]);
            }
            let (a, b) = (h[n - 2], h[n - 3]);
            sub[n - 1] = a + b;
            diag[n - 1] = b;
            rhs[n - 1] = (a * a * d[n - 3] + (2.0 * sub[n - 1] + a) * b * d[n - 2]) / sub[n - 1];
            solve_tridiagonal(&sub, &mut diag, &sup, &mut rhs);
            rhs
        }
    }
}

/// Thomas algorithm; the solution replaces `rhs`. The not-a-knot system is diagonally
/// dominant enough for it without pivoting (as in MATLAB's `spline`).
fn solve_tridiagonal(sub: &[f64], diag: &mut [f64], sup: &[f64], rhs: &mut [f64]) {
    let n = diag.len();
    for i in 1..n {
        let w = sub[i] / diag[i - 1];
        diag[i] -= w * sup[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    rhs[n - 1] /= diag[n - 1];
    for i in (0..n - 1).rev() {
        rhs[i] = (rhs[i] - sup[i] * rhs[i + 1]) / diag[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn cubic(x: f64) -> f64 {
        12.0 + 0.05 * x - 3.0e-5 * x * x + 4.0e-9 * x * x * x
    }
    fn cubic_slope(x: f64) -> f64 {
        0.05 - 6.0e-5 * x + 12.0e-9 * x * x
    }

    #[test]
    fn reproduces_its_stations() {
        let x = vec![0.0, 90.0, 200.0, 260.0, 400.0, 555.0, 700.0];
        let y = vec![600.0, 605.0, 603.0, 611.0, 620.0, 618.0, 630.0];
        let s = CubicSpline::new(x.clone(), y.clone()).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert_relative_eq!(s.value(*xi), *yi, epsilon = 1e-9);
        }
    }

    #[test]
    fn reproduces_a_cubic_exactly() {
        // Uneven stations on y = 12 + 0.05x − 3e−5x² + 4e−9x³: not-a-knot is exact for cubics.
        let x: Vec<f64> = vec![0.0, 130.0, 270.0, 300.0, 610.0, 900.0, 1250.0, 1600.0];
        let y: Vec<f64> = x.iter().map(|&v| cubic(v)).collect();
        let s = CubicSpline::new(x, y).unwrap();
        for k in 0..=160 {
            let xv = 10.0 * f64::from(k);
            assert_relative_eq!(s.value(xv), cubic(xv), epsilon = 1e-9);
            assert_relative_eq!(s.slope(xv), cubic_slope(xv), epsilon = 1e-12);
        }
    }

    #[test]
    fn four_points_and_three_points_are_exact_for_their_degree() {
        let x = vec![0.0, 100.0, 250.0, 400.0];
        let y: Vec<f64> = x.iter().map(|&v| cubic(v)).collect();
        let s = CubicSpline::new(x, y).unwrap();
        assert_relative_eq!(s.slope(170.0), cubic_slope(170.0), epsilon = 1e-12);
        let p = |x: f64| 3.0 + 0.02 * x - 1e-5 * x * x;
        let x = vec![0.0, 70.0, 300.0];
        let y: Vec<f64> = x.iter().map(|&v| p(v)).collect();
        let s = CubicSpline::new(x, y).unwrap();
        assert_relative_eq!(s.slope(123.0), 0.02 - 2e-5 * 123.0, epsilon = 1e-12);
    }

    #[test]
    fn slope_is_held_beyond_the_ends_and_its_range_is_exact() {
        let x: Vec<f64> = vec![0.0, 400.0, 800.0, 1200.0, 1600.0];
        let y: Vec<f64> = x.iter().map(|&v| cubic(v)).collect();
        let s = CubicSpline::new(x, y).unwrap();
        assert_relative_eq!(s.slope(5000.0), cubic_slope(1600.0), epsilon = 1e-12);
        assert_relative_eq!(s.slope(-5.0), cubic_slope(0.0), epsilon = 1e-12);
        // The cubic's slope has its minimum at x = 6e−5/24e−9 = 2500 > 1600: the least slope
        // on [0, 1600] is at 1600, the greatest at 0.
        let (lo, hi) = s.slope_range();
        assert_relative_eq!(lo, cubic_slope(1600.0), epsilon = 1e-12);
        assert_relative_eq!(hi, cubic_slope(0.0), epsilon = 1e-12);
    }

    #[test]
    fn rejects_bad_stations() {
        let e = CubicSpline::new(vec![0.0], vec![1.0]).unwrap_err();
        assert_eq!(e.field(), "stations");
        let e = CubicSpline::new(vec![0.0, 10.0, 10.0], vec![1.0, 2.0, 3.0]).unwrap_err();
        assert_eq!(e.field(), "stations/2/distance_m");
        let e = CubicSpline::new(vec![0.0, 10.0], vec![1.0, f64::NAN]).unwrap_err();
        assert_eq!(e.field(), "stations/1/elevation_m");
    }
}
