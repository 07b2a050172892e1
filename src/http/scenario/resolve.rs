//! From request types to the model's: every part checked, every error named by its JSON
//! pointer in the request, once.

use super::{
    CriterionRequest, GradeRequest, RoadRequest, ScenarioRequest, SimulationRequest, UntilRequest,
    VehicleRequest,
};
use crate::catalogue::Catalogue;
use crate::http::error::{ApiError, FieldError};
use accel_model::build::VehicleInputs;
use accel_model::cancel::Cancel;
use accel_model::dynamics::driver::{FULL_ACCELERATION, PAPER_DT_S};
use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{
    altitude_coefficient, Road, RoadSpec, DEFAULT_C2, DEFAULT_C3, DEFAULT_CR,
};
use accel_model::dynamics::spline::MAX_STATIONS;
use accel_model::dynamics::vehicle::Vehicle;
use accel_model::dynamics::{Driver, EquilibriumCriterion, Scenario, Simulation, StopCondition};
use accel_model::rules;
use accel_model::specs::{friction, Estimate, Physics};
use accel_model::ModelError;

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
    /// The model the vehicle runs.
    pub physics: Physics,
    /// The values the service estimated (published specs, extended-physics defaults).
    pub estimated: Vec<Estimate>,
    /// Whether the vehicle is one of published specifications under the extended physics
    /// (given inline, or a development table's car): what the 80 % intervals are for.
    pub from_specs: bool,
}

impl Resolved {
    /// The equilibrium criterion of a scenario whose `simulation.until` is the equilibrium
    /// (or absent), where `t_f` and `x_f` are asked for.
    ///
    /// # Errors
    /// 422 naming `/simulation/until` for another stop condition.
    pub fn equilibrium_criterion(&self) -> Result<EquilibriumCriterion, ApiError> {
        match self.scenario.simulation.until() {
            StopCondition::Equilibrium(c) => Ok(c),
            _ => Err(ApiError::Invalid(vec![FieldError::new(
                "/simulation/until",
                "must be { \"equilibrium\": { ... } } (or absent) here: t_f and x_f are defined by the equilibrium criterion",
            )])),
        }
    }

    /// The run's own equilibrium criterion if it stops at the equilibrium, else the default.
    pub fn criterion_or_default(&self) -> EquilibriumCriterion {
        match self.scenario.simulation.until() {
            StopCondition::Equilibrium(c) => c,
            _ => EquilibriumCriterion::default(),
        }
    }
}

/// The pointer `{base}{path}`: `path` itself below a body's root (`""`), the usual case, so
/// that resolving a valid scenario writes no pointer out (only an error reads them).
fn below(base: &str, path: &'static str) -> std::borrow::Cow<'static, str> {
    if base.is_empty() {
        path.into()
    } else {
        format!("{base}{path}").into()
    }
}

/// Limits the HTTP layer puts on scenarios.
#[derive(Debug, Clone)]
pub struct Limits {
    /// Most integration steps of one run.
    pub max_steps: usize,
    /// Whether the client still waits: the resolved scenarios carry it.
    pub cancel: Cancel,
}

impl Limits {
    /// At most `max_steps` steps a run, never cancelled.
    pub fn new(max_steps: usize) -> Self {
        Self {
            max_steps,
            cancel: Cancel::never(),
        }
    }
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
        let vehicle = match self.vehicle.resolve(catalogue, &below(base, "/vehicle")) {
            Ok(v) => Some(v),
            Err(VehicleError::Unknown(e)) => return Err(e),
            Err(VehicleError::Invalid(e)) => {
                errors.extend(e);
                None
            }
        };
        // The vehicle's physics as resolved (a development table's car runs the extended one).
        let physics = vehicle
            .as_ref()
            .map_or(self.vehicle.physics(), |v| v.physics);
        let road = self
            .road
            .to_model(&below(base, "/road"), physics)
            .map_err(|e| errors.push(e))
            .ok();
        let driver = Driver::new(
            self.driver.acceleration_factor.unwrap_or(FULL_ACCELERATION),
            self.driver.smoothing_alpha,
        )
        .map_err(|e| errors.push(FieldError::from_model(&format!("{base}/driver"), &e)))
        .ok();
        let simulation = match self
            .simulation
            .to_model(&limits, &below(base, "/simulation"))
        {
            Ok(s) => Some(s),
            Err(SimulationError::Steps(e)) => return Err(e),
            Err(SimulationError::Field(e)) => {
                errors.push(e);
                None
            }
        };
        match (vehicle, road, driver, simulation) {
            (Some(v), Some((road, road_estimate)), Some(driver), Some(simulation))
                if errors.is_empty() =>
            {
                let mut estimated = v.estimated;
                estimated.extend(road_estimate);
                Ok(Resolved {
                    scenario: Scenario::new(v.vehicle, road, driver, simulation)
                        .with_cancel(limits.cancel.clone()),
                    vehicle_id: v.id,
                    vehicle_name: v.name,
                    physics: v.physics,
                    estimated,
                    from_specs: v.from_specs,
                })
            }
            _ => Err(ApiError::Invalid(errors)),
        }
    }
}

