//! An electric car for SUMO's electric energy model, MMPEVEM (docs/electric.md, "SUMO's
//! energy model"): every parameter it reads, from the same vehicle, and the acceleration
//! profile it can follow without leaving the motor's envelope.
//!
//! MMPEVEM gives NaN for a step whose demand exceeds the motor: the torque at the shaft
//! `M = F·r/(G·η)` above `maximumTorque`, the power `M·ω` above `maximumPower` (both at the
//! step's mean speed), or a point off its loss map. With `gearEfficiency = η`,
//! `maximumTorque = T` and `maximumPower = P` those caps are Eq 13.1's, and the resistances
//! below are Eq 29's, so a demand within the model's acceleration is within the motor.

use crate::dynamics::extended::steady_traction;
use crate::dynamics::road::Road;
use crate::dynamics::vehicle::Vehicle;
use crate::profile::{AccelProfile, SIM_STEP_S};
use crate::units::{C1, G_MPS2, KMH_PER_MPS};

/// MMPEVEM's air density, kg/m³, and gravity, m/s² (its source's constants).
pub const SUMO_AIR_DENSITY: f64 = 1.204;
/// MMPEVEM's gravity, m/s².
pub const SUMO_G_MPS2: f64 = 9.81;
/// The battery pack's nominal voltage, V (a 2020s pack: 350–800 V; only `R·P/U²` matters).
pub const BATTERY_VOLTAGE_V: f64 = 400.0;
/// The battery's own loss at the drive's full power, as a share of it (2020s packs at their
/// peak: 3–6 %): `R = 0.05·U²/P`, so MMPEVEM's `U² − 4·R·P_battery` stays positive.
pub const BATTERY_LOSS_AT_FULL_POWER: f64 = 0.05;
/// The motor's and inverter's copper loss at full torque, as a share of the power (current
/// squared, so torque squared: `0.05·P·(M/T)²`).
pub const COPPER_LOSS_AT_FULL_TORQUE: f64 = 0.05;
/// Their iron and friction loss at the top of the map's speeds, as a share of the power
/// (growing with speed: `0.02·P·n/n_max`).
pub const IRON_LOSS_AT_TOP_SPEED: f64 = 0.02;
/// The auxiliaries' constant draw, W (controls, pumps, no climate: 0.2–0.5 kW).
pub const AUXILIARY_POWER_W: f64 = 300.0;
/// How far under the model's acceleration the profile runs: SUMO's interpolation between
/// the speeds, its 9.81 for 9.8066 on grades, and the six decimals written stay inside it.
pub const PROFILE_MARGIN: f64 = 1e-3;
/// Points of the loss map along each axis.
const MAP_POINTS: usize = 21;

/// Every parameter of MMPEVEM, in SI units, for one vehicle on one road.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyModel {
    /// `mass`, kg: the model's `M`.
    pub mass_kg: f64,
    /// `internalMomentOfInertia`, kg·m²: `(δ − 1)·M·r²`, so that MMPEVEM's
    /// `1 + Θ/(M·r²)` is the model's mass factor `δ` (Eq 13.3).
    pub internal_moment_of_inertia_kg_m2: f64,
    /// `rollDragCoefficient`: Eq 29's constant part, `9.8066·C_r·c3/1000/9.81` (its part
    /// growing with speed is left out: MMPEVEM's rolling force has none).
    pub roll_drag_coefficient: f64,
    /// `airDragCoefficient`: `C_d·C_h` in MMPEVEM's air, `C_d·C_h·ρ/1.204` with the paper's
    /// `ρ = 2·c1·3.6²` (Eq 29), so both drags are one force.
    pub air_drag_coefficient: f64,
    /// `frontSurfaceArea`, m².
    pub front_surface_area_m2: f64,
    /// `gearRatio`: the reduction `G`.
    pub gear_ratio: f64,
    /// `gearEfficiency`: the drive's `η` of Eq 13.1.
    pub gear_efficiency: f64,
    /// `wheelRadius`, m.
    pub wheel_radius_m: f64,
    /// `maximumTorque`, N·m: the system's `T`; without one, the torque at which the driven
    /// wheels slip on this road, `μ·g·M·r/(G·η)` (the most ever asked).
    pub maximum_torque_nm: f64,
    /// `maximumPower`, W: `P`, at most the battery's limit.
    pub maximum_power_w: f64,
    /// `nominalBatteryVoltage`, V.
    pub nominal_battery_voltage_v: f64,
    /// `internalBatteryResistance`, Ω.
    pub internal_battery_resistance_ohm: f64,
    /// `constantPowerIntake`, W.
    pub constant_power_intake_w: f64,
    /// The loss map's motor speeds, rpm: 0 to 1.1 times the motor's at the top speed.
    pub loss_map_rpm: Vec<f64>,
    /// The loss map's torques, N·m: `−T` to `T` (recuperation capped at `T` and `P`).
    pub loss_map_torque_nm: Vec<f64>,
}

