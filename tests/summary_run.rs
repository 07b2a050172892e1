//! The run without columns (`simulate_summary`, what `/v1/equilibrium`, the summary view and
//! the fleet rows use) against the run with them: the same steps, so the same summary and the
//! same first times at each speed, bit for bit, under every kind of scenario.

mod support;

use support::cars::{gearing, intrepid, road};

use accel_profiles::catalogue::Catalogue;
use accel_profiles::model::dynamics::extended::{DrivenAxle, Extension, ExtensionSpec};
use accel_profiles::model::dynamics::forces::Limit;
use accel_profiles::model::dynamics::grade::GradeProfile;
use accel_profiles::model::dynamics::road::{Road, RoadSpec};
use accel_profiles::model::dynamics::{
    simulate, simulate_summary, Driver, EquilibriumCriterion, Scenario, Simulation, StopCondition,
};
use accel_profiles::model::units::kmh_to_mps;

const SPEEDS_KMH: [f64; 6] = [0.0, 30.0, 60.0, 100.0, 150.0, 500.0];

/// Both runs of `s`: equal summaries, equal first times at every speed of [`SPEEDS_KMH`].
fn same_as_the_full_run(s: &Scenario) {
    let speeds: Vec<f64> = SPEEDS_KMH.iter().map(|&v| kmh_to_mps(v)).collect();
    let full = simulate(s).unwrap();
    let (summary, tally) = simulate_summary(s, &speeds).unwrap();
    assert_eq!(summary, full.summary);
    for (i, &v) in speeds.iter().enumerate() {
        assert_eq!(
            tally.reached(i),
            full.trajectory.first_reaching(v),
            "{v} m/s"
        );
    }
}

fn scenario(
    vehicle: accel_profiles::model::dynamics::vehicle::Vehicle,
    road: Road,
    sim: Simulation,
) -> Scenario {
    Scenario {
        vehicle,
        road,
        driver: Driver::default(),
        simulation: sim,
    }
}

#[test]
fn every_catalogue_vehicle_to_its_equilibrium() {
    let catalogue = Catalogue::builtin();
    for entry in catalogue.entries() {
        same_as_the_full_run(&scenario(
            entry.vehicle.clone(),
            Road::flat(),
            Simulation::paper_default(),
        ));
    }
}

#[test]
fn grades_smoothing_a_rolling_start_and_each_stop_condition() {
    let smart = Road::new(RoadSpec {
        altitude_coefficient: 1.0,
        ..RoadSpec::with_grade(GradeProfile::smart_road())
    })
    .unwrap();
    let steep = Road::new(RoadSpec::with_grade(
        GradeProfile::constant_percent(8.0).unwrap(),
    ))
    .unwrap();
    let until = [
        StopCondition::Equilibrium(EquilibriumCriterion::default()),
        StopCondition::Time { t_s: 40.0 },
        StopCondition::Distance { x_m: 800.0 },
        StopCondition::Speed { speed_kmh: 120.0 },
    ];
    for road in [Road::flat(), smart, steep] {
        for &stop in &until {
            for initial_kmh in [0.0, 80.0] {
                let sim = Simulation::new(0.1, kmh_to_mps(initial_kmh), stop, 100_000).unwrap();
                let mut s = scenario(intrepid(), road.clone(), sim);
                same_as_the_full_run(&s);
                s.driver = Driver::new(0.8, Some(0.08)).unwrap();
                same_as_the_full_run(&s);
            }
        }
    }
}

#[test]
fn the_extended_physics_with_gears_shifts_and_weight_transfer() {
    // Shifts (limit "shift"), the friction-to-engine turn of the extended crossover, the
    // launch and the limiter all pass through the tally.
    let gearing = gearing(6300.0);
    let mut turned = 0;
    for (axle, mu) in [
        (DrivenAxle::Front, 0.3),
        (DrivenAxle::Rear, 0.3),
        (DrivenAxle::All, 1.1),
        (DrivenAxle::Front, 1.1),
    ] {
        let v = intrepid().with_extension(
            Extension::new(ExtensionSpec {
                gearing: Some(gearing.clone()),
                shift_time_s: 0.3,
                cg_height_to_wheelbase: 0.25,
                ..ExtensionSpec::neutral(axle)
            })
            .unwrap(),
        );
        let s = scenario(v, road(mu), Simulation::paper_default());
        let full = simulate(&s).unwrap();
        turned += usize::from(full.summary.crossover_speed_mps.is_some());
        assert!(full.trajectory.limit.contains(&Limit::Shift));
        same_as_the_full_run(&s);
    }
    assert!(
        turned >= 1,
        "runs that turn from friction to the engine: {turned}"
    );
}
