//! A prediction as an answer row: its values ([`Cells`], also the Arrow columns'), and its
//! CSV line, a derived `Serialize` through the csv writer, whose field names are the header.

use std::sync::LazyLock;

use serde::{Serialize, Serializer};

use super::FleetRow;
use accel_model::dynamics::road::Road;
use accel_model::fleet::{predict, Prediction};
use accel_model::intervals;
use accel_model::numeric::Rounding;
use accel_model::specs::Physics;
use accel_model::vocabulary::Words;

/// One answer row.
pub struct PredictionRow<'a> {
    row: &'a FleetRow,
    prediction: Result<Prediction, String>,
}

/// The values of an answer row, in the order of the header; numbers to 4 decimals, none
/// where there is no value.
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

/// A number as the table writes it: the shortest text that reads back to it (`1300`, `9.866`).
#[derive(Clone, Copy, Default)]
struct Num(f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&self.0)
    }
}

/// The answer's CSV line: its field names are the header, in order.
#[derive(Serialize, Default)]
struct Line<'a> {
    id: &'a str,
    t0_100_s: Option<Num>,
    vmax_kmh: Option<Num>,
    t0_60mph_s: Option<Num>,
    x0_100_m: Option<Num>,
    crossover_kmh: Option<Num>,
    t0_100_s_low: Option<Num>,
    t0_100_s_high: Option<Num>,
    vmax_kmh_low: Option<Num>,
    vmax_kmh_high: Option<Num>,
    physics: &'a str,
    mass_kg: Num,
    frontal_area_m2: Num,
    drag_coefficient: Num,
    tractive_axle_fraction: Num,
    efficiency: Num,
    gearing: &'a str,
    note: &'a str,
}

impl<'a> From<&Cells<'a>> for Line<'a> {
    fn from(c: &Cells<'a>) -> Self {
        let p = c.predicted.map(|v| v.map(Num));
        let i = c.inputs.map(Num);
        Self {
            id: c.id,
            t0_100_s: p[0],
            vmax_kmh: p[1],
            t0_60mph_s: p[2],
            x0_100_m: p[3],
            crossover_kmh: p[4],
            t0_100_s_low: p[5],
            t0_100_s_high: p[6],
            vmax_kmh_low: p[7],
            vmax_kmh_high: p[8],
            physics: c.physics,
            mass_kg: i[0],
            frontal_area_m2: i[1],
            drag_coefficient: i[2],
            tractive_axle_fraction: i[3],
            efficiency: i[4],
            gearing: c.gearing,
            note: c.note.unwrap_or_default(),
        }
    }
}

/// A writer of answer lines: fields separated by commas, lines ended by `\n`.
fn writer(headers: bool) -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new()
        .has_headers(headers)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new())
}

/// The answer's header line, without its `\n` (the names of [`Line`]'s fields).
pub fn header() -> &'static str {
    static HEADER: LazyLock<String> = LazyLock::new(|| {
        let mut w = writer(true);
        w.serialize(Line::default()).expect("a Vec takes any line");
        let text = String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default();
        text.lines().next().unwrap_or_default().to_owned()
    });
    &HEADER
}

impl FleetRow {
    /// The prediction of this row on `road`.
    pub fn predict(&self, road: &Road, max_steps: usize) -> PredictionRow<'_> {
        PredictionRow {
            row: self,
            prediction: predict(&self.vehicle, road, max_steps).map_err(|e| e.to_string()),
        }
    }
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
                Some(intervals::of(ext, p.t0_100_s, p.vmax_kmh))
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
            physics: self.row.physics.word(),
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
}

/// The CSV lines of `rows` (no header; text quoted where RFC 4180 needs it).
pub fn lines(rows: &[PredictionRow<'_>]) -> csv::Result<Vec<u8>> {
    let mut w = writer(false);
    for row in rows {
        w.serialize(Line::from(&row.cells()))?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_header_is_the_line_fields_in_order() {
        assert_eq!(
            super::header(),
            "id,t0_100_s,vmax_kmh,t0_60mph_s,x0_100_m,crossover_kmh,t0_100_s_low,t0_100_s_high,vmax_kmh_low,vmax_kmh_high,physics,mass_kg,frontal_area_m2,drag_coefficient,tractive_axle_fraction,efficiency,gearing,note"
        );
    }
}
