//! Model helpers the extended-physics tests share: the Intrepid, a flat road, a timed run.

use accel_model::dynamics::extended::{EngineCurve, Gearing, GearingSpec};
use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{Road, RoadSpec};
use accel_model::dynamics::vehicle::Vehicle;
use accel_model::dynamics::{simulate, Driver, Run, Scenario, Simulation, StopCondition};
use accel_model::units::G_MPS2;

pub fn intrepid() -> Vehicle {
    accel_model::table1::vehicle("dodge-intrepid-1995").unwrap()
}

pub fn road(mu: f64) -> Road {
    Road::new(RoadSpec {
        friction_coefficient: mu,
        ..RoadSpec::with_grade(GradeProfile::flat())
    })
    .unwrap()
}

pub fn run_for(vehicle: Vehicle, road: Road, t_s: f64) -> Run {
    simulate(&Scenario::new(
        vehicle,
        road,
        Driver::default(),
        Simulation::new(0.1, 0.0, StopCondition::Time { t_s }, 100_000).unwrap(),
    ))
    .unwrap()
}

/// Resistance at rest on the flat (Eq 29): rolling only, `g·M·C_r/1000·c3`.
pub fn rest_resistance(m: f64) -> f64 {
    G_MPS2 * m * 1.25 / 1000.0 * 4.575
}

/// Five gears, 4.0 final drive, 0.30 m wheels, 6000 rpm rated, launch at 4200 rpm, petrol.
pub fn gearing(max_rpm: f64) -> Gearing {
    Gearing::new(GearingSpec {
        gear_ratios: vec![3.55, 1.9, 1.31, 0.97, 0.82],
        final_drive: 4.0,
        wheel_radius_m: 0.30,
        rated_rpm: 6000.0,
        max_rpm,
        launch_rpm: 4200.0,
        curve: EngineCurve::Petrol,
        boost_torque_ratio: None,
        max_torque_nm: None,
    })
    .unwrap()
}
