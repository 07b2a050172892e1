//! Grade profiles (§2): constant, polynomial in distance, the Smart Road preset (Eq 34),
//! surveyed stations through a cubic spline.
//!
//! A grade is a fraction (m/m: 0.03 = 3 %); the resistance uses `sin θ ≈ G` (Eq 29).

use super::spline::CubicSpline;
use crate::error::ModelError;
use crate::numeric::golden_section_min;
use crate::rules;

/// The steepest grade accepted anywhere, as a fraction (50 %): beyond it the small-angle form
/// of Eq 29 is no longer a fair model.
pub const MAX_ABS_GRADE: f64 = rules::GRADE_PERCENT.high / 100.0;
/// Most polynomial coefficients accepted (degree 7).
pub const MAX_POLYNOMIAL_COEFFICIENTS: usize = 8;
/// The longest road a distance-varying profile may cover, m (the rule table's end of a
/// polynomial grade).
pub const MAX_PROFILE_LENGTH_M: f64 = rules::MAX_DISTANCE_M.high;

/// The Smart Road's test-section grade, Eq 34: `G(x) = 0.059628 + 3.32e−6·x − 3.79e−8·x²
/// + 1.42e−11·x³`, x in m, valid 0–1600 m.
pub const SMART_ROAD_COEFFICIENTS: [f64; 4] = [0.059628, 3.32e-6, -3.79e-8, 1.42e-11];
/// The end of Eq 34's valid range, m.
pub const SMART_ROAD_LENGTH_M: f64 = 1600.0;

/// How the grade varies with distance along the road.
#[derive(Debug, Clone, PartialEq)]
pub enum GradeProfile {
    /// The same grade everywhere (fraction).
    Constant(f64),
    /// `G(x) = Σ c_k·x^k` on `[0, max_distance_m]`, held at its end value beyond.
    Polynomial {
        /// `c_k`, in fraction per m^k.
        coefficients: Vec<f64>,
        /// End of the valid range, m.
        max_distance_m: f64,
    },
    /// The slope of a cubic spline through surveyed (distance, elevation) stations, held at
    /// the last station's slope beyond it (and the first's before it).
    Stations(CubicSpline),
}

impl GradeProfile {
    /// A flat road.
    pub fn flat() -> Self {
        Self::Constant(0.0)
    }

    /// A constant grade given in percent.
    ///
    /// # Errors
    /// `grade_percent` not finite or beyond ±50 %.
    pub fn constant_percent(grade_percent: f64) -> Result<Self, ModelError> {
        rules::GRADE_PERCENT.check(grade_percent)?;
        Ok(Self::Constant(grade_percent / 100.0))
    }

    /// A polynomial profile in distance, checked: 1 to 8 finite coefficients, a valid range
    /// in (0, 1e6] m, and a grade within ±50 % over that range.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `coefficients`, `coefficients/{k}` or `max_distance_m`.
    pub fn polynomial(coefficients: Vec<f64>, max_distance_m: f64) -> Result<Self, ModelError> {
        if coefficients.is_empty() || coefficients.len() > MAX_POLYNOMIAL_COEFFICIENTS {
            return Err(ModelError::invalid(
                "coefficients",
                format!(
                    "needs between 1 and {MAX_POLYNOMIAL_COEFFICIENTS} coefficients (got {})",
                    coefficients.len()
                ),
            ));
        }
        for (k, c) in coefficients.iter().enumerate() {
            if !c.is_finite() {
                return Err(ModelError::invalid(
                    format!("coefficients/{k}"),
                    "must be a finite number",
                ));
            }
        }
        rules::MAX_DISTANCE_M.check(max_distance_m)?;
        let profile = Self::Polynomial {
            coefficients,
            max_distance_m,
        };
        profile.check_steepness("coefficients")?;
        Ok(profile)
    }

    /// The paper's Smart Road test section, Eq 34 on 0–1600 m (5.96 % at 0 m, 2.608 % at
    /// 1600 m), held at its end grade beyond.
    ///
    /// ```
    /// use accel_model::dynamics::grade::GradeProfile;
    /// let g = GradeProfile::smart_road();
    /// assert!((g.grade_at(0.0) - 0.059628).abs() < 1e-12);
    /// assert!((g.grade_at(1600.0) - 0.026084).abs() < 1e-5);
    /// assert_eq!(g.grade_at(6000.0), g.grade_at(1600.0));
    /// ```
    pub fn smart_road() -> Self {
        Self::Polynomial {
            coefficients: SMART_ROAD_COEFFICIENTS.to_vec(),
            max_distance_m: SMART_ROAD_LENGTH_M,
        }
    }

    /// Surveyed `(distance_m, elevation_m)` stations through a not-a-knot cubic spline.
    ///
    /// # Errors
    /// As [`CubicSpline::new`], and `stations` when the spline's slope exceeds ±50 % or the
    /// stations span more than 1e6 m.
    pub fn stations(distance_m: Vec<f64>, elevation_m: Vec<f64>) -> Result<Self, ModelError> {
        let spline = CubicSpline::new(distance_m, elevation_m)?;
        let profile = Self::Stations(spline);
        if let Self::Stations(s) = &profile {
            if s.x_max().abs() > MAX_PROFILE_LENGTH_M {
                return Err(ModelError::invalid(
                    "stations",
                    format!("distances must lie within ±{MAX_PROFILE_LENGTH_M} m"),
                ));
            }
        }
        profile.check_steepness("stations")?;
        Ok(profile)
    }

