//! In-process cost of the model: the default trajectory (Intrepid, flat, Δt = 0.1 s, to the
//! equilibrium criterion, about 1500 steps) and the equilibrium speed alone.

use accel_profiles::catalogue::Catalogue;
use accel_profiles::model::dynamics::{simulate, Driver, Scenario, Simulation};
use accel_profiles::model::equilibrium::equilibrium_speed_mps;
use accel_profiles::model::road::Road;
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

criterion_group!(benches, model);
criterion_main!(benches);
