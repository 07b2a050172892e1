//! A vehicle built from what a form gives of it: a catalogue entry with overrides, the six
//! inputs inline, or published specifications (docs/model.md §11), under the paper's physics
//! or the extended one, with every value it estimated and its rule. Errors name each input
//! by its path in the vehicle (`specs/power_kw`, `gearing/max_rpm`, `physics/mass_factor`),
//! which a caller only prefixes; inputs only the extended physics reads are refused under the
//! paper's, never ignored.

use crate::dynamics::extended::{
    DrivenAxle, Extension, ExtensionSpec, Gearing, GearingSpec, Motor, MotorSpec,
};
use crate::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
use crate::error::ModelError;
use crate::rules;
use crate::specs::{
    base_from_specs, default_extension, electric, extension_estimates, Estimate, Fuel,
    GearingFigures, Physics, Powertrain, PublishedSpecs, Transmission,
};
use crate::units::kmh_to_mps;

mod check;
mod inputs;

pub use inputs::{GearingInput, MotorInput, PowerFactorInput, SpecsInput};

/// Everything a form may give of a vehicle besides its catalogue id, each optional.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VehicleInputs<'a> {
    /// A name (at most 200 characters).
    pub name: Option<&'a str>,
    /// Engine power, kW (overrides the base's or the estimate).
    pub power_kw: Option<f64>,
    /// Efficiency η.
    pub efficiency: Option<f64>,
    /// Mass, kg.
    pub mass_kg: Option<f64>,
    /// The share of the mass on the tractive axle.
    pub tractive_axle_fraction: Option<f64>,
    /// Frontal area, m².
    pub frontal_area_m2: Option<f64>,
    /// Drag coefficient.
    pub drag_coefficient: Option<f64>,
    /// The power factor β.
    pub power_factor: Option<PowerFactorInput>,
    /// Published specifications instead of the model's inputs.
    pub specs: Option<SpecsInput>,
    /// The physics (absent: the paper's).
    pub physics: Option<Physics>,
    /// The extended physics' `h/L`.
    pub cg_height_to_wheelbase: Option<f64>,
    /// The extended physics' `δ_0`.
    pub mass_factor: Option<f64>,
    /// The extended physics' `k` of `δ = δ_0 + k·(i_g·i_f)²`.
    pub mass_factor_per_ratio2: Option<f64>,
    /// The extended physics' shift time, s.
    pub shift_time_s: Option<f64>,
    /// Driven wheels (without specs).
    pub driven_wheels: Option<DrivenAxle>,
    /// Fuel.
    pub fuel: Option<Fuel>,
    /// Gearbox.
    pub transmission: Option<Transmission>,
    /// Turbocharged.
    pub turbo: Option<bool>,
    /// Gearing.
    pub gearing: Option<&'a GearingInput>,
    /// An electric drive (not with gearing).
    pub motor: Option<&'a MotorInput>,
    /// The maker's top-speed limit, km/h.
    pub top_speed_limit_kmh: Option<f64>,
}

/// A vehicle built, with the physics it runs and every value estimated.
#[derive(Debug, Clone)]
pub struct Built {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The physics it runs.
    pub physics: Physics,
    /// The values estimated (published specs, extended-physics defaults), with their rules.
    pub estimated: Vec<Estimate>,
}

/// The six inputs of a vehicle given inline (Table 1's), in the order errors name them.
pub const SIX: [&str; 6] = [
    "power_kw",
    "efficiency",
    "mass_kg",
    "tractive_axle_fraction",
    "frontal_area_m2",
    "drag_coefficient",
];

