//! The electric drive and the top-speed limit (docs/electric.md) against hand calculations:
//! the motors' torque to the base speed and their power above it, the rotating inertia of
//! their reduction, the limit held and never passed.

use crate::support::cars::{intrepid, rest_resistance, road, run_for};

use accel_model::dynamics::extended::{DrivenAxle, Extension, ExtensionSpec, Motor, MotorSpec};
use accel_model::dynamics::forces::Limit;
use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
use accel_model::dynamics::{equilibrium_speed_mps, simulate, Driver, Scenario, Simulation};
use accel_model::dynamics::{EquilibriumCriterion, StopCondition};
use approx::assert_relative_eq;

/// A 2 t electric car of 150 kW and 310 N·m through 11.5 on 0.35 m wheels, η = 0.9, rear
/// drive, no weight transfer.
pub fn electric(k: f64, limit_kmh: Option<f64>) -> Vehicle {
    let spec = VehicleSpec {
        power_kw: 150.0,
        efficiency: 0.9,
        mass_kg: 2000.0,
        tractive_axle_fraction: 0.55,
        frontal_area_m2: 2.4,
        drag_coefficient: 0.28,
        power_factor: PowerFactor::FULL,
    };
    let motor = Motor::new(MotorSpec {
        max_torque_nm: Some(310.0),
        reduction_ratio: 11.5,
        wheel_radius_m: 0.35,
        motors: 1,
    })
    .unwrap();
    Vehicle::new(spec).unwrap().with_extension(
        Extension::new(ExtensionSpec {
            motor: Some(motor),
            mass_factor_per_ratio2: k,
            top_speed_limit_mps: limit_kmh.map(|u| u / 3.6),
            ..ExtensionSpec::neutral(DrivenAxle::Rear)
        })
        .unwrap(),
    )
}

#[test]
fn from_rest_the_motors_torque_through_the_reduction_drives_the_car() {
    // Eq 13.1 at rest: F = η·T·G/r = 0.9·310·11.5/0.35 = 9 167.1 N, below μ·M·g·f_ta =
    // 1.1·2000·9.8066·0.55 = 11 866 N; a = (F − R)/(δ·M), δ = 1 + 0.0002·11.5² = 1.02645.
    let run = run_for(electric(0.0002, None), road(1.1), 2.0);
    let t = &run.trajectory;
    let f = 0.9 * 310.0 * 11.5 / 0.35;
    let delta = 1.0 + 0.0002 * 11.5 * 11.5;
    assert_relative_eq!(t.tractive_force_n[0], f, max_relative = 1e-12);
    assert_relative_eq!(
        t.accel_mps2[0],
        (f - rest_resistance(2000.0)) / (delta * 2000.0),
        max_relative = 1e-12
    );
    assert_eq!(t.limit[0], Limit::Power);
}

#[test]
fn above_the_base_speed_the_motors_give_their_power() {
    // v_b = P·r/(T·G) = 150 000·0.35/3 565 = 14.73 m/s: below it the force is the torque's,
    // above it F·v = η·P.
    let run = run_for(electric(0.0, None), road(1.1), 30.0);
    let t = &run.trajectory;
    let vb = 150_000.0 * 0.35 / (310.0 * 11.5);
    let mut above = 0;
    for (i, &v) in t.speed_mps.iter().enumerate() {
        if v < 0.9 * vb {
            assert_relative_eq!(
                t.tractive_force_n[i],
                0.9 * 310.0 * 11.5 / 0.35,
                max_relative = 1e-12
            );
        } else if v > 1.1 * vb {
            assert_relative_eq!(
                t.tractive_force_n[i] * v,
                0.9 * 150_000.0,
                max_relative = 1e-12
            );
            above += 1;
        }
    }
    assert!(above > 100, "{above} rows above the base speed");
}