impl EnergyModel {
    /// MMPEVEM's parameters of `vehicle` on `road` up to `top_speed_mps` (the vType's
    /// `maxSpeed`); none without an electric drive.
    pub fn of(vehicle: &Vehicle, road: &Road, top_speed_mps: f64) -> Option<Self> {
        let ext = vehicle.extension()?;
        let motor = ext.motor()?;
        let s = vehicle.spec();
        let r = road.spec();
        let (g, radius, eta) = (
            motor.reduction_ratio(),
            motor.wheel_radius_m(),
            s.efficiency,
        );
        let torque = motor
            .max_torque_nm()
            .unwrap_or_else(|| r.friction_coefficient * G_MPS2 * s.mass_kg * radius / (g * eta));
        // The motors' power at most the battery's (Eq 13.1): what the drive can give.
        let power_w = 1000.0 * motor.power_kw(s.power_kw);
        let rho = 2.0 * C1 * KMH_PER_MPS * KMH_PER_MPS;
        let top_rpm = 1.1 * motor.motor_rpm(top_speed_mps).max(1.0);
        let axis = |low: f64, high: f64| -> Vec<f64> {
            (0..MAP_POINTS)
                .map(|i| low + (high - low) * i as f64 / (MAP_POINTS - 1) as f64)
                .collect()
        };
        Some(Self {
            mass_kg: s.mass_kg,
            internal_moment_of_inertia_kg_m2: (ext.mass_factor(None) - 1.0)
                * s.mass_kg
                * radius
                * radius,
            roll_drag_coefficient: G_MPS2 * r.rolling_cr * r.rolling_c3 / 1000.0 / SUMO_G_MPS2,
            air_drag_coefficient: s.drag_coefficient * r.altitude_coefficient * rho
                / SUMO_AIR_DENSITY,
            front_surface_area_m2: s.frontal_area_m2,
            gear_ratio: g,
            gear_efficiency: eta,
            wheel_radius_m: radius,
            maximum_torque_nm: torque,
            maximum_power_w: power_w,
            nominal_battery_voltage_v: BATTERY_VOLTAGE_V,
            internal_battery_resistance_ohm: BATTERY_LOSS_AT_FULL_POWER
                * BATTERY_VOLTAGE_V
                * BATTERY_VOLTAGE_V
                / power_w,
            constant_power_intake_w: AUXILIARY_POWER_W,
            loss_map_rpm: axis(0.0, top_rpm),
            loss_map_torque_nm: axis(-torque, torque),
        })
    }

    /// The motor's and inverter's loss at `rpm` and `torque_nm`, W: copper loss growing with
    /// the torque squared, iron and friction loss with the speed.
    pub fn loss_w(&self, rpm: f64, torque_nm: f64) -> f64 {
        let top = self.loss_map_rpm.last().copied().unwrap_or(1.0);
        let m = torque_nm / self.maximum_torque_nm;
        self.maximum_power_w
            * (COPPER_LOSS_AT_FULL_TORQUE * m * m + IRON_LOSS_AT_TOP_SPEED * rpm / top)
    }

    /// `powerLossMap` as MMPEVEM reads it: `2,1|speeds;torques|losses`, the speed axis
    /// running fastest.
    pub fn power_loss_map(&self) -> String {
        let join = |v: &mut dyn Iterator<Item = f64>| {
            v.map(|x| format!("{}", (x * 1e3).round() / 1e3))
                .collect::<Vec<_>>()
                .join(",")
        };
        let losses = self
            .loss_map_torque_nm
            .iter()
            .flat_map(|&m| self.loss_map_rpm.iter().map(move |&n| (n, m)))
            .map(|(n, m)| self.loss_w(n, m));
        format!(
            "2,1|{};{}|{}",
            join(&mut self.loss_map_rpm.iter().copied()),
            join(&mut self.loss_map_torque_nm.iter().copied()),
            join(&mut losses.into_iter())
        )
    }

