//! The rule table: the range of every bounded number a client gives (a JSON field, a query
//! parameter, a fleet table's column), declared once with its unit and which physics reads
//! it. The model's checks are these bounds' [`Bound::check`]; the service's checks of what
//! it alone takes (a platoon's duration), its fleet table reader, its OpenAPI document and
//! its test of every form at every bound read the same constants.

use crate::error::{check_range, ModelError};

/// Which physics reads an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reads {
    /// Both the paper's model and the extended physics.
    Both,
    /// The extended physics only (refused under the paper's).
    Extended,
}

/// One input's range, open or closed at each end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// The input's name (its path relative to its owner, as errors name it).
    pub name: &'static str,
    /// Its unit (`""` for a ratio).
    pub unit: &'static str,
    /// The low end.
    pub low: f64,
    /// Whether the low end is excluded.
    pub low_open: bool,
    /// The high end.
    pub high: f64,
    /// Whether the high end is excluded.
    pub high_open: bool,
    /// Which physics reads it.
    pub reads: Reads,
}

impl Bound {
    /// `[low, high]`.
    pub const fn closed(name: &'static str, unit: &'static str, low: f64, high: f64) -> Self {
        Self {
            name,
            unit,
            low,
            low_open: false,
            high,
            high_open: false,
            reads: Reads::Both,
        }
    }

    /// `[low, high)`.
    pub const fn under(name: &'static str, unit: &'static str, low: f64, high: f64) -> Self {
        Self {
            high_open: true,
            ..Self::closed(name, unit, low, high)
        }
    }

    /// `(low, high)`.
    pub const fn open(name: &'static str, unit: &'static str, low: f64, high: f64) -> Self {
        Self {
            low_open: true,
            high_open: true,
            ..Self::closed(name, unit, low, high)
        }
    }

    /// `(low, high]`.
    pub const fn above(name: &'static str, unit: &'static str, low: f64, high: f64) -> Self {
        Self {
            low_open: true,
            ..Self::closed(name, unit, low, high)
        }
    }

    /// The same bound, read by the extended physics only.
    pub const fn extended(self) -> Self {
        Self {
            reads: Reads::Extended,
            ..self
        }
    }

    /// Whether `value` is finite and within the bound.
    pub fn holds(&self, value: f64) -> bool {
        let lo = if self.low_open {
            value > self.low
        } else {
            value >= self.low
        };
        let hi = if self.high_open {
            value < self.high
        } else {
            value <= self.high
        };
        value.is_finite() && lo && hi
    }

    /// `value`, or the error naming this input and its interval.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming [`Bound::name`].
    pub fn check(&self, value: f64) -> Result<f64, ModelError> {
        self.check_as(self.name, value)
    }

    /// As [`Bound::check`], naming `field` (the input under another owner's path).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `field`.
    pub fn check_as(&self, field: &str, value: f64) -> Result<f64, ModelError> {
        check_range(
            field,
            value,
            self.low,
            self.low_open,
            self.high,
            self.high_open,
        )
    }

    /// The interval as people write it: `(0, 5000]`.
    ///
    /// ```
    /// assert_eq!(accel_model::rules::POWER_KW.interval(), "(0, 5000]");
    /// ```
    pub fn interval(&self) -> String {
        format!(
            "{}{}, {}{}",
            if self.low_open { "(" } else { "[" },
            self.low,
            self.high,
            if self.high_open { ")" } else { "]" },
        )
    }

    /// The same bound in another unit, `scale` of it to one of this (the fleet table's
    /// `r_dyn_mm` is [`WHEEL_RADIUS_M`] × 1000).
    pub const fn scaled(self, name: &'static str, unit: &'static str, scale: f64) -> Self {
        Self {
            name,
            unit,
            low: self.low * scale,
            high: self.high * scale,
            ..self
        }
    }
}

/// Rated engine power, kW (a vehicle's, and its published specs').
pub const POWER_KW: Bound = Bound::above("power_kw", "kW", 0.0, 5000.0);
/// Empty mass, kg (published specs; 75 kg are added for driver and fuel).
pub const EMPTY_MASS_KG: Bound = Bound::closed("empty_mass_kg", "kg", 10.0, 99_000.0);
/// Width, m (published specs).
pub const WIDTH_M: Bound = Bound::closed("width_m", "m", 0.5, 3.0);
/// Height, m (published specs).
pub const HEIGHT_M: Bound = Bound::closed("height_m", "m", 0.5, 4.5);

