//! The vehicle: engine power, efficiency, mass, tractive axle, aerodynamics, power factor
//! (Eq 26–28).

use super::extended::Extension;
use crate::error::ModelError;
use crate::rules;
use crate::units::{kmh_to_mps, mps_to_kmh, G_MPS2};
use std::sync::Arc;

/// The power factor β of Eq 26.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PowerFactor {
    /// A constant β (the paper's conclusion: 1.0 suffices for light-duty vehicles; field
    /// values 0.9–1.0).
    Constant {
        /// β, dimensionless, in (0, 1].
        beta: f64,
    },
    /// The variable factor of Eq 27, rising linearly from `1/u_p` at rest to 1 at `u_p`.
    Variable {
        /// `u_p`, km/h: the speed at which full power is reached.
        max_power_speed_kmh: f64,
    },
}

impl PowerFactor {
    /// The constant factor β = 1.
    pub const FULL: Self = Self::Constant { beta: 1.0 };

    /// β at speed `u` (km/h). Eq 27: `β(u) = (1/u_p)·[1 + min(u, u_p)·(1 − 1/u_p)]`.
    ///
    /// ```
    /// use accel_model::dynamics::vehicle::PowerFactor;
    /// let pf = PowerFactor::Variable { max_power_speed_kmh: 100.0 };
    /// assert!((pf.beta(0.0) - 0.01).abs() < 1e-12);
    /// assert!((pf.beta(100.0) - 1.0).abs() < 1e-12);
    /// assert!((pf.beta(150.0) - 1.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn beta(&self, speed_kmh: f64) -> f64 {
        match *self {
            Self::Constant { beta } => beta,
            Self::Variable {
                max_power_speed_kmh: up,
            } => (1.0 + speed_kmh.min(up) * (1.0 - 1.0 / up)) / up,
        }
    }

    /// `u_p` from Eq 28: `u_p = 1164·w^−0.75`, `w = M/P` in kg/kW. Fitted on trucks: on cars
    /// it gives 97–189 km/h and runs far slower than observed.
    ///
    /// ```
    /// // Dodge Intrepid: 2040 kg, 120.1 kW → w = 16.99 kg/kW → u_p ≈ 140 km/h.
    /// let up = accel_model::dynamics::vehicle::PowerFactor::eq28_max_power_speed_kmh(2040.0, 120.1);
    /// assert!((up - 1164.0 * (2040.0f64 / 120.1).powf(-0.75)).abs() < 1e-9);
    /// ```
    pub fn eq28_max_power_speed_kmh(mass_kg: f64, power_kw: f64) -> f64 {
        1164.0 * (mass_kg / power_kw).powf(-0.75)
    }
}

/// Everything that defines a vehicle, unchecked: build a [`Vehicle`] from it with
/// [`Vehicle::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSpec {
    /// Engine power `P`, kW.
    pub power_kw: f64,
    /// Efficiency `η` (Table 1's "engine efficiency", the equations' "transmission efficiency").
    pub efficiency: f64,
    /// Mass `M`, kg (with passengers).
    pub mass_kg: f64,
    /// Fraction of the mass on the tractive axle, `f_ta` (1.0 for 4WD).
    pub tractive_axle_fraction: f64,
    /// Frontal area `A_f`, m².
    pub frontal_area_m2: f64,
    /// Drag coefficient `C_d`.
    pub drag_coefficient: f64,
    /// The power factor β.
    pub power_factor: PowerFactor,
}

/// A valid vehicle: every field finite and within its physical range; with an
/// [`Extension`], it runs the extended physics (docs/model.md §10), else the paper's.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    spec: VehicleSpec,
    extension: Option<Arc<Extension>>,
}

impl Vehicle {
    /// Checks every field of `spec`.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the first field out of range: `power_kw` in (0, 5000],
    /// `efficiency` in (0, 1], `mass_kg` in [10, 100000], `tractive_axle_fraction` in (0, 1],
    /// `frontal_area_m2` in (0, 50], `drag_coefficient` in (0, 3], `power_factor/beta` in
    /// (0, 1], `power_factor/max_power_speed_kmh` in [1, 500].
    ///
    /// ```
    /// use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
    /// let spec = VehicleSpec { power_kw: 120.1, efficiency: 0.68, mass_kg: 2040.0,
    ///     tractive_axle_fraction: 0.535, frontal_area_m2: 2.30, drag_coefficient: 0.31,
    ///     power_factor: PowerFactor::FULL };
    /// assert!(Vehicle::new(spec.clone()).is_ok());
    /// let err = Vehicle::new(VehicleSpec { mass_kg: -1.0, ..spec }).unwrap_err();
    /// assert_eq!(err.field(), "mass_kg");
    /// ```
    pub fn new(spec: VehicleSpec) -> Result<Self, ModelError> {
        rules::POWER_KW.check(spec.power_kw)?;
        rules::EFFICIENCY.check(spec.efficiency)?;
        rules::MASS_KG.check(spec.mass_kg)?;
        rules::TRACTIVE_AXLE_FRACTION.check(spec.tractive_axle_fraction)?;
        rules::FRONTAL_AREA_M2.check(spec.frontal_area_m2)?;
        rules::DRAG_COEFFICIENT.check(spec.drag_coefficient)?;
        match spec.power_factor {
            PowerFactor::Constant { beta } => {
                rules::POWER_FACTOR_BETA.check(beta)?;
            }
            PowerFactor::Variable {
                max_power_speed_kmh,
            } => {
                rules::MAX_POWER_SPEED_KMH.check(max_power_speed_kmh)?;
            }
        }
        Ok(Self {
            spec,
            extension: None,
        })
    }

