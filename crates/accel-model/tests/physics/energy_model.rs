//! An electric car's parameters of SUMO's energy model (MMPEVEM) against hand calculations,
//! and its profile stepped as SUMO steps it against MMPEVEM's own test of each step (the
//! shaft torque and power at the step's mean speed, the loss map's domain), re-done here.

use crate::electric::electric;
use crate::support::cars::road;

use accel_model::energy_model::{stepped_profile, EnergyModel, SUMO_AIR_DENSITY, SUMO_G_MPS2};
use accel_model::profile::{accel_profile, AccelProfile, SIM_STEP_S};
use approx::assert_relative_eq;

#[test]
fn every_parameter_is_the_vehicles_own() {
    let v = electric(0.0002, Some(160.0));
    let m = EnergyModel::of(&v, &road(1.1), 160.0 / 3.6).unwrap();
    assert_eq!(m.mass_kg, 2000.0);
    // δ = 1 + 0.0002·11.5² = 1.02645: Θ = 0.02645·2000·0.35² = 6.48025 kg·m².
    assert_relative_eq!(
        m.internal_moment_of_inertia_kg_m2,
        6.48025,
        max_relative = 1e-12
    );
    // Eq 29's constant rolling part: 9.8066·1.25·4.575/1000 = 0.056081 N/kg, over 9.81.
    assert_relative_eq!(
        m.roll_drag_coefficient * SUMO_G_MPS2,
        9.8066 * 1.25 * 4.575 / 1000.0,
        max_relative = 1e-12
    );
    // The paper's drag c1·C_d·A·u² (u in km/h) is MMPEVEM's ρ/2·c_d·A·v².
    let v_mps = 30.0;
    assert_relative_eq!(
        0.5 * SUMO_AIR_DENSITY * m.air_drag_coefficient * m.front_surface_area_m2 * v_mps * v_mps,
        0.047285 * 0.28 * 2.4 * (v_mps * 3.6) * (v_mps * 3.6),
        max_relative = 1e-12
    );
    assert_eq!(
        (m.gear_ratio, m.gear_efficiency, m.wheel_radius_m),
        (11.5, 0.9, 0.35)
    );
    assert_eq!((m.maximum_torque_nm, m.maximum_power_w), (310.0, 150_000.0));
    // R = 0.05·400²/150 000 = 0.053333 Ω: 4·R·P = 0.2·U² at full power.
    assert_relative_eq!(m.internal_battery_resistance_ohm, 8000.0 / 150_000.0);
    // The map: 160 km/h turns the motor at 44.444·11.5/0.35 rad/s = 13 945.0 rpm; 1.1 times.
    assert_relative_eq!(
        *m.loss_map_rpm.last().unwrap(),
        1.1 * 13_945.0,
        epsilon = 0.02
    );
    assert_eq!(m.loss_map_torque_nm[0], -310.0);
    // At rest and full torque: 0.05·150 000 = 7 500 W; at the top speed and no torque, 0.02·P.
    assert_relative_eq!(m.loss_w(0.0, 310.0), 7500.0);
    assert_relative_eq!(m.loss_w(*m.loss_map_rpm.last().unwrap(), 0.0), 3000.0);
    let map = m.power_loss_map();
    let parts: Vec<&str> = map.split('|').collect();
    assert_eq!(parts[0], "2,1");
    assert_eq!(parts[2].split(',').count(), 21 * 21);
    assert!(parts[2].starts_with("7500,"), "{}", &parts[2][..40]);
    // Without an electric drive: nothing.
    assert!(EnergyModel::of(&crate::support::cars::intrepid(), &road(1.1), 50.0).is_none());
}

/// MMPEVEM's test of one step from `v` to `v_next` (its `calcPowerConsumption`): true if the
/// shaft torque and power at the mean speed are within the motor and on the map.
fn valid_step(m: &EnergyModel, v: f64, v_next: f64, dt: f64) -> bool {
    let a = (v_next - v) / dt;
    let v_mean = v_next - 0.5 * a * dt;
    let e_i = 1.0 + m.internal_moment_of_inertia_kg_m2 / (m.mass_kg * m.wheel_radius_m.powi(2));
    let rolling = if v_mean.abs() <= 1e-6 {
        0.0
    } else {
        m.mass_kg * SUMO_G_MPS2 * m.roll_drag_coefficient
    };
    let drag =
        0.5 * m.air_drag_coefficient * m.front_surface_area_m2 * SUMO_AIR_DENSITY * v_mean * v_mean;
    let f = m.mass_kg * a * e_i + rolling + drag;
    let rpm = v_mean / (2.0 * std::f64::consts::PI * m.wheel_radius_m) * 60.0 * m.gear_ratio;
    let omega = (2.0 * std::f64::consts::PI * rpm / 60.0).max(1e-6);
    let torque = f * m.wheel_radius_m / m.gear_ratio / m.gear_efficiency;
    let on_map = rpm <= *m.loss_map_rpm.last().unwrap() && torque.abs() <= m.maximum_torque_nm;
    torque <= m.maximum_torque_nm && torque * omega <= m.maximum_power_w && on_map
}

/// The steps of a run from rest under `profile` stepped as SUMO's Krauss model at full
/// acceleration steps it (`v + a(v)·Δt`, capped at `maxSpeed`) that MMPEVEM refuses.
fn refused(m: &EnergyModel, profile: &AccelProfile, dt: f64) -> usize {
    let mut v = 0.0_f64;
    let mut bad = 0;
    for _ in 0..(60.0 / dt) as usize {
        let next = (v + profile.accel_at(v) * dt).min(profile.equilibrium_speed_mps);
        bad += usize::from(!valid_step(m, v, next, dt));
        v = next;
    }
    bad
}

#[test]
fn the_stepped_profile_never_asks_more_than_the_motor_gives() {
    for (k, limit) in [(0.0002, Some(160.0)), (0.0, Some(200.0)), (0.0004, None)] {
        let v = electric(k, limit);
        let r = road(1.1);
        let raw = accel_profile(&v, &r, 0.0, 0.5).unwrap();
        let m = EnergyModel::of(&v, &r, raw.equilibrium_speed_mps).unwrap();
        let stepped = stepped_profile(&v, &r, 0.0, &raw, SIM_STEP_S);
        // The model's own profile is refused where power limits it (the mean speed of a
        // step is above its start): the test can fail.
        assert!(refused(&m, &raw, SIM_STEP_S) > 10, "{k} {limit:?}");
        assert_eq!(refused(&m, &stepped, SIM_STEP_S), 0, "{k} {limit:?}");
        // And it costs little time: 0–100 km/h within 3 % of the model's profile.
        let (t_raw, t_stepped) = (
            raw.time_to_speed(100.0 / 3.6, SIM_STEP_S).unwrap(),
            stepped.time_to_speed(100.0 / 3.6, SIM_STEP_S).unwrap(),
        );
        assert!(
            t_stepped > t_raw && t_stepped < 1.03 * t_raw,
            "{t_raw} {t_stepped}"
        );
    }
}
