//! The physics of Rakha, Snare & Dion (2004), as `docs/model.md` states it.
//!
//! Nothing here knows about HTTP or JSON: pure functions over plain, validated types.
//! Every quantity is SI inside (m, s, m/s, N, W); speeds in km/h appear only where the
//! paper writes them (the force formulas) and in names that say so (`_kmh`).
//!
//! - [`dynamics`]: the Rakha–Lucic vehicle dynamics model (Eq 20–35) and its equilibrium;
//! - [`comparison`]: the models the paper compares it with (Eq 5–19), their calibration and
//!   the five-domain goodness of fit (its Figure 3);
//! - [`following`]: car following with the dynamics cap (Eq 1–4), platoons, queue discharge;
//! - [`build`]: a vehicle from what a form gives of it (a catalogue entry with overrides, the
//!   six inputs inline, published specs), with every estimate and its rule;
//! - [`specs`]: vehicles from published specifications, by documented rules, and
//!   [`vocabulary`], the words of a fleet table;
//! - [`calibration`]: fitting parameters of a scenario to observed runs;
//! - [`fleet`]: a fleet row's prediction, and [`intervals`], its 80 % prediction intervals;
//! - [`kinematics`]: a trajectory of any model on a common time base;
//! - [`profile`]: the maximum acceleration against speed, a(v), for other tools, and
//!   [`energy_model`], an electric car's parameters of SUMO's energy model;
//! - [`table1`]: the 13 test vehicles of the paper's Table 1;
//! - [`numeric`], [`units`], [`error`], [`cancel`]: what the others share.

pub mod build;
pub mod calibration;
pub mod cancel;
pub mod comparison;
pub mod dynamics;
pub mod energy_model;
pub mod error;
pub mod fleet;
pub mod following;
pub mod intervals;
pub mod kinematics;
pub mod numeric;
pub mod profile;
pub mod rules;
pub mod specs;
pub mod table1;
pub mod units;
pub mod vocabulary;

pub use error::ModelError;
pub use kinematics::Kinematics;

/// The README's example, run as a doc test.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
