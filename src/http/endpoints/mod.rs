//! The endpoints, one file per group; each only translates: parse, resolve the scenario,
//! call the model, encode the answer.

pub mod batch;
pub mod calibrations;
pub mod comparisons;
pub mod dashboard;
pub mod equilibrium;
pub mod fleet;
pub mod fleet_sumo;
pub mod ops;
pub mod platoons;
pub mod polynomial;
pub mod queue_discharge;
pub mod sumo;
pub mod trajectories;
pub mod vehicles;
