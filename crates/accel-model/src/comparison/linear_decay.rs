//! The linear-decay model (Eq 6–8): `a = a_m·(1 − u/u_e)`.

use super::ClosedForm;
use crate::error::{check_range, ModelError};

/// A linear-decay model: maximum acceleration `a_m` at rest, falling linearly to 0 at `u_e`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearDecay {
    /// `a_m` (the paper's `a0`), m/s².
    pub am_mps2: f64,
    /// `u_e`, m/s.
    pub ue_mps: f64,
    /// Initial speed, m/s.
    pub u0_mps: f64,
}

impl LinearDecay {
    /// Checks `a_m` in (0, 20] m/s², `u_e` in (0, 500] km/h, `u_0` in [0, 500] km/h.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `am_mps2`, `ue_kmh` or `u0_kmh`.
    pub fn new(am_mps2: f64, ue_mps: f64, u0_mps: f64) -> Result<Self, ModelError> {
        check_range("am_mps2", am_mps2, 0.0, true, 20.0, false)?;
        check_range("ue_kmh", ue_mps * 3.6, 0.0, true, 500.0, false)?;
        check_range("u0_kmh", u0_mps * 3.6, 0.0, false, 500.0, false)?;
        Ok(Self {
            am_mps2,
            ue_mps,
            u0_mps,
        })
    }

    /// Distance, speed and acceleration at `t_s` (Eq 6–8):
    /// `u(t) = u_e(1 − e^{−a_m t/u_e}) + u_0·e^{−a_m t/u_e}`,
    /// `x(t) = u_e·t − (u_e²/a_m)(1 − e^{−a_m t/u_e}) + (u_0·u_e/a_m)(1 − e^{−a_m t/u_e})`.
    ///
    /// ```
    /// use accel_model::comparison::linear_decay::LinearDecay;
    /// let m = LinearDecay::new(2.0, 40.0, 0.0).unwrap();
    /// let (_, u, a) = m.at(1e6);
    /// assert!((u - 40.0).abs() < 1e-9 && a.abs() < 1e-9);
    /// ```
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let Self {
            am_mps2: am,
            ue_mps: ue,
            u0_mps: u0,
        } = *self;
        let one_minus_e = -(-am * t_s / ue).exp_m1();
        let u = ue * one_minus_e + u0 * (1.0 - one_minus_e);
        let x = ue * t_s - ue * ue / am * one_minus_e + u0 * ue / am * one_minus_e;
        (x, u, am * (1.0 - u / ue))
    }

    /// Least squares in the acceleration–speed domain (§6): a linear regression of `a` on
    /// `u`; `a_m` = intercept, `u_e = −intercept/slope`.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] (field `reference`) when the regression does not give a
    /// positive intercept and a negative slope.
    pub fn fit(speed_mps: &[f64], accel_mps2: &[f64], u0_mps: f64) -> Result<Self, ModelError> {
        let n = speed_mps.len() as f64;
        let (mu, ma) = (
            speed_mps.iter().sum::<f64>() / n,
            accel_mps2.iter().sum::<f64>() / n,
        );
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for (u, a) in speed_mps.iter().zip(accel_mps2) {
            sxy += (u - mu) * (a - ma);
            sxx += (u - mu) * (u - mu);
        }
        let slope = sxy / sxx;
        let intercept = ma - slope * mu;
        if !(slope < 0.0 && intercept > 0.0) {
            return Err(ModelError::invalid(
                "reference",
                format!("a linear decay cannot be fitted: acceleration against speed has slope {slope:.4e} and intercept {intercept:.4} (needs a negative slope and a positive intercept)"),
            ));
        }
        Self::new(intercept, -intercept / slope, u0_mps).map_err(|e| e.within("reference"))
    }
}

impl ClosedForm for LinearDecay {
    fn at(&self, t_s: f64) -> (f64, f64, f64) {
        Self::at(self, t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn fit_recovers_an_exact_line() {
        let speeds: Vec<f64> = (0..50).map(f64::from).collect();
        let accels: Vec<f64> = speeds.iter().map(|u| 3.0 * (1.0 - u / 60.0)).collect();
        let m = LinearDecay::fit(&speeds, &accels, 0.0).unwrap();
        assert_relative_eq!(m.am_mps2, 3.0, max_relative = 1e-12);
        assert_relative_eq!(m.ue_mps, 60.0, max_relative = 1e-12);
        assert_eq!(
            LinearDecay::fit(&speeds, &speeds, 0.0).unwrap_err().field(),
            "reference"
        );
    }
}
