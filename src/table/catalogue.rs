//! Catalogue vehicles from the development tables of `vehicles/` (`fleet-dev.csv`,
//! `ev-dev.csv`), read at start: each row a vehicle of the extended physics from its published
//! specifications, exactly as `POST /v1/fleet/predictions` builds that row, with its published
//! figures, its source and its licence.

use std::path::Path;
use std::sync::Arc;

use bytes::Bytes;

use super::{columns, parse_row, reader, BadCell};
use crate::catalogue::{Catalogue, CatalogueError, Entry, Listing, Published, VehicleFile};
use accel_model::specs::{Physics, Powertrain};

/// A table of the catalogue: its file, the SPDX id of its licence, the licence file beside it,
/// and the source of rows that name none.
#[derive(Debug, Clone, Copy)]
pub struct Table {
    /// The CSV file in the folder.
    pub file: &'static str,
    /// The SPDX licence id of its data.
    pub license: &'static str,
    /// The licence's text, beside the data (it must be there).
    pub license_file: &'static str,
    /// Where the data come from, for rows without a `source_url`.
    pub source: &'static str,
    /// The id's prefix for rows whose first cell is a number (the source's own id).
    pub id_prefix: &'static str,
}

/// The folder of the development tables when none is given (the repository's `vehicles/`).
pub const DEFAULT_TABLES: &str = "vehicles";

/// The development tables (vehicles/README.md).
pub const TABLES: [Table; 2] = [
    Table {
        file: "fleet-dev.csv",
        license: "EUPL-1.1",
        license_file: "LICENSE-EUPL-1.1-co2mpas_driver.txt",
        source: "EuroSegmentCar.csv of co2mpas-driver 1.3.4 (JRC), EUPL 1.1 or later",
        id_prefix: "jrc-",
    },
    Table {
        file: "ev-dev.csv",
        license: "CDLA-Permissive-2.0",
        license_file: "LICENSE-CDLA-Permissive-2.0-open-ev-data.txt",
        source: "open-ev-data (open-ev-data/open-ev-data-dataset, 2025-12-30), CDLA-Permissive-2.0",
        id_prefix: "",
    },
];

/// Most rows of one table.
const MAX_ROWS: usize = 10_000;

/// A name for a car from its cells: make, model and variant with the year where the table
/// gives them, else from its segment, body, year and power (`C-segment hatchback 2012,
/// 81 kW`).
fn name(get: &dyn Fn(&str) -> Option<String>, power_kw: f64) -> String {
    let year = get("year").or_else(|| get("release_year"));
    match (get("make"), get("model")) {
        (Some(make), Some(model)) => {
            let mut n = year.map_or_else(String::new, |y| format!("{y} "));
            n.push_str(&format!("{make} {model}"));
            if let Some(v) = get("variant").filter(|v| v != "Base") {
                n.push_str(&format!(" {v}"));
            }
            n
        }
        _ => {
            let segment = get("segment").map_or_else(String::new, |s| format!("{s}-segment "));
            let body = get("carbody").unwrap_or_else(|| "car".into());
            let year = year.map_or_else(String::new, |y| format!(" {y}"));
            format!("{segment}{body}{year}, {power_kw} kW")
        }
    }
}

/// `catalogue` and the cars of every development table in `dir` ([`TABLES`]), after its own.
///
/// # Errors
/// A table or its licence missing, a bad row, or an id already used.
pub fn with_tables(mut catalogue: Catalogue, dir: &Path) -> Result<Catalogue, CatalogueError> {
    for table in &TABLES {
        for e in load(dir, table)? {
            catalogue.push(e).map_err(|message| CatalogueError {
                file: dir.join(table.file).display().to_string(),
                field: "id".into(),
                message,
            })?;
        }
    }
    Ok(catalogue)
}

/// Bad cells as one line: `column: rule; …`.
fn text(cells: &[BadCell]) -> String {
    cells
        .iter()
        .map(|c| format!("{}: {}", c.column, c.rule))
        .collect::<Vec<_>>()
        .join("; ")
}