enum VehicleError {
    Unknown(ApiError),
    Invalid(Vec<FieldError>),
}

struct ResolvedVehicle {
    vehicle: Vehicle,
    id: Option<String>,
    name: Option<String>,
    physics: Physics,
    estimated: Vec<Estimate>,
    from_specs: bool,
}

impl VehicleRequest {
    /// The physics the vehicle runs (absent: the paper's).
    pub fn physics(&self) -> Physics {
        self.physics.as_ref().map_or(Physics::Paper, |p| p.variant)
    }

    /// What the request gives of the vehicle besides its catalogue id, as the model takes it.
    fn inputs(&self) -> VehicleInputs<'_> {
        let p = self.physics.as_ref();
        VehicleInputs {
            name: self.name.as_deref(),
            power_kw: self.power_kw,
            efficiency: self.efficiency,
            mass_kg: self.mass_kg,
            tractive_axle_fraction: self.tractive_axle_fraction,
            frontal_area_m2: self.frontal_area_m2,
            drag_coefficient: self.drag_coefficient,
            power_factor: self.power_factor,
            specs: self.specs,
            physics: p.map(|p| p.variant),
            cg_height_to_wheelbase: p.and_then(|p| p.cg_height_to_wheelbase),
            mass_factor: p.and_then(|p| p.mass_factor),
            mass_factor_per_ratio2: p.and_then(|p| p.mass_factor_per_ratio2),
            shift_time_s: p.and_then(|p| p.shift_time_s),
            driven_wheels: self.driven_wheels,
            fuel: self.fuel,
            transmission: self.transmission,
            turbo: self.turbo,
            gearing: self.gearing.as_ref(),
            motor: self.motor.as_ref(),
            top_speed_limit_kmh: self.top_speed_limit_kmh,
        }
    }

    fn resolve(&self, catalogue: &Catalogue, base: &str) -> Result<ResolvedVehicle, VehicleError> {
        let refused = |errors: Vec<ModelError>| {
            VehicleError::Invalid(
                errors
                    .iter()
                    .map(|e| FieldError::from_model(base, e))
                    .collect(),
            )
        };
        let inputs = self.inputs();
        // A development table's car runs the extended physics of its specs (unless the paper's
        // is asked for): the request's six inputs override its estimates, its drive stays.
        let table_car = self
            .id
            .as_ref()
            .and_then(|id| catalogue.vehicle(id))
            .and_then(|e| e.vehicle.extension().map(|x| (e, x)))
            // Its own physics unless another is asked for.
            .filter(|_| {
                self.physics
                    .as_ref()
                    .is_none_or(|p| p.variant == Physics::Extended)
            });
        if let Some((entry, ext)) = table_car {
            if self.specs.is_some() {
                return Err(VehicleError::Invalid(vec![FieldError::new(
                    &format!("{base}/specs"),
                    "give a catalogue id or published specs, not both",
                )]));
            }
            let six = VehicleInputs {
                physics: None,
                ..self.inputs()
            };
            // Its drive is its specs': the extended physics' own inputs are not for it.
            six.check().map_err(|errors| {
                refused(
                    errors
                        .iter()
                        .map(|e| {
                            ModelError::invalid(
                                e.field(),
                                "a development table's car has its drive from its published specs: override only power_kw, efficiency, mass_kg, tractive_axle_fraction, frontal_area_m2 or drag_coefficient",
                            )
                        })
                        .collect(),
                )
            })?;
            let built = six.build(Some(entry.vehicle.spec())).map_err(refused)?;
            return Ok(ResolvedVehicle {
                vehicle: built.vehicle.with_extension(ext.clone()),
                id: self.id.clone(),
                name: Some(self.name.clone().unwrap_or_else(|| entry.file.name.clone())),
                physics: Physics::Extended,
                estimated: Vec::new(),
                from_specs: true,
            });
        }
        inputs.check().map_err(refused)?;
        let (entry, id, name) = match (&self.id, &self.specs) {
            (Some(_), Some(_)) => {
                return Err(VehicleError::Invalid(vec![FieldError::new(
                    &format!("{base}/specs"),
                    "give a catalogue id or published specs, not both",
                )]))
            }
            (Some(id), None) => {
                let entry = catalogue
                    .vehicle(id)
                    .ok_or_else(|| VehicleError::Unknown(ApiError::UnknownVehicle(id.clone())))?;
                let name = self.name.clone().unwrap_or_else(|| entry.file.name.clone());
                (Some(entry.vehicle.spec()), Some(id.clone()), Some(name))
            }
            (None, _) => (None, None, self.name.clone()),
        };
        let built = inputs.build(entry).map_err(refused)?;
        Ok(ResolvedVehicle {
            vehicle: built.vehicle,
            id,
            name,
            physics: built.physics,
            estimated: built.estimated,
            from_specs: self.specs.is_some() && built.physics == Physics::Extended,
        })
    }
}

