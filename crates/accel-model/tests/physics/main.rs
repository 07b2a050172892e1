//! The physics tests, one binary: the model against docs/model.md §9 (closed forms,
//! identities between models, the paper's own figures, properties), on the paper's Table 1
//! ([`accel_model::table1`]).

mod support;

mod electric;
mod electric_split;
mod energy_model;
mod extended;
mod following;
mod governed;
mod model;
mod summary_run;
