//! In-process cost of the model: the default trajectory (Intrepid, flat, Δt = 0.1 s, to the
//! equilibrium criterion, about 1500 steps), the same run without columns as POST
//! /v1/equilibrium makes it, the equilibrium speed alone, the served answer (JSON, Arrow),
//! and car following (a 20-vehicle platoon for 60 s, a 20-vehicle queue discharge).

use accel_model::cancel::Cancel;
use accel_model::dynamics::road::Road;
use accel_model::dynamics::{
    equilibria, equilibrium, equilibrium_speed_mps, simulate, Driver, EquilibriumCriterion,
    Scenario, Simulation,
};
use accel_profiles::catalogue::Catalogue;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn model(c: &mut Criterion) {
    let vehicle = Catalogue::builtin()
        .vehicle("dodge-intrepid-1995")
        .unwrap()
        .vehicle
        .clone();
    let scenario = Scenario::new(
        vehicle.clone(),
        Road::flat(),
        Driver::default(),
        Simulation::paper_default(),
    );
    c.bench_function("trajectory/intrepid_flat_equilibrium", |b| {
        b.iter(|| simulate(black_box(&scenario)).unwrap())
    });
    // What POST /v1/equilibrium computes: u_f and the run to the criterion, no columns.
    c.bench_function("equilibrium/intrepid_flat_summary_run", |b| {
        b.iter(|| {
            equilibrium(
                black_box(&scenario),
                EquilibriumCriterion::AccelBelow { accel_mps2: 0.005 },
            )
            .unwrap()
        })
    });
    // A batch's equilibria: 32 masses (1500–2400 kg, as benches/load.sh sends), one by one and
    // stepped side by side (the same results).
    let batch: Vec<Scenario> = (0..32)
        .map(|i| {
            let spec = accel_model::dynamics::vehicle::VehicleSpec {
                mass_kg: 1500.0 + 900.0 * f64::from(i) / 32.0,
                ..vehicle.spec().clone()
            };
            Scenario {
                vehicle: accel_model::dynamics::vehicle::Vehicle::new(spec).unwrap(),
                ..scenario.clone()
            }
        })
        .collect();
    let items: Vec<_> = batch
        .iter()
        .map(|s| (s, EquilibriumCriterion::default()))
        .collect();
    let mut g = c.benchmark_group("equilibrium/32_masses");
    g.bench_function("one_by_one", |b| {
        b.iter(|| {
            items
                .iter()
                .map(|(s, c)| equilibrium(black_box(s), *c).unwrap().time_s)
                .sum::<f64>()
        })
    });
    g.bench_function("side_by_side", |b| {
        b.iter(|| {
            equilibria(black_box(&items))
                .into_iter()
                .map(|r| r.unwrap().time_s)
                .sum::<f64>()
        })
    });
    g.finish();
    let road = Road::flat();
    c.bench_function("equilibrium_speed/intrepid_flat", |b| {
        b.iter(|| {
            equilibrium_speed_mps(black_box(&vehicle), black_box(&road), black_box(0.0)).unwrap()
        })
    });
}

fn served(c: &mut Criterion) {
    use accel_profiles::http::encode::arrow::arrow_body;
    use accel_profiles::http::encode::json::json_body;
    use accel_profiles::http::encode::trajectory::respond;
    use accel_profiles::http::responses::VehicleRef;
    use accel_profiles::http::scenario::{Limits, ScenarioRequest, VehicleRequest};
    let catalogue = Catalogue::builtin();
    let req = ScenarioRequest {
        vehicle: VehicleRequest {
            id: Some("dodge-intrepid-1995".into()),
            ..VehicleRequest::default()
        },
        ..ScenarioRequest::default()
    };
    let resolved = req.resolve(&catalogue, Limits::new(100_000), "").unwrap();
    let vehicle = VehicleRef::from(&resolved);
    let run = |r: &accel_profiles::http::scenario::Resolved| simulate(&r.scenario).unwrap();
    let mut g = c.benchmark_group("trajectory/computed_and_serialised");
    g.bench_function("one_buffer", |b| {
        b.iter(|| json_body(&vehicle, &run(black_box(&resolved)), None, None).unwrap())
    });
    g.bench_function("serde_struct", |b| {
        b.iter(|| {
            serde_json::to_vec(&respond(&vehicle, &run(black_box(&resolved)), None, None)).unwrap()
        })
    });
    g.bench_function("one_buffer_decimals_3", |b| {
        b.iter(|| json_body(&vehicle, &run(black_box(&resolved)), Some(3), None).unwrap())
    });
    g.bench_function("arrow", |b| {
        b.iter(|| arrow_body(&vehicle, &run(black_box(&resolved)), None, None).unwrap())
    });
    g.finish();
}

/// Car following (Eq 1–4): a 20-vehicle platoon (a leader released at 1 s, nineteen
/// catalogue cars behind it) for 60 s at Δt = 0.1 s, and a 20-vehicle queue discharge.
fn following(c: &mut Criterion) {
    use accel_model::following::{
        discharge, run_platoon, Dynamics, Follower, Leader, SteadyState, Until,
    };
    let catalogue = Catalogue::builtin();
    let ids: Vec<&str> = catalogue
        .entries()
        .iter()
        .map(|e| e.file.id.as_str())
        .collect();
    let dynamics = |id: &str| Dynamics {
        vehicle: catalogue.vehicle(id).unwrap().vehicle.clone(),
        road: Road::flat(),
        driver: Driver::default(),
    };
    let rule = SteadyState::pipes(7.0, 1.2, 50.0 / 3.6).unwrap();
    let followers: Vec<Follower> = (0..19)
        .map(|i| Follower {
            dynamics: dynamics(ids[i % ids.len()]),
            rule,
            reaction_time_s: 1.0,
            braking_mps2: 3.0,
            initial_spacing_m: 7.0,
            seen_spacing_m: 7.0,
            initial_speed_mps: 0.0,
        })
        .collect();
    let leader = Leader::Stopped {
        release: Some((dynamics("dodge-intrepid-1995"), 50.0 / 3.6)),
        until_s: 1.0,
    };
    c.bench_function("platoon/20_vehicles_60s", |b| {
        b.iter(|| {
            run_platoon(
                black_box(&leader),
                0.0,
                black_box(&followers),
                0.1,
                Until::Steps(600),
                &Cancel::never(),
            )
            .unwrap()
        })
    });
    let queue: Vec<Follower> = (0..20).map(|_| followers[0].clone()).collect();
    c.bench_function("queue_discharge/20_vehicles", |b| {
        b.iter(|| discharge(black_box(&queue), 1.0, 0.1, 1_000_000, &Cancel::never()).unwrap())
    });
}

criterion_group!(benches, model, served, following);
criterion_main!(benches);
