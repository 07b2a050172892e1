//! The catalogue: the 13 test vehicles of the paper's Table 1 (§8), the physics crate's
//! [`accel_model::table1`], or the vehicle files of a folder, validated when loaded; the cars
//! of the development tables of `vehicles/` join it at start (`crate::table::catalogue`).

use std::path::Path;

use serde::{Deserialize, Serialize};

use accel_model::dynamics::equilibrium_speed_mps;
use accel_model::dynamics::extended::DrivenAxle;
use accel_model::dynamics::grade::GradeProfile;
use accel_model::dynamics::road::{Road, RoadSpec};
use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};
use accel_model::specs::{default_surface, Body, Physics, Powertrain};
use accel_model::table1::{self, Row, TABLE_1};
use accel_model::units::mps_to_kmh;
use accel_model::vocabulary;

/// Most vehicle files read from a folder.
pub const MAX_FILES: usize = 10_000;

/// One vehicle file, as read from a folder (`--vehicles`); a built-in vehicle's is its row of
/// Table 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// Identifier: lowercase letters, digits and `-` (`dodge-intrepid-1995`).
    pub id: String,
    /// Name as printed (`1995 Dodge Intrepid`).
    pub name: String,
    /// Make.
    pub make: String,
    /// Model.
    pub model: String,
    /// Model year.
    pub year: u16,
    /// EPA class (`subcompact`, `compact`, `midsize`, `large`, `minivan`, `pickup`, `suv`).
    pub epa_class: String,
    /// Whether the class was inferred rather than read (Table 1's class cells are merged).
    pub epa_class_inferred: bool,
    /// Engine power as printed in hp.
    pub power_hp: f64,
    /// Engine power, kW (the model input).
    pub power_kw: f64,
    /// Efficiency η.
    pub efficiency: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Fraction of the mass on the tractive axle.
    pub tractive_axle_fraction: f64,
    /// Frontal area, m².
    pub frontal_area_m2: f64,
    /// Drag coefficient.
    pub drag_coefficient: f64,
    /// Where the values come from.
    pub source: String,
    /// Known faults of the source and other remarks.
    pub notes: Vec<String>,
}

impl From<&Row> for VehicleFile {
    fn from(r: &Row) -> Self {
        Self {
            id: r.id.into(),
            name: r.name.into(),
            make: r.make.into(),
            model: r.model.into(),
            year: r.year,
            epa_class: r.epa_class.into(),
            epa_class_inferred: true,
            power_hp: r.power_hp,
            power_kw: r.power_kw,
            efficiency: r.efficiency,
            mass_kg: r.mass_kg,
            tractive_axle_fraction: r.tractive_axle_fraction,
            frontal_area_m2: r.frontal_area_m2,
            drag_coefficient: r.drag_coefficient,
            source: table1::SOURCE.into(),
            notes: table1::NOTES
                .iter()
                .chain(&r.remark)
                .map(|n| (*n).into())
                .collect(),
        }
    }
}

/// What the list shows and filters a vehicle by, derived once when the vehicle is loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct Listing {
    /// What drives it: electric if its model vehicle has an electric drive.
    pub powertrain: Powertrain,
    /// The driven wheels, where known (a table's cars: their extended physics').
    pub wheel_drive: Option<DrivenAxle>,
    /// The body as the table gives it, where known.
    pub body: Option<String>,
    /// That body read through the vocabulary (the fleet table's `carbody` words), for the
    /// list's filter.
    pub body_kind: Option<Body>,
    /// The SPDX licence of its data.
    pub license: &'static str,
    /// The published 0–100 km/h time, s, where the table gives it.
    pub published_t0_100_s: Option<f64>,
    /// The published top speed, km/h, where the table gives it.
    pub published_vmax_kmh: Option<f64>,
    /// The physics it runs: extended if its model vehicle carries an extension.
    pub physics: Physics,
    /// Its equilibrium speed on a flat road at sea level, km/h, on the default surface of its
    /// physics (the paper's μ = 0.6, or dry asphalt for the extended physics).
    pub flat_road_equilibrium_speed_kmh: f64,
}

/// The licence of the paper's Table 1 as this project transcribed it (the repository's own).
pub const TABLE_1_LICENSE: &str = "MIT OR Apache-2.0";

/// What a source says of a vehicle beside its model inputs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Published {
    /// The body, as written.
    pub body: Option<String>,
    /// The 0–100 km/h time, s.
    pub t0_100_s: Option<f64>,
    /// The top speed, km/h.
    pub vmax_kmh: Option<f64>,
}