    /// Every parameter as `(key, value)` in SUMO's names, the battery device first.
    pub fn params(&self) -> Vec<(&'static str, String)> {
        let f = |x: f64| format!("{}", (x * 1e6).round() / 1e6);
        vec![
            ("has.battery.device", "true".into()),
            ("maximumTorque", f(self.maximum_torque_nm)),
            ("maximumPower", f(self.maximum_power_w)),
            ("maximumRecuperationTorque", f(self.maximum_torque_nm)),
            ("maximumRecuperationPower", f(self.maximum_power_w)),
            ("gearRatio", f(self.gear_ratio)),
            ("gearEfficiency", f(self.gear_efficiency)),
            ("wheelRadius", f(self.wheel_radius_m)),
            (
                "internalMomentOfInertia",
                f(self.internal_moment_of_inertia_kg_m2),
            ),
            ("rollDragCoefficient", f(self.roll_drag_coefficient)),
            ("radialDragCoefficient", "0".into()),
            ("airDragCoefficient", f(self.air_drag_coefficient)),
            ("frontSurfaceArea", f(self.front_surface_area_m2)),
            ("constantPowerIntake", f(self.constant_power_intake_w)),
            ("nominalBatteryVoltage", f(self.nominal_battery_voltage_v)),
            (
                "internalBatteryResistance",
                f(self.internal_battery_resistance_ohm),
            ),
            ("propulsionEfficiency", f(self.gear_efficiency)),
            ("recuperationEfficiency", f(self.gear_efficiency)),
            ("powerLossMap", self.power_loss_map()),
        ]
    }
}

/// The profile an electric car follows in a simulator stepping `dt_s` under MMPEVEM: each
/// speed's acceleration is the model's at the fastest mean speed of a step that may start
/// up to the next sample, `v_i + h_i + a_i·Δt/2` (at most the equilibrium speed), times
/// `1 −` [`PROFILE_MARGIN`], the top-speed limit aside (SUMO holds `maxSpeed` itself). The
/// model's acceleration of an electric drive falls with speed, so no step asks more of the
/// motor than Eq 13.1 gives at its mean speed; the speeds and the equilibrium stay. A
/// vehicle without an extension keeps its profile.
pub fn stepped_profile(
    vehicle: &Vehicle,
    road: &Road,
    grade: f64,
    profile: &AccelProfile,
    dt_s: f64,
) -> AccelProfile {
    let Some(ext) = vehicle.extension() else {
        return profile.clone();
    };
    let uf = profile.equilibrium_speed_mps;
    let s = &profile.speed_mps;
    // The drive's own force at the shifted speed, the limit aside: SUMO holds `maxSpeed`
    // itself, and a step that ends at it asks less than one that would pass it.
    let free = ext.without_limit();
    let accel = |v: f64| {
        steady_traction(vehicle, road, &free, v, grade)
            .accel_mps2
            .max(0.0)
    };
    let accel_mps2 = s
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if v >= uf {
                return 0.0;
            }
            let h = s.get(i + 1).map_or(0.0, |&next| next - v);
            let a = profile.accel_mps2[i];
            (1.0 - PROFILE_MARGIN) * accel((v + h + 0.5 * a * dt_s).min(uf))
        })
        .collect();
    AccelProfile {
        accel_mps2,
        ..profile.clone()
    }
}

/// An electric car's vType for SUMO on `grade`: its `profile` stepped for MMPEVEM at
/// [`SIM_STEP_S`] and its energy model's parameters; none for a car without an electric
/// drive (its profile is used as it is).
pub fn electric_vtype(
    vehicle: &Vehicle,
    road: &Road,
    grade: f64,
    profile: &AccelProfile,
) -> Option<(AccelProfile, EnergyModel)> {
    let model = EnergyModel::of(vehicle, road, profile.equilibrium_speed_mps)?;
    Some((
        stepped_profile(vehicle, road, grade, profile, SIM_STEP_S),
        model,
    ))
}
