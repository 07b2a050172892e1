//! The battery's power limit (Eq 13.1) and an all-wheel electric drive split by axle
//! (Eq 13.5), against hand calculations and identities with the drives they reduce to.

use crate::support::cars::{rest_resistance, road, run_for};

use accel_model::dynamics::equilibrium_speed_mps;
use accel_model::dynamics::extended::{
    DrivenAxle, Extension, ExtensionSpec, Motor, MotorSpec, FRONT_AXLE_LOAD,
};
use accel_model::dynamics::forces::Limit;
use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
use accel_model::units::G_MPS2;
use approx::assert_relative_eq;

/// A 2 t car of `power_kw` through 11.5 on 0.35 m wheels, η = 0.9, `f_ta` of its axle, the
/// motor's torque `torque_nm` (none: power-limited only), `h/L`, and the drive's options.
fn car(
    power_kw: f64,
    torque_nm: Option<f64>,
    axle: DrivenAxle,
    f_ta: f64,
    hl: f64,
    battery_kw: Option<f64>,
    front_share: Option<f64>,
) -> Vehicle {
    let spec = VehicleSpec {
        power_kw,
        efficiency: 0.9,
        mass_kg: 2000.0,
        tractive_axle_fraction: f_ta,
        frontal_area_m2: 2.4,
        drag_coefficient: 0.28,
        power_factor: PowerFactor::FULL,
    };
    let motor = Motor::new(MotorSpec {
        max_torque_nm: torque_nm,
        reduction_ratio: 11.5,
        wheel_radius_m: 0.35,
        motors: 2,
    })
    .and_then(|m| m.with_battery_power_kw(battery_kw))
    .and_then(|m| m.with_front_axle_share(front_share))
    .unwrap();
    Vehicle::new(spec).unwrap().with_extension(
        Extension::new(ExtensionSpec {
            motor: Some(motor),
            cg_height_to_wheelbase: hl,
            mass_factor_base: 1.05,
            ..ExtensionSpec::neutral(axle)
        })
        .unwrap(),
    )
}

#[test]
fn the_battery_caps_the_motors_power_and_moves_the_base_speed() {
    // 150 kW motors on a 120 kW battery: v_b = 120 000·0.35/(310·11.5) = 11.781 m/s (Eq 13.2);
    // above it F·v = η·120 kW.
    let v = car(
        150.0,
        Some(310.0),
        DrivenAxle::Rear,
        0.55,
        0.0,
        Some(120.0),
        None,
    );
    let m = v.extension().unwrap().motor().unwrap();
    assert_relative_eq!(m.base_speed_mps(150.0).unwrap(), 11.781_206, epsilon = 1e-6);
    assert_relative_eq!(m.wheel_force_n(30.0, 150.0), 4000.0, max_relative = 1e-15);
    let run = run_for(v, road(1.1), 20.0);
    let t = &run.trajectory;
    let i = t.speed_mps.iter().position(|&s| s > 20.0).unwrap();
    assert_relative_eq!(
        t.tractive_force_n[i] * t.speed_mps[i],
        0.9 * 120_000.0,
        max_relative = 1e-12
    );
    // The same run as 120 kW motors without a battery limit, step for step.
    let same = run_for(
        car(120.0, Some(310.0), DrivenAxle::Rear, 0.55, 0.0, None, None),
        road(1.1),
        20.0,
    );
    assert_eq!(t.speed_mps, same.trajectory.speed_mps);
    // A battery above the motors' power changes nothing.
    let big = run_for(
        car(
            150.0,
            Some(310.0),
            DrivenAxle::Rear,
            0.55,
            0.0,
            Some(300.0),
            None,
        ),
        road(1.1),
        20.0,
    );
    let rated = run_for(
        car(150.0, Some(310.0), DrivenAxle::Rear, 0.55, 0.0, None, None),
        road(1.1),
        20.0,
    );
    assert_eq!(big.trajectory.speed_mps, rated.trajectory.speed_mps);
}

#[test]
fn split_at_the_load_share_without_transfer_is_the_whole_cars_traction() {
    // h/L = 0 and s = φ_0 = 0.5: each axle carries half the weight and gets half the force,
    // so min(s·F, μ·g·M/2) + min((1−s)·F, μ·g·M/2) = min(F, μ·g·M), step for step.
    for torque in [Some(310.0), Some(900.0), None] {
        let split = car(
            300.0,
            torque,
            DrivenAxle::All,
            1.0,
            0.0,
            None,
            Some(FRONT_AXLE_LOAD),
        );
        let whole = car(300.0, torque, DrivenAxle::All, 1.0, 0.0, None, None);
        let (a, b) = (
            run_for(split, road(0.9), 15.0),
            run_for(whole, road(0.9), 15.0),
        );
        for (x, y) in a.trajectory.speed_mps.iter().zip(&b.trajectory.speed_mps) {
            assert_relative_eq!(x, y, max_relative = 1e-12);
        }
        assert_eq!(a.trajectory.limit, b.trajectory.limit);
    }
}

