//! The flat scenario of the GET endpoints' query strings, for a catalogue vehicle, and the
//! one table that names its parameters in errors.

use serde::{Deserialize, Serialize};
use utoipa::IntoParams;

use super::physics::PhysicsRequest;
use super::{
    DriverRequest, GradeRequest, RoadRequest, ScenarioRequest, SimulationRequest, UntilRequest,
    VehicleRequest,
};
use crate::http::error::{ApiError, FieldError};
use accel_model::dynamics::extended::DrivenAxle;
use accel_model::dynamics::road::Surface;
use accel_model::specs::Physics;

/// The flat scenario of the GET endpoints' query strings (docs/api.md), for a catalogue vehicle.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct ScenarioQuery {
    /// Constant grade, percent, in [−50, 50] (default 0).
    pub grade_percent: Option<f64>,
    /// Altitude, m (default 0). Not with `altitude_coefficient`.
    pub altitude_m: Option<f64>,
    /// Altitude coefficient `C_h`, in (0.5, 1.1] (not with `altitude_m`).
    pub altitude_coefficient: Option<f64>,
    /// Friction coefficient μ (default 0.6).
    pub friction_coefficient: Option<f64>,
    /// Override: engine power, kW.
    pub power_kw: Option<f64>,
    /// Override: efficiency.
    pub efficiency: Option<f64>,
    /// Override: mass, kg.
    pub mass_kg: Option<f64>,
    /// Override: fraction of mass on the tractive axle.
    pub tractive_axle_fraction: Option<f64>,
    /// Override: frontal area, m².
    pub frontal_area_m2: Option<f64>,
    /// Override: drag coefficient.
    pub drag_coefficient: Option<f64>,
    /// The maker's top-speed limit, km/h, in [10, 500], held by the drive (extended physics).
    pub top_speed_limit_kmh: Option<f64>,
    /// γ, in (0, 1] (default 1).
    pub acceleration_factor: Option<f64>,
    /// α per 0.1 s, in (0, 1] (default off).
    pub smoothing_alpha: Option<f64>,
    /// Time step, s (default 0.1).
    pub dt_s: Option<f64>,
    /// Initial speed, km/h (default 0).
    pub initial_speed_kmh: Option<f64>,
    /// Stop after this time, s (at most one of the `until_` parameters).
    pub until_time_s: Option<f64>,
    /// Stop at this distance, m (at most one of the `until_` parameters).
    pub until_distance_m: Option<f64>,
    /// Stop at this speed, km/h (at most one of the `until_` parameters).
    pub until_speed_kmh: Option<f64>,
    /// Round output values to this many decimals, 0 to 12 (default: full precision).
    #[param(maximum = 12)]
    pub decimals: Option<u8>,
    /// `paper` (default: the paper's model, bit for bit) or `extended` (docs/model.md §10,
    /// with the defaults of §11).
    #[param(inline)]
    pub physics: Option<Physics>,
    /// The driven wheels, for the extended physics: `front`, `rear` or `all` (default: all
    /// when `tractive_axle_fraction` is 1, else front).
    #[param(inline)]
    pub driven_wheels: Option<DrivenAxle>,
    /// The road surface, for μ (not with `friction_coefficient`): `paper` 0.6, `dry` 1.1,
    /// `wet` 0.6, `snow` 0.2, `ice` 0.1 (default `paper`, or `dry` with the extended physics).
    #[param(inline)]
    pub surface: Option<Surface>,
}

impl ScenarioQuery {
    /// The scenario it stands for, for catalogue vehicle `id`.
    ///
    /// # Errors
    /// 422 naming the query parameter when more than one `until_*` is given.
    pub fn to_request(&self, id: &str) -> Result<ScenarioRequest, ApiError> {
        let untils = [
            self.until_time_s.map(UntilRequest::TimeS),
            self.until_distance_m.map(UntilRequest::DistanceM),
            self.until_speed_kmh.map(UntilRequest::SpeedKmh),
        ];
        let mut given = untils.into_iter().flatten();
        let until = given.next();
        if given.next().is_some() {
            return Err(ApiError::Invalid(vec![FieldError::new(
                "/until_time_s",
                "give at most one of until_time_s, until_distance_m, until_speed_kmh",
            )]));
        }
        Ok(ScenarioRequest {
            vehicle: VehicleRequest {
                id: Some(id.to_owned()),
                power_kw: self.power_kw,
                efficiency: self.efficiency,
                mass_kg: self.mass_kg,
                tractive_axle_fraction: self.tractive_axle_fraction,
                frontal_area_m2: self.frontal_area_m2,
                drag_coefficient: self.drag_coefficient,
                physics: self.physics.map(PhysicsRequest::of),
                driven_wheels: self.driven_wheels,
                top_speed_limit_kmh: self.top_speed_limit_kmh,
                ..VehicleRequest::default()
            },
            road: RoadRequest {
                grade: GradeRequest::Constant {
                    grade_percent: self.grade_percent.unwrap_or(0.0),
                },
                friction_coefficient: self.friction_coefficient,
                altitude_m: self.altitude_m,
                altitude_coefficient: self.altitude_coefficient,
                surface: self.surface,
                ..RoadRequest::default()
            },
            driver: DriverRequest {
                acceleration_factor: self.acceleration_factor,
                smoothing_alpha: self.smoothing_alpha,
            },
            simulation: SimulationRequest {
                dt_s: self.dt_s,
                initial_speed_kmh: self.initial_speed_kmh,
                until,
            },
        })
    }
}

