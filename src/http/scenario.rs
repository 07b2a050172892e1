//! Request types of the scenario (API.md) and their translation to model types.
//!
//! Every struct refuses unknown fields: a typo such as `mass_kgs` is an error, not ignored.

use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

use super::error::{ApiError, FieldError};
use crate::catalogue::Catalogue;
use crate::model::dynamics::{Driver, Scenario, Simulation, StopCondition};
use crate::model::equilibrium::EquilibriumCriterion;
use crate::model::grade::GradeProfile;
use crate::model::road::{
    altitude_coefficient, Road, RoadSpec, DEFAULT_C2, DEFAULT_C3, DEFAULT_CR, DEFAULT_FRICTION,
};
use crate::model::vehicle::{PowerFactor, Vehicle, VehicleSpec};
use crate::model::ModelError;

/// A scenario: a vehicle on a road with a driver, and how to integrate.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({
    "vehicle": { "id": "dodge-intrepid-1995" },
    "road": { "grade": { "kind": "constant", "grade_percent": 0.0 }, "friction_coefficient": 0.6, "altitude_m": 0.0 },
    "driver": { "acceleration_factor": 1.0 },
    "simulation": { "dt_s": 0.1, "until": { "equilibrium": {} } }
}))]
pub struct ScenarioRequest {
    /// The vehicle: a catalogue id, an id with overrides, or a full inline specification.
    pub vehicle: VehicleRequest,
    /// The road (default: flat, the paper's friction and rolling coefficients, sea level).
    #[serde(default)]
    pub road: RoadRequest,
    /// The driver (default: maximum acceleration, no smoothing).
    #[serde(default)]
    pub driver: DriverRequest,
    /// The integration (default: Δt = 0.1 s from rest to the equilibrium criterion).
    #[serde(default)]
    pub simulation: SimulationRequest,
}

/// A vehicle: `{ "id": ... }`, `{ "id": ..., <overrides> }`, or every parameter inline
/// (`power_kw`, `efficiency`, `mass_kg`, `tractive_axle_fraction`, `frontal_area_m2`,
/// `drag_coefficient`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleRequest {
    /// Catalogue id (see `GET /v1/vehicles`).
    #[schema(example = "dodge-intrepid-1995")]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// A name for an inline vehicle.
    #[schema(max_length = 200)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Engine power, kW, in (0, 5000].
    #[schema(exclusive_minimum = 0.0, maximum = 5000.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_kw: Option<f64>,
    /// Efficiency η, in (0, 1].
    #[schema(exclusive_minimum = 0.0, maximum = 1.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub efficiency: Option<f64>,
    /// Mass with passengers, kg, in [10, 100000].
    #[schema(minimum = 10.0, maximum = 100000.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Fraction of the mass on the tractive axle, in (0, 1] (1 for 4WD).
    #[schema(exclusive_minimum = 0.0, maximum = 1.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tractive_axle_fraction: Option<f64>,
    /// Frontal area, m², in (0, 50].
    #[schema(exclusive_minimum = 0.0, maximum = 50.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frontal_area_m2: Option<f64>,
    /// Drag coefficient, in (0, 3].
    #[schema(exclusive_minimum = 0.0, maximum = 3.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drag_coefficient: Option<f64>,
    /// Power factor β (default constant 1.0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_factor: Option<PowerFactorRequest>,
}

/// The power factor β of Eq 26.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum PowerFactorRequest {
    /// A constant β in (0, 1] (default 1.0).
    Constant {
        /// β.
        #[schema(exclusive_minimum = 0.0, maximum = 1.0)]
        #[serde(default = "one")]
        beta: f64,
    },
    /// Eq 27: β rises linearly from `1/u_p` at rest to 1 at `u_p`. Default `u_p` from Eq 28
    /// (`1164·(M/P)^−0.75`), fitted on trucks: on cars it gives far slower runs than observed.
    Variable {
        /// `u_p`, km/h, in [1, 500].
        #[schema(minimum = 1.0, maximum = 500.0)]
        #[serde(default, skip_serializing_if = "Option::is_none")]
        max_power_speed_kmh: Option<f64>,
    },
}

fn one() -> f64 {
    1.0
}

