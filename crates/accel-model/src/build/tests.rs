//! The builder's unit tests.

use super::*;
use crate::specs::Body;

fn intrepid() -> VehicleSpec {
    crate::table1::row("dodge-intrepid-1995").unwrap().spec()
}

#[test]
fn an_override_wins_and_the_paper_refuses_what_it_does_not_read() {
    let given = VehicleInputs {
        mass_kg: Some(2150.0),
        ..VehicleInputs::default()
    };
    let built = given.build(Some(&intrepid())).unwrap();
    assert_eq!(built.vehicle.spec().mass_kg, 2150.0);
    assert!(built.estimated.is_empty() && built.physics == Physics::Paper);
    let paper = VehicleInputs {
        fuel: Some(Fuel::Diesel),
        shift_time_s: Some(0.2),
        ..VehicleInputs::default()
    };
    let fields: Vec<String> = paper
        .check()
        .unwrap_err()
        .iter()
        .map(|e| e.field().to_owned())
        .collect();
    assert_eq!(fields, ["fuel", "physics/shift_time_s"]);
}

#[test]
fn a_vehicle_from_specs_reports_each_estimate_and_an_inline_one_needs_all_six() {
    let specs = VehicleInputs {
        specs: Some(SpecsInput {
            power_kw: 74.0,
            empty_mass_kg: 1225.0,
            body: Body::Hatchback,
            width_m: 1.76,
            height_m: 1.51,
            driven_wheels: DrivenAxle::Front,
            powertrain: None,
            max_torque_nm: None,
            motors: None,
            reduction_ratio: None,
            battery_power_kw: None,
            front_axle_share: None,
        }),
        efficiency: Some(0.75),
        ..VehicleInputs::default()
    };
    let built = specs.build(None).unwrap();
    // docs/model.md §11: M = empty + 75 kg; η given, so not estimated.
    assert_eq!(built.vehicle.spec().mass_kg, 1300.0);
    assert_eq!(built.vehicle.spec().efficiency, 0.75);
    assert!(built.estimated.iter().any(|e| e.field == "mass_kg"));
    assert!(!built.estimated.iter().any(|e| e.field == "efficiency"));
    let inline = VehicleInputs {
        power_kw: Some(90.0),
        ..VehicleInputs::default()
    };
    let missing: Vec<String> = inline
        .build(None)
        .unwrap_err()
        .iter()
        .map(|e| e.field().to_owned())
        .collect();
    assert_eq!(missing, &SIX[1..]);
    let bad = VehicleInputs {
        specs: Some(SpecsInput {
            power_kw: 0.0,
            ..specs.specs.unwrap()
        }),
        ..VehicleInputs::default()
    };
    assert_eq!(bad.build(None).unwrap_err()[0].field(), "specs/power_kw");
}
