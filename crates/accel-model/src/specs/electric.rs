//! Electric cars from published specifications (docs/electric.md): the drive's efficiency,
//! the reduction, the wheel radius and the drag coefficient when not published, each by a
//! stated rule; nothing per car.

use super::{Body, Estimate};
use crate::dynamics::extended::{Motor, MotorSpec};
use crate::error::ModelError;
use crate::rules;
use crate::units::kmh_to_mps;

crate::vocabulary::words! {
    /// What drives the car.
    #[schema = "Powertrain"]
    pub enum Powertrain {
        /// A combustion engine through a gearbox.
        Ice = "ice" | "combustion" | "petrol/diesel",
        /// A battery-electric drive: motors through one reduction.
        Bev = "bev" | "electric" | "ev",
    }
}

/// The electric drive's efficiency at full load, from the maker's rated power to the wheels
/// (inverter, motor, one reduction: 0.85–0.93), chosen by cross-validation on the
/// development table within that range (`tests/fleet/constants_cv.py`).
pub const DRIVE_EFFICIENCY: f64 = 0.85;
/// The motors' highest speed, rpm, that the maker's top speed is taken to meet when the
/// reduction is not published (modern permanent-magnet and induction motors: 15 000–21 000),
/// chosen with [`DRIVE_EFFICIENCY`] by cross-validation, at the top of that range.
pub const MAX_MOTOR_RPM: f64 = 21_000.0;
/// The reduction when neither it nor the top-speed limit is published (single reductions of
/// electric cars: 8–12).
pub const TYPICAL_REDUCTION: f64 = 10.0;
/// The dynamic wheel radius when not published, m (225/45 R18 to 255/45 R20: 0.32–0.36).
pub const WHEEL_RADIUS_M: f64 = 0.34;

/// A traction motor's rotor inertia, kg·m² (the rotors of 100–250 kW motors are 0.03–0.1).
pub const ROTOR_INERTIA_KG_M2: f64 = 0.05;

/// The rotors' share of the mass factor per reduction squared, `k` of `δ = δ_0 + k·G²`
/// (Eq 13.3): `n·J/(M·r²)`, `n` motors of [`ROTOR_INERTIA_KG_M2`] each (at most the rule
/// table's bound of `k`).
///
/// ```
/// use accel_model::dynamics::extended::{Motor, MotorSpec};
/// use accel_model::specs::electric::rotor_mass_factor_per_ratio2;
/// let m = Motor::new(MotorSpec { max_torque_nm: Some(310.0), reduction_ratio: 11.5,
///     wheel_radius_m: 0.35, motors: 2 }).unwrap();
/// // 2 × 0.05/(2000 × 0.35²) = 4.0816e−4; with G = 11.5, δ − δ_0 = 0.054.
/// assert!((rotor_mass_factor_per_ratio2(&m, 2000.0) - 0.1 / 245.0).abs() < 1e-15);
/// ```
pub fn rotor_mass_factor_per_ratio2(motor: &Motor, mass_kg: f64) -> f64 {
    let r = motor.wheel_radius_m();
    (f64::from(motor.motors()) * ROTOR_INERTIA_KG_M2 / (mass_kg * r * r))
        .min(rules::MASS_FACTOR_PER_RATIO2.high)
}

/// What is known of an electric drive: published, or given by a form.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriveFigures {
    /// The whole system's torque, N·m.
    pub max_torque_nm: Option<f64>,
    /// The motors.
    pub motors: Option<u8>,
    /// The reduction.
    pub reduction_ratio: Option<f64>,
    /// The dynamic wheel radius, m.
    pub wheel_radius_m: Option<f64>,
    /// The maker's top-speed limit, km/h.
    pub top_speed_limit_kmh: Option<f64>,
    /// The most the battery gives the motors, kW (Eq 13.1); none: their rated power.
    pub battery_power_kw: Option<f64>,
    /// An all-wheel drive's front-axle share (Eq 13.5); none: one force for the car.
    pub front_axle_share: Option<f64>,
}

/// A count of motors as a form gives it: in the rule table's range, and whole.
///
/// # Errors
/// [`ModelError::Invalid`] naming `field`.
pub fn motors(field: &str, n: f64) -> Result<u8, ModelError> {
    let n = rules::MOTORS.check_as(field, n)?;
    if n.fract() == 0.0 {
        Ok(n as u8)
    } else {
        Err(ModelError::invalid(field, "must be a whole number"))
    }
}

impl Body {
    /// The drag coefficient of an electric car by body when not published: lower than a
    /// combustion car's (closed grille, flat floor, no exhaust), the middle of 2020s cars.
    pub fn electric_drag_coefficient(self) -> f64 {
        match self {
            Self::Sedan | Self::Coupe => 0.24,
            Self::Hatchback | Self::Stationwagon | Self::SuvCrossover => 0.28,
            Self::Mpv | Self::Cabriolet => 0.30,
        }
    }
}

/// The electric drive of published specs, with what it estimated: the reduction `G` given,
/// else the one that turns the motors at [`MAX_MOTOR_RPM`] at the top-speed limit,
/// `G = (2π·n_max/60)·r/v_max`, else [`TYPICAL_REDUCTION`]; the wheel radius given or
/// [`WHEEL_RADIUS_M`]; one motor unless given. Without a published torque the drive is
/// power-limited only (`P/v`, the traction limit at launch).
///
/// # Errors
/// [`ModelError::Invalid`] naming `max_torque_nm`, `reduction_ratio` or `motors`.
pub fn motor(specs: &DriveFigures) -> Result<(Motor, Vec<Estimate>), ModelError> {
    let mut estimates = Vec::new();
    let r = match specs.wheel_radius_m {
        Some(r) => r,
        None => {
            estimates.push(Estimate {
                field: "motor/wheel_radius_m",
                value: WHEEL_RADIUS_M,
                rule: "0.34 m, the dynamic radius of 18–20 inch wheels",
            });
            WHEEL_RADIUS_M
        }
    };
    let g = match (specs.reduction_ratio, specs.top_speed_limit_kmh) {
        (Some(g), _) => g,
        (None, Some(limit)) => {
            let g = (MAX_MOTOR_RPM * 2.0 * std::f64::consts::PI / 60.0 * r / kmh_to_mps(limit))
                .clamp(rules::REDUCTION_RATIO.low, rules::REDUCTION_RATIO.high);
            estimates.push(Estimate {
                field: "motor/reduction_ratio",
                value: g,
                rule: "the reduction that turns the motors at 21 000 rpm at the top-speed limit",
            });
            g
        }
        (None, None) => {
            estimates.push(Estimate {
                field: "motor/reduction_ratio",
                value: TYPICAL_REDUCTION,
                rule: "10, a typical single reduction (no top-speed limit to size it by)",
            });
            TYPICAL_REDUCTION
        }
    };
    let motor = Motor::new(MotorSpec {
        max_torque_nm: specs.max_torque_nm,
        reduction_ratio: g,
        wheel_radius_m: r,
        motors: specs.motors.unwrap_or(1),
    })
    .and_then(|m| m.with_battery_power_kw(specs.battery_power_kw))
    .and_then(|m| m.with_front_axle_share(specs.front_axle_share))
    .map_err(|e| e.within("motor"))?;
    Ok((motor, estimates))
}
