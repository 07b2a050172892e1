//! The scenario as the API takes it: request types (every struct refuses unknown fields: a
//! typo such as `mass_kgs` is an error, not ignored), their translation to the model's types
//! ([`resolve`]), and the flat form of the GET endpoints' query strings ([`query`]).

pub mod following;
pub mod leader;
pub mod physics;
pub mod query;
pub mod resolve;

pub use query::{QueryPointers, ScenarioQuery};
pub use resolve::{Limits, Resolved};

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use accel_model::dynamics::extended::DrivenAxle;
use accel_model::dynamics::road::Surface;
use accel_model::specs::{Fuel, Transmission};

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
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_kw: Option<f64>,
    /// Efficiency η, in (0, 1].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub efficiency: Option<f64>,
    /// Mass with passengers, kg, in [10, 100000].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Fraction of the mass on the tractive axle, in (0, 1] (1 for 4WD).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tractive_axle_fraction: Option<f64>,
    /// Frontal area, m², in (0, 50].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frontal_area_m2: Option<f64>,
    /// Drag coefficient, in (0, 3].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drag_coefficient: Option<f64>,
    /// Power factor β (default constant 1.0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_factor: Option<PowerFactorRequest>,
    /// Published specifications instead of the model's inputs (not with `id`): mass,
    /// frontal area, drag coefficient, axle share and efficiency are estimated (the answer's
    /// `vehicle.estimated` lists each with its rule); any of them given above wins.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specs: Option<physics::SpecsRequest>,
    /// The model: absent, the paper's; `{"variant": "extended", ...}` adds weight transfer,
    /// rotating inertia, gearing and shifts (docs/model.md §10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physics: Option<physics::PhysicsRequest>,
    /// Driven wheels (extended physics: where the weight transfer goes; default all when
    /// `tractive_axle_fraction` is 1, else front).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub driven_wheels: Option<DrivenAxle>,
    /// Fuel (extended physics: the full-load curve; default petrol).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuel: Option<Fuel>,
    /// Gearbox (extended physics: the shift time; default manual).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transmission: Option<Transmission>,
    /// Turbocharged or supercharged engine (extended physics with gearing: the full-load
    /// curve's boost plateau, `gearing.boost_torque_ratio`; default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turbo: Option<bool>,
    /// Gearing (extended physics only): without it the engine gives `η·P/v` as in the
    /// paper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gearing: Option<physics::GearingRequest>,
    /// An electric drive instead of engine and gears (extended physics only, docs/model.md
    /// docs/electric.md): the motors' torque through one reduction up to their base speed, their power
    /// above it. Not with `gearing`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<physics::MotorRequest>,
    /// The maker's top-speed limit, km/h, in [10, 500] (extended physics only): the drive
    /// holds the speed there, for combustion cars too.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top_speed_limit_kmh: Option<f64>,
}

/// The power factor β of Eq 26: the model's input type, its schema `PowerFactorRequest`.
pub use accel_model::build::PowerFactorInput as PowerFactorRequest;

/// The road.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RoadRequest {
    /// The grade profile (default: flat).
    #[serde(default)]
    pub grade: GradeRequest,
    /// Tyre–pavement friction μ, in (0, 1.5] (default 0.6).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_coefficient: Option<f64>,
    /// Rolling coefficient `C_r`, in [0, 20] (default 1.25).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_cr: Option<f64>,
    /// Rolling coefficient `c2`, per km/h, in [0, 1] (default 0.0328).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_c2: Option<f64>,
    /// Rolling coefficient `c3`, in [0, 50] (default 4.575).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_c3: Option<f64>,
    /// Altitude, m, in [−1000, 5000] (default 0): `C_h = 1 − 8.5e−5·H`. Not with
    /// `altitude_coefficient`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude_m: Option<f64>,
    /// Altitude coefficient `C_h` directly, in (0.5, 1.1] (the paper's Smart Road: 0.95).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude_coefficient: Option<f64>,
    /// The surface, for μ (not with `friction_coefficient`): `paper` 0.6, `dry` 1.1, `wet`
    /// 0.6, `snow` 0.2, `ice` 0.1. Default: `paper`, or `dry` for a vehicle under the
    /// extended physics.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface: Option<Surface>,
}

/// A grade profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum GradeRequest {
    /// The same grade everywhere.
    Constant {
        /// Grade, percent, in [−50, 50] (positive uphill).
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
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_factor: Option<f64>,
    /// α of Eq 35 per 0.1 s step, in (0, 1] (the paper's 0.08); default off. Rescaled for
    /// other steps so that the physics does not depend on `dt_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smoothing_alpha: Option<f64>,
}

/// The integration.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationRequest {
    /// Time step, s, in [0.001, 1] (default 0.1, the paper's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
    /// Initial speed, km/h, in [0, 400] (default 0).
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
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accel_below_mps2: Option<f64>,
    /// The first step within this many km/h of the equilibrium speed, in (0, 100].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub within_kmh: Option<f64>,
    /// The first step within `(1 − fraction)·u_f` of `u_f`, fraction in (0, 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fraction: Option<f64>,
}
