//! Physics beyond the paper, opt-in (docs/model.md §10). A [`Vehicle`] without an
//! [`Extension`] runs the paper's model bit for bit; with one, each effect below is a named
//! physical term that reduces to the paper when neutral:
//!
//! - **weight transfer** onto the driven axle (§10.2): the axle's normal load is
//!   `M·g·(f_ta ± (h/L)·(a/g + G))`, `+` for the rear axle, `−` for the front, none for all
//!   wheels; the friction limit then depends on the acceleration it allows, and the step
//!   solves that linear equation exactly ([`traction`]);
//! - **rotating inertia** (§10.3): the accelerated mass is `δ·M`, `δ = δ_0 + k·(i_g·i_f)²`
//!   in the gear engaged (Wong's form `1.04 + 0.0025·ξ²`), `δ_0` alone without gearing;
//! - **gearing and the full-load curve** (§10.4): the engine force in the gear an ideal
//!   driver selects, from Leiderman's curve, the engine held at a launch speed while the
//!   clutch slips, a torque ceiling when known (the launch limit), the limiter at `max_rpm`;
//! - **shifts** (§10.5): no traction for the shift time when the gear changes;
//! - **an electric drive** (docs/electric.md): motors through one reduction instead of engine and gears,
//!   their torque up to the base speed and their power above it, `δ = δ_0 + k·G²`;
//! - **a top-speed limit** (docs/electric.md): the drive holds the maker's limit, never above it.
//!
//! Tyre–road friction by surface and the driveline efficiency by powertrain are inputs of
//! the road and vehicle: the HTTP layer maps names to numbers.
//!
//! [`Vehicle`]: super::vehicle::Vehicle

pub mod gearing;
pub mod motor;
pub mod traction;

pub use gearing::{EngineCurve, Gearing, GearingSpec};
pub use motor::{Motor, MotorSpec, FRONT_AXLE_LOAD};
pub use traction::{extended_equilibrium_speed_mps, steady_traction, ShiftState, Traction};

use crate::error::ModelError;
use crate::rules;

crate::vocabulary::words! {
    /// The driven wheels: where the weight transfer goes (docs/model.md §10.2).
    #[schema = "DrivenWheels"]
    pub enum DrivenAxle {
        /// Front wheels: acceleration unloads them.
        Front = "front" | "fwd",
        /// Rear wheels: acceleration loads them.
        Rear = "rear" | "rwd",
        /// All wheels: the whole weight is on driven wheels whatever the acceleration.
        All = "all" | "front+rear" | "awd" | "4wd",
    }
}

impl DrivenAxle {
    /// The sign of the transfer onto this axle: `−1`, `+1`, `0`.
    #[inline]
    pub fn transfer_sign(self) -> f64 {
        match self {
            Self::Front => -1.0,
            Self::Rear => 1.0,
            Self::All => 0.0,
        }
    }
}

/// The effects beyond the paper a vehicle carries, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Extension {
    axle: DrivenAxle,
    cg_height_to_wheelbase: f64,
    mass_factor_base: f64,
    mass_factor_per_ratio2: f64,
    gearing: Option<Gearing>,
    motor: Option<Motor>,
    shift_time_s: f64,
    top_speed_limit_mps: Option<f64>,
}

/// The unchecked parts of an [`Extension`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExtensionSpec {
    /// The driven axle.
    pub axle: DrivenAxle,
    /// Centre-of-gravity height over wheelbase, `h/L`, in [0, 0.5]; 0: no weight transfer.
    pub cg_height_to_wheelbase: f64,
    /// `δ_0`, the mass factor without the engine's share, in [1, 2]; 1: none.
    pub mass_factor_base: f64,
    /// `k` of `δ = δ_0 + k·(i_g·i_f)²`, in [0, 0.01]; needs gearing unless 0.
    pub mass_factor_per_ratio2: f64,
    /// Gearing and the full-load curve; none: the paper's `η·β·P/v`.
    pub gearing: Option<Gearing>,
    /// An electric drive (not with `gearing`); none: the engine of `gearing`, or the paper's
    /// power limit.
    pub motor: Option<Motor>,
    /// Time without traction at each gear change, s, in [0, 3].
    pub shift_time_s: f64,
    /// The maker's top-speed limit, m/s; none: the physics' own top speed.
    pub top_speed_limit_mps: Option<f64>,
}

/// The rule of an axle split (Eq 13.5) given to a drive that is not all-wheel.
pub const SPLIT_RULE: &str = "splits an all-wheel drive between its axles: give driven_wheels all";

impl ExtensionSpec {
    /// Whether its motor is split by axle (Eq 13.5) while not all its wheels are driven.
    pub fn splits_off_all_wheels(&self) -> bool {
        self.axle != DrivenAxle::All
            && self
                .motor
                .as_ref()
                .is_some_and(|m| m.front_axle_share().is_some())
    }