#[test]
fn the_whole_drive_on_the_front_axle_is_a_front_wheel_drive() {
    // s = 1 of an all-wheel car with φ_0 = 0.5 is a front-drive car with f_ta = 0.5: at rest,
    // tyre-limited, a = (μ·g·M·φ_0 − R)/(δ·M + μ·M·h/L) (§10.2 with s = −1).
    let (mu, hl) = (1.0, 0.2);
    let split = car(
        300.0,
        Some(900.0),
        DrivenAxle::All,
        1.0,
        hl,
        None,
        Some(1.0),
    );
    let front = car(300.0, Some(900.0), DrivenAxle::Front, 0.5, hl, None, None);
    let (a, b) = (
        run_for(split, road(mu), 10.0),
        run_for(front, road(mu), 10.0),
    );
    let want =
        (mu * G_MPS2 * 2000.0 * 0.5 - rest_resistance(2000.0)) / (1.05 * 2000.0 + mu * 2000.0 * hl);
    assert_relative_eq!(a.trajectory.accel_mps2[0], want, max_relative = 1e-12);
    assert_eq!(a.trajectory.limit[0], Limit::Friction);
    for (x, y) in a.trajectory.speed_mps.iter().zip(&b.trajectory.speed_mps) {
        assert_relative_eq!(x, y, max_relative = 1e-12);
    }
}

#[test]
fn a_front_axle_unloaded_by_the_launch_holds_an_even_split_back() {
    // 900 N·m through 11.5 on 0.35 m at η = 0.9: F = 26 614 N, half on each axle. With
    // μ = 1, h/L = 0.2: the front tyres give μ·g·M·(0.5 − 0.2·a/g) and slip first, the rear
    // motor's 13 307 N is under its tyres' limit, so δ·M·a = μ·g·M·0.5 − μ·M·0.2·a + 13 307 − R,
    // R = 112.16 N: a = (9 806.65 + 13 307.14 − 112.16)/(1.05·2000 + 400) = 9.2006 m/s² (hand
    // calculation), below the whole car's (μ·g·M − R)/(δ·M) = 9.2863.
    let mu = 1.0;
    let split = car(
        300.0,
        Some(900.0),
        DrivenAxle::All,
        1.0,
        0.2,
        None,
        Some(0.5),
    );
    let run = run_for(split, road(mu), 1.0);
    let f = 0.9 * 900.0 * 11.5 / 0.35;
    let r = rest_resistance(2000.0);
    let want = (mu * G_MPS2 * 2000.0 * FRONT_AXLE_LOAD + 0.5 * f - r) / (1.05 * 2000.0 + 400.0);
    assert_relative_eq!(run.trajectory.accel_mps2[0], want, max_relative = 1e-12);
    assert_relative_eq!(want, 9.2006, epsilon = 1e-4);
    assert_relative_eq!(
        run.trajectory.tractive_force_n[0],
        1.05 * 2000.0 * want + r,
        max_relative = 1e-12
    );
    let whole = (mu * G_MPS2 * 2000.0 - r) / (1.05 * 2000.0);
    assert!(want < whole, "{want} {whole}");
    // The rear's tyres are not at their limit: 13 307 N < μ·g·M·(0.5 + 0.2·a/g).
    assert!(0.5 * f < mu * 2000.0 * (G_MPS2 * 0.5 + 0.2 * want));
}

#[test]
fn the_equilibrium_speed_of_a_split_drive_is_its_motors() {
    // At its top speed no tyre is at its limit: the split changes nothing there.
    let split = car(
        150.0,
        Some(310.0),
        DrivenAxle::All,
        1.0,
        0.2,
        None,
        Some(0.3),
    );
    let whole = car(150.0, Some(310.0), DrivenAxle::All, 1.0, 0.2, None, None);
    let r = road(1.0);
    assert_relative_eq!(
        equilibrium_speed_mps(&split, &r, 0.0).unwrap(),
        equilibrium_speed_mps(&whole, &r, 0.0).unwrap(),
        max_relative = 1e-9
    );
}

#[test]
fn a_split_is_refused_off_an_all_wheel_drive_and_out_of_range() {
    let motor = |share| {
        Motor::new(MotorSpec {
            max_torque_nm: Some(310.0),
            reduction_ratio: 11.5,
            wheel_radius_m: 0.35,
            motors: 2,
        })
        .unwrap()
        .with_front_axle_share(share)
    };
    let err = Extension::new(ExtensionSpec {
        motor: Some(motor(Some(0.4)).unwrap()),
        ..ExtensionSpec::neutral(DrivenAxle::Rear)
    })
    .unwrap_err();
    assert_eq!(err.field(), "motor/front_axle_share");
    assert_eq!(motor(Some(1.2)).unwrap_err().field(), "front_axle_share");
    let battery = Motor::new(MotorSpec {
        max_torque_nm: None,
        reduction_ratio: 10.0,
        wheel_radius_m: 0.34,
        motors: 1,
    })
    .unwrap()
    .with_battery_power_kw(Some(0.0));
    assert_eq!(battery.unwrap_err().field(), "battery_power_kw");
}
