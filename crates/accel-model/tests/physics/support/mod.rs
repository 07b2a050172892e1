//! What the physics tests share.

pub mod cars;