/// The vehicles of `table` in `dir`, in row order.
///
/// # Errors
/// The file or its licence missing, or a row the fleet endpoint would refuse, naming the file
/// and the cell.
pub fn load(dir: &Path, table: &Table) -> Result<Vec<Entry>, CatalogueError> {
    let path = dir.join(table.file);
    let shown = path.display().to_string();
    let err = |field: &str, message: String| CatalogueError {
        file: shown.clone(),
        field: field.into(),
        message,
    };
    if !dir.join(table.license_file).is_file() {
        return Err(err(
            ".",
            format!("its licence {} must be beside it", table.license_file),
        ));
    }
    let body = std::fs::read(&path).map_err(|e| err(".", e.to_string()))?;
    let mut rdr = reader(Bytes::from(body));
    let header = rdr.headers().map_err(|e| err(".", e.to_string()))?.clone();
    let index = |name: &str| header.iter().position(|h| h == name);
    let electric = index("powertrain").is_some() && index("top_speed_limit_kmh").is_none();
    // An electric car's published top speed is its maker's limit (vehicles/README.md): given.
    let mut header_read = header.clone();
    if electric {
        header_read.push_field("top_speed_limit_kmh");
    }
    let (cols, _) = columns(&header_read, &[]).map_err(|cells| err(".", text(&cells)))?;
    let cols = Arc::new(cols);
    let mut out = Vec::new();
    for (n, record) in rdr.records().enumerate() {
        let line = n as u64 + 2;
        if n >= MAX_ROWS {
            return Err(err(".", format!("more than {MAX_ROWS} rows")));
        }
        let record = record.map_err(|e| err(&format!("line {line}"), e.to_string()))?;
        let get = |name: &str| {
            index(name)
                .and_then(|i| record.get(i))
                .filter(|s| !s.is_empty())
                .map(str::to_owned)
        };
        let mut read = record.clone();
        if electric {
            read.push_field(&get("vmax_kmh").unwrap_or_default());
        }
        let row = parse_row(&read, &cols, line, Physics::Extended)
            .map_err(|cells| err(&format!("line {line}"), text(&cells)))?;
        let raw_id = row.id().to_owned();
        let id = if raw_id.bytes().all(|b| b.is_ascii_digit()) {
            format!("{}{raw_id}", table.id_prefix)
        } else {
            raw_id.clone()
        };
        let number = |name: &str| get(name).and_then(|s| s.parse::<f64>().ok());
        let vehicle = row.vehicle().clone();
        let s = vehicle.spec();
        let listing = Listing::of(
            &vehicle,
            table.license,
            Published {
                body: get("carbody"),
                t0_100_s: number("t0_100_s"),
                vmax_kmh: number("vmax_kmh"),
            },
        );
        let file = VehicleFile {
            id: id.clone(),
            name: name(&get, s.power_kw),
            make: get("make").unwrap_or_default(),
            model: get("model").unwrap_or_default(),
            year: get("year")
                .or_else(|| get("release_year"))
                .and_then(|y| y.parse().ok())
                .unwrap_or(0),
            epa_class: get("vehicle_type").unwrap_or_else(|| get("carbody").unwrap_or_default()),
            epa_class_inferred: true,
            power_hp: s.power_kw / 0.745_699_872,
            power_kw: s.power_kw,
            efficiency: s.efficiency,
            mass_kg: s.mass_kg,
            tractive_axle_fraction: s.tractive_axle_fraction,
            frontal_area_m2: s.frontal_area_m2,
            drag_coefficient: s.drag_coefficient,
            source: get("source_url").unwrap_or_else(|| table.source.into()),
            notes: vec![format!(
                "Row {} of vehicles/{}: the model's inputs estimated from its published specifications under the extended physics (docs/model.md §11{}).",
                raw_id,
                table.file,
                if listing.powertrain == Powertrain::Bev { ", docs/electric.md" } else { "" }
            )],
        };
        out.push(Entry {
            listing,
            file,
            vehicle,
        });
    }
    Ok(out)
}
