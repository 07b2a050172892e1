//! The Searle model (Eq 16–19): constant-power acceleration, `u² = u_0² + 2kt`.
//!
//! In SI, `k = η_a·P[W]/M[kg]` (m²/s³). The paper's `k = 7.9·η_a·P/M` holds only for bhp,
//! long tons and ft/s (7.9 = 550·32.174/2240); applied to kW and tonnes it overstates k
//! 7.9-fold.

use super::ClosedForm;
use crate::error::{check_range, ModelError};
use crate::numeric::golden_section_min;

/// A Searle model: `k` and the initial speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Searle {
    /// `k`, m²/s³.
    pub k_m2ps3: f64,
    /// Initial speed, m/s.
    pub u0_mps: f64,
}

impl Searle {
    /// Checks `k` in (0, 1e4] m²/s³ and `u_0` in [0, 500] km/h.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `k_m2ps3` or `u0_kmh`.
    pub fn new(k_m2ps3: f64, u0_mps: f64) -> Result<Self, ModelError> {
        check_range("k_m2ps3", k_m2ps3, 0.0, true, 1.0e4, false)?;
        check_range("u0_kmh", u0_mps * 3.6, 0.0, false, 500.0, false)?;
        Ok(Self { k_m2ps3, u0_mps })
    }

    /// `k = η_a·P/M` in SI, from power in kW and mass in kg.
    ///
    /// ```
    /// // 100 kW at η_a = 0.7 on 1400 kg: k = 70 000 / 1400 = 50 m²/s³.
    /// let k = accel_model::comparison::searle::Searle::k_from_power(0.7, 100.0, 1400.0);
    /// assert!((k - 50.0).abs() < 1e-12);
    /// ```
    pub fn k_from_power(efficiency: f64, power_kw: f64, mass_kg: f64) -> f64 {
        efficiency * power_kw * 1000.0 / mass_kg
    }

    /// Distance, speed and acceleration at `t_s`: `u = √(u_0² + 2kt)` (Eq 16),
    /// `x = [(u_0² + 2kt)^1.5 − u_0³]/(3k)` (Eq 17–18), `a = k/u` (Eq 19; infinite at rest).
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let Self {
            k_m2ps3: k,
            u0_mps: u0,
        } = *self;
        let s = u0 * u0 + 2.0 * k * t_s;
        let u = s.sqrt();
        ((s * u - u0 * u0 * u0) / (3.0 * k), u, k / u)
    }

    /// Least squares in the speed–time domain (§6). From rest it is closed:
    /// `√(2k) = Σ u√t / Σ t`; from `u_0 > 0` the one-dimensional least squares in `k` is
    /// minimised by golden-section search.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] (field `reference`) when no positive `k` fits.
    pub fn fit(t_s: &[f64], speed_mps: &[f64], u0_mps: f64) -> Result<Self, ModelError> {
        let k = if u0_mps == 0.0 {
            let num: f64 = t_s.iter().zip(speed_mps).map(|(t, u)| u * t.sqrt()).sum();
            let den: f64 = t_s.iter().sum();
            let c = num / den;
            c * c / 2.0
        } else {
            let sse = |k: f64| -> f64 {
                t_s.iter()
                    .zip(speed_mps)
                    .map(|(t, u)| (u - (u0_mps * u0_mps + 2.0 * k * t).sqrt()).powi(2))
                    .sum()
            };
            // SSE is unimodal in ln k: search ln k over [1e−6, 1e4].
            golden_section_min(|l: f64| sse(l.exp()), (1e-6f64).ln(), (1e4f64).ln(), 200).exp()
        };
        Self::new(k, u0_mps).map_err(|e| e.within("reference"))
    }
}

impl ClosedForm for Searle {
    fn at(&self, t_s: f64) -> (f64, f64, f64) {
        Self::at(self, t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn distance_and_speed_satisfy_eq_17() {
        let m = Searle::new(40.0, 2.0).unwrap();
        // Eq 17: u³ = u_0³ + 3kx.
        let (x, u, _) = m.at(17.0);
        assert_relative_eq!(u.powi(3), 8.0 + 3.0 * 40.0 * x, max_relative = 1e-12);
    }

    #[test]
    fn fit_recovers_k_from_rest_and_from_a_rolling_start() {
        let t: Vec<f64> = (1..=60).map(f64::from).collect();
        for u0 in [0.0, 5.0] {
            let truth = Searle::new(33.0, u0).unwrap();
            let u: Vec<f64> = t.iter().map(|&t| truth.at(t).1).collect();
            let fit = Searle::fit(&t, &u, u0).unwrap();
            assert_relative_eq!(fit.k_m2ps3, 33.0, max_relative = 1e-6);
        }
    }
}