impl Listing {
    /// The listing of `vehicle`, its data under `license`: powertrain, drive, physics and flat
    /// road equilibrium speed from the model vehicle, the rest as published.
    pub fn of(vehicle: &Vehicle, license: &'static str, published: Published) -> Self {
        let ext = vehicle.extension();
        let physics = if ext.is_some() {
            Physics::Extended
        } else {
            Physics::Paper
        };
        let road = Road::new(RoadSpec {
            friction_coefficient: default_surface(physics).friction_coefficient(),
            ..RoadSpec::with_grade(GradeProfile::Constant(0.0))
        });
        // Every catalogue vehicle moves on a flat road (validated ranges guarantee F > R at rest).
        let flat_road_equilibrium_speed_kmh = road
            .ok()
            .and_then(|road| equilibrium_speed_mps(vehicle, &road, 0.0).ok())
            .map_or(0.0, mps_to_kmh);
        Self {
            powertrain: if ext.and_then(|e| e.motor()).is_some() {
                Powertrain::Bev
            } else {
                Powertrain::Ice
            },
            wheel_drive: ext.map(|e| e.axle()),
            body_kind: published
                .body
                .as_deref()
                .and_then(|b| vocabulary::read(&b.to_ascii_lowercase()).ok()),
            body: published.body,
            license,
            published_t0_100_s: published.t0_100_s,
            published_vmax_kmh: published.vmax_kmh,
            physics,
            flat_road_equilibrium_speed_kmh,
        }
    }
}

/// A catalogue vehicle: its file and the validated model vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The file as read.
    pub file: VehicleFile,
    /// The model vehicle (constant power factor β = 1); a table's car carries the extended
    /// physics of its specs.
    pub vehicle: Vehicle,
    /// What the list shows of it.
    pub listing: Listing,
}

/// A vehicle file that could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {field}: {message}")]
pub struct CatalogueError {
    /// The file.
    pub file: String,
    /// The field (`mass_kg`), or `.` for the file as a whole.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// The vehicles, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Catalogue {
    entries: Vec<Entry>,
}

impl Catalogue {
    /// The 13 vehicles of Table 1 ([`accel_model::table1`]), in the table's order.
    pub fn builtin() -> Self {
        Self {
            entries: TABLE_1
                .iter()
                .map(|row| {
                    let vehicle = row.vehicle();
                    Entry {
                        file: VehicleFile::from(row),
                        listing: Listing::of(&vehicle, TABLE_1_LICENSE, Published::default()),
                        vehicle,
                    }
                })
                .collect(),
        }
    }