/// The road.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RoadRequest {
    /// The grade profile (default: flat).
    #[serde(default)]
    pub grade: GradeRequest,
    /// Tyre–pavement friction μ, in (0, 1.5] (default 0.6).
    #[schema(exclusive_minimum = 0.0, maximum = 1.5)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_coefficient: Option<f64>,
    /// Rolling coefficient `C_r`, in [0, 20] (default 1.25).
    #[schema(minimum = 0.0, maximum = 20.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_cr: Option<f64>,
    /// Rolling coefficient `c2`, per km/h, in [0, 1] (default 0.0328).
    #[schema(minimum = 0.0, maximum = 1.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_c2: Option<f64>,
    /// Rolling coefficient `c3`, in [0, 50] (default 4.575).
    #[schema(minimum = 0.0, maximum = 50.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_c3: Option<f64>,
    /// Altitude, m, in [−1000, 5000] (default 0): `C_h = 1 − 8.5e−5·H`. Not with
    /// `altitude_coefficient`.
    #[schema(minimum = -1000.0, maximum = 5000.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude_m: Option<f64>,
    /// Altitude coefficient `C_h` directly, in (0.5, 1.1] (the paper's Smart Road: 0.95).
    #[schema(exclusive_minimum = 0.5, maximum = 1.1)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude_coefficient: Option<f64>,
}

/// A grade profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum GradeRequest {
    /// The same grade everywhere.
    Constant {
        /// Grade, percent, in [−50, 50] (positive uphill).
        #[schema(minimum = -50.0, maximum = 50.0)]
        grade_percent: f64,
    },
    /// The paper's Smart Road test section (Eq 34 on 0–1600 m, 5.96 % to 2.608 %), held at
    /// its end grade beyond. Its altitude (600 m) is the road's own field.
    SmartRoad {},
    /// `G(x) = Σ c_k·x^k`, `G` a fraction (0.03 = 3 %), `x` in m, on `[0, max_distance_m]`
    /// and held at its end value beyond.
    Polynomial {
        /// `c_k` in fraction per m^k, 1 to 8 of them.
        #[schema(min_items = 1, max_items = 8)]
        coefficients: Vec<f64>,
        /// End of the valid range, m, in (0, 1e6].
        #[schema(exclusive_minimum = 0.0, maximum = 1000000.0)]
        max_distance_m: f64,
    },
    /// Surveyed stations through a not-a-knot cubic spline; the grade is its slope, held
    /// beyond the last station.
    Stations {
        /// 2 to 10 000 stations, distances strictly increasing.
        #[schema(min_items = 2, max_items = 10000)]
        stations: Vec<Station>,
    },
}

impl Default for GradeRequest {
    fn default() -> Self {
        Self::Constant { grade_percent: 0.0 }
    }
}

/// A surveyed station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Distance along the road, m.
    pub distance_m: f64,
    /// Elevation, m.
    pub elevation_m: f64,
}

/// The driver.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DriverRequest {
    /// γ of Eq 33, in (0, 1] (default 1: maximum acceleration).
    #[schema(exclusive_minimum = 0.0, maximum = 1.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_factor: Option<f64>,
    /// α of Eq 35 per 0.1 s step, in (0, 1] (the paper's 0.08); default off. Rescaled for
    /// other steps so that the physics does not depend on `dt_s`.
    #[schema(exclusive_minimum = 0.0, maximum = 1.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smoothing_alpha: Option<f64>,
}

/// The integration.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationRequest {
    /// Time step, s, in [0.001, 1] (default 0.1, the paper's).
    #[schema(minimum = 0.001, maximum = 1.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
    /// Initial speed, km/h, in [0, 400] (default 0).
    #[schema(minimum = 0.0, maximum = 400.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_speed_kmh: Option<f64>,
    /// When to stop (default: the equilibrium criterion).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub until: Option<UntilRequest>,
}

/// When to stop: exactly one of these.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum UntilRequest {
    /// After this time, s.
    TimeS(f64),
    /// At the first step at or beyond this distance, m.
    DistanceM(f64),
    /// At the first step at or above this speed, km/h (an error if out of reach).
    SpeedKmh(f64),
    /// When the equilibrium criterion is met.
    Equilibrium(CriterionRequest),
}

/// The equilibrium criterion: at most one field (default: `accel_below_mps2` = 0.005).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CriterionRequest {
    /// The first step with |acceleration| below this, m/s², in (0, 10].
    #[schema(exclusive_minimum = 0.0, maximum = 10.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accel_below_mps2: Option<f64>,
    /// The first step within this many km/h of the equilibrium speed, in (0, 100].
    #[schema(exclusive_minimum = 0.0, maximum = 100.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub within_kmh: Option<f64>,
    /// The first step within `(1 − fraction)·u_f` of `u_f`, fraction in (0, 1).
    #[schema(exclusive_minimum = 0.0, exclusive_maximum = 1.0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fraction: Option<f64>,
}

