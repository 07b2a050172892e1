//! The vehicle's extended physics and published specifications as the API takes them
//! (docs/api.md, "Physics beyond the paper"), and their translation to the model's
//! [`Extension`] with every estimated value reported.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::http::error::FieldError;
use accel_model::dynamics::extended::{DrivenAxle, Extension, ExtensionSpec, Gearing, GearingSpec};
use accel_model::specs::{
    default_extension, extension_estimates, Body, Estimate, Fuel, GearingFigures, Physics,
    PublishedSpecs, Transmission,
};

/// Which model the vehicle runs, and the extended physics' parameters (each optional, with
/// the defaults of docs/model.md §11). Absent: the paper's model, bit for bit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PhysicsRequest {
    /// `paper` (the paper's model) or `extended` (docs/model.md §10).
    pub variant: Physics,
    /// Centre-of-gravity height over wheelbase `h/L`, in [0, 0.5] (default 0.25; 0: no
    /// weight transfer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_height_to_wheelbase: Option<f64>,
    /// Mass factor `δ_0` (rotating inertia of wheels and driveline), in [1, 2] (default
    /// 1.04).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_factor: Option<f64>,
    /// The engine's share `k` of `δ = δ_0 + k·(i_g·i_f)²`, in [0, 0.01] (default 0.001 with
    /// gearing; needs gearing unless 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_factor_per_ratio2: Option<f64>,
    /// Time without traction at each gear change, s, in [0, 3] (default: manual 0.3,
    /// automatic 0.1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shift_time_s: Option<f64>,
}

impl PhysicsRequest {
    /// `variant` with every parameter at its default.
    pub fn of(variant: Physics) -> Self {
        Self {
            variant,
            cg_height_to_wheelbase: None,
            mass_factor: None,
            mass_factor_per_ratio2: None,
            shift_time_s: None,
        }
    }
}

/// Gearing (extended physics only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct GearingRequest {
    /// Gear ratios, first gear first, 1–12 of them, each in (0, 10].
    #[schema(min_items = 1, max_items = 12)]
    pub gear_ratios: Vec<f64>,
    /// Final drive ratio, in (0, 10].
    pub final_drive: f64,
    /// Dynamic rolling radius of the driven wheels, m, in [0.15, 0.8].
    pub wheel_radius_m: f64,
    /// Engine speed at rated power, rpm, in [1000, 20000].
    pub rated_rpm: f64,
    /// Highest engine speed, rpm (default: rated × 1.05 petrol, × 1.2 diesel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_rpm: Option<f64>,
    /// Engine speed held while the clutch slips at launch, rpm (default rated × 0.7).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub launch_rpm: Option<f64>,
    /// Peak engine torque, N·m (the launch limit), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque_nm: Option<f64>,
    /// The boost plateau of a turbocharged engine: peak torque over the torque at rated
    /// power, in [1, 2] (default 1.3 with `"turbo": true`; given, the engine is turbocharged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boost_torque_ratio: Option<f64>,
}

/// A vehicle by its published specifications: the service estimates mass, frontal area,
/// drag coefficient, axle share and efficiency (docs/model.md §11) and reports each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SpecsRequest {
    /// Rated engine power, kW.
    pub power_kw: f64,
    /// Empty mass, kg (75 kg are added for driver and fuel).
    pub empty_mass_kg: f64,
    /// Body type.
    pub body: Body,
    /// Width, m.
    pub width_m: f64,
    /// Height, m.
    pub height_m: f64,
    /// Driven wheels.
    pub driven_wheels: DrivenAxle,
}

/// What the extended physics needs of a vehicle besides its model inputs.
pub struct ExtendedInputs<'a> {
    /// `vehicle.physics`.
    pub physics: &'a PhysicsRequest,
    /// Driven wheels, if known.
    pub driven: Option<DrivenAxle>,
    /// The tractive axle fraction (for the default driven wheels).
    pub tractive_axle_fraction: f64,
    /// Fuel, gearbox, gearing, if known.
    pub fuel: Option<Fuel>,
    /// Gearbox.
    pub transmission: Option<Transmission>,
    /// Turbocharged, if said.
    pub turbo: Option<bool>,
    /// Gearing.
    pub gearing: Option<&'a GearingRequest>,
}

