//! The extension a vehicle from published specs gets under the extended physics, and the
//! values it estimated (docs/model.md §11).

use super::*;
use crate::dynamics::extended::{EngineCurve, Gearing, GearingSpec};

/// The extension a vehicle gets under the extended physics from what is known of it.
///
/// # Errors
/// [`ModelError::Invalid`] naming a gearing field out of range.
pub fn default_extension(
    driven: DrivenAxle,
    fuel: Fuel,
    transmission: Transmission,
    turbo: bool,
    gearing: Option<&GearingFigures>,
    max_torque_nm: Option<f64>,
) -> Result<ExtensionSpec, ModelError> {
    let gearing = match gearing {
        None => None,
        Some(g) => {
            let (curve, max_fraction) = match fuel {
                Fuel::Petrol => (EngineCurve::Petrol, MAX_RPM_FRACTION_PETROL),
                Fuel::Diesel => (EngineCurve::Diesel, MAX_RPM_FRACTION_DIESEL),
            };
            rules::RATED_RPM.check_as("gearing/rated_rpm", g.rated_rpm)?;
            Some(
                Gearing::new(GearingSpec {
                    gear_ratios: g.gear_ratios.clone(),
                    final_drive: g.final_drive,
                    wheel_radius_m: g.wheel_radius_m,
                    rated_rpm: g.rated_rpm,
                    max_rpm: max_fraction * g.rated_rpm,
                    launch_rpm: LAUNCH_RPM_FRACTION * g.rated_rpm,
                    curve,
                    boost_torque_ratio: turbo.then_some(BOOST_TORQUE_RATIO),
                    max_torque_nm,
                })
                .map_err(|e| e.within("gearing"))?,
            )
        }
    };
    Ok(ExtensionSpec {
        axle: driven,
        cg_height_to_wheelbase: CG_HEIGHT_TO_WHEELBASE,
        mass_factor_base: MASS_FACTOR_BASE,
        mass_factor_per_ratio2: if gearing.is_some() {
            MASS_FACTOR_PER_RATIO2
        } else {
            0.0
        },
        gearing,
        motor: None,
        shift_time_s: match transmission {
            Transmission::Manual => SHIFT_TIME_MANUAL_S,
            Transmission::Automatic => SHIFT_TIME_AUTOMATIC_S,
        },
        top_speed_limit_mps: None,
    })
}

/// The estimated values of a default extension, for the answer.
pub fn extension_estimates(ext: &ExtensionSpec) -> Vec<Estimate> {
    let mut out = vec![
        Estimate {
            field: "physics/cg_height_to_wheelbase",
            value: ext.cg_height_to_wheelbase,
            rule: "0.25, centre-of-gravity height over wheelbase of passenger cars",
        },
        Estimate {
            field: "physics/mass_factor",
            value: ext.mass_factor_base,
            rule: "1.04, wheels and driveline (Wong)",
        },
    ];
    // No shifts without a gearbox: an electric drive has one reduction.
    if ext.motor.is_none() {
        out.push(Estimate {
            field: "physics/shift_time_s",
            value: ext.shift_time_s,
            rule: "by gearbox: manual 0.3 s, automatic 0.1 s",
        });
    }
    if ext.motor.is_some() {
        out.push(Estimate {
            field: "physics/mass_factor_per_ratio2",
            value: ext.mass_factor_per_ratio2,
            rule: "the rotors' share: motors × 0.05 kg·m² / (M·r²), per reduction squared",
        });
    }
    if let Some(g) = &ext.gearing {
        out.push(Estimate {
            field: "physics/mass_factor_per_ratio2",
            value: ext.mass_factor_per_ratio2,
            rule: "0.001 per overall ratio squared (the engine's rotating inertia)",
        });
        out.push(Estimate {
            field: "gearing/max_rpm",
            value: g.max_rpm(),
            rule: "rated rpm × 1.05 (petrol) or × 1.2 (diesel)",
        });
        out.push(Estimate {
            field: "gearing/launch_rpm",
            value: g.launch_rpm(),
            rule: "rated rpm × 0.7",
        });
        if let Some(tau) = g.boost_torque_ratio() {
            out.push(Estimate {
                field: "gearing/boost_torque_ratio",
                value: tau,
                rule: "turbocharged: peak torque 1.3 × the torque at rated power, held until the power reaches rated",
            });
        }
    }
    out
}
