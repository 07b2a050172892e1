//! The fleet table, in one place for both fleet endpoints and without HTTP: its columns, each
//! row read into a model vehicle with every bad cell named by line and column (through the
//! model's vocabulary and rule table), and each prediction written as an answer row, a
//! derived `Serialize` through the csv writer.

mod answer;
pub mod catalogue;
mod row;

pub use answer::{header, lines, Cells, PredictionRow};
pub use row::{parse_row, FleetRow, COLUMNS, RPM_AT_PMAX, R_DYN_MM};

use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{Road, RoadSpec, Surface};
use accel_model::specs::{default_surface, Physics};
use bytes::{Buf, Bytes};

/// The road a fleet table is predicted on: flat, with the friction of `surface` (by default
/// the physics' own, [`default_surface`]). `POST /v1/fleet/predictions` and the Python
/// package's `predict` both take it from here.
///
/// # Errors
/// None for a surface's friction (each is in range); the model's error otherwise.
pub fn road(physics: Physics, surface: Option<Surface>) -> Result<Road, accel_model::ModelError> {
    let surface = surface.unwrap_or(default_surface(physics));
    Road::new(RoadSpec {
        friction_coefficient: surface.friction_coefficient(),
        ..RoadSpec::with_grade(GradeProfile::flat())
    })
}

/// A cell, a row or the table refused: where, and the rule, for people.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadCell {
    /// The line (the header is line 1); none for the table as a whole.
    pub line: Option<u64>,
    /// The column's name (empty for the whole row).
    pub column: String,
    /// The rule broken.
    pub rule: String,
}

impl BadCell {
    /// The cell of `column` at `line` (the whole line when `column` is empty).
    pub fn at(line: u64, column: &str, rule: &str) -> Self {
        Self {
            line: Some(line),
            column: column.to_owned(),
            rule: rule.to_owned(),
        }
    }

    /// The table as a whole.
    pub fn table(rule: &str) -> Self {
        Self {
            line: None,
            column: String::new(),
            rule: rule.to_owned(),
        }
    }
}

/// A reader of a table's rows: cells trimmed, every row as long as the header.
pub type Reader = csv::Reader<bytes::buf::Reader<Bytes>>;

/// A reader of `body`'s rows (see [`Reader`]).
pub fn reader(body: Bytes) -> Reader {
    csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(false)
        .from_reader(body.reader())
}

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
const EXTRA: [&str; 8] = [
    "max_torque_nm",
    "powertrain",
    "motors",
    "reduction_ratio",
    "battery_power_kw",
    "front_axle_share",
    "top_speed_limit_kmh",
    "drag_coefficient",
];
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
/// Each required column that is missing, or a column given twice, at line 1.
pub fn columns(
    header: &csv::StringRecord,
    also: &[&'static str],
) -> Result<(Columns, Vec<String>), Vec<BadCell>> {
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
                    errors.push(BadCell::at(1, name, "the column is given twice"));
                }
            }
            None if TARGETS.contains(&name) => {}
            None => ignored.push(name.to_owned()),
        }
    }
    if header.is_empty() {
        errors.push(BadCell::at(1, "", "the header row is empty"));
    }
    for required in &KNOWN[..6] {
        if !cols.index.contains_key(required) {
            errors.push(BadCell::at(1, required, "this column is required"));
        }
    }
    if errors.is_empty() {
        Ok((cols, ignored))
    } else {
        Err(errors)
    }
}

/// The header row of a table being read, its columns (with `also`, as [`columns`]) and the
/// names of those ignored.
///
/// # Errors
/// At line 1 for a header that is not CSV, or as [`columns`].
pub fn read_header<R: std::io::Read>(
    reader: &mut csv::Reader<R>,
    also: &[&'static str],
) -> Result<(csv::StringRecord, Columns, Vec<String>), Vec<BadCell>> {
    let header = reader
        .headers()
        .map_err(|e| vec![BadCell::at(1, "", &format!("the header row: {e}"))])?
        .clone();
    let (cols, ignored) = columns(&header, also)?;
    Ok((header, cols, ignored))
}

/// The refusal of a row that is not CSV, at its line.
pub fn not_csv(e: &csv::Error) -> BadCell {
    let line = e.position().map_or(0, csv::Position::line);
    BadCell::at(line, "", &format!("not a CSV row: {e}"))
}

/// Most bad cells listed in a refusal.
pub const MAX_LISTED: usize = 1000;

/// A table's bad cells as they are found: the first [`MAX_LISTED`] kept, the others counted.
#[derive(Debug, Default)]
pub struct BadCells {
    listed: Vec<BadCell>,
    more: usize,
}

impl BadCells {
    /// One more bad cell.
    pub fn push(&mut self, e: BadCell) {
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
    /// The bad cells, then how many more were not listed.
    pub fn verdict(mut self, rows: usize) -> Result<(), Vec<BadCell>> {
        if rows == 0 && self.listed.is_empty() {
            self.listed
                .push(BadCell::at(2, "", "the table has a header but no rows"));
        }
        if self.more > 0 {
            self.listed.push(BadCell::table(&format!(
                "and {} more bad cells, not listed",
                self.more
            )));
        }
        if self.listed.is_empty() {
            Ok(())
        } else {
            Err(self.listed)
        }
    }
}