/// The driveline's efficiency η (Eq 26).
pub const EFFICIENCY: Bound = Bound::above("efficiency", "", 0.0, 1.0);
/// The vehicle's mass `M`, kg.
pub const MASS_KG: Bound = Bound::closed("mass_kg", "kg", 10.0, 100_000.0);
/// The share of the mass on the tractive axle (Eq 26).
pub const TRACTIVE_AXLE_FRACTION: Bound = Bound::above("tractive_axle_fraction", "", 0.0, 1.0);
/// Frontal area `A_f`, m² (Eq 29).
pub const FRONTAL_AREA_M2: Bound = Bound::above("frontal_area_m2", "m²", 0.0, 50.0);
/// Drag coefficient `C_d` (Eq 29).
pub const DRAG_COEFFICIENT: Bound = Bound::above("drag_coefficient", "", 0.0, 3.0);

/// A constant power factor β (Eq 27).
pub const POWER_FACTOR_BETA: Bound = Bound::above("power_factor/beta", "", 0.0, 1.0);
/// The speed of full power of a variable power factor (Eq 27), km/h.
pub const MAX_POWER_SPEED_KMH: Bound =
    Bound::closed("power_factor/max_power_speed_kmh", "km/h", 1.0, 500.0);

/// A gear ratio (each of them).
pub const GEAR_RATIO: Bound = Bound::above("gear_ratios", "", 0.0, 10.0).extended();
/// Final drive ratio.
pub const FINAL_DRIVE: Bound = Bound::above("final_drive", "", 0.0, 10.0).extended();
/// Dynamic rolling radius of the driven wheels, m.
pub const WHEEL_RADIUS_M: Bound = Bound::closed("wheel_radius_m", "m", 0.15, 0.8).extended();
/// Engine speed at rated power, rpm.
pub const RATED_RPM: Bound = Bound::closed("rated_rpm", "rpm", 1000.0, 20_000.0).extended();
/// Peak engine torque, N·m.
pub const MAX_TORQUE_NM: Bound = Bound::above("max_torque_nm", "N·m", 0.0, 5000.0).extended();
/// Engine speed at 120 km/h in top gear, rpm (a fleet table's column, for the final drive).
pub const RPM_AT_120KMH: Bound = Bound::closed("rpm_at_120kmh", "rpm", 500.0, 20_000.0).extended();
/// An electric drive's fixed reduction from the motors to the wheels, `G`.
pub const REDUCTION_RATIO: Bound = Bound::closed("reduction_ratio", "", 1.0, 20.0).extended();
/// How many motors an electric drive has.
pub const MOTORS: Bound = Bound::closed("motors", "", 1.0, 4.0).extended();
/// The most an electric car's battery gives its motors, kW (Eq 13.1).
pub const BATTERY_POWER_KW: Bound = Bound::above("battery_power_kw", "kW", 0.0, 2000.0).extended();
/// The share of an all-wheel electric drive's torque and power on the front axle (Eq 13.5).
pub const FRONT_AXLE_SHARE: Bound = Bound::closed("front_axle_share", "", 0.0, 1.0).extended();
/// The maker's top-speed limit, km/h: the drive holds the speed there (docs/electric.md).
pub const TOP_SPEED_LIMIT_KMH: Bound =
    Bound::closed("top_speed_limit_kmh", "km/h", 10.0, 500.0).extended();
/// The boost plateau: peak torque over the torque at rated power.
pub const BOOST_TORQUE_RATIO: Bound = Bound::closed("boost_torque_ratio", "", 1.0, 2.0).extended();

