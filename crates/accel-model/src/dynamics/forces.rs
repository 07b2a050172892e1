//! The forces on the vehicle (Eq 26, 29): the tractive force, the lesser of the power and
//! friction limits, against aerodynamic, rolling and grade resistance.

use super::road::Road;
use super::vehicle::Vehicle;
use crate::units::{mps_to_kmh, C1, G_MPS2};

crate::vocabulary::words! {
    /// Which limit sets the tractive force (Eq 26).
    #[schema = "LimitName"]
    pub enum Limit {
        /// `3600·η·β·P/u`: the engine's power.
        Power = "power",
        /// `9.8066·M_ta·μ`: tyre–pavement friction.
        Friction = "friction",
        /// No traction while the gear changes (extended physics only, docs/model.md §10.5).
        Shift = "shift",
        /// The drive holds the maker's top-speed limit (extended physics only, docs/electric.md).
        SpeedLimit = "speed_limit",
    }
}

/// The forces on the vehicle at one speed and grade, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forces {
    /// Tractive force `F = min(power limit, friction limit)` (Eq 26).
    pub tractive_n: f64,
    /// The limit that sets `F`.
    pub limit: Limit,
    /// Aerodynamic resistance `c1·C_d·C_h·A_f·u²` (Eq 29).
    pub aero_n: f64,
    /// Rolling resistance `9.8066·M·(C_r/1000)·(c2·u + c3)` (Eq 29, with the `/1000` the
    /// paper omits).
    pub rolling_n: f64,
    /// Grade resistance `9.8066·M·G` (Eq 29, `sin θ ≈ G`).
    pub grade_n: f64,
}

impl Forces {
    /// Total resistance `R = aero + rolling + grade`, N (Eq 29).
    #[inline]
    pub fn resistance_n(&self) -> f64 {
        self.aero_n + self.rolling_n + self.grade_n
    }

    /// Net force `F − R`, N.
    #[inline]
    pub fn net_n(&self) -> f64 {
        self.tractive_n - self.resistance_n()
    }
}

/// The vehicle cannot climb the grade: at rest, friction-limited traction does not exceed the
/// resistance.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the vehicle cannot climb a {grade_percent:.4} % grade: at rest its tractive force {tractive_n:.1} N does not exceed the resistance {resistance_n:.1} N")]
pub struct CannotClimb {
    /// The grade, percent.
    pub grade_percent: f64,
    /// Tractive force at rest (the friction limit), N.
    pub tractive_n: f64,
    /// Resistance at rest, N.
    pub resistance_n: f64,
}

/// Tractive force and the three resistance parts at `speed_mps` on grade `grade` (fraction).
///
/// ```
/// use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
/// use accel_model::dynamics::{forces, road::Road, Limit};
/// // Table 1: the 1995 Dodge Intrepid.
/// let intrepid = Vehicle::new(VehicleSpec { power_kw: 120.1, efficiency: 0.68, mass_kg: 2040.0,
///     tractive_axle_fraction: 0.535, frontal_area_m2: 2.3, drag_coefficient: 0.31,
///     power_factor: PowerFactor::FULL }).unwrap();
/// let f = forces(&intrepid, &Road::flat(), 0.0, 0.0);
/// assert_eq!(f.limit, Limit::Friction); // at rest the power term is infinite (Eq 26)
/// assert!((f.tractive_n - 9.8066 * 0.535 * 2040.0 * 0.6).abs() < 1e-9);
/// ```
#[inline]
pub fn forces(vehicle: &Vehicle, road: &Road, speed_mps: f64, grade: f64) -> Forces {
    let r = road.spec();
    let friction = vehicle.friction_limit_n(r.friction_coefficient);
    let (tractive_n, limit) = if speed_mps > 0.0 {
        let power = vehicle.power_limit_n(speed_mps);
        if power < friction {
            (power, Limit::Power)
        } else {
            (friction, Limit::Friction)
        }
    } else {
        (friction, Limit::Friction)
    };
    let (aero_n, rolling_n, grade_n) = resistances(vehicle, road, speed_mps, grade);
    Forces {
        tractive_n,
        limit,
        aero_n,
        rolling_n,
        grade_n,
    }
}

/// The three resistance parts at `speed_mps` on `grade` (Eq 29), N: aerodynamic
/// `c1·C_d·C_h·A_f·u²`, rolling `9.8066·M·(C_r/1000)·(c2·u + c3)`, grade `9.8066·M·G`.
#[inline]
pub fn resistances(vehicle: &Vehicle, road: &Road, speed_mps: f64, grade: f64) -> (f64, f64, f64) {
    let v = vehicle.spec();
    let r = road.spec();
    let u = mps_to_kmh(speed_mps);
    (
        C1 * v.drag_coefficient * r.altitude_coefficient * v.frontal_area_m2 * u * u,
        G_MPS2 * v.mass_kg * (r.rolling_cr / 1000.0) * (r.rolling_c2 * u + r.rolling_c3),
        G_MPS2 * v.mass_kg * grade,
    )
}

