//! The polynomial model of Akçelik & Biggs (Eq 9–15), calibrated by `(u_f, x_f, t_f)`.
//!
//! The closed forms of Eq 14 and 15 subtract nearly equal terms as `m → 0` (where `b` of
//! Eq 10 diverges). They are evaluated here in an algebraically identical form in
//! `r = (θ^m − 1)/m = expm1(m·ln θ)/m`, whose terms never cancel:
//! `b·(1 − θ^m)² = 2(m+1)(m+2)·a_avg·r²`, and so on; `m = 0` is then just `r = ln θ`.

use crate::error::ModelError;
use crate::kinematics::Kinematics;
use crate::rules;

/// Inputs of the calibration: final speed, distance and time to reach it, initial speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolynomialInputs {
    /// `u_f`, m/s.
    pub uf_mps: f64,
    /// `x_f`, m.
    pub xf_m: f64,
    /// `t_f`, s.
    pub tf_s: f64,
    /// `u_0`, m/s.
    pub u0_mps: f64,
}

/// A calibrated polynomial model. `valid` is false outside `m > −0.5` (⇔ 1/3 < ρ < 0.8),
/// where the acceleration of Eq 9 is unbounded as t → 0; the numbers are still reported.
#[derive(Debug, Clone, PartialEq)]
pub struct Polynomial {
    /// The inputs.
    pub inputs: PolynomialInputs,
    /// `ρ = (u_avg − u_0)/(u_f − u_0)` (Eq 12).
    pub rho: f64,
    /// `m` (Eq 11), infinite at ρ = 1/3.
    pub m: f64,
    /// `b`, m/s² (Eq 10); `None` where it is infinite (m = 0 or m infinite).
    pub b_mps2: Option<f64>,
    /// `θ_m`, the relative time of peak acceleration (Eq 13); `None` outside `m > −0.5`.
    pub theta_m: Option<f64>,
    /// Whether `m > −0.5`.
    pub valid: bool,
    /// Why the calibration is outside the model's domain, when it is.
    pub invalid_reason: Option<String>,
}

/// `m` from `ρ`, Eq 11 (with the square root the extraction lost):
/// `m = [15 − 27ρ + √(81ρ² − 138ρ + 73)] / (12ρ − 4)`.
///
/// ```
/// use accel_model::comparison::polynomial::{m_from_rho, rho_from_m};
/// assert!((m_from_rho(rho_from_m(1.7)) - 1.7).abs() < 1e-12);
/// ```
pub fn m_from_rho(rho: f64) -> f64 {
    (15.0 - 27.0 * rho + (81.0 * rho * rho - 138.0 * rho + 73.0).sqrt()) / (12.0 * rho - 4.0)
}

/// `ρ` from `m`, the inverse of Eq 11, from integrating Eq 9 twice:
/// `ρ(m) = (2m² + 15m + 19) / (3(m+3)(2m+3))`.
pub fn rho_from_m(m: f64) -> f64 {
    (2.0 * m * m + 15.0 * m + 19.0) / (3.0 * (m + 3.0) * (2.0 * m + 3.0))
}

/// `θ_m = (1 + 2m)^(−1/m)` (Eq 13), `e^−2` at `m = 0`; `None` for `m ≤ −0.5`.
///
/// ```
/// let t = accel_model::comparison::polynomial::theta_m(0.0).unwrap();
/// assert!((t - (-2.0f64).exp()).abs() < 1e-15);
/// ```
pub fn theta_m(m: f64) -> Option<f64> {
    if m.is_nan() || m <= -0.5 {
        return None;
    }
    if m == 0.0 {
        return Some((-2.0f64).exp());
    }
    if m.is_infinite() {
        return Some(1.0);
    }
    Some((-(2.0 * m).ln_1p() / m).exp())
}

