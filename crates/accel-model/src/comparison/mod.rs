//! The models the paper compares the dynamics model with, and the comparison itself (§2, §6):
//!
//! - [`polynomial`]: Akçelik & Biggs (Eq 9–15), calibrated by `(u_f, x_f, t_f)`;
//! - [`dual_regime`]: constant acceleration in two regimes (Eq 5);
//! - [`linear_decay`]: acceleration falling linearly with speed (Eq 6–8);
//! - [`searle`]: constant power (Eq 16–19);
//! - [`fit`]: fitting them to a reference and the five-domain RMSE;
//! - [`compare`]: the paper's Figure 3 procedure, all five on one scenario.

pub mod compare;
pub mod dual_regime;
pub mod fit;
pub mod linear_decay;
pub mod polynomial;
pub mod searle;

use crate::kinematics::Kinematics;

/// A model given in closed form: distance, speed and acceleration at any time.
pub trait ClosedForm {
    /// `(x, u, a)` at `t_s`: m, m/s, m/s².
    fn at(&self, t_s: f64) -> (f64, f64, f64);

    /// The model on the grid `0, dt, …, t_end_s`.
    fn trajectory(&self, dt_s: f64, t_end_s: f64) -> Kinematics {
        Kinematics::sample(dt_s, t_end_s, |t| self.at(t))
    }
}

#[cfg(test)]
mod tests {
    use super::linear_decay::LinearDecay;
    use super::searle::Searle;
    use crate::numeric::check_against_rk4;

    #[test]
    fn closed_forms_match_integrating_their_own_laws() {
        // RK4 on du/dt = a(u), dx/dt = u against each closed form: linear decay
        // a = a_m(1 − u/u_e) (Eq 6–8), Searle a = k/u from u_0 = 2 m/s (Eq 16–19).
        let ld = LinearDecay::new(2.4, 45.0, 3.0).unwrap();
        check_against_rk4(
            |t| ld.at(t),
            |u| 2.4 * (1.0 - u / 45.0),
            3.0,
            60_000,
            5000,
            1e-10,
        );
        let searle = Searle::new(40.0, 2.0).unwrap();
        check_against_rk4(|t| searle.at(t), |u| 40.0 / u, 2.0, 30_000, 3000, 1e-9);
    }
}
