//! Car following with the dynamics cap (the paper's Eq 1–4 with Eq 30–33): a steady-state
//! rule gives the speed a driver wants at a spacing, the dynamics model caps it at what the
//! vehicle can reach in a step, and collision avoidance caps it at what is safe behind a
//! slower leader. Speed is the control variable, as the paper says.
//!
//! - [`rule`]: the steady-state rules, Pipes (Eq 1) and Van Aerde;
//! - [`driver`]: a driver's car following as given, with its defaults;
//! - [`platoon`]: a leader and followers on one lane, step by step;
//! - [`queue`]: a queue's discharge at a signal, measured as the HCM does.

pub mod driver;
pub mod platoon;
pub mod queue;
pub mod rule;

pub use platoon::{
    run_platoon, Constraint, ConstraintCounts, Dynamics, Follower, Leader, PlatoonRun, Track, Until,
};
pub use queue::{discharge, Discharge};
pub use rule::{Rule, SteadyState};