impl Polynomial {
    /// Calibrates the model from `(u_f, x_f, t_f, u_0)` (Eq 10–13).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `uf_kmh` (in [0.1, 500] km/h, at least 0.1 km/h above
    /// `u0_kmh`), `xf_m` (in (0, 1e7]), `tf_s` (in [0.1, 1e5]) or `u0_kmh` (in [0, 500)).
    ///
    /// ```
    /// use accel_model::comparison::polynomial::{Polynomial, PolynomialInputs};
    /// // The paper's Intrepid: (169 km/h, 5994 m, 152 s) → ρ = 0.840, m = −0.643: not valid.
    /// let p = Polynomial::calibrate(PolynomialInputs { uf_mps: 169.0 / 3.6, xf_m: 5994.0,
    ///     tf_s: 152.0, u0_mps: 0.0 }).unwrap();
    /// assert!((p.m + 0.643).abs() < 5e-4);
    /// assert!(!p.valid);
    /// ```
    pub fn calibrate(inputs: PolynomialInputs) -> Result<Self, ModelError> {
        let PolynomialInputs {
            uf_mps,
            xf_m,
            tf_s,
            u0_mps,
        } = inputs;
        rules::U0_KMH.check(u0_mps * 3.6)?;
        rules::UF_KMH.check(uf_mps * 3.6)?;
        rules::XF_M.check(xf_m)?;
        rules::TF_S.check(tf_s)?;
        // A margin keeps ρ = (x_f/t_f − u_0)/(u_f − u_0) finite.
        if uf_mps * 3.6 < u0_mps * 3.6 + 0.1 {
            return Err(ModelError::invalid(
                "uf_kmh",
                "must exceed u0_kmh by at least 0.1 km/h",
            ));
        }
        let rho = (xf_m / tf_s - u0_mps) / (uf_mps - u0_mps);
        let m = m_from_rho(rho);
        let valid = m.is_finite() && m > -0.5;
        let a_avg = (uf_mps - u0_mps) / tf_s;
        let b = 2.0 * (m + 1.0) * (m + 2.0) * a_avg / (m * m);
        let invalid_reason = (!valid).then(|| {
            format!(
                "ρ = {rho:.4} lies outside (1/3, 0.8), so m = {m:.4} is not above −0.5: the acceleration of Eq 9 is unbounded as t → 0{}",
                if m > -1.0 {
                    " (speeds and distances stay finite)"
                } else {
                    "; speeds are unbounded too, so no trajectory is given"
                }
            )
        });
        Ok(Self {
            inputs,
            rho,
            m,
            b_mps2: b.is_finite().then_some(b),
            theta_m: if valid { theta_m(m) } else { None },
            valid,
            invalid_reason,
        })
    }

    /// Whether Eq 14–15 give finite speeds and distances (`−1 < m < ∞`).
    pub fn has_trajectory(&self) -> bool {
        self.m.is_finite() && self.m > -1.0
    }

