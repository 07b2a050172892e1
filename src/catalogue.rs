//! The catalogue: the 13 test vehicles of the paper's Table 1 (§8), one JSON file each under
//! `vehicles/`, built into the binary and validated when loaded.

use std::path::Path;

use serde::{Deserialize, Serialize};

use accel_model::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};

/// The built-in files, `(file name, contents)`.
const BUILTIN: [(&str, &str); 13] = [
    (
        "geo-metro-1996.json",
        include_str!("../vehicles/geo-metro-1996.json"),
    ),
    (
        "acura-integra-1995.json",
        include_str!("../vehicles/acura-integra-1995.json"),
    ),
    (
        "saturn-sl-1995.json",
        include_str!("../vehicles/saturn-sl-1995.json"),
    ),
    (
        "mazda-protege-2001.json",
        include_str!("../vehicles/mazda-protege-2001.json"),
    ),
    (
        "plymouth-neon-2001.json",
        include_str!("../vehicles/plymouth-neon-2001.json"),
    ),
    (
        "ford-taurus-1998.json",
        include_str!("../vehicles/ford-taurus-1998.json"),
    ),
    (
        "honda-accord-1998.json",
        include_str!("../vehicles/honda-accord-1998.json"),
    ),
    (
        "bmw-740i-1995.json",
        include_str!("../vehicles/bmw-740i-1995.json"),
    ),
    (
        "dodge-intrepid-1995.json",
        include_str!("../vehicles/dodge-intrepid-1995.json"),
    ),
    (
        "ford-crown-victoria-1999.json",
        include_str!("../vehicles/ford-crown-victoria-1999.json"),
    ),
    (
        "ford-windstar-1998.json",
        include_str!("../vehicles/ford-windstar-1998.json"),
    ),
    (
        "chevrolet-s10-1995.json",
        include_str!("../vehicles/chevrolet-s10-1995.json"),
    ),
    (
        "chevrolet-blazer-1995.json",
        include_str!("../vehicles/chevrolet-blazer-1995.json"),
    ),
];

/// Most vehicle files read from a folder.
pub const MAX_FILES: usize = 10_000;

/// One vehicle file, as stored under `vehicles/`.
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

/// A catalogue vehicle: its file and the validated model vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The file as read.
    pub file: VehicleFile,
    /// The model vehicle (constant power factor β = 1).
    pub vehicle: Vehicle,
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
    /// The 13 vehicles of Table 1, built into the binary.
    ///
    /// # Panics
    /// Never for the shipped files: a test loads them.
    pub fn builtin() -> Self {
        Self::from_files(
            BUILTIN
                .iter()
                .map(|(n, c)| ((*n).to_owned(), (*c).to_owned())),
        )
        .expect("the built-in catalogue is valid (tested)")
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
            entries.push(Entry { file, vehicle });
        }
        Ok(Self { entries })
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
        // Every file in vehicles/ is built in.
        let on_disk = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/vehicles"))
            .unwrap()
            .count();
        assert_eq!(on_disk, BUILTIN.len());
    }

    #[test]
    fn rows_are_as_printed() {
        let c = Catalogue::builtin();
        let s10 = &c.vehicle("chevrolet-s10-1995").unwrap().file;
        assert_eq!(
            (s10.power_hp, s10.power_kw, s10.mass_kg),
            (155.0, 145.47, 1930.0)
        );
        assert!(s10.notes.iter().any(|n| n.contains("195 hp")));
        let i = &c.vehicle("dodge-intrepid-1995").unwrap().file;
        assert_eq!(
            (
                i.power_kw,
                i.efficiency,
                i.mass_kg,
                i.tractive_axle_fraction,
                i.frontal_area_m2,
                i.drag_coefficient
            ),
            (120.1, 0.68, 2040.0, 0.535, 2.30, 0.31)
        );
        // Power in kW is hp × 0.746 (the paper's factor) to the printed precision, but for
        // the S-10 row.
        for e in c
            .entries()
            .iter()
            .filter(|e| e.file.id != "chevrolet-s10-1995")
        {
            assert!(
                (e.file.power_hp * 0.746 - e.file.power_kw).abs() < 0.2,
                "{}",
                e.file.id
            );
        }
    }

    #[test]
    fn bad_files_name_the_file_and_the_field() {
        let good = BUILTIN[0].1.to_owned();
        let e = Catalogue::from_files([(
            "a.json".to_owned(),
            good.replace("\"mass_kg\": 1130", "\"mass_kg\": -5"),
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