/// The extension and its estimated values, or the field errors (below `base`, the vehicle's
/// pointer).
///
/// # Errors
/// Each invalid field, named by its pointer.
pub fn extension(
    inputs: &ExtendedInputs<'_>,
    base: &str,
) -> Result<(Extension, Vec<Estimate>), Vec<FieldError>> {
    let mut estimates = Vec::new();
    let driven: DrivenAxle = match inputs.driven {
        Some(d) => d,
        None => {
            let all = inputs.tractive_axle_fraction >= 1.0;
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
    let fuel: Fuel = inputs.fuel.unwrap_or(Fuel::Petrol);
    let transmission: Transmission = inputs.transmission.unwrap_or(Transmission::Manual);
    let figures = inputs.gearing.map(|g| GearingFigures {
        gear_ratios: g.gear_ratios.clone(),
        final_drive: g.final_drive,
        wheel_radius_m: g.wheel_radius_m,
        rated_rpm: g.rated_rpm,
    });
    let gbase = format!("{base}/gearing");
    let field_err =
        |prefix: &str, e: accel_model::ModelError| vec![FieldError::from_model(prefix, &e)];
    let boost = inputs.gearing.and_then(|g| g.boost_torque_ratio);
    if boost.is_some() && inputs.turbo == Some(false) {
        return Err(vec![FieldError::new(
            &format!("{gbase}/boost_torque_ratio"),
            "is a turbocharged engine's: not with \"turbo\": false",
        )]);
    }
    let mut spec: ExtensionSpec = default_extension(
        driven,
        fuel,
        transmission,
        inputs.turbo.unwrap_or(false) || boost.is_some(),
        figures.as_ref(),
        inputs.gearing.and_then(|g| g.max_torque_nm),
    )
    .map_err(|e| {
        // default_extension names gearing fields as `gearing/...`.
        field_err(base, e)
    })?;
    // Explicit gearing speeds replace the defaults.
    if let (Some(g), Some(req)) = (spec.gearing.clone(), inputs.gearing) {
        if req.max_rpm.is_some() || req.launch_rpm.is_some() || boost.is_some() {
            spec.gearing = Some(
                Gearing::new(GearingSpec {
                    gear_ratios: g.gear_ratios().to_vec(),
                    final_drive: g.final_drive(),
                    wheel_radius_m: g.wheel_radius_m(),
                    rated_rpm: g.rated_rpm(),
                    max_rpm: req.max_rpm.unwrap_or(g.max_rpm()),
                    launch_rpm: req.launch_rpm.unwrap_or(g.launch_rpm()),
                    curve: g.curve(),
                    boost_torque_ratio: boost.or(g.boost_torque_ratio()),
                    max_torque_nm: g.max_torque_nm(),
                })
                .map_err(|e| field_err(&gbase, e))?,
            );
        }
    }
    let p = inputs.physics;
    if let Some(v) = p.cg_height_to_wheelbase {
        spec.cg_height_to_wheelbase = v;
    }
    if let Some(v) = p.mass_factor {
        spec.mass_factor_base = v;
    }
    if let Some(v) = p.mass_factor_per_ratio2 {
        if v > 0.0 && spec.gearing.is_none() {
            return Err(vec![FieldError::new(
                &format!("{base}/physics/mass_factor_per_ratio2"),
                "needs vehicle.gearing (the overall ratio of the gear engaged)",
            )]);
        }
        spec.mass_factor_per_ratio2 = v;
    }
    if let Some(v) = p.shift_time_s {
        spec.shift_time_s = v;
    }
    let given = |f: &str| match f {
        "physics/cg_height_to_wheelbase" => p.cg_height_to_wheelbase.is_some(),
        "physics/mass_factor" => p.mass_factor.is_some(),
        "physics/mass_factor_per_ratio2" => p.mass_factor_per_ratio2.is_some(),
        "physics/shift_time_s" => p.shift_time_s.is_some(),
        "gearing/max_rpm" => inputs.gearing.is_some_and(|g| g.max_rpm.is_some()),
        "gearing/launch_rpm" => inputs.gearing.is_some_and(|g| g.launch_rpm.is_some()),
        "gearing/boost_torque_ratio" => boost.is_some(),
        _ => false,
    };
    estimates.extend(
        extension_estimates(&spec)
            .into_iter()
            .filter(|e| !given(e.field)),
    );
    let ext = Extension::new(spec).map_err(|e| field_err(&format!("{base}/physics"), e))?;
    Ok((ext, estimates))
}

/// The model's published specs from the request's, with the vehicle's fuel, gearbox and
/// gearing.
pub fn published_specs(
    s: &SpecsRequest,
    fuel: Option<Fuel>,
    transmission: Option<Transmission>,
    turbo: Option<bool>,
) -> PublishedSpecs {
    PublishedSpecs {
        power_kw: s.power_kw,
        empty_mass_kg: s.empty_mass_kg,
        body: s.body,
        width_m: s.width_m,
        height_m: s.height_m,
        driven: s.driven_wheels,
        fuel: fuel.unwrap_or(Fuel::Petrol),
        transmission: transmission.unwrap_or(Transmission::Manual),
        turbo: turbo.unwrap_or(false),
        gearing: None,
        max_torque_nm: None,
    }
}

/// The physics a request asks for (absent: the paper's).
pub fn variant(p: Option<&PhysicsRequest>) -> Physics {
    match p.map(|p| p.variant) {
        Some(Physics::Extended) => Physics::Extended,
        _ => Physics::Paper,
    }
}
