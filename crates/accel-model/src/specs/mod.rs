//! Vehicles from published specifications (docs/model.md §11): what a brochure gives
//! (power, empty mass, body, width, height, driven wheels, gearing) turned into the model's
//! inputs by documented rules, every estimated value reported with its rule.
//!
//! Two mappings: [`Physics::Paper`] is the baseline of the development data (η 0.70, static
//! axle shares, no extension), so that the paper's model can be judged on real cars;
//! [`Physics::Extended`] adds the effects of [`crate::dynamics::extended`] with the
//! constants below. The constants are global (nothing per vehicle); how each was chosen and
//! its physical range is in docs/model.md §11.

use crate::dynamics::extended::{DrivenAxle, Extension, ExtensionSpec};
use crate::dynamics::road::Surface;
use crate::units::kmh_to_mps;

pub mod electric;
use crate::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
use crate::error::ModelError;
use crate::rules;
pub use electric::Powertrain;
mod extension;
pub use extension::{default_extension, extension_estimates};

/// Mass of the driver and fuel added to the empty mass, kg (one 75 kg occupant, the EU
/// "mass in running order" convention).
pub const OCCUPANT_KG: f64 = 75.0;
/// Frontal area over width × height: the body's section fills about 85 % of its bounding
/// rectangle (wheels, rounded roof and sides).
pub const FRONTAL_AREA_FILL: f64 = 0.85;
/// The paper's efficiency: the mean of its Table 1, used by the paper mapping.
pub const PAPER_EFFICIENCY: f64 = 0.70;
/// Driveline efficiency of the extended model (gearbox, final drive, accessories), chosen by
/// cross-validation on the development data within the physical 0.80–0.92 (docs/model.md
/// §11.4).
pub const DRIVELINE_EFFICIENCY: f64 = 0.81;
/// The boost plateau of a turbocharged engine: peak torque over the torque at rated power
/// (turbocharged petrol and diesel engines 1.2–1.5), chosen by cross-validation on the
/// development data with [`DRIVELINE_EFFICIENCY`] (docs/model.md §11.4).
pub const BOOST_TORQUE_RATIO: f64 = 1.3;
/// Centre-of-gravity height over wheelbase, chosen on the development data within the
/// physical 0.18–0.27 of passenger cars.
pub const CG_HEIGHT_TO_WHEELBASE: f64 = 0.25;
/// The mass factor's base `δ_0` (Wong: 1.04, the wheels and the driveline).
pub const MASS_FACTOR_BASE: f64 = 1.04;
/// The engine's share per overall ratio squared, `k` of `δ = δ_0 + k·(i_g·i_f)²` (Wong:
/// 0.0025 for the cars of the 1970s; lighter flywheels give less), chosen on the development
/// data within 0.0005–0.0025.
pub const MASS_FACTOR_PER_RATIO2: f64 = 0.001;
/// Launch engine speed over rated speed (clutch or converter slipping near peak torque).
pub const LAUNCH_RPM_FRACTION: f64 = 0.7;
/// Highest engine speed over rated speed, petrol (the limiter a little above rated power).
pub const MAX_RPM_FRACTION_PETROL: f64 = 1.05;
/// Highest engine speed over rated speed, diesel (rated power well below the limiter).
pub const MAX_RPM_FRACTION_DIESEL: f64 = 1.2;
/// Traction interruption per shift, manual gearbox, s.
pub const SHIFT_TIME_MANUAL_S: f64 = 0.3;
/// Traction interruption per shift, automatic (torque converter or dual clutch), s.
pub const SHIFT_TIME_AUTOMATIC_S: f64 = 0.1;

crate::vocabulary::words! {
    /// The model variant.
    #[schema = "PhysicsVariant"]
    pub enum Physics {
        /// The paper's model, bit for bit.
        Paper = "paper",
        /// The paper's model with the extensions of docs/model.md §10.
        Extended = "extended",
    }
}

crate::vocabulary::words! {
    /// Body type, for the drag coefficient.
    #[schema = "BodyName"]
    pub enum Body {
        /// Hatchback, 0.30.
        Hatchback = "hatchback",
        /// Sedan (saloon), 0.27.
        Sedan = "sedan" | "saloon",
        /// Station wagon (estate), 0.28.
        Stationwagon = "stationwagon" | "estate" | "wagon",
        /// SUV or crossover, 0.35.
        SuvCrossover = "suv_crossover" | "suv/crossover" | "suv" | "crossover",
        /// MPV (people carrier), 0.30.
        Mpv = "mpv" | "van",
        /// Cabriolet, 0.28.
        Cabriolet = "cabriolet" | "convertible" | "roadster",
        /// Coupé, 0.27 (`coup?`: the development table's coupé with its accent lost).
        Coupe = "coupe" | "coupé" | "coup?",
    }
}

