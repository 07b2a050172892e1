//! The paper's Table 1, "Characteristics of Test Vehicles": the 13 test vehicles as printed,
//! their six model inputs (Eq 26–29: power, efficiency, mass, the tractive axle's share of it,
//! frontal area, drag coefficient), and what the printed table gets wrong. The physics tests
//! run on these; a service's catalogue is built from them.

use crate::dynamics::vehicle::{PowerFactor, Vehicle, VehicleSpec};

/// Where every row comes from.
pub const SOURCE: &str = "Rakha, H., Snare, M., Dion, F. (2004). Vehicle Dynamics Model for Estimating Maximum Light Duty Vehicle Acceleration Levels. Transportation Research Record. Table 1: Characteristics of Test Vehicles.";

/// What holds for every row.
pub const NOTES: [&str; 3] = [
    "Values as printed in Table 1: they are the paper's model inputs.",
    "The tractive-axle column is headed \"Mass on Tractive Axle (%)\" but holds fractions; stored as a fraction.",
    "The EPA-class cells are merged in the text extraction of Table 1 (Subcompact, Compact, Midsize, Large, Minivan, Pickup, SUV); the class is inferred from the row order and the vehicle.",
];

/// One row, as printed (the tractive-axle share as a fraction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Identifier: lowercase letters, digits and `-` (`dodge-intrepid-1995`).
    pub id: &'static str,
    /// Name as printed.
    pub name: &'static str,
    /// Make.
    pub make: &'static str,
    /// Model.
    pub model: &'static str,
    /// Model year.
    pub year: u16,
    /// EPA class, inferred (the table's class cells are merged): see [`NOTES`].
    pub epa_class: &'static str,
    /// Engine power as printed, hp.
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
    /// What this row alone gets wrong or leaves open.
    pub remark: Option<&'static str>,
}

impl Row {
    /// The row's model inputs, at full power (β = 1, Eq 27).
    pub fn spec(&self) -> VehicleSpec {
        VehicleSpec {
            power_kw: self.power_kw,
            efficiency: self.efficiency,
            mass_kg: self.mass_kg,
            tractive_axle_fraction: self.tractive_axle_fraction,
            frontal_area_m2: self.frontal_area_m2,
            drag_coefficient: self.drag_coefficient,
            power_factor: PowerFactor::FULL,
        }
    }

    /// The row's vehicle.
    ///
    /// # Panics
    /// Never: every row is a valid vehicle (a test builds each).
    pub fn vehicle(&self) -> Vehicle {
        Vehicle::new(self.spec()).expect("Table 1's rows are valid vehicles (tested)")
    }
}

/// The row of `id`.
pub fn row(id: &str) -> Option<&'static Row> {
    TABLE_1.iter().find(|r| r.id == id)
}

/// The vehicle of `id`: [`row`]'s [`Row::vehicle`].
///
/// ```
/// let v = accel_model::table1::vehicle("dodge-intrepid-1995").unwrap();
/// assert_eq!(v.spec().mass_kg, 2040.0);
/// ```
pub fn vehicle(id: &str) -> Option<Vehicle> {
    row(id).map(Row::vehicle)
}

