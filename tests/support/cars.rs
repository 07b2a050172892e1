//! Model helpers the extended-physics tests share: the Intrepid, a flat road, a timed run.

use accel_profiles::catalogue::Catalogue;
use accel_profiles::model::dynamics::grade::GradeProfile;
use accel_profiles::model::dynamics::road::{Road, RoadSpec};
use accel_profiles::model::dynamics::vehicle::Vehicle;
use accel_profiles::model::dynamics::{simulate, Driver, Run, Scenario, Simulation, StopCondition};
use accel_profiles::model::units::G_MPS2;

pub fn intrepid() -> Vehicle {
    Catalogue::builtin()
        .vehicle("dodge-intrepid-1995")
        .unwrap()
        .vehicle
        .clone()
}

pub fn road(mu: f64) -> Road {
    Road::new(RoadSpec {
        friction_coefficient: mu,
        ..RoadSpec::with_grade(GradeProfile::flat())
    })
    .unwrap()
}

pub fn run_for(vehicle: Vehicle, road: Road, t_s: f64) -> Run {
    simulate(&Scenario {
        vehicle,
        road,
        driver: Driver::default(),
        simulation: Simulation::new(0.1, 0.0, StopCondition::Time { t_s }, 100_000).unwrap(),
    })
    .unwrap()
}

/// Resistance at rest on the flat (Eq 29): rolling only, `g·M·C_r/1000·c3`.
pub fn rest_resistance(m: f64) -> f64 {
    G_MPS2 * m * 1.25 / 1000.0 * 4.575
}