impl Body {
    /// The drag coefficient by body (the table co2mpas-driver uses).
    pub fn drag_coefficient(self) -> f64 {
        match self {
            Self::Hatchback | Self::Mpv => 0.30,
            Self::Sedan | Self::Coupe => 0.27,
            Self::Stationwagon | Self::Cabriolet => 0.28,
            Self::SuvCrossover => 0.35,
        }
    }
}

crate::vocabulary::words! {
    /// Fuel: the shape of the full-load curve and the limiter's margin.
    #[schema = "FuelName"]
    pub enum Fuel {
        /// Spark ignition.
        Petrol = "petrol" | "gasoline",
        /// Compression ignition.
        Diesel = "diesel",
    }
}

crate::vocabulary::words! {
    /// Gearbox: the shift time.
    #[schema = "TransmissionName"]
    pub enum Transmission {
        /// Manual.
        Manual = "manual",
        /// Automatic (torque converter, dual clutch, automated).
        Automatic = "automatic" | "auto",
    }
}

/// What a brochure gives, unchecked.
#[derive(Debug, Clone, PartialEq)]
pub struct PublishedSpecs {
    /// Rated engine power, kW.
    pub power_kw: f64,
    /// Empty mass, kg.
    pub empty_mass_kg: f64,
    /// Body type.
    pub body: Body,
    /// Width, m.
    pub width_m: f64,
    /// Height, m.
    pub height_m: f64,
    /// The driven wheels.
    pub driven: DrivenAxle,
    /// Fuel.
    pub fuel: Fuel,
    /// Gearbox.
    pub transmission: Transmission,
    /// Turbocharged (or supercharged): the full-load curve has a boost plateau.
    pub turbo: bool,
    /// Gearing, if known: ratios, final drive, dynamic wheel radius (m), rated rpm.
    pub gearing: Option<GearingFigures>,
    /// Peak engine torque, N·m, if known; an electric car's whole system torque.
    pub max_torque_nm: Option<f64>,
    /// What drives the car.
    pub powertrain: Powertrain,
    /// An electric car's motors.
    pub motors: Option<u8>,
    /// An electric car's reduction.
    pub reduction_ratio: Option<f64>,
    /// An electric car's dynamic wheel radius, m (a combustion car's is its gearing's).
    pub wheel_radius_m: Option<f64>,
    /// The maker's top-speed limit, km/h.
    pub top_speed_limit_kmh: Option<f64>,
    /// The published drag coefficient (wins over the estimate by body).
    pub drag_coefficient: Option<f64>,
    /// An electric car's battery power limit, kW.
    pub battery_power_kw: Option<f64>,
    /// An all-wheel electric car's front-axle share of its drive.
    pub front_axle_share: Option<f64>,
}

impl PublishedSpecs {
    /// What the specs give of an electric drive.
    pub fn drive(&self) -> electric::DriveFigures {
        electric::DriveFigures {
            max_torque_nm: self.max_torque_nm,
            motors: self.motors,
            reduction_ratio: self.reduction_ratio,
            wheel_radius_m: self.wheel_radius_m,
            top_speed_limit_kmh: self.top_speed_limit_kmh,
            battery_power_kw: self.battery_power_kw,
            front_axle_share: self.front_axle_share,
        }
    }
}

/// The gearing figures of a brochure.
#[derive(Debug, Clone, PartialEq)]
pub struct GearingFigures {
    /// Gear ratios, first gear first.
    pub gear_ratios: Vec<f64>,
    /// Final drive ratio.
    pub final_drive: f64,
    /// Dynamic rolling radius, m.
    pub wheel_radius_m: f64,
    /// Engine speed at rated power, rpm.
    pub rated_rpm: f64,
}

impl GearingFigures {
    /// The gearing of a table's row: its ratios, dynamic rolling radius (mm) and rated rpm,
    /// and its final drive — given, or else from the engine speed at 120 km/h in top gear,
    /// `i_f = (2π·n_120/60)·r / (v_120·i_top)` (v_120 = 120/3.6 m/s); none without either
    /// (or without a ratio).
    ///
    /// ```
    /// use accel_model::specs::GearingFigures;
    /// // 3000 rpm at 120 km/h in a 0.8 top gear on a 0.3 m wheel: i_f = 314.159·0.3/33.333/0.8.
    /// let g = GearingFigures::from_table(vec![3.5, 0.8], 300.0, 6000.0, None, Some(3000.0)).unwrap();
    /// assert!((g.final_drive - 3.534_291_7).abs() < 1e-6);
    /// ```
    pub fn from_table(
        gear_ratios: Vec<f64>,
        r_dyn_mm: f64,
        rated_rpm: f64,
        final_drive: Option<f64>,
        rpm_at_120kmh: Option<f64>,
    ) -> Option<Self> {
        let radius = r_dyn_mm / 1000.0;
        let top = *gear_ratios.last()?;
        let final_drive = final_drive.or_else(|| {
            rpm_at_120kmh
                .map(|n120| n120 * 2.0 * std::f64::consts::PI / 60.0 * radius / (120.0 / 3.6) / top)
        })?;
        Some(Self {
            gear_ratios,
            final_drive,
            wheel_radius_m: radius,
            rated_rpm,
        })
    }
}

