//! The rows of a fleet table: which column holds what, one row into a model vehicle (every
//! bad cell named by line and column), one prediction into an answer row.

use std::fmt::Write as _;
use std::sync::Arc;

use crate::http::bounds::{RPM_AT_PMAX, R_DYN_MM};
use crate::http::common::Rounding;
use crate::http::encode::arrow::Column;
use crate::http::error::{ApiError, FieldError};
use accel_model::dynamics::extended::DrivenAxle;
use accel_model::dynamics::road::Road;
use accel_model::dynamics::vehicle::Vehicle;
use accel_model::fleet::{predict, Prediction};
use accel_model::intervals;
use accel_model::rules::{self, Bound};
use accel_model::specs::{
    vehicle_from_specs, Body, Fuel, GearingFigures, Physics, PublishedSpecs, Transmission,
};
use accel_model::vocabulary;

/// The answer's header row.
pub const OUTPUT_HEADER: &str = "id,t0_100_s,vmax_kmh,t0_60mph_s,x0_100_m,crossover_kmh,t0_100_s_low,t0_100_s_high,vmax_kmh_low,vmax_kmh_high,physics,mass_kg,frontal_area_m2,drag_coefficient,tractive_axle_fraction,efficiency,gearing,note";

/// The columns the service reads, by name.
const KNOWN: [&str; 14] = [
    "power_kw",
    "empty_mass_kg",
    "wheel_drive",
    "carbody",
    "width_m",
    "height_m",
    "fuel",
    "transmission",
    "turbo",
    "gear_ratios",
    "final_drive",
    "r_dyn_mm",
    "rpm_at_pmax",
    "rpm_at_120kmh",
];
/// Read when present (besides [`KNOWN`]).
const EXTRA: [&str; 1] = ["max_torque_nm"];
/// The target columns of the development table: allowed, not read.
const TARGETS: [&str; 3] = ["t0_100_s", "vmax_kmh", "v_at_pmax_rpm_top_gear_kmh"];

/// Where each known column is (index into the record).
#[derive(Debug, Clone, Default)]
pub struct Columns {
    index: std::collections::HashMap<&'static str, usize>,
}

impl Columns {
    /// The cell of column `name` in `record`, if the column is there and the cell not empty.
    pub fn get<'r>(&self, record: &'r csv::StringRecord, name: &str) -> Option<&'r str> {
        self.index
            .get(name)
            .and_then(|&i| record.get(i))
            .filter(|s| !s.is_empty())
    }
}

