//! The Rakha–Lucic vehicle dynamics model (§1, Eq 20–35), in the order the paper builds it:
//!
//! - [`vehicle`]: the vehicle's parameters and its two traction limits (Eq 26–28);
//! - [`road`], [`grade`], [`spline`]: the road, its resistance coefficients and altitude
//!   (Eq 29–30), its grade profile (constant, polynomial, the Smart Road of Eq 34, stations);
//! - [`mod@forces`]: tractive force and resistance at one state (Eq 26, 29);
//! - [`driver`]: the driver factor γ (Eq 33) and the smoothing of Eq 35;
//! - [`mod@equilibrium`]: the equilibrium speed `u_f` where `F = R` (§3) and when a run has
//!   reached it;
//! - [`simulation`]: how a run is integrated and when it stops;
//! - `propulsion`: the paper's or the extended traction, one interface for the step loop;
//! - [`step`]: the paper's explicit step (Eq 24–25), the one update every run makes;
//! - [`integrate`]: that step from a scenario to a [`Run`];
//! - [`run`]: what a run holds: its columns and its summary;
//! - [`tally`]: a run's summary kept step by step, without its columns;
//! - [`extended`]: physics beyond the paper, opt-in (docs/model.md §10);
//! - [`time_to_equilibrium`]: `t_f` and `x_f`, the run until the criterion is met;
//! - [`side_by_side`]: many such runs stepped at once, for batches.

pub mod driver;
pub mod equilibrium;
pub mod extended;
pub mod forces;
pub mod grade;
pub mod integrate;
mod propulsion;
pub mod road;
pub mod run;
pub mod side_by_side;
pub mod simulation;
pub mod spline;
pub mod step;
pub mod tally;
pub mod time_to_equilibrium;
pub mod vehicle;

pub use driver::{alpha_for_step, Driver, PAPER_DT_S};
pub use equilibrium::{equilibrium_speed_mps, EquilibriumCriterion};
pub use forces::{forces, CannotClimb, Forces, Limit};
pub use integrate::{simulate, simulate_summary, Scenario};
pub use run::{Run, StopReason, Summary, Trajectory};
pub use side_by_side::equilibria;
pub use simulation::{Simulation, StopCondition, DEFAULT_MAX_STEPS};
pub use time_to_equilibrium::{equilibrium, Equilibrium};
