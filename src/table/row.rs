//! One row of the table into a model vehicle: each column's range is the model input's
//! (`accel_model::rules`, in the column's unit), each word the model's vocabulary.

use std::sync::Arc;

use super::{BadCell, Columns};
use accel_model::dynamics::extended::DrivenAxle;
use accel_model::dynamics::vehicle::Vehicle;
use accel_model::rules::{self, Bound};
use accel_model::specs::electric;
use accel_model::specs::{
    vehicle_from_specs, Body, Fuel, GearingFigures, Physics, Powertrain, PublishedSpecs,
    Transmission,
};
use accel_model::vocabulary;

/// The table's wheel radius, in mm.
pub const R_DYN_MM: Bound = rules::WHEEL_RADIUS_M.scaled("r_dyn_mm", "mm", 1000.0);
/// The table's rated engine speed.
pub const RPM_AT_PMAX: Bound = rules::RATED_RPM.scaled("rpm_at_pmax", "rpm", 1.0);

/// The table's bounded columns (each in the column's unit).
pub const COLUMNS: &[Bound] = &[
    rules::POWER_KW,
    rules::EMPTY_MASS_KG,
    rules::WIDTH_M,
    rules::HEIGHT_M,
    rules::FINAL_DRIVE,
    R_DYN_MM,
    RPM_AT_PMAX,
    rules::RPM_AT_120KMH,
    rules::MAX_TORQUE_NM,
    rules::MOTORS,
    rules::REDUCTION_RATIO,
    rules::BATTERY_POWER_KW,
    rules::FRONT_AXLE_SHARE,
    rules::TOP_SPEED_LIMIT_KMH,
    rules::DRAG_COEFFICIENT,
];

/// A checked row: its id and its model vehicle.
#[derive(Debug, Clone)]
pub struct FleetRow {
    pub(super) id: String,
    pub(super) vehicle: Vehicle,
    pub(super) gearing: &'static str,
    pub(super) physics: Physics,
}

