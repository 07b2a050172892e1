//! What the service exports for other tools: the dynamics model's maximum acceleration
//! against speed ([`profile`]) and that profile as an Eclipse SUMO `<vType>` ([`sumo`]).

pub mod profile;
pub mod sumo;