    /// Distance (m), speed (m/s) and acceleration (m/s²) at time `t_s` (Eq 9, 14, 15);
    /// held at `u_f` with zero acceleration after `t_f`.
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let PolynomialInputs {
            uf_mps,
            xf_m,
            tf_s,
            u0_mps,
        } = self.inputs;
        let m = self.m;
        let a_avg = (uf_mps - u0_mps) / tf_s;
        if t_s >= tf_s {
            return (xf_m + uf_mps * (t_s - tf_s), uf_mps, 0.0);
        }
        if t_s <= 0.0 {
            let a0 = if m > -0.5 {
                0.0
            } else if m == -0.5 {
                // Eq 9 at m = −0.5 is b·(θ^0.5 − 1)²·... → b as θ → 0.
                2.0 * (m + 1.0) * (m + 2.0) * a_avg / (m * m)
            } else {
                f64::INFINITY
            };
            return (0.0, u0_mps, a0);
        }
        let theta = t_s / tf_s;
        let ln = theta.ln();
        let r = if m == 0.0 { ln } else { (m * ln).exp_m1() / m };
        let accel = 2.0 * (m + 1.0) * (m + 2.0) * a_avg * theta * r * r;
        let speed = u0_mps + tf_s * a_avg * theta * theta * (1.0 - 2.0 * r + (m + 2.0) * r * r);
        let d = (m + 3.0) * (2.0 * m + 3.0);
        let bracket = (2.0 * m * m + 15.0 * m + 19.0) / (6.0 * d) - (3.0 * m + 5.0) * r / d
            + (m + 2.0) * r * r / (2.0 * (2.0 * m + 3.0));
        let x = u0_mps * t_s + tf_s * tf_s * theta.powi(3) * 2.0 * a_avg * bracket;
        (x, speed, accel)
    }

    /// The model on the grid `0, dt, 2dt, …` up to `t_end_s`, or `None` where Eq 14–15 are
    /// unbounded (`m ≤ −1`).
    pub fn trajectory(&self, dt_s: f64, t_end_s: f64) -> Option<Kinematics> {
        self.has_trajectory()
            .then(|| Kinematics::sample(dt_s, t_end_s, |t| self.at(t)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn model(uf_kmh: f64, xf: f64, tf: f64, u0_kmh: f64) -> Polynomial {
        Polynomial::calibrate(PolynomialInputs {
            uf_mps: uf_kmh / 3.6,
            xf_m: xf,
            tf_s: tf,
            u0_mps: u0_kmh / 3.6,
        })
        .unwrap()
    }

    /// Eq 9, 10, 14, 15 as printed (with the corrections of docs/model.md), for checking the
    /// cancellation-free form against.
    fn paper_forms(p: &Polynomial, t: f64) -> (f64, f64, f64) {
        let PolynomialInputs {
            uf_mps,
            tf_s,
            u0_mps,
            ..
        } = p.inputs;
        let m = p.m;
        let b = p.b_mps2.unwrap();
        let th = t / tf_s;
        let a = b * th * (1.0 - th.powf(m)).powi(2);
        let u = u0_mps
            + tf_s
                * b
                * th
                * th
                * (0.5 - 2.0 * th.powf(m) / (m + 2.0) + th.powf(2.0 * m) / (2.0 * m + 2.0));
        let x = u0_mps * t
            + tf_s
                * tf_s
                * b
                * th.powi(3)
                * (1.0 / 6.0 - 2.0 * th.powf(m) / ((m + 2.0) * (m + 3.0))
                    + th.powf(2.0 * m) / ((2.0 * m + 2.0) * (2.0 * m + 3.0)));
        let _ = uf_mps;
        (x, u, a)
    }

    #[test]
    fn eq11_inverts_rho_across_the_domain() {
        for k in 0..=400 {
            let m = -0.49 + 0.05 * f64::from(k); // −0.49 … 19.5
            assert_relative_eq!(m_from_rho(rho_from_m(m)), m, max_relative = 1e-9);
        }
        // The domain's ends: ρ(−0.5) = 0.8, ρ(∞) = 1/3.
        assert_relative_eq!(rho_from_m(-0.5), 0.8, epsilon = 1e-15);
        assert_relative_eq!(rho_from_m(1e9), 1.0 / 3.0, epsilon = 1e-8);
    }

    #[test]
    fn reaches_uf_and_xf_at_tf() {
        for (uf, xf, tf, u0) in [
            (100.0, 400.0, 25.0, 0.0),
            (120.0, 700.0, 30.0, 20.0),
            (90.0, 480.0, 26.0, 0.0),
        ] {
            let p = model(uf, xf, tf, u0);
            assert!(p.valid, "{p:?}");
            let (x, u, a) = p.at(tf * (1.0 - 1e-12));
            assert_relative_eq!(u * 3.6, uf, max_relative = 1e-9);
            assert_relative_eq!(x, xf, max_relative = 1e-9);
            assert!(a.abs() < 1e-6);
        }
    }

    #[test]
    fn matches_the_printed_forms_away_from_m_zero() {
        // ρ = 0.5 gives m = 1.5 (Eq 11: [15 − 13.5 + √(20.25 − 69 + 73)]/2 = (1.5 + 4.924)/2).
        let p = model(100.0, 0.5 * 100.0 / 3.6 * 40.0, 40.0, 0.0);
        assert_relative_eq!(p.m, (1.5 + 24.25f64.sqrt()) / 2.0, max_relative = 1e-12);
        for k in 1..40 {
            let t = f64::from(k);
            let (x, u, a) = p.at(t);
            let (xe, ue, ae) = paper_forms(&p, t);
            assert_relative_eq!(x, xe, max_relative = 1e-10);
            assert_relative_eq!(u, ue, max_relative = 1e-10);
            assert_relative_eq!(a, ae, max_relative = 1e-10);
        }
    }

    #[test]
    fn theta_m_is_the_argmax_of_the_acceleration() {
        for rho in [0.4, 0.5, 0.6, 0.7, 0.75] {
            let p = model(100.0, rho * 100.0 / 3.6 * 30.0, 30.0, 0.0);
            let tm = p.theta_m.unwrap() * 30.0;
            let (_, _, peak) = p.at(tm);
            for k in 1..3000 {
                let (_, _, a) = p.at(f64::from(k) * 0.01);
                assert!(
                    a <= peak * (1.0 + 1e-12),
                    "ρ={rho}: a({}) = {a} > {peak}",
                    f64::from(k) * 0.01
                );
            }
        }
    }

    #[test]
    fn smooth_through_m_zero() {
        // ρ = 19/27 gives m = 0, where b diverges; the model stays continuous in m.
        let tf = 30.0;
        let p0 = model(100.0, 19.0 / 27.0 * 100.0 / 3.6 * tf, tf, 0.0);
        assert!(p0.m.abs() < 1e-9);
        let p1 = model(100.0, (19.0 / 27.0 + 1e-7) * 100.0 / 3.6 * tf, tf, 0.0);
        for k in 1..30 {
            let (x0, u0, a0) = p0.at(f64::from(k));
            let (x1, u1, a1) = p1.at(f64::from(k));
            assert_relative_eq!(x0, x1, max_relative = 1e-5);
            assert_relative_eq!(u0, u1, max_relative = 1e-5);
            assert_relative_eq!(a0, a1, max_relative = 1e-5);
        }
    }

    #[test]
    fn degenerate_inputs_are_refused_not_infinite() {
        let calibrate = |uf: f64, xf: f64, tf: f64, u0: f64| {
            Polynomial::calibrate(PolynomialInputs {
                uf_mps: uf / 3.6,
                xf_m: xf,
                tf_s: tf,
                u0_mps: u0 / 3.6,
            })
        };
        assert_eq!(
            calibrate(169.0, 5994.0, 5e-324, 0.0).unwrap_err().field(),
            "tf_s"
        );
        assert_eq!(
            calibrate(50.0, 100.0, 10.0, 49.95).unwrap_err().field(),
            "uf_kmh"
        );
        // At the bounds every number is finite.
        let p = calibrate(0.1, 1.0e7, 0.1, 0.0).unwrap();
        assert!(p.rho.is_finite() && p.m.is_finite() && !p.valid);
    }

    #[test]
    fn the_papers_intrepid_is_outside_the_domain() {
        // docs/model.md §4: (169 km/h, 5994 m, 152 s) → ρ = 0.840, m = −0.643.
        let p = model(169.0, 5994.0, 152.0, 0.0);
        assert_relative_eq!(p.rho, 5994.0 / 152.0 / (169.0 / 3.6), max_relative = 1e-12);
        assert!((p.rho - 0.840).abs() < 5e-4);
        assert!((p.m + 0.643).abs() < 5e-4);
        assert!(!p.valid && p.theta_m.is_none());
        assert!(p.invalid_reason.as_deref().unwrap().contains("−0.5"));
        // m > −1: the speeds stay finite and still reach u_f at t_f.
        assert!(p.has_trajectory());
        let (x, u, _) = p.at(152.0 - 1e-9);
        assert_relative_eq!(u * 3.6, 169.0, max_relative = 1e-7);
        assert_relative_eq!(x, 5994.0, max_relative = 1e-7);
        assert!(p.at(1e-6).2 > 50.0); // unbounded as t → 0
    }
}