    /// Every `*.json` file of `dir`, in name order.
    ///
    /// # Errors
    /// The first file that cannot be read, parsed or validated, naming the file and field.
    pub fn load_dir(dir: &Path) -> Result<Self, CatalogueError> {
        let err = |file: &str, message: String| CatalogueError {
            file: file.to_owned(),
            field: ".".into(),
            message,
        };
        let shown = dir.display().to_string();
        let mut names: Vec<_> = std::fs::read_dir(dir)
            .map_err(|e| err(&shown, e.to_string()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .take(MAX_FILES + 1)
            .collect();
        if names.len() > MAX_FILES {
            return Err(err(&shown, format!("more than {MAX_FILES} vehicle files")));
        }
        names.sort();
        let mut files = Vec::with_capacity(names.len());
        for path in names {
            let shown = path.display().to_string();
            let text = std::fs::read_to_string(&path).map_err(|e| err(&shown, e.to_string()))?;
            files.push((shown, text));
        }
        if files.is_empty() {
            return Err(err(&shown, "holds no *.json vehicle file".into()));
        }
        Self::from_files(files)
    }

    /// Parses and validates `(file name, JSON text)` pairs.
    ///
    /// # Errors
    /// The first bad file, naming it and the field; duplicate ids are an error too.
    pub fn from_files(
        files: impl IntoIterator<Item = (String, String)>,
    ) -> Result<Self, CatalogueError> {
        let mut entries: Vec<Entry> = Vec::new();
        for (name, text) in files {
            let de = &mut serde_json::Deserializer::from_str(&text);
            let file: VehicleFile =
                serde_path_to_error::deserialize(de).map_err(|e| CatalogueError {
                    file: name.clone(),
                    field: e.path().to_string(),
                    message: e.inner().to_string(),
                })?;
            let bad = |field: &str, message: String| CatalogueError {
                file: name.clone(),
                field: field.to_owned(),
                message,
            };
            if file.id.is_empty()
                || file.id.len() > 64
                || !file
                    .id
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-')
            {
                return Err(bad(
                    "id",
                    "must be 1–64 characters of a–z, 0–9 and -".into(),
                ));
            }
            if entries.iter().any(|e| e.file.id == file.id) {
                return Err(bad(
                    "id",
                    format!("{} is already used by another file", file.id),
                ));
            }
            let vehicle = Vehicle::new(VehicleSpec {
                power_kw: file.power_kw,
                efficiency: file.efficiency,
                mass_kg: file.mass_kg,
                tractive_axle_fraction: file.tractive_axle_fraction,
                frontal_area_m2: file.frontal_area_m2,
                drag_coefficient: file.drag_coefficient,
                power_factor: PowerFactor::FULL,
            })
            .map_err(|e| bad(e.field(), e.to_string()))?;
            entries.push(Entry {
                file,
                listing: Listing::of(&vehicle, TABLE_1_LICENSE, Published::default()),
                vehicle,
            });
        }
        Ok(Self { entries })
    }

    /// Adds `entry` after the others.
    ///
    /// # Errors
    /// Its id already used, as the message.
    pub fn push(&mut self, entry: Entry) -> Result<(), String> {
        if self.vehicle(&entry.file.id).is_some() {
            return Err(format!(
                "{} is already used by another vehicle",
                entry.file.id
            ));
        }
        self.entries.push(entry);
        Ok(())
    }

    /// The vehicle with this id.
    pub fn vehicle(&self, id: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.file.id == id)
    }

    /// Every vehicle, in file order.
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A built-in vehicle as a file of a folder.
    fn file_text(n: usize) -> String {
        serde_json::to_string_pretty(&Catalogue::builtin().entries()[n].file).unwrap()
    }

    #[test]
    fn builtin_holds_the_13_vehicles_of_table_1_under_their_ids() {
        let c = Catalogue::builtin();
        let ids: Vec<&str> = c.entries().iter().map(|e| e.file.id.as_str()).collect();
        // docs/model.md §8's identifiers, in Table 1's order.
        assert_eq!(
            ids,
            [
                "geo-metro-1996",
                "acura-integra-1995",
                "saturn-sl-1995",
                "mazda-protege-2001",
                "plymouth-neon-2001",
                "ford-taurus-1998",
                "honda-accord-1998",
                "bmw-740i-1995",
                "dodge-intrepid-1995",
                "ford-crown-victoria-1999",
                "ford-windstar-1998",
                "chevrolet-s10-1995",
                "chevrolet-blazer-1995",
            ]
        );
        let s10 = &c.vehicle("chevrolet-s10-1995").unwrap().file;
        assert_eq!(s10.notes.len(), 4, "the three of every row and its own");
        assert!(s10.notes[3].contains("195 hp"));
    }

    #[test]
    fn the_built_in_vehicles_written_as_files_read_back_as_the_built_in_catalogue() {
        let files = (0..TABLE_1.len()).map(|n| (format!("{n}.json"), file_text(n)));
        assert_eq!(Catalogue::from_files(files).unwrap(), Catalogue::builtin());
    }

    #[test]
    fn bad_files_name_the_file_and_the_field() {
        let good = file_text(0);
        let e = Catalogue::from_files([(
            "a.json".to_owned(),
            good.replace("\"mass_kg\": 1130.0", "\"mass_kg\": -5"),
        )])
        .unwrap_err();
        assert_eq!((e.file.as_str(), e.field.as_str()), ("a.json", "mass_kg"));
        let e = Catalogue::from_files([(
            "b.json".to_owned(),
            good.replace("\"mass_kg\"", "\"mass_kgs\""),
        )])
        .unwrap_err();
        assert_eq!(e.file, "b.json");
        assert!(e.message.contains("mass_kgs"), "{e}");
        let e = Catalogue::from_files([("c.json".to_owned(), good.replace("0.65", "\"x\""))])
            .unwrap_err();
        assert_eq!(e.field, "efficiency");
        let twice = [
            ("d.json".to_owned(), good.clone()),
            ("e.json".to_owned(), good),
        ];
        assert_eq!(Catalogue::from_files(twice).unwrap_err().file, "e.json");
    }
}