/// The 13 rows, in the table's order.
pub const TABLE_1: [Row; 13] = [
    Row {
        id: "geo-metro-1996",
        name: "1996 Geo Metro Hatchback",
        make: "Geo",
        model: "Metro Hatchback",
        year: 1996,
        epa_class: "subcompact",
        power_hp: 55.0,
        power_kw: 41.0,
        efficiency: 0.65,
        mass_kg: 1130.0,
        tractive_axle_fraction: 0.38,
        frontal_area_m2: 1.88,
        drag_coefficient: 0.34,
        remark: None,
    },
    Row {
        id: "acura-integra-1995",
        name: "1995 Acura Integra SE",
        make: "Acura",
        model: "Integra SE",
        year: 1995,
        epa_class: "compact",
        power_hp: 142.0,
        power_kw: 105.9,
        efficiency: 0.68,
        mass_kg: 1670.0,
        tractive_axle_fraction: 0.515,
        frontal_area_m2: 1.94,
        drag_coefficient: 0.32,
        remark: None,
    },
    Row {
        id: "saturn-sl-1995",
        name: "1995 Saturn SL",
        make: "Saturn",
        model: "SL",
        year: 1995,
        epa_class: "compact",
        power_hp: 124.0,
        power_kw: 92.5,
        efficiency: 0.72,
        mass_kg: 1240.0,
        tractive_axle_fraction: 0.56,
        frontal_area_m2: 1.95,
        drag_coefficient: 0.33,
        remark: None,
    },
    Row {
        id: "mazda-protege-2001",
        name: "2001 Mazda Protégé LX 2.0",
        make: "Mazda",
        model: "Protégé LX 2.0",
        year: 2001,
        epa_class: "compact",
        power_hp: 130.0,
        power_kw: 97.0,
        efficiency: 0.7,
        mass_kg: 1610.0,
        tractive_axle_fraction: 0.525,
        frontal_area_m2: 2.04,
        drag_coefficient: 0.34,
        remark: None,
    },
    Row {
        id: "plymouth-neon-2001",
        name: "2001 Plymouth Neon",
        make: "Plymouth",
        model: "Neon",
        year: 2001,
        epa_class: "compact",
        power_hp: 132.0,
        power_kw: 98.5,
        efficiency: 0.75,
        mass_kg: 1650.0,
        tractive_axle_fraction: 0.495,
        frontal_area_m2: 2.07,
        drag_coefficient: 0.36,
        remark: Some("Table 1 says Plymouth Neon; the paper's text says Dodge Neon (the same car, sold under both brands)."),
    },
    Row {
        id: "ford-taurus-1998",
        name: "1998 Ford Taurus",
        make: "Ford",
        model: "Taurus",
        year: 1998,
        epa_class: "midsize",
        power_hp: 145.0,
        power_kw: 108.2,
        efficiency: 0.8,
        mass_kg: 1970.0,
        tractive_axle_fraction: 0.575,
        frontal_area_m2: 2.26,
        drag_coefficient: 0.3,
        remark: None,
    },
    Row {
        id: "honda-accord-1998",
        name: "1998 Honda Accord",
        make: "Honda",
        model: "Accord",
        year: 1998,
        epa_class: "midsize",
        power_hp: 150.0,
        power_kw: 111.9,
        efficiency: 0.75,
        mass_kg: 1770.0,
        tractive_axle_fraction: 0.61,
        frontal_area_m2: 2.12,
        drag_coefficient: 0.34,
        remark: None,
    },
    Row {
        id: "bmw-740i-1995",
        name: "1995 BMW 740i",
        make: "BMW",
        model: "740i",
        year: 1995,
        epa_class: "large",
        power_hp: 282.0,
        power_kw: 210.4,
        efficiency: 0.7,
        mass_kg: 2370.0,
        tractive_axle_fraction: 0.515,
        frontal_area_m2: 2.27,
        drag_coefficient: 0.32,
        remark: None,
    },
    Row {
        id: "dodge-intrepid-1995",
        name: "1995 Dodge Intrepid",
        make: "Dodge",
        model: "Intrepid",
        year: 1995,
        epa_class: "large",
        power_hp: 161.0,
        power_kw: 120.1,
        efficiency: 0.68,
        mass_kg: 2040.0,
        tractive_axle_fraction: 0.535,
        frontal_area_m2: 2.3,
        drag_coefficient: 0.31,
        remark: None,
    },
    Row {
        id: "ford-crown-victoria-1999",
        name: "1999 Ford Crown Victoria",
        make: "Ford",
        model: "Crown Victoria",
        year: 1999,
        epa_class: "large",
        power_hp: 200.0,
        power_kw: 149.2,
        efficiency: 0.7,
        mass_kg: 2300.0,
        tractive_axle_fraction: 0.59,
        frontal_area_m2: 2.44,
        drag_coefficient: 0.34,
        remark: None,
    },
    Row {
        id: "ford-windstar-1998",
        name: "1998 Ford Windstar LX",
        make: "Ford",
        model: "Windstar LX",
        year: 1998,
        epa_class: "minivan",
        power_hp: 200.0,
        power_kw: 149.2,
        efficiency: 0.65,
        mass_kg: 2270.0,
        tractive_axle_fraction: 0.55,
        frontal_area_m2: 2.73,
        drag_coefficient: 0.4,
        remark: None,
    },
    Row {
        id: "chevrolet-s10-1995",
        name: "1995 Chevy S-10",
        make: "Chevrolet",
        model: "S-10",
        year: 1995,
        epa_class: "pickup",
        power_hp: 155.0,
        power_kw: 145.47,
        efficiency: 0.72,
        mass_kg: 1930.0,
        tractive_axle_fraction: 0.605,
        frontal_area_m2: 2.31,
        drag_coefficient: 0.45,
        remark: Some("The row prints 155 hp but 145.47 kW (= 195 hp, the Blazer's value); 155 hp would be 115.6 kW. The printed kW value is the one the paper's model used, and is kept."),
    },
    Row {
        id: "chevrolet-blazer-1995",
        name: "1995 Chevy Blazer",
        make: "Chevrolet",
        model: "Blazer",
        year: 1995,
        epa_class: "suv",
        power_hp: 195.0,
        power_kw: 145.47,
        efficiency: 0.65,
        mass_kg: 2310.0,
        tractive_axle_fraction: 0.56,
        frontal_area_m2: 2.49,
        drag_coefficient: 0.45,
        remark: Some("195 hp × 0.746 = 145.47 kW, consistent."),
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_is_a_vehicle_with_an_identifier_of_its_own() {
        for (i, r) in TABLE_1.iter().enumerate() {
            Vehicle::new(r.spec()).unwrap();
            assert!(r
                .id
                .bytes()
                .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-'));
            assert!(r.id.ends_with(&r.year.to_string()), "{}", r.id);
            assert!(TABLE_1[..i].iter().all(|o| o.id != r.id));
        }
    }

    #[test]
    fn the_printed_power_agrees_with_the_model_input_but_where_remarked() {
        // 1 hp = 0.7457 kW; the S-10's row prints 155 hp beside the Blazer's 145.47 kW.
        for r in &TABLE_1 {
            let off = (r.power_hp * 0.7457 - r.power_kw).abs() / r.power_kw;
            assert_eq!(off > 0.01, r.id == "chevrolet-s10-1995", "{}: {off}", r.id);
        }
        assert!(row("chevrolet-s10-1995")
            .unwrap()
            .remark
            .unwrap()
            .contains("195 hp"));
    }
}