/// The columns of a header row, and the names of those ignored; `also` names columns an
/// endpoint reads beside the vehicle's (the SUMO distribution's `weight`).
///
/// # Errors
/// 422 naming each required column that is missing, or a column given twice.
pub fn columns(
    header: &csv::StringRecord,
    also: &[&'static str],
) -> Result<(Columns, Vec<String>), ApiError> {
    let mut cols = Columns::default();
    let mut ignored = Vec::new();
    let mut errors = Vec::new();
    for (i, name) in header.iter().enumerate().skip(1) {
        let known = KNOWN
            .iter()
            .chain(EXTRA.iter())
            .chain(also.iter())
            .find(|&&k| k == name);
        match known {
            Some(&k) => {
                if cols.index.insert(k, i).is_some() {
                    errors.push(FieldError::at_cell(1, name, "the column is given twice"));
                }
            }
            None if TARGETS.contains(&name) => {}
            None => ignored.push(name.to_owned()),
        }
    }
    if header.is_empty() {
        errors.push(FieldError::at_cell(1, "", "the header row is empty"));
    }
    for required in &KNOWN[..6] {
        if !cols.index.contains_key(required) {
            errors.push(FieldError::at_cell(1, required, "this column is required"));
        }
    }
    if errors.is_empty() {
        Ok((cols, ignored))
    } else {
        Err(ApiError::Invalid(errors))
    }
}

/// The header row of a table being read, its columns (with `also`, as [`columns`]) and the
/// names of those ignored.
///
/// # Errors
/// 422 at line 1 for a header that is not CSV, or as [`columns`].
pub fn read_header<R: std::io::Read>(
    reader: &mut csv::Reader<R>,
    also: &[&'static str],
) -> Result<(csv::StringRecord, Columns, Vec<String>), ApiError> {
    let header = reader
        .headers()
        .map_err(|e| {
            ApiError::Invalid(vec![FieldError::at_cell(
                1,
                "",
                &format!("the header row: {e}"),
            )])
        })?
        .clone();
    let (cols, ignored) = columns(&header, also)?;
    Ok((header, cols, ignored))
}

/// The refusal of a row that is not CSV, at its line.
pub fn not_csv(e: &csv::Error) -> FieldError {
    let line = e.position().map_or(0, csv::Position::line);
    FieldError::at_cell(line, "", &format!("not a CSV row: {e}"))
}

/// Most bad cells listed in a refusal.
pub const MAX_LISTED: usize = 1000;

/// A table's bad cells as they are found: the first [`MAX_LISTED`] kept, the others counted.
#[derive(Debug, Default)]
pub struct BadCells {
    listed: Vec<FieldError>,
    more: usize,
}

impl BadCells {
    /// One more bad cell.
    pub fn push(&mut self, e: FieldError) {
        if self.listed.len() < MAX_LISTED {
            self.listed.push(e);
        } else {
            self.more += 1;
        }
    }

    /// The table's verdict after `rows` rows: none bad, or the refusal listing them (a table
    /// of no rows is refused too).
    ///
    /// # Errors
    /// 422 listing the bad cells, then how many more were not listed.
    pub fn verdict(mut self, rows: usize) -> Result<(), ApiError> {
        if rows == 0 && self.listed.is_empty() {
            self.listed.push(FieldError::at_cell(
                2,
                "",
                "the table has a header but no rows",
            ));
        }
        if self.more > 0 {
            self.listed.push(FieldError::new(
                "",
                &format!("and {} more bad cells, not listed", self.more),
            ));
        }
        if self.listed.is_empty() {
            Ok(())
        } else {
            Err(ApiError::Invalid(self.listed))
        }
    }
}

/// A checked row: its id and its model vehicle.
#[derive(Debug, Clone)]
pub struct FleetRow {
    id: String,
    vehicle: Vehicle,
    gearing: &'static str,
    physics: Physics,
}

/// One answer row.
pub struct PredictionRow<'a> {
    row: &'a FleetRow,
    prediction: Result<Prediction, String>,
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
) -> Result<FleetRow, Vec<FieldError>> {
    let mut errors = Vec::new();
    let id = record.get(0).unwrap_or("").to_owned();
    // Each column's range is the model input's (accel_model::rules), in the column's unit.
    let mut number = |bound: Bound, required: bool| -> Option<f64> {
        let name = bound.name;
        match cols.get(record, name) {
            None => {
                if required {
                    errors.push(FieldError::at_cell(line, name, "is required"));
                }
                None
            }
            Some(s) => match s.parse::<f64>() {
                Ok(v) if bound.holds(v) => Some(v),
                _ => {
                    let rule = format!("must be a number in {} (got {s:?})", bound.interval());
                    errors.push(FieldError::at_cell(line, name, &rule));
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
    let mut word = |name: &str, required: bool| -> Option<String> {
        match cols.get(record, name) {
            None if required => {
                errors.push(FieldError::at_cell(line, name, "is required"));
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
    let gear_ratios = ratios.and_then(|s| cell(e, line, "gear_ratios", vocabulary::gear_ratios(s)));
    if !errors.is_empty() {
        return Err(errors);
    }
    // Gearing when ratios, wheel radius and rated rpm are known (docs/model.md §11).
    let gearing = match (gear_ratios, r_dyn_mm, rated_rpm) {
        (Some(g), Some(r), Some(n)) => GearingFigures::from_table(g, r, n, final_drive, rpm_120),
        _ => None,
    };
    let gearing_note = match (&gearing, final_drive) {
        (None, _) => "none",
        (Some(_), Some(_)) => "given",
        (Some(_), None) => "final drive from rpm_at_120kmh",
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
                ["gearing", "max_torque_nm"] => "max_torque_nm",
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
            Err(vec![FieldError::at_cell(line, column, &detail)])
        }
    }
}

/// The value of a cell the model read, or its refusal recorded at `line`, `column`.
fn cell<T>(
    errors: &mut Vec<FieldError>,
    line: u64,
    column: &str,
    read: Result<T, String>,
) -> Option<T> {
    read.map_err(|rule| errors.push(FieldError::at_cell(line, column, &rule)))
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

    /// The prediction of this row on `road`.
    pub fn predict(&self, road: &Road, max_steps: usize) -> PredictionRow<'_> {
        PredictionRow {
            row: self,
            prediction: predict(&self.vehicle, road, max_steps).map_err(|e| e.to_string()),
        }
    }
}

/// The values of an answer row, in the order of [`OUTPUT_HEADER`]; numbers to 4 decimals,
/// none where there is no value.
pub struct Cells<'a> {
    /// The row's id.
    pub id: &'a str,
    /// `t0_100_s`, `vmax_kmh`, `t0_60mph_s`, `x0_100_m`, `crossover_kmh`, and the 80 %
    /// intervals `t0_100_s_low`, `t0_100_s_high`, `vmax_kmh_low`, `vmax_kmh_high` (extended
    /// physics only).
    pub predicted: [Option<f64>; 9],
    /// `paper` or `extended`.
    pub physics: &'static str,
    /// `mass_kg`, `frontal_area_m2`, `drag_coefficient`, `tractive_axle_fraction`,
    /// `efficiency`.
    pub inputs: [f64; 5],
    /// Where the gearing came from.
    pub gearing: &'static str,
    /// Why a value is missing.
    pub note: Option<&'a str>,
}

impl PredictionRow<'_> {
    /// The row's values.
    pub fn cells(&self) -> Cells<'_> {
        let four = |v: f64| Rounding::to(Some(4)).of(v);
        let p = self.prediction.as_ref().ok();
        let s = self.row.vehicle.spec();
        // The 80 % intervals (docs/model.md §11.5) are those of the extended physics.
        let within = match (p, self.row.vehicle.extension()) {
            (Some(p), Some(ext)) if self.row.physics == Physics::Extended => {
                Some(intervals::of(ext.axle(), p.t0_100_s, p.vmax_kmh))
            }
            _ => None,
        };
        Cells {
            id: &self.row.id,
            predicted: [
                p.and_then(|p| p.t0_100_s),
                p.map(|p| p.vmax_kmh),
                p.and_then(|p| p.t0_60mph_s),
                p.and_then(|p| p.x0_100_m),
                p.and_then(|p| p.crossover_kmh),
                within.and_then(|i| i.t0_100_s).map(|(lo, _)| lo),
                within.and_then(|i| i.t0_100_s).map(|(_, hi)| hi),
                within.map(|i| i.vmax_kmh.0),
                within.map(|i| i.vmax_kmh.1),
            ]
            .map(|v| v.map(four)),
            physics: match self.row.physics {
                Physics::Paper => "paper",
                Physics::Extended => "extended",
            },
            inputs: [
                s.mass_kg,
                s.frontal_area_m2,
                s.drag_coefficient,
                s.tractive_axle_fraction,
                s.efficiency,
            ]
            .map(four),
            gearing: self.row.gearing,
            note: match &self.prediction {
                Err(e) => Some(e),
                Ok(p) if p.t0_100_s.is_none() => Some("100 km/h is above the top speed"),
                Ok(_) => None,
            },
        }
    }

    /// Writes the answer row (numbers to 4 decimals; empty where there is no value; text
    /// quoted where RFC 4180 needs it).
    ///
    /// # Errors
    /// What the writer's `Vec` cannot take (nothing: it only grows).
    pub fn write_csv(&self, out: &mut csv::Writer<Vec<u8>>) -> csv::Result<()> {
        let c = self.cells();
        let mut number = String::new();
        let mut write_number = |out: &mut csv::Writer<Vec<u8>>, v: f64| {
            number.clear();
            let _ = write!(number, "{v}");
            out.write_field(&number)
        };
        out.write_field(c.id)?;
        for v in c.predicted {
            match v {
                Some(v) => write_number(out, v)?,
                None => out.write_field("")?,
            }
        }
        out.write_field(c.physics)?;
        for v in c.inputs {
            write_number(out, v)?;
        }
        out.write_field(c.gearing)?;
        out.write_field(c.note.unwrap_or_default())?;
        out.write_record(None::<&[u8]>)
    }
}

/// A writer of answer rows: fields separated by commas, rows ended by `\n`.
pub fn csv_writer() -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new())
}

/// Answer rows as Arrow columns, named and ordered as [`OUTPUT_HEADER`]: text, numbers (null
/// where the CSV cell is empty), the same values as the CSV's cells.
pub fn arrow_columns<'a>(cells: &[Cells<'a>]) -> Vec<Column<'a>> {
    let names: Vec<&'static str> = OUTPUT_HEADER.split(',').collect();
    let mut columns = vec![Column::Text(names[0], cells.iter().map(|c| c.id).collect())];
    for i in 0..9 {
        columns.push(Column::MaybeNumbers(
            names[1 + i],
            cells.iter().map(|c| c.predicted[i]).collect(),
        ));
    }
    columns.push(Column::Text(
        names[10],
        cells.iter().map(|c| c.physics).collect(),
    ));
    for i in 0..5 {
        columns.push(Column::Numbers(
            names[11 + i],
            cells.iter().map(|c| c.inputs[i]).collect(),
        ));
    }
    columns.push(Column::Text(
        names[16],
        cells.iter().map(|c| c.gearing).collect(),
    ));
    columns.push(Column::MaybeText(
        names[17],
        cells.iter().map(|c| c.note).collect(),
    ));
    columns
}