/// The net force of [`forces`] with its constant factors multiplied out once, for a vehicle of
/// constant β on a constant grade: `F − R` from the same products in the same order, so the
/// same bits (a test holds them equal), at a fraction of the operations per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct NetForce {
    /// `1000·η·β·P`, so that the power limit is this over the speed in m/s (Eq 26).
    pub power_n_mps: f64,
    /// `9.8066·M_ta·μ` (Eq 26).
    pub friction_n: f64,
    /// `c1·C_d·C_h·A_f`, times `u²` in km/h (Eq 29).
    pub aero: f64,
    /// `9.8066·M·C_r/1000`, times `c2·u + c3` (Eq 29).
    pub rolling: f64,
    /// `c2`, `c3` (Eq 29).
    pub c2: f64,
    pub c3: f64,
    /// `9.8066·M·G` (Eq 29).
    pub grade_n: f64,
}

impl NetForce {
    /// The factors for `vehicle` on `road` at `grade`; none for a β that varies with speed.
    pub(super) fn of(vehicle: &Vehicle, road: &Road, grade: f64) -> Option<Self> {
        let super::vehicle::PowerFactor::Constant { beta } = vehicle.spec().power_factor else {
            return None;
        };
        let (v, r) = (vehicle.spec(), road.spec());
        Some(Self {
            power_n_mps: 1000.0 * v.efficiency * beta * v.power_kw,
            friction_n: vehicle.friction_limit_n(r.friction_coefficient),
            aero: C1 * v.drag_coefficient * r.altitude_coefficient * v.frontal_area_m2,
            rolling: G_MPS2 * v.mass_kg * (r.rolling_cr / 1000.0),
            c2: r.rolling_c2,
            c3: r.rolling_c3,
            grade_n: G_MPS2 * v.mass_kg * grade,
        })
    }

    /// `F − R` at `speed_mps` (≥ 0), N: [`Forces::net_n`] of [`forces`]. At rest the power
    /// term is `+∞` (or NaN for no power), never below the friction limit, as in [`forces`].
    #[inline(always)]
    pub(super) fn net_n(&self, speed_mps: f64) -> f64 {
        let power = self.power_n_mps / speed_mps;
        let tractive = if power < self.friction_n {
            power
        } else {
            self.friction_n
        };
        let u = mps_to_kmh(speed_mps);
        tractive - (self.aero * u * u + self.rolling * (self.c2 * u + self.c3) + self.grade_n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::grade::GradeProfile;
    use crate::dynamics::road::RoadSpec;
    use crate::dynamics::vehicle::{PowerFactor, VehicleSpec};

    #[test]
    fn the_net_force_multiplied_out_is_that_of_forces_bit_for_bit() {
        let road = Road::new(RoadSpec {
            friction_coefficient: 0.7,
            altitude_coefficient: 0.93,
            ..RoadSpec::with_grade(GradeProfile::flat())
        })
        .unwrap();
        // Four rows of Table 1: Geo Metro, BMW 740i, Chevrolet Blazer, Ford Windstar.
        let table_1 = [
            (41.0, 0.65, 1130.0, 0.38, 1.88, 0.34),
            (210.4, 0.7, 2370.0, 0.515, 2.27, 0.32),
            (145.47, 0.65, 2310.0, 0.56, 2.49, 0.45),
            (149.2, 0.65, 2270.0, 0.55, 2.73, 0.4),
        ];
        let mut checked = 0;
        for (power_kw, efficiency, mass_kg, fta, area, cd) in table_1 {
            let vehicle = Vehicle::new(VehicleSpec {
                power_kw,
                efficiency,
                mass_kg,
                tractive_axle_fraction: fta,
                frontal_area_m2: area,
                drag_coefficient: cd,
                power_factor: PowerFactor::FULL,
            })
            .unwrap();
            for grade in [0.0, 0.042, -0.03] {
                let net = NetForce::of(&vehicle, &road, grade).unwrap();
                // Rest, crawling, the crossover's neighbourhood, top speeds.
                for i in 0..=4000 {
                    let v = f64::from(i) * 0.0173;
                    let f = forces(&vehicle, &road, v, grade);
                    assert_eq!(net.net_n(v).to_bits(), f.net_n().to_bits(), "{v} m/s");
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 4 * 3 * 4001);
    }
}