    /// The same vehicle under the extended physics.
    #[must_use]
    pub fn with_extension(mut self, extension: Extension) -> Self {
        self.extension = Some(Arc::new(extension));
        self
    }

    /// The checked parameters.
    pub fn spec(&self) -> &VehicleSpec {
        &self.spec
    }

    /// The extended physics, if any (none: the paper's model).
    pub fn extension(&self) -> Option<&Extension> {
        self.extension.as_deref()
    }

    /// Mass on the tractive axle `M_ta = f_ta·M`, kg.
    #[inline]
    pub fn tractive_mass_kg(&self) -> f64 {
        self.spec.tractive_axle_fraction * self.spec.mass_kg
    }

    /// The friction limit of the tractive force, `9.8066·M_ta·μ`, N (Eq 26, second term).
    #[inline]
    pub fn friction_limit_n(&self, friction_coefficient: f64) -> f64 {
        G_MPS2 * self.tractive_mass_kg() * friction_coefficient
    }

    /// The power limit of the tractive force at `speed_mps`, N (Eq 26, first term):
    /// `3600·η·β·P/u` with `u` in km/h, i.e. `1000·η·β·P/v`; infinite at rest.
    #[inline]
    pub fn power_limit_n(&self, speed_mps: f64) -> f64 {
        let beta = self.spec.power_factor.beta(mps_to_kmh(speed_mps));
        1000.0 * self.spec.efficiency * beta * self.spec.power_kw / speed_mps
    }

    /// The lowest speed (m/s) at which the power limit is no larger than the friction limit:
    /// where the tractive force changes from friction- to power-limited. `None` if the power
    /// limit stays above the friction limit up to 500 km/h.
    pub fn crossover_speed_mps(&self, friction_coefficient: f64) -> Option<f64> {
        let friction = self.friction_limit_n(friction_coefficient);
        let excess = |v: f64| self.power_limit_n(v) - friction;
        // power/v strictly decreases (also with the variable β of Eq 27), so bisect.
        let (mut lo, mut hi) = (1e-9, kmh_to_mps(500.0));
        if excess(hi) > 0.0 {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if excess(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        Some(hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    pub(crate) fn intrepid() -> Vehicle {
        crate::table1::vehicle("dodge-intrepid-1995").unwrap()
    }

    #[test]
    fn friction_limit_is_g_m_ta_mu() {
        // Intrepid: 9.8066 · 0.535 · 2040 · 0.6 = 6421.76 N (hand calculation).
        assert_relative_eq!(intrepid().friction_limit_n(0.6), 6421.7538, epsilon = 1e-3);
    }

    #[test]
    fn power_limit_is_3600_eta_beta_p_over_u() {
        // At u = 100 km/h: 3600 · 0.68 · 120.1 / 100 = 2940.05 N (Eq 26 in km/h).
        let v = kmh_to_mps(100.0);
        assert_relative_eq!(intrepid().power_limit_n(v), 2940.048, epsilon = 1e-6);
    }

    #[test]
    fn crossover_is_where_the_limits_meet() {
        // 1000·η·P / (g·M_ta·μ) = 81668 / (9.8066·0.535·2040·0.6) = 12.71740 m/s.
        let v = intrepid().crossover_speed_mps(0.6).unwrap();
        assert_relative_eq!(
            v,
            81668.0 / (9.8066 * 0.535 * 2040.0 * 0.6),
            max_relative = 1e-10
        );
    }

    #[test]
    fn eq27_rises_linearly_to_one() {
        let pf = PowerFactor::Variable {
            max_power_speed_kmh: 50.0,
        };
        assert_relative_eq!(pf.beta(0.0), 1.0 / 50.0);
        assert_relative_eq!(pf.beta(25.0), (1.0 + 25.0 * (1.0 - 0.02)) / 50.0);
        assert_relative_eq!(pf.beta(50.0), 1.0);
    }

    #[test]
    fn every_field_is_checked() {
        let ok = intrepid().spec().clone();
        let cases: Vec<(&str, VehicleSpec)> = vec![
            (
                "power_kw",
                VehicleSpec {
                    power_kw: 0.0,
                    ..ok.clone()
                },
            ),
            (
                "efficiency",
                VehicleSpec {
                    efficiency: 1.01,
                    ..ok.clone()
                },
            ),
            (
                "mass_kg",
                VehicleSpec {
                    mass_kg: f64::NAN,
                    ..ok.clone()
                },
            ),
            (
                "tractive_axle_fraction",
                VehicleSpec {
                    tractive_axle_fraction: 0.0,
                    ..ok.clone()
                },
            ),
            (
                "frontal_area_m2",
                VehicleSpec {
                    frontal_area_m2: f64::INFINITY,
                    ..ok.clone()
                },
            ),
            (
                "drag_coefficient",
                VehicleSpec {
                    drag_coefficient: -0.3,
                    ..ok.clone()
                },
            ),
            (
                "power_factor/beta",
                VehicleSpec {
                    power_factor: PowerFactor::Constant { beta: 1.5 },
                    ..ok.clone()
                },
            ),
            (
                "power_factor/max_power_speed_kmh",
                VehicleSpec {
                    power_factor: PowerFactor::Variable {
                        max_power_speed_kmh: 0.5,
                    },
                    ..ok.clone()
                },
            ),
        ];
        for (field, spec) in cases {
            assert_eq!(Vehicle::new(spec).unwrap_err().field(), field);
        }
    }
}
