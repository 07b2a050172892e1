//! The run without columns (`simulate_summary`, what `/v1/equilibrium`, the summary view and
//! the fleet rows use) against the run with them: the same steps, so the same summary and the
//! same first times at each speed, bit for bit, under every kind of scenario.

use crate::support::cars::{gearing, intrepid, road};

use accel_model::dynamics::extended::{DrivenAxle, Extension, ExtensionSpec};
use accel_model::dynamics::forces::Limit;
use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{Road, RoadSpec};
use accel_model::dynamics::{
    simulate, simulate_summary, Driver, EquilibriumCriterion, Scenario, Simulation, StopCondition,
};
use accel_model::table1::TABLE_1;
use accel_model::units::kmh_to_mps;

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
    vehicle: accel_model::dynamics::vehicle::Vehicle,
    road: Road,
    sim: Simulation,
) -> Scenario {
    Scenario::new(vehicle, road, Driver::default(), sim)
}

#[test]
fn every_table_1_vehicle_to_its_equilibrium() {
    for row in &TABLE_1 {
        same_as_the_full_run(&scenario(
            row.vehicle(),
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
                let sim = Simulation::new(0.1, initial_kmh, stop, 100_000).unwrap();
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

/// The equilibria stepped side by side (what `/v1/batch` uses) against [`equilibrium`] one
/// at a time: the same results, bit for bit and error for error, whatever the mix of runs
/// that share the lanes (long and short, stopping, not moving, over the step bound, extended).
#[test]
fn equilibria_side_by_side_are_those_of_single_runs() {
    use accel_model::dynamics::side_by_side::LANES;
    use accel_model::dynamics::vehicle::Vehicle;
    use accel_model::dynamics::{equilibria, equilibrium};
    use accel_model::error::ModelError;
    let grade = |percent: f64| {
        Road::new(RoadSpec::with_grade(
            GradeProfile::constant_percent(percent).unwrap(),
        ))
        .unwrap()
    };
    let smart = Road::new(RoadSpec::with_grade(GradeProfile::smart_road())).unwrap();
    // The Intrepid on 30 % cannot climb: an error from the root finding, before any run.
    let roads = [Road::flat(), grade(4.0), grade(-3.0), smart, grade(30.0)];
    let criteria = [
        EquilibriumCriterion::default(),
        EquilibriumCriterion::WithinKmh { speed_kmh: 1.0 },
        EquilibriumCriterion::FractionOfSpeed { fraction: 0.99 },
    ];
    let mut scenarios = Vec::new();
    for (n, row) in TABLE_1.iter().enumerate() {
        let spec = row.spec();
        let heavier = Vehicle::new(accel_model::dynamics::vehicle::VehicleSpec {
            mass_kg: spec.mass_kg * 1.37,
            ..spec.clone()
        })
        .unwrap();
        for vehicle in [row.vehicle(), heavier] {
            let road = roads[n % roads.len()].clone();
            // Rest, a rolling start, a start above the top speed (the run slows to it), and a
            // bound of 300 steps that the run to the default criterion does not meet; rest
            // written −0 (the lanes once read it as −∞ of power and stopped the run).
            for (initial_kmh, max_steps) in [
                (0.0, 100_000),
                (-0.0, 100_000),
                (80.0, 100_000),
                (260.0, 100_000),
                (0.0, 300),
            ] {
                let sim = Simulation::new(
                    0.1,
                    initial_kmh,
                    StopCondition::Time { t_s: 1.0 },
                    max_steps,
                );
                let Ok(sim) = sim else { continue };
                let mut s = scenario(vehicle.clone(), road.clone(), sim);
                if n % 3 == 0 {
                    s.driver = Driver::new(0.8, Some(0.08)).unwrap();
                }
                // Mostly the default criterion (the runs that go side by side), some others.
                let c = scenarios.len() % 4;
                scenarios.push((s, criteria[if c == 3 { 1 + n % 2 } else { 0 }]));
            }
        }
    }
    // A vehicle that cannot move on its grade (too little friction), and the extended physics.
    let slippery = Road::new(RoadSpec {
        friction_coefficient: 0.05,
        ..RoadSpec::with_grade(GradeProfile::constant_percent(8.0).unwrap())
    })
    .unwrap();
    scenarios.push((
        scenario(intrepid(), slippery, Simulation::paper_default()),
        criteria[0],
    ));
    let extended = intrepid().with_extension(
        Extension::new(ExtensionSpec {
            gearing: Some(gearing(6300.0)),
            ..ExtensionSpec::neutral(DrivenAxle::Front)
        })
        .unwrap(),
    );
    scenarios.push((
        scenario(extended, Road::flat(), Simulation::paper_default()),
        criteria[0],
    ));

    // Long runs (Δt = 0.01 s, ~15 000 rows) among short ones, where only short runs may
    // finish: both stop at the first cancellation check, at row 4 095.
    for mass in [1500.0, 1900.0] {
        let fine = Simulation::new(0.01, 0.0, StopCondition::Time { t_s: 1.0 }, 100_000).unwrap();
        let mut s = scenario(intrepid(), Road::flat(), fine);
        s.vehicle = Vehicle::new(accel_model::dynamics::vehicle::VehicleSpec {
            mass_kg: mass,
            ..s.vehicle.spec().clone()
        })
        .unwrap();
        scenarios.push((s, criteria[0]));
    }
    // Each scenario with a token set from the start: a run looks at its own, alone or in
    // the lanes, and stops at its first look.
    let set: Vec<_> = scenarios
        .iter()
        .map(|(s, c)| {
            let s = s
                .clone()
                .with_cancel(accel_model::cancel::Cancel::at_first_check());
            (s, *c)
        })
        .collect();
    let short_items: Vec<_> = set.iter().map(|(s, c)| (s, *c)).collect();
    let short = equilibria(&short_items);
    for ((s, c), got) in short_items.iter().zip(&short) {
        assert_eq!(got, &equilibrium(s, *c));
    }
    let items: Vec<_> = scenarios.iter().map(|(s, c)| (s, *c)).collect();
    assert_eq!(
        short
            .iter()
            .filter(|r| matches!(r, Err(ModelError::Cancelled)))
            .count(),
        2
    );
    let side_by_side = equilibria(&items);
    let (mut ok, mut failed) = (0, 0);
    for ((s, c), got) in items.iter().zip(&side_by_side) {
        let one = equilibrium(s, *c);
        assert_eq!(got, &one, "{:?}", s.vehicle.spec());
        if one.is_ok() {
            ok += 1
        } else {
            failed += 1
        }
    }
    // Every kind of end is there, and more runs than lanes.
    let kinds = |f: fn(&ModelError) -> bool| {
        side_by_side
            .iter()
            .filter(|r| r.as_ref().err().is_some_and(f))
            .count()
    };
    assert!(ok > 4 * LANES, "{ok} equilibria");
    assert!(kinds(|e| matches!(e, ModelError::StepLimit { .. })) > 0);
    assert!(
        kinds(|e| matches!(e, ModelError::Unreachable { .. })) >= 2,
        "{failed} failed"
    );
}