/// Parses one row into a vehicle.
///
/// # Errors
/// Every bad cell of the row, named by line and column.
pub fn parse_row(
    record: &csv::StringRecord,
    cols: &Arc<Columns>,
    line: u64,
    physics: Physics,
) -> Result<FleetRow, Vec<BadCell>> {
    let mut errors = Vec::new();
    let id = record.get(0).unwrap_or("").to_owned();
    // Each column's range is the model input's (accel_model::rules), in the column's unit.
    let mut number = |bound: Bound, required: bool| -> Option<f64> {
        let name = bound.name;
        match cols.get(record, name) {
            None => {
                if required {
                    errors.push(BadCell::at(line, name, "is required"));
                }
                None
            }
            Some(s) => match s.parse::<f64>() {
                Ok(v) if bound.holds(v) => Some(v),
                _ => {
                    let rule = format!("must be a number in {} (got {s:?})", bound.interval());
                    errors.push(BadCell::at(line, name, &rule));
                    None
                }
            },
        }
    };
    let power_kw = number(rules::POWER_KW, true);
    let empty_mass_kg = number(rules::EMPTY_MASS_KG, true);
    let width_m = number(rules::WIDTH_M, true);
    let height_m = number(rules::HEIGHT_M, true);
    let final_drive = number(rules::FINAL_DRIVE, false);
    let r_dyn_mm = number(R_DYN_MM, false);
    let rated_rpm = number(RPM_AT_PMAX, false);
    let rpm_120 = number(rules::RPM_AT_120KMH, false);
    let max_torque_nm = number(rules::MAX_TORQUE_NM, false);
    let motors = number(rules::MOTORS, false);
    let reduction_ratio = number(rules::REDUCTION_RATIO, false);
    let battery_power_kw = number(rules::BATTERY_POWER_KW, false);
    let front_axle_share = number(rules::FRONT_AXLE_SHARE, false);
    let top_speed_limit_kmh = number(rules::TOP_SPEED_LIMIT_KMH, false);
    let drag_coefficient = number(rules::DRAG_COEFFICIENT, false);
    let mut word = |name: &str, required: bool| -> Option<String> {
        match cols.get(record, name) {
            None if required => {
                errors.push(BadCell::at(line, name, "is required"));
                None
            }
            other => other.map(str::to_ascii_lowercase),
        }
    };
    let drive = word("wheel_drive", true);
    let body = word("carbody", true);
    let fuel = word("fuel", false);
    let transmission = word("transmission", false);
    let turbo = word("turbo", false);
    let powertrain = word("powertrain", false);
    let ratios = cols.get(record, "gear_ratios");
    // Each cell read by the model's vocabulary; a refused word is named by line and column.
    let e = &mut errors;
    let driven = drive
        .as_deref()
        .and_then(|d| cell(e, line, "wheel_drive", vocabulary::read(d)));
    let body = body
        .as_deref()
        .and_then(|b| cell(e, line, "carbody", vocabulary::read(b)));
    let fuel = cell(
        e,
        line,
        "fuel",
        fuel.as_deref().map_or(Ok(Fuel::Petrol), vocabulary::read),
    );
    let transmission = cell(
        e,
        line,
        "transmission",
        transmission
            .as_deref()
            .map_or(Ok(Transmission::Manual), vocabulary::read),
    );
    let turbo = cell(e, line, "turbo", vocabulary::turbo(turbo.as_deref()));
    let powertrain = cell(
        e,
        line,
        "powertrain",
        powertrain
            .as_deref()
            .map_or(Ok(Powertrain::Ice), vocabulary::read),
    );
    let bev = powertrain == Some(Powertrain::Bev);
    // In range (read above) and whole: the model's rule for a count of motors.
    let motors = motors.and_then(|n| match electric::motors("motors", n) {
        Ok(n) => Some(n),
        Err(err) => {
            let rule = match &err {
                accel_model::ModelError::Invalid { rule, .. } => rule.clone(),
                other => other.to_string(),
            };
            e.push(BadCell::at(line, "motors", &rule));
            None
        }
    });
    // What only an electric drive has (the model's list, in its order), and what it has not.
    let electric_only = [
        motors.is_some(),
        reduction_ratio.is_some(),
        battery_power_kw.is_some(),
        front_axle_share.is_some(),
    ];
    if !bev {
        for (b, _) in rules::ELECTRIC_ONLY
            .iter()
            .zip(electric_only)
            .filter(|&(_, g)| g)
        {
            e.push(BadCell::at(line, b.name, rules::ELECTRIC_ONLY_RULE));
        }
    }
    if ratios.is_some() && bev {
        e.push(BadCell::at(
            line,
            "gear_ratios",
            "an electric car has one reduction: give reduction_ratio",
        ));
    }
    let gear_ratios = ratios.and_then(|s| cell(e, line, "gear_ratios", vocabulary::gear_ratios(s)));
    if !errors.is_empty() {
        return Err(errors);
    }
    // Gearing when ratios, wheel radius and rated rpm are known (docs/model.md §11).
    let gearing = match (gear_ratios, r_dyn_mm, rated_rpm) {
        (Some(g), Some(r), Some(n)) => GearingFigures::from_table(g, r, n, final_drive, rpm_120),
        _ => None,
    };
    let gearing_note = match (&gearing, final_drive, bev) {
        (_, _, true) => match (reduction_ratio, top_speed_limit_kmh) {
            (Some(_), _) => "one reduction, given",
            (None, Some(_)) => "one reduction, from top_speed_limit_kmh",
            (None, None) => "one reduction, typical",
        },
        (None, _, _) => "none",
        (Some(_), Some(_), _) => "given",
        (Some(_), None, _) => "final drive from rpm_at_120kmh",
    };
    let specs = PublishedSpecs {
        power_kw: power_kw.unwrap_or_default(),
        empty_mass_kg: empty_mass_kg.unwrap_or_default(),
        body: body.unwrap_or(Body::Sedan),
        width_m: width_m.unwrap_or_default(),
        height_m: height_m.unwrap_or_default(),
        driven: driven.unwrap_or(DrivenAxle::Front),
        fuel: fuel.unwrap_or(Fuel::Petrol),
        transmission: transmission.unwrap_or(Transmission::Manual),
        turbo: turbo.unwrap_or(false),
        gearing,
        max_torque_nm,
        powertrain: powertrain.unwrap_or(Powertrain::Ice),
        motors,
        reduction_ratio,
        wheel_radius_m: if bev {
            r_dyn_mm.map(|r| r / 1000.0)
        } else {
            None
        },
        top_speed_limit_kmh,
        drag_coefficient,
        battery_power_kw,
        front_axle_share,
    };
    match vehicle_from_specs(&specs, physics) {
        Ok((vehicle, _)) => Ok(FleetRow {
            id,
            vehicle,
            gearing: if physics == Physics::Paper {
                "not used"
            } else {
                gearing_note
            },
            physics,
        }),
        Err(e) => {
            // The model names its own field (`gearing/gear_ratios/4`): point at the column.
            let field = e.field();
            let column = match field.split('/').collect::<Vec<_>>().as_slice() {
                ["gearing", "gear_ratios", ..] => "gear_ratios",
                ["gearing", "final_drive"] => "final_drive",
                ["gearing", "wheel_radius_m"] => "r_dyn_mm",
                ["gearing", "rated_rpm" | "max_rpm" | "launch_rpm"] => "rpm_at_pmax",
                ["gearing", "max_torque_nm"] | ["motor", "max_torque_nm"] => "max_torque_nm",
                ["motor", "reduction_ratio"] => "reduction_ratio",
                ["motor", "wheel_radius_m"] => "r_dyn_mm",
                ["motor", "motors"] => "motors",
                ["motor", "battery_power_kw"] => "battery_power_kw",
                ["motor", "front_axle_share"] => "front_axle_share",
                ["top_speed_limit_kmh"] => "top_speed_limit_kmh",
                ["drag_coefficient"] => "drag_coefficient",
                ["power_kw"] => "power_kw",
                ["empty_mass_kg" | "mass_kg"] => "empty_mass_kg",
                ["width_m"] => "width_m",
                ["height_m"] => "height_m",
                _ => "",
            };
            let detail = match &e {
                accel_model::ModelError::Invalid { rule, .. } => format!("{field}: {rule}"),
                other => other.to_string(),
            };
            Err(vec![BadCell::at(line, column, &detail)])
        }
    }
}

/// The value of a cell the model read, or its refusal recorded at `line`, `column`.
fn cell<T>(
    errors: &mut Vec<BadCell>,
    line: u64,
    column: &str,
    read: Result<T, String>,
) -> Option<T> {
    read.map_err(|rule| errors.push(BadCell::at(line, column, &rule)))
        .ok()
}

impl FleetRow {
    /// The row's id (its first cell).
    pub fn id(&self) -> &str {
        &self.id
    }

    /// The row's model vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }
}