impl VehicleInputs<'_> {
    /// The physics the vehicle runs (absent: the paper's).
    pub fn physics(&self) -> Physics {
        self.physics.unwrap_or(Physics::Paper)
    }

    /// The vehicle on `base`, a catalogue entry's inputs (none: from `specs`, or inline).
    ///
    /// # Errors
    /// Each refused input, by its path in the vehicle.
    pub fn build(&self, base: Option<&VehicleSpec>) -> Result<Built, Vec<ModelError>> {
        let physics = self.physics();
        let mut estimated = Vec::new();
        let mut spec = match (base, &self.specs) {
            (Some(spec), _) => spec.clone(),
            (None, Some(s)) => {
                let published = PublishedSpecs {
                    power_kw: s.power_kw,
                    empty_mass_kg: s.empty_mass_kg,
                    body: s.body,
                    width_m: s.width_m,
                    height_m: s.height_m,
                    driven: s.driven_wheels,
                    fuel: self.fuel.unwrap_or(Fuel::Petrol),
                    transmission: self.transmission.unwrap_or(Transmission::Manual),
                    turbo: self.turbo.unwrap_or(false),
                    gearing: None,
                    max_torque_nm: None,
                    powertrain: s.powertrain.unwrap_or(Powertrain::Ice),
                    motors: None,
                    reduction_ratio: None,
                    wheel_radius_m: None,
                    top_speed_limit_kmh: None,
                    drag_coefficient: None,
                    battery_power_kw: None,
                    front_axle_share: None,
                };
                let (spec, e) =
                    base_from_specs(&published, physics).map_err(|e| vec![e.within("specs")])?;
                // A value given beside the specs wins over its estimate.
                estimated.extend(e.into_iter().filter(|e| self.given(e.field).is_none()));
                spec
            }
            (None, None) => {
                let missing: Vec<ModelError> = SIX
                    .iter()
                    .filter(|f| self.given(f).is_none())
                    .map(|f| {
                        ModelError::invalid(
                            *f,
                            "is required for a vehicle given without a catalogue id",
                        )
                    })
                    .collect();
                if !missing.is_empty() {
                    return Err(missing);
                }
                VehicleSpec {
                    power_kw: 0.0,
                    efficiency: 0.0,
                    mass_kg: 0.0,
                    tractive_axle_fraction: 0.0,
                    frontal_area_m2: 0.0,
                    drag_coefficient: 0.0,
                    power_factor: PowerFactor::FULL,
                }
            }
        };
        if self.name.is_some_and(|n| n.chars().count() > 200) {
            return Err(vec![ModelError::invalid(
                "name",
                "must be at most 200 characters",
            )]);
        }
        for (slot, f) in [
            (&mut spec.power_kw, "power_kw"),
            (&mut spec.efficiency, "efficiency"),
            (&mut spec.mass_kg, "mass_kg"),
            (&mut spec.tractive_axle_fraction, "tractive_axle_fraction"),
            (&mut spec.frontal_area_m2, "frontal_area_m2"),
            (&mut spec.drag_coefficient, "drag_coefficient"),
        ] {
            if let Some(v) = self.given(f) {
                *slot = v;
            }
        }
        match self.power_factor {
            None => {}
            Some(PowerFactorInput::Constant { beta }) => {
                spec.power_factor = PowerFactor::Constant { beta }
            }
            Some(PowerFactorInput::Variable {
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
        let vehicle = Vehicle::new(spec).map_err(|e| vec![e])?;
        let vehicle = if physics == Physics::Extended {
            let driven = self.driven_wheels.or(self.specs.map(|s| s.driven_wheels));
            let (ext, e) = self
                .extension(driven, vehicle.spec())
                .map_err(|e| vec![e])?;
            estimated.extend(e);
            vehicle.with_extension(ext)
        } else {
            vehicle
        };
        Ok(Built {
            vehicle,
            physics,
            estimated,
        })
    }

    /// One of the six inputs, if given.
    fn given(&self, field: &str) -> Option<f64> {
        match field {
            "power_kw" => self.power_kw,
            "efficiency" => self.efficiency,
            "mass_kg" => self.mass_kg,
            "tractive_axle_fraction" => self.tractive_axle_fraction,
            "frontal_area_m2" => self.frontal_area_m2,
            "drag_coefficient" => self.drag_coefficient,
            _ => None,
        }
    }

    /// The extension and the values it estimated.
    fn extension(
        &self,
        driven: Option<DrivenAxle>,
        base: &VehicleSpec,
    ) -> Result<(Extension, Vec<Estimate>), ModelError> {
        let tractive_axle_fraction = base.tractive_axle_fraction;
        let mut estimates = Vec::new();
        let driven = match driven {
            Some(d) => d,
            None => {
                let all = tractive_axle_fraction >= 1.0;
                estimates.push(Estimate {
                    field: "driven_wheels",
                    value: if all { 1.0 } else { 0.0 },
                    rule: "not given: all wheels (1) when tractive_axle_fraction is 1, else the front (0)",
                });
                if all {
                    DrivenAxle::All
                } else {
                    DrivenAxle::Front
                }
            }
        };
        let gearing = self.gearing;
        let figures = gearing.map(|g| GearingFigures {
            gear_ratios: g.gear_ratios.clone(),
            final_drive: g.final_drive,
            wheel_radius_m: g.wheel_radius_m,
            rated_rpm: g.rated_rpm,
        });
        let boost = gearing.and_then(|g| g.boost_torque_ratio);
        if boost.is_some() && self.turbo == Some(false) {
            return Err(ModelError::invalid(
                "gearing/boost_torque_ratio",
                "is a turbocharged engine's: not with \"turbo\": false",
            ));
        }
        // default_extension names gearing inputs as `gearing/...`.
        let mut spec: ExtensionSpec = default_extension(
            driven,
            self.fuel.unwrap_or(Fuel::Petrol),
            self.transmission.unwrap_or(Transmission::Manual),
            self.turbo.unwrap_or(false) || boost.is_some(),
            figures.as_ref(),
            gearing.and_then(|g| g.max_torque_nm),
        )?;
        // Explicit gearing speeds replace the defaults.
        if let (Some(g), Some(given)) = (spec.gearing.clone(), gearing) {
            if given.max_rpm.is_some() || given.launch_rpm.is_some() || boost.is_some() {
                spec.gearing = Some(
                    Gearing::new(GearingSpec {
                        gear_ratios: g.gear_ratios().to_vec(),
                        final_drive: g.final_drive(),
                        wheel_radius_m: g.wheel_radius_m(),
                        rated_rpm: g.rated_rpm(),
                        max_rpm: given.max_rpm.unwrap_or(g.max_rpm()),
                        launch_rpm: given.launch_rpm.unwrap_or(g.launch_rpm()),
                        curve: g.curve(),
                        boost_torque_ratio: boost.or(g.boost_torque_ratio()),
                        max_torque_nm: g.max_torque_nm(),
                    })
                    .map_err(|e| e.within("gearing"))?,
                );
            }
        }
        if let Some(v) = self.cg_height_to_wheelbase {
            spec.cg_height_to_wheelbase = v;
        }
        if let Some(v) = self.mass_factor {
            spec.mass_factor_base = v;
        }
        if let Some(m) = self.motor {
            if self.gearing.is_some() {
                return Err(ModelError::invalid(
                    "motor",
                    "an electric drive has one reduction, not a gearbox: give gearing or motor",
                ));
            }
            let motors = electric::motors("motor/motors", m.motors.unwrap_or(1.0))?;
            let motor = Motor::new(MotorSpec {
                max_torque_nm: Some(m.max_torque_nm),
                reduction_ratio: m.reduction_ratio,
                wheel_radius_m: m.wheel_radius_m,
                motors,
            })
            .and_then(|d| d.with_battery_power_kw(m.battery_power_kw))
            .and_then(|d| d.with_front_axle_share(m.front_axle_share))
            .map_err(|e| e.within("motor"))?;
            spec.mass_factor_per_ratio2 =
                electric::rotor_mass_factor_per_ratio2(&motor, base.mass_kg);
            spec.motor = Some(motor);
        } else if let Some(s) = self.specs.filter(|s| s.powertrain == Some(Powertrain::Bev)) {
            // An electric car from its specs: the drive estimated as the fleet table's is.
            if self.gearing.is_some() {
                return Err(ModelError::invalid(
                    "gearing",
                    "an electric car has one reduction, not a gearbox: give motor instead",
                ));
            }
            let motors = s
                .motors
                .map(|n| electric::motors("specs/motors", n))
                .transpose()?;
            if let Some(t) = s.max_torque_nm {
                rules::MAX_TORQUE_NM.check_as("specs/max_torque_nm", t)?;
            }
            if let Some(g) = s.reduction_ratio {
                rules::REDUCTION_RATIO.check_as("specs/reduction_ratio", g)?;
            }
            if let Some(p) = s.battery_power_kw {
                rules::BATTERY_POWER_KW.check_as("specs/battery_power_kw", p)?;
            }
            if let Some(f) = s.front_axle_share {
                rules::FRONT_AXLE_SHARE.check_as("specs/front_axle_share", f)?;
            }
            let (motor, e) = electric::motor(&electric::DriveFigures {
                max_torque_nm: s.max_torque_nm,
                motors,
                reduction_ratio: s.reduction_ratio,
                top_speed_limit_kmh: self.top_speed_limit_kmh,
                battery_power_kw: s.battery_power_kw,
                front_axle_share: s.front_axle_share,
                ..Default::default()
            })?;
            estimates.extend(e);
            spec.mass_factor_per_ratio2 =
                electric::rotor_mass_factor_per_ratio2(&motor, base.mass_kg);
            spec.shift_time_s = 0.0;
            spec.motor = Some(motor);
        }
        if let Some(v) = self.top_speed_limit_kmh {
            rules::TOP_SPEED_LIMIT_KMH.check(v)?;
            spec.top_speed_limit_mps = Some(kmh_to_mps(v));
        }
        if let Some(v) = self.mass_factor_per_ratio2 {
            if v > 0.0 && spec.gearing.is_none() && spec.motor.is_none() {
                return Err(ModelError::invalid(
                    "physics/mass_factor_per_ratio2",
                    "needs vehicle.gearing or vehicle.motor (the ratio to the wheels)",
                ));
            }
            spec.mass_factor_per_ratio2 = v;
        }
        if let Some(v) = self.shift_time_s {
            spec.shift_time_s = v;
        }
        let given = |f: &str| match f {
            "physics/cg_height_to_wheelbase" => self.cg_height_to_wheelbase.is_some(),
            "physics/mass_factor" => self.mass_factor.is_some(),
            "physics/mass_factor_per_ratio2" => self.mass_factor_per_ratio2.is_some(),
            "physics/shift_time_s" => self.shift_time_s.is_some(),
            "gearing/max_rpm" => gearing.is_some_and(|g| g.max_rpm.is_some()),
            "gearing/launch_rpm" => gearing.is_some_and(|g| g.launch_rpm.is_some()),
            "gearing/boost_torque_ratio" => boost.is_some(),
            _ => false,
        };
        estimates.extend(
            extension_estimates(&spec)
                .into_iter()
                .filter(|e| !given(e.field)),
        );
        if spec.splits_off_all_wheels() {
            // Named where it was given: the motor, or the specs it was estimated from.
            let owner = if self.motor.is_some() {
                "motor"
            } else {
                "specs"
            };
            return Err(ModelError::invalid(
                format!("{owner}/front_axle_share"),
                crate::dynamics::extended::SPLIT_RULE,
            ));
        }
        let ext = Extension::new(spec).map_err(|e| e.within("physics"))?;
        Ok((ext, estimates))
    }
}

#[cfg(test)]
mod tests;