impl CriterionRequest {
    /// The model criterion, or the field error for more than one field.
    pub fn to_model(&self, pointer: &str) -> Result<EquilibriumCriterion, FieldError> {
        let c = match (self.accel_below_mps2, self.within_kmh, self.fraction) {
            (None, None, None) => EquilibriumCriterion::default(),
            (Some(a), None, None) => EquilibriumCriterion::AccelBelow { accel_mps2: a },
            (None, Some(k), None) => EquilibriumCriterion::WithinKmh { speed_kmh: k },
            (None, None, Some(f)) => EquilibriumCriterion::FractionOfSpeed { fraction: f },
            _ => {
                return Err(FieldError::new(
                    pointer,
                    "give at most one of accel_below_mps2, within_kmh, fraction",
                ))
            }
        };
        c.check().map_err(|e| FieldError::from_model(pointer, &e))?;
        Ok(c)
    }
}

/// A scenario as model types, with what the response should say about its vehicle.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The model scenario.
    pub scenario: Scenario,
    /// The catalogue id, when the vehicle came from the catalogue.
    pub vehicle_id: Option<String>,
    /// The vehicle's name.
    pub vehicle_name: Option<String>,
}

/// Limits the HTTP layer puts on scenarios.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Most integration steps of one run.
    pub max_steps: usize,
}

impl ScenarioRequest {
    /// Translates to model types, collecting one error per offending part (vehicle, road,
    /// driver, simulation), each named by JSON pointer below `base` (`""` for a body).
    ///
    /// # Errors
    /// 404 for an unknown vehicle id; 422 listing the invalid fields.
    pub fn resolve(
        &self,
        catalogue: &Catalogue,
        limits: Limits,
        base: &str,
    ) -> Result<Resolved, ApiError> {
        let mut errors = Vec::new();
        let vehicle = match self.vehicle.resolve(catalogue, &format!("{base}/vehicle")) {
            Ok(v) => Some(v),
            Err(VehicleError::Unknown(e)) => return Err(e),
            Err(VehicleError::Invalid(e)) => {
                errors.extend(e);
                None
            }
        };
        let road = self
            .road
            .to_model(&format!("{base}/road"))
            .map_err(|e| errors.push(e))
            .ok();
        let driver = Driver::new(
            self.driver.acceleration_factor.unwrap_or(1.0),
            self.driver.smoothing_alpha,
        )
        .map_err(|e| errors.push(FieldError::from_model(&format!("{base}/driver"), &e)))
        .ok();
        let simulation = match self
            .simulation
            .to_model(limits, &format!("{base}/simulation"))
        {
            Ok(s) => Some(s),
            Err(SimulationError::Steps(e)) => return Err(e),
            Err(SimulationError::Field(e)) => {
                errors.push(e);
                None
            }
        };
        match (vehicle, road, driver, simulation) {
            (
                Some((vehicle, vehicle_id, vehicle_name)),
                Some(road),
                Some(driver),
                Some(simulation),
            ) if errors.is_empty() => Ok(Resolved {
                scenario: Scenario {
                    vehicle,
                    road,
                    driver,
                    simulation,
                },
                vehicle_id,
                vehicle_name,
            }),
            _ => Err(ApiError::Invalid(errors)),
        }
    }
}

enum VehicleError {
    Unknown(ApiError),
    Invalid(Vec<FieldError>),
}

