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