/// Constant grade, percent.
pub const GRADE_PERCENT: Bound = Bound::closed("grade_percent", "%", -50.0, 50.0);
/// Tyre–road friction coefficient μ (Eq 26).
pub const FRICTION_COEFFICIENT: Bound = Bound::above("friction_coefficient", "", 0.0, 1.5);
/// Altitude, m (for `C_h = 1 − 8.5e−5·H`, Eq 29).
pub const ALTITUDE_M: Bound = Bound::closed("altitude_m", "m", -1000.0, 5000.0);
/// Altitude coefficient `C_h` (Eq 29).
pub const ALTITUDE_COEFFICIENT: Bound = Bound::above("altitude_coefficient", "", 0.5, 1.1);
/// The driver's acceleration factor γ (Eq 33).
pub const ACCELERATION_FACTOR: Bound = Bound::above("acceleration_factor", "", 0.0, 1.0);
/// The smoothing α per 0.1 s (Eq 35).
pub const SMOOTHING_ALPHA: Bound = Bound::above("smoothing_alpha", "", 0.0, 1.0);
/// Rolling coefficient `C_r` (Eq 29).
pub const ROLLING_CR: Bound = Bound::closed("rolling_cr", "", 0.0, 20.0);
/// Rolling coefficient `c_2` (Eq 29), per km/h.
pub const ROLLING_C2: Bound = Bound::closed("rolling_c2", "1/(km/h)", 0.0, 1.0);
/// Rolling coefficient `c_3` (Eq 29).
pub const ROLLING_C3: Bound = Bound::closed("rolling_c3", "", 0.0, 50.0);
/// The end of a polynomial grade's valid range, m.
pub const MAX_DISTANCE_M: Bound = Bound::above("max_distance_m", "m", 0.0, 1.0e6);

/// Time step Δt, s.
pub const DT_S: Bound = Bound::closed("dt_s", "s", 0.001, 1.0);
/// Initial speed, km/h.
pub const INITIAL_SPEED_KMH: Bound = Bound::closed("initial_speed_kmh", "km/h", 0.0, 400.0);
/// Stop after this time, s.
pub const UNTIL_TIME_S: Bound = Bound::above("until/time_s", "s", 0.0, 1.0e7);
/// Stop at this distance, m.
pub const UNTIL_DISTANCE_M: Bound = Bound::above("until/distance_m", "m", 0.0, 1.0e7);
/// Stop at this speed, km/h.
pub const UNTIL_SPEED_KMH: Bound = Bound::above("until/speed_kmh", "km/h", 0.0, 400.0);

/// The equilibrium reached at the first step with |a| below this, m/s² (§3).
pub const ACCEL_BELOW_MPS2: Bound = Bound::above("accel_below_mps2", "m/s²", 0.0, 10.0);
/// The equilibrium reached within this many km/h of `u_f`.
pub const WITHIN_KMH: Bound = Bound::above("within_kmh", "km/h", 0.0, 100.0);
/// The equilibrium reached within `(1 − fraction)·u_f` of `u_f`.
pub const FRACTION: Bound = Bound::open("fraction", "", 0.0, 1.0);

/// The polynomial model's `u_f`, km/h (Eq 9–15): at least 0.1 km/h above `u_0` too, so
/// never below 0.1.
pub const UF_KMH: Bound = Bound::closed("uf_kmh", "km/h", 0.1, 500.0);
/// The polynomial model's `x_f`, m.
pub const XF_M: Bound = Bound::above("xf_m", "m", 0.0, 1.0e7);
/// The polynomial model's `t_f`, s.
pub const TF_S: Bound = Bound::closed("tf_s", "s", 0.1, 1.0e5);
/// The polynomial model's `u_0`, km/h.
pub const U0_KMH: Bound = Bound::under("u0_kmh", "km/h", 0.0, 500.0);
/// The step of a closed-form trajectory, s.
pub const CURVE_DT_S: Bound = Bound::closed("dt_s", "s", 0.01, 10.0);
/// The speed step of an acceleration profile (a SUMO vType's `speedTable`), m/s.
pub const SPEED_STEP_MPS: Bound = Bound::closed("speed_step_mps", "m/s", 0.01, 10.0);

/// A car-following driver's perception–reaction time `T` of Eq 1, s.
pub const REACTION_TIME_S: Bound = Bound::closed("reaction_time_s", "s", 0.0, 3.0);
/// The deceleration from which a driver brakes for a slower leader (Eq 3–4), m/s².
pub const BRAKING_MPS2: Bound = Bound::closed("braking_mps2", "m/s²", 0.5, 10.0);
/// A car-following driver's desired (free) speed, km/h (Eq 1).
pub const DESIRED_SPEED_KMH: Bound = Bound::closed("desired_speed_kmh", "km/h", 1.0, 360.0);
/// Pipes's jam spacing `h_j`, m, front to front (Eq 1).
pub const JAM_SPACING_M: Bound = Bound::closed("jam_spacing_m", "m", 2.0, 50.0);
/// Pipes's time gap `c_3`, s (Eq 1).
pub const TIME_GAP_S: Bound = Bound::closed("time_gap_s", "s", 0.1, 10.0);
/// Van Aerde's jam density, vehicles per km and lane.
pub const JAM_DENSITY_VEH_PER_KM: Bound =
    Bound::closed("jam_density_veh_per_km", "veh/km", 20.0, 500.0);
