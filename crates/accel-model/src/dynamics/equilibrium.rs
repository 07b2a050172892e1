//! Equilibrium speed (§3): the speed `u_f` at which `F(u) = R(u)` on a constant grade, and
//! the criteria that say when a run has reached it.

use super::forces::{forces, CannotClimb};
use super::road::Road;
use super::vehicle::Vehicle;
use crate::error::ModelError;
use crate::numeric::illinois_root;
use crate::rules;
use crate::units::mps_to_kmh;

/// The default criterion's threshold: the first step with |acceleration| below this, m/s².
pub const DEFAULT_ACCEL_THRESHOLD_MPS2: f64 = 0.005;

/// The equilibrium speed `u_f` (m/s) on a constant `grade` (fraction): the unique root of
/// `F(v) − R(v)` for `v > 0`, which strictly decreases there (Eq 26, 29), found by
/// regula falsi (Illinois) in a bracket, to 1e−12 relative.
///
/// # Errors
/// [`CannotClimb`] when `F ≤ R` at rest.
///
/// ```
/// use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
/// use accel_model::dynamics::{equilibrium::equilibrium_speed_mps, road::Road};
/// // Table 1: the 1995 Dodge Intrepid.
/// let intrepid = Vehicle::new(VehicleSpec { power_kw: 120.1, efficiency: 0.68, mass_kg: 2040.0,
///     tractive_axle_fraction: 0.535, frontal_area_m2: 2.3, drag_coefficient: 0.31,
///     power_factor: PowerFactor::FULL }).unwrap();
/// // docs/model.md §9: 192.8 km/h on a flat road with C_h = 1.
/// let uf = equilibrium_speed_mps(&intrepid, &Road::flat(), 0.0).unwrap() * 3.6;
/// assert!((uf - 192.8).abs() < 0.05);
/// ```
pub fn equilibrium_speed_mps(
    vehicle: &Vehicle,
    road: &Road,
    grade: f64,
) -> Result<f64, CannotClimb> {
    if let Some(ext) = vehicle.extension() {
        return super::extended::extended_equilibrium_speed_mps(vehicle, road, ext, grade);
    }
    let net = |v: f64| forces(vehicle, road, v, grade).net_n();
    let at_rest = forces(vehicle, road, 0.0, grade);
    if at_rest.net_n() <= 0.0 {
        return Err(CannotClimb {
            grade_percent: grade * 100.0,
            tractive_n: at_rest.tractive_n,
            resistance_n: at_rest.resistance_n(),
        });
    }
    let (mut a, mut fa) = (0.0, at_rest.net_n());
    let mut b = 50.0;
    let mut fb = net(b);
    while fb > 0.0 {
        // Aerodynamic drag grows as v²: some speed below 1e4 m/s always has F < R.
        a = b;
        fa = fb;
        b *= 2.0;
        fb = net(b);
        if b > 1.0e4 {
            break;
        }
    }
    Ok(illinois_root(net, (a, fa), (b, fb), 1e-12, 200))
}

/// Whether a run can reach `speed_mps` under a top speed of `ceiling_mps` (an equilibrium
/// speed): below it, or at it where the ceiling is the maker's limit, which a governed car
/// reaches (its step lands on the limit, Eq 13.4), while it only tends to its own equilibrium.
///
/// ```
/// use accel_model::dynamics::equilibrium::reaches;
/// use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
/// let car = Vehicle::new(VehicleSpec { power_kw: 120.1, efficiency: 0.68, mass_kg: 2040.0,
///     tractive_axle_fraction: 0.535, frontal_area_m2: 2.3, drag_coefficient: 0.31,
///     power_factor: PowerFactor::FULL }).unwrap();
/// assert!(reaches(&car, 50.0, 53.0));
/// assert!(!reaches(&car, 53.0, 53.0)); // no limit: u_f is tended to, never reached
/// ```
pub fn reaches(vehicle: &Vehicle, speed_mps: f64, ceiling_mps: f64) -> bool {
    let limit = vehicle
        .extension()
        .and_then(super::extended::Extension::top_speed_limit_mps);
    reaches_under(limit, speed_mps, ceiling_mps)
}

/// [`reaches`] for a vehicle whose maker's limit is `limit_mps` (none: no limit).
pub(crate) fn reaches_under(limit_mps: Option<f64>, speed_mps: f64, ceiling_mps: f64) -> bool {
    speed_mps < ceiling_mps || (speed_mps == ceiling_mps && limit_mps == Some(ceiling_mps))
}

/// When a run counts as having reached the equilibrium (§3). The equilibrium is reached
/// only asymptotically, so `t_f` and `x_f` depend on this choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EquilibriumCriterion {
    /// The first step whose |acceleration| is below this (m/s²). Default: 0.005.
    AccelBelow {
        /// m/s², > 0.
        accel_mps2: f64,
    },
    /// The first step within this many km/h of `u_f`.
    WithinKmh {
        /// km/h, > 0.
        speed_kmh: f64,
    },
    /// The first step within `(1 − fraction)·u_f` of `u_f` (from rest: at `fraction·u_f`).
    FractionOfSpeed {
        /// In (0, 1).
        fraction: f64,
    },
}

impl Default for EquilibriumCriterion {
    fn default() -> Self {
        Self::AccelBelow {
            accel_mps2: DEFAULT_ACCEL_THRESHOLD_MPS2,
        }
    }
}

impl EquilibriumCriterion {
    /// Checks the criterion's number: `accel_below_mps2` in (0, 10], `within_kmh` in
    /// (0, 100], `fraction` in (0, 1).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the field.
    pub fn check(&self) -> Result<(), ModelError> {
        match *self {
            Self::AccelBelow { accel_mps2 } => {
                rules::ACCEL_BELOW_MPS2.check(accel_mps2)?;
            }
            Self::WithinKmh { speed_kmh } => {
                rules::WITHIN_KMH.check(speed_kmh)?;
            }
            Self::FractionOfSpeed { fraction } => {
                rules::FRACTION.check(fraction)?;
            }
        }
        Ok(())
    }

    /// Whether the criterion needs `u_f` (the speed-based ones do).
    pub fn needs_equilibrium_speed(&self) -> bool {
        !matches!(self, Self::AccelBelow { .. })
    }

    /// Whether a state with acceleration `a` (m/s²) and speed `v` (m/s) meets it, given the
    /// equilibrium speed `uf` (m/s) for the speed-based criteria.
    #[inline]
    pub fn is_met(&self, a: f64, v: f64, uf: Option<f64>) -> bool {
        match (*self, uf) {
            (Self::AccelBelow { accel_mps2 }, _) => a.abs() < accel_mps2,
            (Self::WithinKmh { speed_kmh }, Some(uf)) => mps_to_kmh((v - uf).abs()) <= speed_kmh,
            (Self::FractionOfSpeed { fraction }, Some(uf)) => {
                (v - uf).abs() <= (1.0 - fraction) * uf
            }
            _ => false,
        }
    }

    /// A one-line description, e.g. `acceleration below 0.005 m/s²`.
    pub fn describe(&self) -> String {
        match *self {
            Self::AccelBelow { accel_mps2 } => {
                format!("first step with |acceleration| below {accel_mps2} m/s²")
            }
            Self::WithinKmh { speed_kmh } => {
                format!("first step within {speed_kmh} km/h of the equilibrium speed")
            }
            Self::FractionOfSpeed { fraction } => {
                format!(
                    "first step within {} % of the equilibrium speed",
                    (1.0 - fraction) * 100.0
                )
            }
        }
    }
}
