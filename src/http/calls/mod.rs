//! What `POST /v1/batch` (`endpoints/batch.rs`) is made of: its items read line by line as
//! they stream in ([`lines`]), and the calls an endpoint's own code answers without the
//! router ([`direct`]).

pub mod direct;
pub mod lines;
