//! What drives a run's step: the paper's traction (Eq 26, 29, 33) or the extended physics'
//! (docs/model.md §10, in [`super::extended`]), behind one interface so that the step loop
//! of [`super::integrate`] is the same for both, without a branch on which.

use super::forces::{forces, Forces};
use super::road::Road;
use super::vehicle::Vehicle;

/// The traction of one step.
pub(crate) trait Propulsion {
    /// Whether [`Propulsion::at`] reads the step's time (the extended physics' shifts do).
    const READS_TIME: bool;

    /// At speed `v` (m/s) on `grade` (fraction) at time `t` (s): the forces, the driver's
    /// acceleration from them (m/s², γ applied) and whether a gear shift is in progress.
    fn at(&mut self, v: f64, grade: f64, t: f64) -> (Forces, f64, bool);
}

/// The paper's model: `a = γ·(F − R)/M` (Eq 26, 29, 33).
pub(crate) struct Paper<'a> {
    /// The vehicle.
    pub vehicle: &'a Vehicle,
    /// The road.
    pub road: &'a Road,
    /// `γ/M`, 1/kg.
    pub gamma_over_m: f64,
}

impl Propulsion for Paper<'_> {
    const READS_TIME: bool = false;

    #[inline(always)]
    fn at(&mut self, v: f64, grade: f64, _t: f64) -> (Forces, f64, bool) {
        let f = forces(self.vehicle, self.road, v, grade);
        (f, self.gamma_over_m * f.net_n(), false)
    }
}
