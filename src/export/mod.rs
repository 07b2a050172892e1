//! What the service exports for other tools: the dynamics model's acceleration profile
//! ([`accel_model::profile`]) as an Eclipse SUMO `<vType>` ([`sumo`]).

pub mod sumo;
