//! From request types to the model's: every part checked, every error named by its JSON
//! pointer in the request, once.

use super::physics::{self as phys, ExtendedInputs};
use super::{
    CriterionRequest, GradeRequest, PowerFactorRequest, RoadRequest, ScenarioRequest,
    SimulationRequest, UntilRequest, VehicleRequest,
};
use crate::catalogue::Catalogue;
use crate::http::error::{ApiError, FieldError};
use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{
    altitude_coefficient, Road, RoadSpec, DEFAULT_C2, DEFAULT_C3, DEFAULT_CR, DEFAULT_FRICTION,
};
use accel_model::dynamics::spline::MAX_STATIONS;
use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
use accel_model::dynamics::{Driver, EquilibriumCriterion, Scenario, Simulation, StopCondition};
use accel_model::rules;
use accel_model::specs::{default_surface, Estimate, Physics};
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
        let vehicle = match self.vehicle.resolve(catalogue, &below(base, "/vehicle")) {
            Ok(v) => Some(v),
            Err(VehicleError::Unknown(e)) => return Err(e),
            Err(VehicleError::Invalid(e)) => {
                errors.extend(e);
                None
            }
        };
        let extended = phys::variant(self.vehicle.physics.as_ref()) == Physics::Extended;
        let road = self
            .road
            .to_model(&below(base, "/road"), extended)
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
            .to_model(limits, &below(base, "/simulation"))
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
                    scenario: Scenario {
                        vehicle: v.vehicle,
                        road,
                        driver,
                        simulation,
                    },
                    vehicle_id: v.id,
                    vehicle_name: v.name,
                    physics: v.physics,
                    estimated,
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
}

impl VehicleRequest {
    /// Refuses what only the extended physics reads when the vehicle runs the paper's.
    fn check_paper_only(&self, base: &str) -> Result<(), VehicleError> {
        let mut errors = Vec::new();
        let rule =
            "is only read by the extended physics: add \"physics\": {\"variant\": \"extended\"}";
        let p = self.physics.as_ref();
        let extended_only = [
            self.gearing.is_some(),
            self.driven_wheels.is_some() && self.specs.is_none(),
            self.fuel.is_some(),
            self.transmission.is_some(),
            self.turbo.is_some(),
        ];
        let extended_physics = [
            p.is_some_and(|p| p.cg_height_to_wheelbase.is_some()),
            p.is_some_and(|p| p.mass_factor.is_some()),
            p.is_some_and(|p| p.mass_factor_per_ratio2.is_some()),
            p.is_some_and(|p| p.shift_time_s.is_some()),
        ];
        // Names put together only for a field given: this runs for every vehicle resolved.
        let physics = rules::EXTENDED_PHYSICS.iter().map(|b| ("physics/", b.name));
        let given = rules::EXTENDED_ONLY
            .iter()
            .map(|n| ("", *n))
            .zip(extended_only)
            .chain(physics.zip(extended_physics));
        for ((owner, name), given) in given {
            if given {
                errors.push(FieldError::new(&format!("{base}/{owner}{name}"), rule));
            }
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(VehicleError::Invalid(errors))
        }
    }

    fn resolve(&self, catalogue: &Catalogue, base: &str) -> Result<ResolvedVehicle, VehicleError> {
        let field = |f: &str| format!("{base}/{f}");
        let physics = phys::variant(self.physics.as_ref());
        if self.specs.is_some() && self.driven_wheels.is_some() {
            // Under either physics: one place for the driven wheels, not two that may differ.
            return Err(VehicleError::Invalid(vec![FieldError::new(
                &field("driven_wheels"),
                "give it in specs.driven_wheels",
            )]));
        }
        if physics == Physics::Paper {
            self.check_paper_only(base)?;
        }
        let mut estimated = Vec::new();
        let (mut spec, id, name) = match (&self.id, &self.specs) {
            (Some(_), Some(_)) => {
                return Err(VehicleError::Invalid(vec![FieldError::new(
                    &field("specs"),
                    "give a catalogue id or published specs, not both",
                )]))
            }
            (None, Some(specs)) => {
                let published =
                    phys::published_specs(specs, self.fuel, self.transmission, self.turbo);
                let (spec, e) =
                    accel_model::specs::base_from_specs(&published, physics).map_err(|e| {
                        VehicleError::Invalid(vec![FieldError::from_model(&field("specs"), &e)])
                    })?;
                // A value given beside the specs wins over its estimate.
                let given = |f: &str| match f {
                    "mass_kg" => self.mass_kg.is_some(),
                    "frontal_area_m2" => self.frontal_area_m2.is_some(),
                    "drag_coefficient" => self.drag_coefficient.is_some(),
                    "tractive_axle_fraction" => self.tractive_axle_fraction.is_some(),
                    "efficiency" => self.efficiency.is_some(),
                    _ => false,
                };
                estimated.extend(e.into_iter().filter(|e| !given(e.field)));
                (spec, None, self.name.clone())
            }
            (Some(id), None) => {
                let entry = catalogue
                    .vehicle(id)
                    .ok_or_else(|| VehicleError::Unknown(ApiError::UnknownVehicle(id.clone())))?;
                (
                    entry.vehicle.spec().clone(),
                    Some(id.clone()),
                    Some(self.name.clone().unwrap_or_else(|| entry.file.name.clone())),
                )
            }
            (None, None) => {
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
        let vehicle = Vehicle::new(spec)
            .map_err(|e| VehicleError::Invalid(vec![FieldError::from_model(base, &e)]))?;
        let vehicle = match (&self.physics, physics) {
            (Some(p), Physics::Extended) => {
                let inputs = ExtendedInputs {
                    physics: p,
                    driven: self
                        .driven_wheels
                        .or(self.specs.as_ref().map(|s| s.driven_wheels)),
                    tractive_axle_fraction: vehicle.spec().tractive_axle_fraction,
                    fuel: self.fuel,
                    transmission: self.transmission,
                    turbo: self.turbo,
                    gearing: self.gearing.as_ref(),
                };
                let (ext, e) = phys::extension(&inputs, base).map_err(VehicleError::Invalid)?;
                estimated.extend(e);
                vehicle.with_extension(ext)
            }
            _ => vehicle,
        };
        Ok(ResolvedVehicle {
            vehicle,
            id,
            name,
            physics,
            estimated,
        })
    }
}

impl RoadRequest {
    /// The road; under the extended physics with neither μ nor a surface given, on dry
    /// asphalt (reported as estimated).
    fn to_model(&self, base: &str, extended: bool) -> Result<(Road, Option<Estimate>), FieldError> {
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
        let mut estimate = None;
        let friction_coefficient = match (self.friction_coefficient, self.surface) {
            (Some(_), Some(_)) => {
                return Err(FieldError::new(
                    &format!("{base}/surface"),
                    "give friction_coefficient or surface, not both",
                ))
            }
            (Some(mu), None) => mu,
            (None, Some(s)) => s.friction_coefficient(),
            (None, None) if extended => {
                let mu = default_surface(Physics::Extended).friction_coefficient();
                estimate = Some(Estimate {
                    field: "road/friction_coefficient",
                    value: mu,
                    rule: "not given: dry asphalt with modern tyres (surface dry), the extended physics' default",
                });
                mu
            }
            (None, None) => DEFAULT_FRICTION,
        };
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