/// Van Aerde's capacity, vehicles per hour and lane.
pub const CAPACITY_VEH_PER_H: Bound = Bound::closed("capacity_veh_per_h", "veh/h", 100.0, 5000.0);

/// A follower's spacing behind the vehicle ahead at the start, m, front to front; at least
/// its own rule's jam spacing too.
pub const INITIAL_SPACING_M: Bound =
    Bound::closed("initial_spacing_m", "m", JAM_SPACING_M.low, 1.0e7);

/// The step of a platoon or a queue discharge, s.
pub const FOLLOWING_DT_S: Bound = Bound::closed("dt_s", "s", 0.01, 1.0);
/// A platoon's duration, s.
pub const DURATION_S: Bound = Bound::above("duration_s", "s", 0.0, 3600.0);
/// The speed a platoon's leader keeps once reached, km/h.
pub const LEADER_DESIRED_SPEED_KMH: Bound = Bound::closed("desired_speed_kmh", "km/h", 1.0, 400.0);
/// When a stopped leader starts, s.
pub const LEADER_UNTIL_S: Bound = Bound::closed("until_s", "s", 0.0, 3600.0);
/// A leader's speed profile, km/h (each point).
pub const PROFILE_SPEED_KMH: Bound = Bound::closed("speed_kmh", "km/h", 0.0, 400.0);
/// How far behind the stop line the queue's first front stands, m.
pub const SETBACK_M: Bound = Bound::closed("setback_m", "m", 0.0, 10.0);
/// A queue discharge's grades, percent (each of them; the HCM's factor is for ±20 %).
pub const QUEUE_GRADE_PERCENT: Bound = Bound::closed("grades_percent", "%", -20.0, 20.0);

/// A fleet's road grade for its SUMO vTypeDistribution, percent.
pub const FLEET_GRADE_PERCENT: Bound = Bound::closed("grade_percent", "%", -30.0, 30.0);
/// Krauss's driver imperfection σ written into a SUMO vType.
pub const SIGMA: Bound = Bound::closed("sigma", "", 0.0, 1.0);

/// The extended physics' centre-of-gravity height over wheelbase `h/L`.
pub const CG_HEIGHT_TO_WHEELBASE: Bound =
    Bound::closed("cg_height_to_wheelbase", "", 0.0, 0.5).extended();
/// The extended physics' mass factor `δ_0`.
pub const MASS_FACTOR: Bound = Bound::closed("mass_factor", "", 1.0, 2.0).extended();
/// The engine's share `k` of `δ = δ_0 + k·(i_g·i_f)²`.
pub const MASS_FACTOR_PER_RATIO2: Bound =
    Bound::closed("mass_factor_per_ratio2", "", 0.0, 0.01).extended();
/// Time without traction at each gear change, s.
pub const SHIFT_TIME_S: Bound = Bound::closed("shift_time_s", "s", 0.0, 3.0).extended();

/// A vehicle's inputs, beside the bounds marked [`Reads::Extended`], that only the extended
/// physics reads: the paper's model refuses them rather than ignore them.
pub const EXTENDED_ONLY: [&str; 7] = [
    "gearing",
    "driven_wheels",
    "fuel",
    "transmission",
    "turbo",
    "motor",
    "top_speed_limit_kmh",
];

/// The extended physics' own parameters (a vehicle's `physics`), all extended-only.
pub const EXTENDED_PHYSICS: [Bound; 4] = [
    CG_HEIGHT_TO_WHEELBASE,
    MASS_FACTOR,
    MASS_FACTOR_PER_RATIO2,
    SHIFT_TIME_S,
];

/// The published figures of an electric drive (a vehicle's `specs`, a fleet row's columns):
/// read for `powertrain` `bev` under the extended physics only.
pub const ELECTRIC_SPECS: [Bound; 5] = [
    MAX_TORQUE_NM,
    MOTORS,
    REDUCTION_RATIO,
    BATTERY_POWER_KW,
    FRONT_AXLE_SHARE,
];

