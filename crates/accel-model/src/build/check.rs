//! What a vehicle's inputs refuse before it is built: the driven wheels given twice, the
//! extended physics' inputs under the paper's, an electric drive's figures on a car that is
//! not electric.

use super::VehicleInputs;
use crate::error::ModelError;
use crate::rules;
use crate::specs::{Physics, Powertrain};

impl VehicleInputs<'_> {
    /// What can be refused before the vehicle's base is known: the driven wheels given twice,
    /// under the paper's physics every input only the extended physics reads, and under the
    /// extended physics an electric drive's figures in the specs of a car that is not electric.
    ///
    /// # Errors
    /// Each refused input.
    pub fn check(&self) -> Result<(), Vec<ModelError>> {
        if self.specs.is_some() && self.driven_wheels.is_some() {
            // Under either physics: one place for the driven wheels, not two that may differ.
            return Err(vec![ModelError::invalid(
                "driven_wheels",
                "give it in specs.driven_wheels",
            )]);
        }
        if self.physics() == Physics::Extended {
            return self.check_powertrain();
        }
        let rule =
            "is only read by the extended physics: add \"physics\": {\"variant\": \"extended\"}";
        let extended_only = [
            self.gearing.is_some(),
            self.driven_wheels.is_some() && self.specs.is_none(),
            self.fuel.is_some(),
            self.transmission.is_some(),
            self.turbo.is_some(),
            self.motor.is_some(),
            self.top_speed_limit_kmh.is_some(),
        ];
        let extended_physics = [
            self.cg_height_to_wheelbase.is_some(),
            self.mass_factor.is_some(),
            self.mass_factor_per_ratio2.is_some(),
            self.shift_time_s.is_some(),
        ];
        // Names put together only for an input given: this runs for every vehicle built.
        let physics = rules::EXTENDED_PHYSICS.iter().map(|b| ("physics/", b.name));
        let electric = self.specs.map_or([false; 5], |s| {
            [
                s.max_torque_nm.is_some(),
                s.motors.is_some(),
                s.reduction_ratio.is_some(),
                s.battery_power_kw.is_some(),
                s.front_axle_share.is_some(),
            ]
        });
        let specs = rules::ELECTRIC_SPECS.iter().map(|b| ("specs/", b.name));
        let errors: Vec<ModelError> = rules::EXTENDED_ONLY
            .iter()
            .map(|n| ("", *n))
            .zip(extended_only)
            .chain(physics.zip(extended_physics))
            .chain(specs.zip(electric))
            .filter(|&(_, given)| given)
            .map(|((owner, name), _)| ModelError::invalid(format!("{owner}{name}"), rule))
            .collect();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }

    /// The specs of a car that is not electric refuse what only an electric drive has, as a
    /// fleet row does, and a torque (a combustion engine's is `gearing.max_torque_nm`):
    /// nothing given is left unread.
    fn check_powertrain(&self) -> Result<(), Vec<ModelError>> {
        let Some(s) = self.specs.filter(|s| s.powertrain != Some(Powertrain::Bev)) else {
            return Ok(());
        };
        let given = [
            s.motors.is_some(),
            s.reduction_ratio.is_some(),
            s.battery_power_kw.is_some(),
            s.front_axle_share.is_some(),
        ];
        let mut errors: Vec<ModelError> = rules::ELECTRIC_ONLY
            .iter()
            .zip(given)
            .filter(|&(_, given)| given)
            .map(|(b, _)| {
                ModelError::invalid(format!("specs/{}", b.name), rules::ELECTRIC_ONLY_RULE)
            })
            .collect();
        if s.max_torque_nm.is_some() {
            errors.push(ModelError::invalid(
                "specs/max_torque_nm",
                "is an electric car's system torque: give powertrain bev (a combustion engine's is gearing.max_torque_nm)",
            ));
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }
}