#[test]
fn the_drive_holds_the_makers_limit_and_never_passes_it() {
    // Without a limit the car tops out near 200 km/h; limited to 160 km/h it reaches 160 and
    // stays there, the equilibrium is the limit, and the rows at it say so.
    let free = equilibrium_speed_mps(&electric(0.0, None), &road(1.1), 0.0).unwrap();
    assert!(free * 3.6 > 180.0, "{} km/h", free * 3.6);
    let limited = electric(0.0, Some(160.0));
    assert_eq!(
        equilibrium_speed_mps(&limited, &road(1.1), 0.0).unwrap(),
        160.0 / 3.6
    );
    let run = simulate(&Scenario::new(
        limited,
        road(1.1),
        Driver::default(),
        Simulation::new(
            0.1,
            0.0,
            StopCondition::Equilibrium(EquilibriumCriterion::default()),
            100_000,
        )
        .unwrap(),
    ))
    .unwrap();
    let t = &run.trajectory;
    let top = t.speed_mps.iter().copied().fold(0.0, f64::max);
    assert!(top <= 160.0 / 3.6, "{} km/h", top * 3.6);
    assert_relative_eq!(top, 160.0 / 3.6, max_relative = 1e-12);
    assert_eq!(t.limit.last(), Some(&Limit::SpeedLimit));
    // Below the limit, every row is the run without it.
    let unlimited = run_for(electric(0.0, None), road(1.1), 10.0);
    for (a, b) in t.speed_mps.iter().zip(&unlimited.trajectory.speed_mps) {
        assert_eq!(a, b);
    }
    // A limit above the car's own top speed changes nothing.
    let high = equilibrium_speed_mps(&electric(0.0, Some(400.0)), &road(1.1), 0.0).unwrap();
    assert_eq!(high, free);
}

#[test]
fn down_a_grade_the_drive_holds_the_limit_too() {
    // On −8 % the car would coast past 160 km/h; the drive holds the limit (recuperating).
    let down = accel_model::dynamics::road::Road::new(accel_model::dynamics::road::RoadSpec {
        friction_coefficient: 1.1,
        ..accel_model::dynamics::road::RoadSpec::with_grade(
            accel_model::dynamics::grade::GradeProfile::constant_percent(-8.0).unwrap(),
        )
    })
    .unwrap();
    let run = run_for(electric(0.0, Some(160.0)), down.clone(), 120.0);
    let t = &run.trajectory;
    let top = t.speed_mps.iter().copied().fold(0.0, f64::max);
    assert!(top <= 160.0 / 3.6, "{} km/h", top * 3.6);
    assert_relative_eq!(
        *t.speed_mps.last().unwrap(),
        160.0 / 3.6,
        max_relative = 1e-12
    );
    // Holding it takes a braking force: the grade's pull less the resistance.
    assert!(*t.tractive_force_n.last().unwrap() < 0.0);
    assert_eq!(t.limit.last(), Some(&Limit::SpeedLimit));
}

#[test]
fn a_combustion_car_takes_the_limit_too() {
    // The Intrepid under the extended physics (power limit, no gearing) limited to 120 km/h.
    let v = intrepid().with_extension(
        Extension::new(ExtensionSpec {
            top_speed_limit_mps: Some(120.0 / 3.6),
            ..ExtensionSpec::neutral(DrivenAxle::Front)
        })
        .unwrap(),
    );
    assert_eq!(
        equilibrium_speed_mps(&v, &road(0.6), 0.0).unwrap(),
        120.0 / 3.6
    );
}

#[test]
fn a_gearbox_and_an_electric_drive_are_refused_together() {
    let motor = Motor::new(MotorSpec {
        max_torque_nm: Some(310.0),
        reduction_ratio: 11.5,
        wheel_radius_m: 0.35,
        motors: 1,
    })
    .unwrap();
    let e = Extension::new(ExtensionSpec {
        motor: Some(motor),
        gearing: Some(crate::support::cars::gearing(6300.0)),
        ..ExtensionSpec::neutral(DrivenAxle::Rear)
    })
    .unwrap_err();
    assert_eq!(e.field(), "motor");
}