impl VehicleRequest {
    fn resolve(
        &self,
        catalogue: &Catalogue,
        base: &str,
    ) -> Result<(Vehicle, Option<String>, Option<String>), VehicleError> {
        let field = |f: &str| format!("{base}/{f}");
        let (mut spec, id, name) = match &self.id {
            Some(id) => {
                let entry = catalogue
                    .vehicle(id)
                    .ok_or_else(|| VehicleError::Unknown(ApiError::UnknownVehicle(id.clone())))?;
                (
                    entry.vehicle.spec().clone(),
                    Some(id.clone()),
                    Some(self.name.clone().unwrap_or_else(|| entry.file.name.clone())),
                )
            }
            None => {
                let missing: Vec<FieldError> = [
                    ("power_kw", self.power_kw),
                    ("efficiency", self.efficiency),
                    ("mass_kg", self.mass_kg),
                    ("tractive_axle_fraction", self.tractive_axle_fraction),
                    ("frontal_area_m2", self.frontal_area_m2),
                    ("drag_coefficient", self.drag_coefficient),
                ]
                .iter()
                .filter(|(_, v)| v.is_none())
                .map(|(f, _)| {
                    FieldError::new(
                        &field(f),
                        "is required for a vehicle given without a catalogue id",
                    )
                })
                .collect();
                if !missing.is_empty() {
                    return Err(VehicleError::Invalid(missing));
                }
                let placeholder = VehicleSpec {
                    power_kw: 0.0,
                    efficiency: 0.0,
                    mass_kg: 0.0,
                    tractive_axle_fraction: 0.0,
                    frontal_area_m2: 0.0,
                    drag_coefficient: 0.0,
                    power_factor: PowerFactor::FULL,
                };
                (placeholder, None, self.name.clone())
            }
        };
        if let Some(n) = &self.name {
            if n.chars().count() > 200 {
                return Err(VehicleError::Invalid(vec![FieldError::new(
                    &field("name"),
                    "must be at most 200 characters",
                )]));
            }
        }
        let set = |slot: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *slot = v;
            }
        };
        set(&mut spec.power_kw, self.power_kw);
        set(&mut spec.efficiency, self.efficiency);
        set(&mut spec.mass_kg, self.mass_kg);
        set(
            &mut spec.tractive_axle_fraction,
            self.tractive_axle_fraction,
        );
        set(&mut spec.frontal_area_m2, self.frontal_area_m2);
        set(&mut spec.drag_coefficient, self.drag_coefficient);
        match &self.power_factor {
            None => {}
            Some(PowerFactorRequest::Constant { beta }) => {
                spec.power_factor = PowerFactor::Constant { beta: *beta }
            }
            Some(PowerFactorRequest::Variable {
                max_power_speed_kmh,
            }) => {
                // Eq 28 needs a valid mass and power: if they are not, Vehicle::new names them.
                let up = max_power_speed_kmh.unwrap_or_else(|| {
                    let w = PowerFactor::eq28_max_power_speed_kmh(spec.mass_kg, spec.power_kw);
                    if w.is_finite() {
                        w.clamp(1.0, 500.0)
                    } else {
                        1.0
                    }
                });
                spec.power_factor = PowerFactor::Variable {
                    max_power_speed_kmh: up,
                };
            }
        }
        Vehicle::new(spec)
            .map(|v| (v, id, name))
            .map_err(|e| VehicleError::Invalid(vec![FieldError::from_model(base, &e)]))
    }
}

impl RoadRequest {
    fn to_model(&self, base: &str) -> Result<Road, FieldError> {
        let grade_base = format!("{base}/grade");
        let grade = match &self.grade {
            GradeRequest::Constant { grade_percent } => {
                GradeProfile::constant_percent(*grade_percent)
            }
            GradeRequest::SmartRoad {} => Ok(GradeProfile::smart_road()),
            GradeRequest::Polynomial {
                coefficients,
                max_distance_m,
            } => GradeProfile::polynomial(coefficients.clone(), *max_distance_m),
            GradeRequest::Stations { stations } => {
                if stations.len() > crate::model::spline::MAX_STATIONS {
                    Err(ModelError::invalid(
                        "stations",
                        format!("at most {} stations", crate::model::spline::MAX_STATIONS),
                    ))
                } else {
                    GradeProfile::stations(
                        stations.iter().map(|s| s.distance_m).collect(),
                        stations.iter().map(|s| s.elevation_m).collect(),
                    )
                }
            }
        }
        .map_err(|e| FieldError::from_model(&grade_base, &e))?;
        let ch = match (self.altitude_m, self.altitude_coefficient) {
            (Some(_), Some(_)) => {
                return Err(FieldError::new(
                    &format!("{base}/altitude_coefficient"),
                    "give altitude_m or altitude_coefficient, not both",
                ))
            }
            (Some(h), None) => {
                if !(h.is_finite() && (-1000.0..=5000.0).contains(&h)) {
                    return Err(FieldError::new(
                        &format!("{base}/altitude_m"),
                        &format!("must be a finite number in [-1000, 5000] (got {h})"),
                    ));
                }
                altitude_coefficient(h)
            }
            (None, Some(c)) => c,
            (None, None) => 1.0,
        };
        Road::new(RoadSpec {
            grade,
            friction_coefficient: self.friction_coefficient.unwrap_or(DEFAULT_FRICTION),
            rolling_cr: self.rolling_cr.unwrap_or(DEFAULT_CR),
            rolling_c2: self.rolling_c2.unwrap_or(DEFAULT_C2),
            rolling_c3: self.rolling_c3.unwrap_or(DEFAULT_C3),
            altitude_coefficient: ch,
        })
        .map_err(|e| FieldError::from_model(base, &e))
    }
}

enum SimulationError {
    Steps(ApiError),
    Field(FieldError),
}