/// Those of [`ELECTRIC_SPECS`] that only an electric drive has (a combustion car's published
/// torque is its engine's): refused beside any other powertrain, with [`ELECTRIC_ONLY_RULE`].
pub const ELECTRIC_ONLY: [Bound; 4] = [MOTORS, REDUCTION_RATIO, BATTERY_POWER_KW, FRONT_AXLE_SHARE];
/// Why an electric drive's own figure is refused on a combustion car.
pub const ELECTRIC_ONLY_RULE: &str = "is an electric car's: give powertrain bev";

/// Every bound of the table, for the forms that walk it.
pub const ALL: &[Bound] = &[
    POWER_KW,
    EMPTY_MASS_KG,
    WIDTH_M,
    HEIGHT_M,
    EFFICIENCY,
    MASS_KG,
    TRACTIVE_AXLE_FRACTION,
    FRONTAL_AREA_M2,
    DRAG_COEFFICIENT,
    POWER_FACTOR_BETA,
    MAX_POWER_SPEED_KMH,
    GEAR_RATIO,
    FINAL_DRIVE,
    WHEEL_RADIUS_M,
    RATED_RPM,
    MAX_TORQUE_NM,
    RPM_AT_120KMH,
    BOOST_TORQUE_RATIO,
    REDUCTION_RATIO,
    MOTORS,
    BATTERY_POWER_KW,
    FRONT_AXLE_SHARE,
    TOP_SPEED_LIMIT_KMH,
    GRADE_PERCENT,
    FRICTION_COEFFICIENT,
    ALTITUDE_M,
    ALTITUDE_COEFFICIENT,
    ROLLING_CR,
    ROLLING_C2,
    ROLLING_C3,
    MAX_DISTANCE_M,
    ACCELERATION_FACTOR,
    SMOOTHING_ALPHA,
    DT_S,
    INITIAL_SPEED_KMH,
    UNTIL_TIME_S,
    UNTIL_DISTANCE_M,
    UNTIL_SPEED_KMH,
    ACCEL_BELOW_MPS2,
    WITHIN_KMH,
    FRACTION,
    UF_KMH,
    XF_M,
    TF_S,
    U0_KMH,
    CURVE_DT_S,
    SPEED_STEP_MPS,
    REACTION_TIME_S,
    BRAKING_MPS2,
    DESIRED_SPEED_KMH,
    JAM_SPACING_M,
    TIME_GAP_S,
    JAM_DENSITY_VEH_PER_KM,
    CAPACITY_VEH_PER_H,
    INITIAL_SPACING_M,
    FOLLOWING_DT_S,
    DURATION_S,
    LEADER_DESIRED_SPEED_KMH,
    LEADER_UNTIL_S,
    PROFILE_SPEED_KMH,
    SETBACK_M,
    QUEUE_GRADE_PERCENT,
    FLEET_GRADE_PERCENT,
    SIGMA,
    CG_HEIGHT_TO_WHEELBASE,
    MASS_FACTOR,
    MASS_FACTOR_PER_RATIO2,
    SHIFT_TIME_S,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bound_holds_at_a_closed_end_and_not_at_an_open_one_nor_past_either() {
        assert!(POWER_KW.holds(5000.0) && !POWER_KW.holds(0.0) && !POWER_KW.holds(5000.001));
        assert!(EMPTY_MASS_KG.holds(10.0) && !EMPTY_MASS_KG.holds(9.999));
        assert!(!DT_S.holds(f64::NAN) && !DT_S.holds(f64::INFINITY));
        assert_eq!(
            POWER_KW.check(0.0).unwrap_err().to_string(),
            "power_kw: must be a finite number in (0, 5000] (got 0)"
        );
        let mm = WHEEL_RADIUS_M.scaled("r_dyn_mm", "mm", 1000.0);
        assert_eq!(
            (mm.interval().as_str(), mm.reads),
            ("[150, 800]", Reads::Extended)
        );
        // One name may have a range per owner (a run's `dt_s`, a platoon's), never one twice.
        for (i, b) in ALL.iter().enumerate() {
            assert!(!ALL[..i].contains(b), "{} declared twice", b.name);
        }
        assert_eq!(U0_KMH.interval(), "[0, 500)");
        assert_eq!(FRACTION.interval(), "(0, 1)");
    }
}