impl RoadRequest {
    /// The road; under the extended physics with neither μ nor a surface given, on dry
    /// asphalt (reported as estimated).
    fn to_model(
        &self,
        base: &str,
        physics: Physics,
    ) -> Result<(Road, Option<Estimate>), FieldError> {
        let grade_base = below(base, "/grade");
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
                if stations.len() > MAX_STATIONS {
                    Err(ModelError::invalid(
                        "stations",
                        format!("at most {MAX_STATIONS} stations"),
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
            (Some(h), None) => altitude_coefficient(
                rules::ALTITUDE_M
                    .check(h)
                    .map_err(|e| FieldError::from_model(base, &e))?,
            ),
            (None, Some(c)) => c,
            (None, None) => 1.0,
        };
        let (friction_coefficient, estimate) =
            friction(self.friction_coefficient, self.surface, physics)
                .map_err(|e| FieldError::from_model(base, &e))?;
        Road::new(RoadSpec {
            grade,
            friction_coefficient,
            rolling_cr: self.rolling_cr.unwrap_or(DEFAULT_CR),
            rolling_c2: self.rolling_c2.unwrap_or(DEFAULT_C2),
            rolling_c3: self.rolling_c3.unwrap_or(DEFAULT_C3),
            altitude_coefficient: ch,
        })
        .map(|r| (r, estimate))
        .map_err(|e| FieldError::from_model(base, &e))
    }
}

enum SimulationError {
    Steps(ApiError),
    Field(FieldError),
}

impl SimulationRequest {
    fn to_model(&self, limits: &Limits, base: &str) -> Result<Simulation, SimulationError> {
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
            self.dt_s.unwrap_or(PAPER_DT_S),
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