impl SimulationRequest {
    fn to_model(&self, limits: Limits, base: &str) -> Result<Simulation, SimulationError> {
        let until = match &self.until {
            None => StopCondition::Equilibrium(EquilibriumCriterion::default()),
            Some(UntilRequest::TimeS(t)) => StopCondition::Time { t_s: *t },
            Some(UntilRequest::DistanceM(x)) => StopCondition::Distance { x_m: *x },
            Some(UntilRequest::SpeedKmh(u)) => StopCondition::Speed { speed_kmh: *u },
            Some(UntilRequest::Equilibrium(c)) => StopCondition::Equilibrium(
                c.to_model(&format!("{base}/until/equilibrium"))
                    .map_err(SimulationError::Field)?,
            ),
        };
        Simulation::new(
            self.dt_s.unwrap_or(0.1),
            self.initial_speed_kmh.unwrap_or(0.0),
            until,
            limits.max_steps,
        )
        .map_err(|e| match e {
            ModelError::StepLimit { .. } => SimulationError::Steps(ApiError::from(e)),
            other => SimulationError::Field(FieldError::from_model(base, &other)),
        })
    }
}

/// The flat scenario of the GET endpoints' query strings (API.md), for a catalogue vehicle.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct ScenarioQuery {
    /// Constant grade, percent, in [−50, 50] (default 0).
    #[param(minimum = -50.0, maximum = 50.0)]
    pub grade_percent: Option<f64>,
    /// Altitude, m (default 0). Not with `altitude_coefficient`.
    #[param(minimum = -1000.0, maximum = 5000.0)]
    pub altitude_m: Option<f64>,
    /// Altitude coefficient `C_h`, in (0.5, 1.1].
    #[param(exclusive_minimum = 0.5, maximum = 1.1)]
    pub altitude_coefficient: Option<f64>,
    /// Friction coefficient μ (default 0.6).
    #[param(exclusive_minimum = 0.0, maximum = 1.5)]
    pub friction_coefficient: Option<f64>,
    /// Override: engine power, kW.
    #[param(exclusive_minimum = 0.0, maximum = 5000.0)]
    pub power_kw: Option<f64>,
    /// Override: efficiency.
    #[param(exclusive_minimum = 0.0, maximum = 1.0)]
    pub efficiency: Option<f64>,
    /// Override: mass, kg.
    #[param(minimum = 10.0, maximum = 100000.0)]
    pub mass_kg: Option<f64>,
    /// Override: fraction of mass on the tractive axle.
    #[param(exclusive_minimum = 0.0, maximum = 1.0)]
    pub tractive_axle_fraction: Option<f64>,
    /// Override: frontal area, m².
    #[param(exclusive_minimum = 0.0, maximum = 50.0)]
    pub frontal_area_m2: Option<f64>,
    /// Override: drag coefficient.
    #[param(exclusive_minimum = 0.0, maximum = 3.0)]
    pub drag_coefficient: Option<f64>,
    /// γ, in (0, 1] (default 1).
    #[param(exclusive_minimum = 0.0, maximum = 1.0)]
    pub acceleration_factor: Option<f64>,
    /// α per 0.1 s, in (0, 1] (default off).
    #[param(exclusive_minimum = 0.0, maximum = 1.0)]
    pub smoothing_alpha: Option<f64>,
    /// Time step, s (default 0.1).
    #[param(minimum = 0.001, maximum = 1.0)]
    pub dt_s: Option<f64>,
    /// Initial speed, km/h (default 0).
    #[param(minimum = 0.0, maximum = 400.0)]
    pub initial_speed_kmh: Option<f64>,
    /// Stop after this time, s.
    #[param(exclusive_minimum = 0.0, maximum = 10000000.0)]
    pub until_time_s: Option<f64>,
    /// Stop at this distance, m.
    #[param(exclusive_minimum = 0.0, maximum = 10000000.0)]
    pub until_distance_m: Option<f64>,
    /// Stop at this speed, km/h.
    #[param(exclusive_minimum = 0.0, maximum = 400.0)]
    pub until_speed_kmh: Option<f64>,
    /// Round output values to this many decimals, 0 to 12 (default: full precision).
    #[param(maximum = 12)]
    pub decimals: Option<u8>,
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
                ..VehicleRequest::default()
            },
            road: RoadRequest {
                grade: GradeRequest::Constant {
                    grade_percent: self.grade_percent.unwrap_or(0.0),
                },
                friction_coefficient: self.friction_coefficient,
                altitude_m: self.altitude_m,
                altitude_coefficient: self.altitude_coefficient,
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