/// A value the service estimated, with the rule it used.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// The input's name (`mass_kg`, `drag_coefficient`, ...).
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// The rule, for people.
    pub rule: &'static str,
}

/// The static share of the weight on the driven axle: 0.60 front, 0.55 rear, 1 all-wheel
/// (front-engined cars carry 58–63 % on the front axle; rear-driven ones are 50:50 front-
/// engined to 60 % rear mid-/rear-engined, 0.55 their middle).
pub fn driven_axle_share(driven: DrivenAxle, physics: Physics) -> f64 {
    match (driven, physics) {
        (DrivenAxle::Front, _) => 0.60,
        (DrivenAxle::Rear, Physics::Paper) => 0.45,
        (DrivenAxle::Rear, Physics::Extended) => 0.55,
        (DrivenAxle::All, _) => 1.0,
    }
}

/// The road surface when none is given: the paper's μ under its model, dry asphalt with modern
/// tyres under the extended physics (docs/model.md §11).
///
/// ```
/// use accel_model::dynamics::road::Surface;
/// use accel_model::specs::{default_surface, Physics};
/// assert_eq!(default_surface(Physics::Paper), Surface::Paper);
/// assert_eq!(default_surface(Physics::Extended).friction_coefficient(), 1.1);
/// ```
pub fn default_surface(physics: Physics) -> Surface {
    match physics {
        Physics::Paper => Surface::Paper,
        Physics::Extended => Surface::Dry,
    }
}

/// The friction coefficient μ of a road given μ, a surface or neither, under `physics`: the
/// one given, the surface's, or the default surface's (reported as estimated under the extended
/// physics, whose default is not the paper's).
///
/// ```
/// use accel_model::dynamics::road::Surface;
/// use accel_model::specs::{friction, Physics};
/// assert_eq!(friction(None, Some(Surface::Snow), Physics::Extended).unwrap(), (0.2, None));
/// assert_eq!(friction(None, None, Physics::Paper).unwrap(), (0.6, None));
/// let (mu, estimate) = friction(None, None, Physics::Extended).unwrap();
/// assert_eq!((mu, estimate.unwrap().field), (1.1, "road/friction_coefficient"));
/// assert_eq!(friction(Some(0.8), Some(Surface::Wet), Physics::Paper).unwrap_err().field(), "surface");
/// ```
///
/// # Errors
/// [`ModelError::Invalid`] at `surface` when both are given.
pub fn friction(
    friction_coefficient: Option<f64>,
    surface: Option<Surface>,
    physics: Physics,
) -> Result<(f64, Option<Estimate>), ModelError> {
    match (friction_coefficient, surface) {
        (Some(_), Some(_)) => Err(ModelError::invalid(
            "surface",
            "give friction_coefficient or surface, not both",
        )),
        (Some(mu), None) => Ok((mu, None)),
        (None, Some(s)) => Ok((s.friction_coefficient(), None)),
        (None, None) => {
            let mu = default_surface(physics).friction_coefficient();
            let estimate = (physics == Physics::Extended).then_some(Estimate {
                field: "road/friction_coefficient",
                value: mu,
                rule: "not given: dry asphalt with modern tyres (surface dry), the extended physics' default",
            });
            Ok((mu, estimate))
        }
    }
}

