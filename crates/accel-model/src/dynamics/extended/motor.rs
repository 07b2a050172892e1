//! An electric drive (docs/electric.md): one or more motors through one fixed reduction, the
//! force at the wheels capped by the motors' torque up to their base speed and by their power
//! above it. No gearbox, so no shifts.

use crate::error::ModelError;
use crate::rules;

/// The static share of an electric car's weight on its front axle when its drive is split by
/// axle (Eq 13.5): the battery lies between the axles, so the 2020s electric platforms carry
/// 48–52 % on the front.
pub const FRONT_AXLE_LOAD: f64 = 0.5;

/// The motors and their reduction, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    max_torque_nm: Option<f64>,
    reduction_ratio: f64,
    wheel_radius_m: f64,
    motors: u8,
    battery_power_kw: Option<f64>,
    front_axle_share: Option<f64>,
}

/// The unchecked parts of a [`Motor`].
#[derive(Debug, Clone, PartialEq)]
pub struct MotorSpec {
    /// The whole system's torque at the motor shafts, N·m, in (0, 5000] (every motor's, summed:
    /// what makers publish as the system torque); none: the drive is power-limited only.
    pub max_torque_nm: Option<f64>,
    /// The fixed reduction from the motors to the wheels, `G`, in [1, 20].
    pub reduction_ratio: f64,
    /// Dynamic rolling radius of the driven wheels, m, in [0.15, 0.8].
    pub wheel_radius_m: f64,
    /// How many motors, 1 to 4 (their rotors' inertia; docs/electric.md).
    pub motors: u8,
}

impl Motor {
    /// Checks every field, naming it.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the first field out of range.
    pub fn new(spec: MotorSpec) -> Result<Self, ModelError> {
        if let Some(t) = spec.max_torque_nm {
            rules::MAX_TORQUE_NM.check(t)?;
        }
        rules::REDUCTION_RATIO.check(spec.reduction_ratio)?;
        rules::WHEEL_RADIUS_M.check(spec.wheel_radius_m)?;
        rules::MOTORS.check(f64::from(spec.motors))?;
        Ok(Self {
            max_torque_nm: spec.max_torque_nm,
            reduction_ratio: spec.reduction_ratio,
            wheel_radius_m: spec.wheel_radius_m,
            motors: spec.motors,
            battery_power_kw: None,
            front_axle_share: None,
        })
    }

    /// The same drive with the battery's power limit (Eq 13.1), kW, in (0, 2000]: the most
    /// the battery gives the motors, so that their power is `min(P, P_bat)`; none: the
    /// motors' rated power alone.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `battery_power_kw` out of range.
    pub fn with_battery_power_kw(self, kw: Option<f64>) -> Result<Self, ModelError> {
        if let Some(kw) = kw {
            rules::BATTERY_POWER_KW.check(kw)?;
        }
        Ok(Self {
            battery_power_kw: kw,
            ..self
        })
    }

    /// The same drive split by axle (Eq 13.5): the share of its torque and power on the front
    /// axle, in [0, 1], each axle's force capped by its own tyres; none: one force for the
    /// whole car, shared between the axles as their loads allow (all-wheel drive only).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `front_axle_share` out of range.
    pub fn with_front_axle_share(self, share: Option<f64>) -> Result<Self, ModelError> {
        if let Some(s) = share {
            rules::FRONT_AXLE_SHARE.check(s)?;
        }
        Ok(Self {
            front_axle_share: share,
            ..self
        })
    }

    /// The battery's power limit, kW, if given.
    pub fn battery_power_kw(&self) -> Option<f64> {
        self.battery_power_kw
    }

    /// The front axle's share of the drive, if split by axle.
    pub fn front_axle_share(&self) -> Option<f64> {
        self.front_axle_share
    }

    /// The motors' power, kW: the rated `power_kw`, at most the battery's limit.
    #[inline]
    pub fn power_kw(&self, power_kw: f64) -> f64 {
        self.battery_power_kw.map_or(power_kw, |b| power_kw.min(b))
    }

    /// The system torque, N·m, if known.
    pub fn max_torque_nm(&self) -> Option<f64> {
        self.max_torque_nm
    }

    /// The reduction `G`.
    pub fn reduction_ratio(&self) -> f64 {
        self.reduction_ratio
    }