/// Where the parameters of a flat query stand in the nested request: an error found in the
/// request is named by the query parameter that set the field. One table per query type,
/// next to its fields.
#[derive(Debug, Clone, Copy)]
pub struct QueryPointers(pub &'static [(&'static str, &'static str)]);

impl QueryPointers {
    /// The query parameter for a pointer into the nested request: the entry whose nested
    /// pointer is `pointer` or its longest prefix ending at a `/`; other pointers (those that
    /// already name a parameter) unchanged.
    pub fn flatten(&self, pointer: &str) -> String {
        self.0
            .iter()
            .filter(|(nested, _)| {
                pointer == *nested
                    || pointer
                        .strip_prefix(nested)
                        .is_some_and(|rest| rest.starts_with('/'))
            })
            .max_by_key(|(nested, _)| nested.len())
            .map_or_else(|| pointer.to_owned(), |(_, flat)| (*flat).to_owned())
    }

    /// The error with every pointer flattened.
    pub fn apply(&self, e: ApiError) -> ApiError {
        e.map_pointers(|p| self.flatten(p))
    }
}

impl ScenarioQuery {
    /// The query parameter of each field of the request it stands for.
    pub const POINTERS: QueryPointers = QueryPointers(&[
        ("/vehicle/power_kw", "/power_kw"),
        ("/vehicle/efficiency", "/efficiency"),
        ("/vehicle/mass_kg", "/mass_kg"),
        ("/vehicle/tractive_axle_fraction", "/tractive_axle_fraction"),
        ("/vehicle/frontal_area_m2", "/frontal_area_m2"),
        ("/vehicle/drag_coefficient", "/drag_coefficient"),
        ("/vehicle/top_speed_limit_kmh", "/top_speed_limit_kmh"),
        ("/vehicle/physics", "/physics"),
        ("/vehicle/driven_wheels", "/driven_wheels"),
        ("/road/surface", "/surface"),
        ("/road/grade", "/grade_percent"),
        ("/road/friction_coefficient", "/friction_coefficient"),
        ("/road/altitude_m", "/altitude_m"),
        ("/road/altitude_coefficient", "/altitude_coefficient"),
        ("/driver/acceleration_factor", "/acceleration_factor"),
        ("/driver/smoothing_alpha", "/smoothing_alpha"),
        // The step limit is named at the simulation: its step sets the count.
        ("/simulation", "/dt_s"),
        ("/simulation/initial_speed_kmh", "/initial_speed_kmh"),
        ("/simulation/until/time_s", "/until_time_s"),
        ("/simulation/until/distance_m", "/until_distance_m"),
        ("/simulation/until/speed_kmh", "/until_speed_kmh"),
    ]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_pointers_become_the_parameters_that_set_them() {
        let p = ScenarioQuery::POINTERS;
        assert_eq!(p.flatten("/vehicle/mass_kg"), "/mass_kg");
        assert_eq!(p.flatten("/road/grade/grade_percent"), "/grade_percent");
        assert_eq!(p.flatten("/simulation/until/speed_kmh"), "/until_speed_kmh");
        assert_eq!(p.flatten("/simulation/dt_s"), "/dt_s");
        assert_eq!(p.flatten("/simulation"), "/dt_s");
        // Already flat, or a prefix that is not a whole segment: unchanged.
        assert_eq!(p.flatten("/until_time_s"), "/until_time_s");
        assert_eq!(p.flatten("/vehicle/mass_kgs"), "/vehicle/mass_kgs");
    }
}