    fn check_steepness(&self, field: &str) -> Result<(), ModelError> {
        let (lo, hi) = self.grade_range();
        if !lo.is_finite() || !hi.is_finite() || lo < -MAX_ABS_GRADE || hi > MAX_ABS_GRADE {
            return Err(ModelError::invalid(
                field,
                format!(
                    "the profile's grade must stay within ±{} % (it ranges from {:.3} % to {:.3} %)",
                    MAX_ABS_GRADE * 100.0,
                    lo * 100.0,
                    hi * 100.0
                ),
            ));
        }
        Ok(())
    }

    /// The grade (fraction) at distance `x_m`.
    #[inline]
    pub fn grade_at(&self, x_m: f64) -> f64 {
        match self {
            Self::Constant(g) => *g,
            Self::Polynomial {
                coefficients,
                max_distance_m,
            } => horner(coefficients, x_m.clamp(0.0, *max_distance_m)),
            Self::Stations(s) => s.slope(x_m),
        }
    }

    /// The distance beyond which the grade no longer changes, m (0 for a constant grade).
    pub fn end_distance_m(&self) -> f64 {
        match self {
            Self::Constant(_) => 0.0,
            Self::Polynomial { max_distance_m, .. } => *max_distance_m,
            Self::Stations(s) => s.x_max(),
        }
    }

    /// The grade where the profile ends and is held: the grade an equilibrium refers to (§3).
    pub fn end_grade(&self) -> f64 {
        self.grade_at(self.end_distance_m())
    }

    /// The least and greatest grade over the road from 0 m on.
    pub fn grade_range(&self) -> (f64, f64) {
        match self {
            Self::Constant(g) => (*g, *g),
            Self::Polynomial {
                coefficients,
                max_distance_m,
            } => polynomial_range(coefficients, *max_distance_m),
            Self::Stations(s) => {
                let (lo, hi) = s.slope_range();
                (lo, hi)
            }
        }
    }
}

#[inline]
fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * x + ck)
}

/// Least and greatest value of a polynomial on `[0, x_max]`: dense samples, each sampled
/// extremum refined by golden-section search in its bracket.
fn polynomial_range(c: &[f64], x_max: f64) -> (f64, f64) {
    const N: usize = 2048;
    let xs: Vec<f64> = (0..=N).map(|i| x_max * i as f64 / N as f64).collect();
    let ys: Vec<f64> = xs.iter().map(|&x| horner(c, x)).collect();
    let mut lo = ys[0].min(ys[N]);
    let mut hi = ys[0].max(ys[N]);
    for i in 1..N {
        if ys[i] <= ys[i - 1] && ys[i] <= ys[i + 1] {
            let f = |x| horner(c, x);
            lo = lo.min(f(golden_section_min(f, xs[i - 1], xs[i + 1], 80)));
        }
        if ys[i] >= ys[i - 1] && ys[i] >= ys[i + 1] {
            let f = |x| -horner(c, x);
            hi = hi.max(-f(golden_section_min(f, xs[i - 1], xs[i + 1], 80)));
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn smart_road_matches_eq34_and_is_held_beyond_1600_m() {
        let g = GradeProfile::smart_road();
        // Eq 34 by hand at 800 m: 0.059628 + 0.002656 − 0.024256 + 0.0072704 = 0.0452984.
        assert_relative_eq!(g.grade_at(800.0), 0.045_298_4, epsilon = 1e-12);
        // At 1600 m: 0.059628 + 0.005312 − 0.097024 + 0.0581632 = 0.0260792 (docs/model.md: 2.608 %).
        assert_relative_eq!(g.end_grade(), 0.026_079_2, epsilon = 1e-12);
        assert_eq!(g.grade_at(6000.0), g.end_grade());
        // Extrapolated to 6000 m Eq 34 would give 178 %: never used.
        assert!(horner(&SMART_ROAD_COEFFICIENTS, 6000.0) > 1.7);
    }

    #[test]
    fn polynomial_range_finds_interior_extrema() {
        // G = 0.01 + 1e−4·x − 1e−7·x² on [0, 1000]: maximum at x = 500, 0.035; minimum 0.01.
        let g = GradeProfile::polynomial(vec![0.01, 1e-4, -1e-7], 1000.0).unwrap();
        let (lo, hi) = g.grade_range();
        assert_relative_eq!(hi, 0.035, epsilon = 1e-12);
        assert_relative_eq!(lo, 0.01, epsilon = 1e-12);
    }

    #[test]
    fn rejects_steep_or_malformed_profiles() {
        assert_eq!(
            GradeProfile::constant_percent(60.0).unwrap_err().field(),
            "grade_percent"
        );
        assert_eq!(
            GradeProfile::polynomial(vec![0.0, 1e-3], 1000.0)
                .unwrap_err()
                .field(),
            "coefficients"
        );
        assert_eq!(
            GradeProfile::polynomial(vec![0.0, f64::NAN], 1000.0)
                .unwrap_err()
                .field(),
            "coefficients/1"
        );
        assert_eq!(
            GradeProfile::polynomial(vec![0.0], -1.0)
                .unwrap_err()
                .field(),
            "max_distance_m"
        );
        assert_eq!(
            GradeProfile::stations(vec![0.0, 10.0], vec![0.0, 8.0])
                .unwrap_err()
                .field(),
            "stations"
        );
    }

    #[test]
    fn stations_give_the_slope_as_grade() {
        // A straight 3 % climb surveyed at four stations: grade 0.03 everywhere, held beyond.
        let x = vec![0.0, 100.0, 250.0, 400.0];
        let y: Vec<f64> = x.iter().map(|d| 600.0 + 0.03 * d).collect();
        let g = GradeProfile::stations(x, y).unwrap();
        assert_relative_eq!(g.grade_at(170.0), 0.03, epsilon = 1e-12);
        assert_relative_eq!(g.grade_at(900.0), 0.03, epsilon = 1e-12);
        assert_eq!(g.end_distance_m(), 400.0);
    }
}