    /// The wheel radius, m.
    pub fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }

    /// How many motors.
    pub fn motors(&self) -> u8 {
        self.motors
    }

    /// Eq 13.1, before the drive's efficiency η: the force at the wheels at `speed_mps` with
    /// `power_kw` rated at the motors, `min(T·G/r, P/v)` (the torque's `T·G/r` at rest; `P/v`,
    /// and infinite at rest, without a torque), `P` at most the battery's limit.
    ///
    /// ```
    /// use accel_model::dynamics::extended::{Motor, MotorSpec};
    /// let m = Motor::new(MotorSpec { max_torque_nm: Some(310.0), reduction_ratio: 11.5,
    ///     wheel_radius_m: 0.35, motors: 1 }).unwrap();
    /// // Torque-limited at rest and at 10 m/s: 310·11.5/0.35 = 10 185.7 N.
    /// assert!((m.wheel_force_n(0.0, 125.0) - 310.0 * 11.5 / 0.35).abs() < 1e-9);
    /// assert_eq!(m.wheel_force_n(10.0, 125.0), m.wheel_force_n(0.0, 125.0));
    /// // Power-limited at 30 m/s: 125 000/30 = 4 166.7 N.
    /// assert!((m.wheel_force_n(30.0, 125.0) - 125_000.0 / 30.0).abs() < 1e-9);
    /// ```
    #[inline]
    pub fn wheel_force_n(&self, speed_mps: f64, power_kw: f64) -> f64 {
        let torque = self.max_torque_nm.map_or(f64::INFINITY, |t| {
            t * self.reduction_ratio / self.wheel_radius_m
        });
        if speed_mps > 0.0 {
            torque.min(1000.0 * self.power_kw(power_kw) / speed_mps)
        } else {
            torque
        }
    }

    /// Eq 13.2: the base speed, m/s, where the torque's force meets the power's,
    /// `v_b = P·r/(T·G)` (none without a torque), `P` at most the battery's limit.
    pub fn base_speed_mps(&self, power_kw: f64) -> Option<f64> {
        let p = self.power_kw(power_kw);
        self.max_torque_nm
            .map(|t| 1000.0 * p * self.wheel_radius_m / (t * self.reduction_ratio))
    }

    /// The motor speed at `speed_mps`, rpm: `v·G/r` in rad/s.
    pub fn motor_rpm(&self, speed_mps: f64) -> f64 {
        speed_mps * self.reduction_ratio / self.wheel_radius_m * 60.0 / (2.0 * std::f64::consts::PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn q4() -> Motor {
        Motor::new(MotorSpec {
            max_torque_nm: Some(310.0),
            reduction_ratio: 11.5,
            wheel_radius_m: 0.35,
            motors: 1,
        })
        .unwrap()
    }

    #[test]
    fn the_force_is_the_torques_to_the_base_speed_and_the_powers_above() {
        let m = q4();
        // v_b = 125 000·0.35/(310·11.5) = 12.272 m/s (hand calculation): both forces meet.
        let vb = m.base_speed_mps(125.0).unwrap();
        assert_relative_eq!(vb, 125_000.0 * 0.35 / 3565.0, max_relative = 1e-15);
        assert_relative_eq!(vb, 12.2721, epsilon = 1e-4);
        assert_relative_eq!(
            m.wheel_force_n(vb, 125.0),
            310.0 * 11.5 / 0.35,
            max_relative = 1e-12
        );
        // Below: the torque's; above: the power's (F·v = P).
        assert_eq!(m.wheel_force_n(0.5 * vb, 125.0), 310.0 * 11.5 / 0.35);
        assert_relative_eq!(m.wheel_force_n(2.0 * vb, 125.0) * 2.0 * vb, 125_000.0);
        // 160 km/h turns the motor at 44.444·11.5/0.35 = 1 460.3 rad/s = 13 945.0 rpm.
        assert_relative_eq!(m.motor_rpm(160.0 / 3.6), 13_945.0, epsilon = 0.01);
    }

    #[test]
    fn without_a_torque_the_drive_gives_its_power_alone() {
        let m = Motor::new(MotorSpec {
            max_torque_nm: None,
            reduction_ratio: 11.5,
            wheel_radius_m: 0.35,
            motors: 1,
        })
        .unwrap();
        assert_eq!(m.wheel_force_n(0.0, 125.0), f64::INFINITY);
        assert_eq!(m.wheel_force_n(5.0, 125.0), 25_000.0);
        assert_eq!(m.base_speed_mps(125.0), None);
    }

    #[test]
    fn every_field_is_checked_and_named() {
        let bad = |f: fn(&mut MotorSpec)| {
            let mut s = MotorSpec {
                max_torque_nm: Some(310.0),
                reduction_ratio: 11.5,
                wheel_radius_m: 0.35,
                motors: 1,
            };
            f(&mut s);
            Motor::new(s).unwrap_err().field().to_owned()
        };
        assert_eq!(bad(|s| s.max_torque_nm = Some(0.0)), "max_torque_nm");
        assert_eq!(bad(|s| s.reduction_ratio = 0.5), "reduction_ratio");
        assert_eq!(bad(|s| s.wheel_radius_m = 0.1), "wheel_radius_m");
        assert_eq!(bad(|s| s.motors = 5), "motors");
    }
}