    /// No effect at all: a vehicle with this extension runs as the paper's (to rounding).
    pub fn neutral(axle: DrivenAxle) -> Self {
        Self {
            axle,
            cg_height_to_wheelbase: 0.0,
            mass_factor_base: 1.0,
            mass_factor_per_ratio2: 0.0,
            gearing: None,
            motor: None,
            shift_time_s: 0.0,
            top_speed_limit_mps: None,
        }
    }
}

impl Extension {
    /// Checks every field, naming it.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the first field out of range.
    pub fn new(spec: ExtensionSpec) -> Result<Self, ModelError> {
        rules::CG_HEIGHT_TO_WHEELBASE.check(spec.cg_height_to_wheelbase)?;
        rules::MASS_FACTOR.check(spec.mass_factor_base)?;
        rules::MASS_FACTOR_PER_RATIO2.check(spec.mass_factor_per_ratio2)?;
        rules::SHIFT_TIME_S.check(spec.shift_time_s)?;
        if spec.gearing.is_some() && spec.motor.is_some() {
            return Err(ModelError::invalid(
                "motor",
                "an electric drive has one reduction, not a gearbox: give gearing or motor",
            ));
        }
        if let Some(v) = spec.top_speed_limit_mps {
            rules::TOP_SPEED_LIMIT_KMH.check(crate::units::mps_to_kmh(v))?;
        }
        if spec.splits_off_all_wheels() {
            return Err(ModelError::invalid("motor/front_axle_share", SPLIT_RULE));
        }
        Ok(Self {
            axle: spec.axle,
            cg_height_to_wheelbase: spec.cg_height_to_wheelbase,
            mass_factor_base: spec.mass_factor_base,
            mass_factor_per_ratio2: spec.mass_factor_per_ratio2,
            gearing: spec.gearing,
            motor: spec.motor,
            shift_time_s: spec.shift_time_s,
            top_speed_limit_mps: spec.top_speed_limit_mps,
        })
    }

    /// The driven axle.
    pub fn axle(&self) -> DrivenAxle {
        self.axle
    }
    /// `h/L`.
    pub fn cg_height_to_wheelbase(&self) -> f64 {
        self.cg_height_to_wheelbase
    }
    /// The gearing, if known.
    pub fn gearing(&self) -> Option<&Gearing> {
        self.gearing.as_ref()
    }
    /// Shift time, s.
    pub fn shift_time_s(&self) -> f64 {
        self.shift_time_s
    }
    /// `δ_0`.
    pub fn mass_factor_base(&self) -> f64 {
        self.mass_factor_base
    }
    /// `k`.
    pub fn mass_factor_per_ratio2(&self) -> f64 {
        self.mass_factor_per_ratio2
    }

    /// The same extension with another `δ_0`.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming `mass_factor` outside [1, 2].
    pub fn with_mass_factor_base(&self, mass_factor_base: f64) -> Result<Self, ModelError> {
        rules::MASS_FACTOR.check(mass_factor_base)?;
        Ok(Self {
            mass_factor_base,
            ..self.clone()
        })
    }

    /// The mass factor `δ` in `gear` (Eq 10.3): `δ_0 + k·(i_g·i_f)²`; with an electric drive
    /// `δ_0 + k·G²` (Eq 13.3); `δ_0` without either.
    #[inline]
    pub fn mass_factor(&self, gear: Option<usize>) -> f64 {
        let ratio = match (&self.gearing, gear, &self.motor) {
            (Some(g), Some(i), _) => g.overall_ratio(i),
            (None, _, Some(m)) => m.reduction_ratio(),
            _ => return self.mass_factor_base,
        };
        self.mass_factor_base + self.mass_factor_per_ratio2 * ratio * ratio
    }

    /// The electric drive.
    pub fn motor(&self) -> Option<&Motor> {
        self.motor.as_ref()
    }

    /// The front axle's share of an all-wheel electric drive split by axle (Eq 13.5); none:
    /// one force for the whole car.
    #[inline]
    pub fn axle_split(&self) -> Option<f64> {
        self.motor.as_ref().and_then(Motor::front_axle_share)
    }

    /// The maker's top-speed limit, m/s.
    pub fn top_speed_limit_mps(&self) -> Option<f64> {
        self.top_speed_limit_mps
    }

    /// The same extension without a top-speed limit: the drive's own force at every speed.
    pub fn without_limit(&self) -> Self {
        Self {
            top_speed_limit_mps: None,
            ..self.clone()
        }
    }

    /// Whether the drive holds the limit at `speed_mps` (at it or above: Eq 13.4).
    #[inline]
    pub fn holds_limit(&self, speed_mps: f64) -> bool {
        self.top_speed_limit_mps.is_some_and(|l| speed_mps >= l)
    }
}
