//! In-process cost of the model: the default trajectory (Intrepid, flat, Δt = 0.1 s, to the
//! equilibrium criterion, about 1500 steps) and the equilibrium speed alone.

use accel_profiles::catalogue::Catalogue;
use accel_profiles::model::dynamics::road::Road;
use accel_profiles::model::dynamics::{
    equilibrium_speed_mps, simulate, Driver, Scenario, Simulation,
};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn model(c: &mut Criterion) {
    let vehicle = Catalogue::builtin()
        .vehicle("dodge-intrepid-1995")
        .unwrap()
        .vehicle
        .clone();
    let scenario = Scenario {
        vehicle: vehicle.clone(),
        road: Road::flat(),
        driver: Driver::default(),
        simulation: Simulation::paper_default(),
    };
    c.bench_function("trajectory/intrepid_flat_equilibrium", |b| {
        b.iter(|| simulate(black_box(&scenario)).unwrap())
    });
    let road = Road::flat();
    c.bench_function("equilibrium_speed/intrepid_flat", |b| {
        b.iter(|| {
            equilibrium_speed_mps(black_box(&vehicle), black_box(&road), black_box(0.0)).unwrap()
        })
    });
}

fn served(c: &mut Criterion) {
    use accel_profiles::http::common::VehicleRef;
    use accel_profiles::http::encode::json::json_body;
    use accel_profiles::http::encode::trajectory::respond;
    use accel_profiles::http::scenario::{Limits, ScenarioRequest, VehicleRequest};
    let catalogue = Catalogue::builtin();
    let req = ScenarioRequest {
        vehicle: VehicleRequest {
            id: Some("dodge-intrepid-1995".into()),
            ..VehicleRequest::default()
        },
        ..ScenarioRequest::default()
    };
    let resolved = req
        .resolve(&catalogue, Limits { max_steps: 100_000 }, "")
        .unwrap();
    let vehicle = VehicleRef::from(&resolved);
    let run = |r: &accel_profiles::http::scenario::Resolved| simulate(&r.scenario).unwrap();
    let mut g = c.benchmark_group("trajectory/computed_and_serialised");
    g.bench_function("one_buffer", |b| {
        b.iter(|| json_body(&vehicle, &run(black_box(&resolved)), None).unwrap())
    });
    g.bench_function("serde_struct", |b| {
        b.iter(|| serde_json::to_vec(&respond(&vehicle, &run(black_box(&resolved)), None)).unwrap())
    });
    g.bench_function("one_buffer_decimals_3", |b| {
        b.iter(|| json_body(&vehicle, &run(black_box(&resolved)), Some(3)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, model, served);
criterion_main!(benches);