/// The model inputs for published specs under `physics` (without the extension), with
/// every estimated value.
///
/// # Errors
/// [`ModelError::Invalid`] naming the spec out of range (`empty_mass_kg`, `width_m`, ...).
pub fn base_from_specs(
    specs: &PublishedSpecs,
    physics: Physics,
) -> Result<(VehicleSpec, Vec<Estimate>), ModelError> {
    rules::POWER_KW.check(specs.power_kw)?;
    rules::EMPTY_MASS_KG.check(specs.empty_mass_kg)?;
    rules::WIDTH_M.check(specs.width_m)?;
    rules::HEIGHT_M.check(specs.height_m)?;
    let mass_kg = specs.empty_mass_kg + OCCUPANT_KG;
    let frontal_area_m2 = FRONTAL_AREA_FILL * specs.width_m * specs.height_m;
    let bev = specs.powertrain == Powertrain::Bev;
    if let Some(cd) = specs.drag_coefficient {
        rules::DRAG_COEFFICIENT.check(cd)?;
    }
    let drag_coefficient = match (specs.drag_coefficient, bev) {
        (Some(cd), _) => cd,
        (None, false) => specs.body.drag_coefficient(),
        // The paper's mapping is the baseline of the data, the same for every powertrain.
        (None, true) if physics == Physics::Extended => specs.body.electric_drag_coefficient(),
        (None, true) => specs.body.drag_coefficient(),
    };
    let tractive_axle_fraction = driven_axle_share(specs.driven, physics);
    let efficiency = match (physics, bev) {
        (Physics::Paper, _) => PAPER_EFFICIENCY,
        (Physics::Extended, false) => DRIVELINE_EFFICIENCY,
        (Physics::Extended, true) => electric::DRIVE_EFFICIENCY,
    };
    let mut estimates = vec![
        Estimate {
            field: "mass_kg",
            value: mass_kg,
            rule: "empty mass + 75 kg (driver and fuel)",
        },
        Estimate {
            field: "frontal_area_m2",
            value: frontal_area_m2,
            rule: "0.85 × width × height",
        },
        Estimate {
            field: "tractive_axle_fraction",
            value: tractive_axle_fraction,
            rule: match physics {
                Physics::Paper => "static share by driven wheels: front 0.60, rear 0.45, all 1.0 (the baseline mapping)",
                Physics::Extended => "static share by driven wheels: front 0.60, rear 0.55, all 1.0",
            },
        },
        Estimate {
            field: "efficiency",
            value: efficiency,
            rule: match (physics, bev) {
                (Physics::Paper, _) => "0.70, the mean of the paper's Table 1",
                (Physics::Extended, false) => "driveline efficiency 0.81 (gearbox, final drive, accessories)",
                (Physics::Extended, true) => "electric drive efficiency 0.85 (inverter, motors, one reduction, at full load)",
            },
        },
    ];
    if specs.drag_coefficient.is_none() {
        estimates.insert(
            2,
            Estimate {
                field: "drag_coefficient",
                value: drag_coefficient,
                rule: if bev && physics == Physics::Extended {
                    "by body, electric: sedan/coupé 0.24, hatchback/station wagon/SUV 0.28, MPV/cabriolet 0.30"
                } else {
                    "by body: hatchback/MPV 0.30, sedan/coupé 0.27, station wagon/cabriolet 0.28, SUV/crossover 0.35"
                },
            },
        );
    }
    let spec = VehicleSpec {
        power_kw: specs.power_kw,
        efficiency,
        mass_kg,
        tractive_axle_fraction,
        frontal_area_m2,
        drag_coefficient,
        power_factor: PowerFactor::FULL,
    };
    Ok((spec, estimates))
}

/// The model vehicle for published specs under `physics`, with every estimated value.
///
/// # Errors
/// [`ModelError::Invalid`] naming the spec out of range (`empty_mass_kg`, `gearing/...`).
pub fn vehicle_from_specs(
    specs: &PublishedSpecs,
    physics: Physics,
) -> Result<(Vehicle, Vec<Estimate>), ModelError> {
    let (spec, mut estimates) = base_from_specs(specs, physics)?;
    let vehicle = Vehicle::new(spec)?;
    let vehicle = match physics {
        Physics::Paper => vehicle,
        Physics::Extended => {
            let mut ext = match specs.powertrain {
                Powertrain::Ice => default_extension(
                    specs.driven,
                    specs.fuel,
                    specs.transmission,
                    specs.turbo,
                    specs.gearing.as_ref(),
                    specs.max_torque_nm,
                )?,
                Powertrain::Bev => {
                    let (motor, e) = electric::motor(&specs.drive())?;
                    estimates.extend(e);
                    ExtensionSpec {
                        mass_factor_per_ratio2: electric::rotor_mass_factor_per_ratio2(
                            &motor,
                            vehicle.spec().mass_kg,
                        ),
                        motor: Some(motor),
                        shift_time_s: 0.0,
                        ..default_extension(
                            specs.driven,
                            specs.fuel,
                            specs.transmission,
                            false,
                            None,
                            None,
                        )?
                    }
                }
            };
            if let Some(limit) = specs.top_speed_limit_kmh {
                rules::TOP_SPEED_LIMIT_KMH.check(limit)?;
                ext.top_speed_limit_mps = Some(kmh_to_mps(limit));
            }
            estimates.extend(extension_estimates(&ext));
            vehicle.with_extension(Extension::new(ext)?)
        }
    };
    Ok((vehicle, estimates))
}
