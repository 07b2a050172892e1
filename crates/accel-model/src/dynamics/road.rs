//! The road: friction, rolling resistance coefficients, altitude, grade profile (Eq 29).

use super::grade::GradeProfile;
use crate::error::ModelError;
use crate::rules;

/// The paper's tyre–pavement friction coefficient for good dry asphalt.
pub const DEFAULT_FRICTION: f64 = 0.6;
/// Rolling coefficient `C_r` (good asphalt, radial tyres).
pub const DEFAULT_CR: f64 = 1.25;
/// Rolling coefficient `c2`, per km/h.
pub const DEFAULT_C2: f64 = 0.0328;
/// Rolling coefficient `c3`.
pub const DEFAULT_C3: f64 = 4.575;

crate::vocabulary::words! {
    /// The road surface, for μ (docs/model.md §10.1).
    #[schema = "SurfaceName"]
    pub enum Surface {
        /// The paper's 0.6 ("good dry asphalt" with its tyres).
        Paper = "paper",
        /// Dry asphalt with modern tyres, 1.1 (the peak of current passenger tyres, 1.0–1.2;
        /// Wong's 0.8–0.9 is for the bias-ply tyres of the 1970s); chosen on the development
        /// data within that range. Peak coefficients: Wong, *Theory of Ground Vehicles*,
        /// Table 1.1.
        Dry = "dry",
        /// Wet asphalt, 0.6 (Wong 0.5–0.7).
        Wet = "wet",
        /// Packed snow, 0.2 (Wong 0.2).
        Snow = "snow",
        /// Ice, 0.1 (Wong 0.1).
        Ice = "ice",
    }
}

impl Surface {
    /// The peak friction coefficient μ.
    pub fn friction_coefficient(self) -> f64 {
        match self {
            Self::Paper | Self::Wet => DEFAULT_FRICTION,
            Self::Dry => 1.1,
            Self::Snow => 0.2,
            Self::Ice => 0.1,
        }
    }
}

/// Altitude coefficient `C_h = 1 − 8.5e−5·H`, `H` in m (Eq 29's air density correction).
///
/// ```
/// // The Smart Road at 600 m: 0.949 (the paper rounds to 0.95).
/// let ch = accel_model::dynamics::road::altitude_coefficient(600.0);
/// assert!((ch - 0.949).abs() < 1e-12);
/// ```
#[inline]
pub fn altitude_coefficient(altitude_m: f64) -> f64 {
    1.0 - 8.5e-5 * altitude_m
}

/// Everything that defines a road, unchecked: build a [`Road`] with [`Road::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct RoadSpec {
    /// The grade along the road.
    pub grade: GradeProfile,
    /// Tyre–pavement friction coefficient μ.
    pub friction_coefficient: f64,
    /// Rolling coefficient `C_r` (Eq 29, divided by 1000 there).
    pub rolling_cr: f64,
    /// Rolling coefficient `c2`, per km/h.
    pub rolling_c2: f64,
    /// Rolling coefficient `c3`.
    pub rolling_c3: f64,
    /// Altitude coefficient `C_h`.
    pub altitude_coefficient: f64,
}

impl RoadSpec {
    /// A road with this grade and the paper's defaults: μ = 0.6, `C_r` = 1.25, `c2` = 0.0328,
    /// `c3` = 4.575, `C_h` = 1 (sea level).
    pub fn with_grade(grade: GradeProfile) -> Self {
        Self {
            grade,
            friction_coefficient: DEFAULT_FRICTION,
            rolling_cr: DEFAULT_CR,
            rolling_c2: DEFAULT_C2,
            rolling_c3: DEFAULT_C3,
            altitude_coefficient: 1.0,
        }
    }
}

/// A valid road.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    spec: RoadSpec,
}

impl Road {
    /// Checks every field: `friction_coefficient` in (0, 1.5], `rolling_cr` in [0, 20],
    /// `rolling_c2` in [0, 1], `rolling_c3` in [0, 50], `altitude_coefficient` in (0.5, 1.1]
    /// (altitudes from about −1000 m to 5800 m). The grade profile is valid by construction.
    ///
    /// # Errors
    /// [`ModelError::Invalid`] naming the first field out of range.
    pub fn new(spec: RoadSpec) -> Result<Self, ModelError> {
        rules::FRICTION_COEFFICIENT.check(spec.friction_coefficient)?;
        rules::ROLLING_CR.check(spec.rolling_cr)?;
        rules::ROLLING_C2.check(spec.rolling_c2)?;
        rules::ROLLING_C3.check(spec.rolling_c3)?;
        rules::ALTITUDE_COEFFICIENT.check(spec.altitude_coefficient)?;
        Ok(Self { spec })
    }

    /// A flat road with the paper's defaults at sea level.
    pub fn flat() -> Self {
        Self {
            spec: RoadSpec::with_grade(GradeProfile::flat()),
        }
    }

    /// The checked parameters.
    pub fn spec(&self) -> &RoadSpec {
        &self.spec
    }

    /// The grade profile.
    pub fn grade(&self) -> &GradeProfile {
        &self.spec.grade
    }
}
