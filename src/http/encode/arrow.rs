//! A run as an Apache Arrow IPC stream (`application/vnd.apache.arrow.stream`): one record
//! batch, one column per entry of [`TRAJECTORY_COLUMNS`] (f64, the limit as utf8), the same
//! values as the JSON answer (scaled and rounded the same way, so a reader gets the very
//! same f64s), and the vehicle, the summary and the units as schema metadata. pyarrow,
//! polars and DuckDB read it in one call.

use std::collections::HashMap;
use std::sync::{Arc, LazyLock};

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt32Array};
use arrow_ipc::writer::StreamWriter;
use arrow_schema::{DataType, Field, Fields, Schema, SchemaRef};

use super::ipc::{schema_message, BatchWriter, Shape};
use super::trajectory::summary;
use super::{Values, TRAJECTORY_COLUMNS};
use crate::http::error::ApiError;
use crate::http::output::Rounding;
use crate::http::responses::VehicleRef;
use accel_model::dynamics::{Run, Trajectory};
use accel_model::intervals::Intervals;
use accel_model::vocabulary::Words;

/// The unit of each column, by its name's suffix.
pub fn unit_of(name: &str) -> &'static str {
    match name.rsplit('_').next() {
        Some("s") => "s",
        Some("m") => "m",
        Some("kmh") => "km/h",
        Some("mps2") => "m/s²",
        Some("percent") => "%",
        Some("n") => "N",
        Some("kg") => "kg",
        Some("m2") => "m²",
        _ => "",
    }
}

fn internal(e: impl std::fmt::Display) -> ApiError {
    ApiError::Internal(e.to_string())
}

/// The IPC stream of a run: its schema message (as [`TableStream::new`] writes it), then
/// one record batch written straight from the run's columns, each value scaled and rounded
/// as the JSON writer rounds it (a column's own cap, times: 9 decimals, first), then the end
/// marker. The bytes of [`table_body`] of the rounded columns (a test holds them equal),
/// without the columns built and copied in.
///
/// # Errors
/// 500 if Arrow refuses the schema (it does not), or if the limits' names overflow the
/// 32-bit offsets of a utf8 column (over 268 million rows: no run has the memory for it).
pub fn arrow_body(
    vehicle: &VehicleRef,
    run: &Run,
    d: Option<u8>,
    within: Option<Intervals>,
) -> Result<Vec<u8>, ApiError> {
    let t = &run.trajectory;
    let shapes: Vec<Shape> = TRAJECTORY_COLUMNS
        .iter()
        .map(|column| match column.values(t) {
            Values::Numbers { .. } => Shape::Float64,
            Values::Limits(limits) => Shape::Utf8 {
                bytes: limits.iter().map(|&l| l.word().len()).sum(),
            },
        })
        .collect();
    if shapes
        .iter()
        .any(|s| matches!(s, Shape::Utf8 { bytes } if i32::try_from(*bytes).is_err()))
    {
        return Err(internal(
            "the limit column overflows Arrow's 32-bit offsets",
        ));
    }
    let metadata = vec![
        ("vehicle", serde_json::to_string(vehicle).map_err(internal)?),
        (
            "summary",
            serde_json::to_string(&summary(run, d).with_intervals(within, d)).map_err(internal)?,
        ),
    ];
    let (fields, units) = &*TRAJECTORY_FIELDS;
    let schema = schema_of(fields.clone(), units.clone(), metadata);
    let head = schema_message(&schema).map_err(internal)?;
    let mut batch = BatchWriter::new(head, t.len(), &shapes);
    // A column's values scaled or rounded, before they are copied in.
    let mut scaled = Vec::with_capacity(t.len());
    for column in &TRAJECTORY_COLUMNS {
        match column.values(t) {
            Values::Numbers { values, scale } => {
                let digits = match column.max_decimals {
                    Some(max) => Some(d.unwrap_or(max).min(max)),
                    None => d,
                };
                scaled.clear();
                match digits {
                    None if scale == 1.0 => {
                        batch.float64(values);
                        continue;
                    }
                    // A loop of products alone: vectorised.
                    None => scaled.extend(values.iter().map(|&v| v * scale)),
                    Some(_) => {
                        let rounding = Rounding::to(digits);
                        scaled.extend(values.iter().map(|&v| rounding.of(v * scale)));
                    }
                }
                batch.float64(&scaled);
            }
            Values::Limits(limits) => batch.utf8(limits.iter().map(|&l| l.word())),
        }
    }
    Ok(batch.finish())
}

/// A column of a table answered as Arrow.
pub enum Column<'a> {
    /// f64 values.
    Numbers(&'a str, Vec<f64>),
    /// f64 values or none (null).
    MaybeNumbers(&'a str, Vec<Option<f64>>),
    /// Non-negative integers (an index).
    Index(&'a str, Vec<u32>),
    /// Strings.
    Text(&'a str, Vec<&'a str>),
    /// Strings or none (null).
    MaybeText(&'a str, Vec<Option<&'a str>>),
}

impl Column<'_> {
    /// Its name, Arrow type and whether it may hold nulls.
    fn kind(&self) -> (&str, DataType, bool) {
        match self {
            Self::Numbers(n, _) => (n, DataType::Float64, false),
            Self::MaybeNumbers(n, _) => (n, DataType::Float64, true),
            Self::Index(n, _) => (n, DataType::UInt32, false),
            Self::Text(n, _) => (n, DataType::Utf8, false),
            Self::MaybeText(n, _) => (n, DataType::Utf8, true),
        }
    }

    fn into_array(self) -> ArrayRef {
        match self {
            Self::Numbers(_, v) => Arc::new(Float64Array::from(v)),
            Self::MaybeNumbers(_, v) => Arc::new(Float64Array::from(v)),
            Self::Index(_, v) => Arc::new(UInt32Array::from(v)),
            Self::Text(_, v) => Arc::new(StringArray::from(v)),
            Self::MaybeText(_, v) => Arc::new(StringArray::from(v)),
        }
    }
}

/// The fields of a table shaped as `columns`, each column's unit (by its name, [`unit_of`])
/// in its field's metadata, and the JSON text of all of them (the schema's `units`).
fn fields_of(columns: &[Column<'_>]) -> (Fields, String) {
    let mut units = serde_json::Map::new();
    let fields: Fields = columns
        .iter()
        .map(|c| {
            let (name, data_type, nullable) = c.kind();
            let unit = unit_of(name);
            units.insert(name.into(), unit.into());
            let meta = HashMap::from([("unit".to_owned(), unit.to_owned())]);
            Field::new(name, data_type, nullable).with_metadata(meta)
        })
        .collect();
    (fields, serde_json::Value::Object(units).to_string())
}

/// The schema of `fields` with `metadata` (JSON texts) and the `units`.
fn schema_of(fields: Fields, units: String, metadata: Vec<(&str, String)>) -> Schema {
    let mut meta: HashMap<String, String> = metadata
        .into_iter()
        .map(|(k, v)| (k.to_owned(), v))
        .collect();
    meta.insert("units".to_owned(), units);
    Schema::new_with_metadata(fields, meta)
}

/// The fields of a trajectory's columns and their units, made once.
static TRAJECTORY_FIELDS: LazyLock<(Fields, String)> = LazyLock::new(|| {
    let shapes: Vec<Column<'_>> = TRAJECTORY_COLUMNS
        .iter()
        // The columns' kinds, read from a run without rows.
        .map(|column| match column.values(&Trajectory::default()) {
            Values::Numbers { .. } => Column::Numbers(column.name, Vec::new()),
            Values::Limits(_) => Column::Text(column.name, Vec::new()),
        })
        .collect();
    fields_of(&shapes)
});

/// An Arrow IPC stream written a record batch at a time (for answers streamed in chunks):
/// the schema first, then each batch's bytes as it is written, then the end marker.
pub struct TableStream {
    schema: Arc<Schema>,
    writer: StreamWriter<Vec<u8>>,
}

impl TableStream {
    /// A stream of batches shaped as `columns` (their values are not written), each column's
    /// unit (by its name, [`unit_of`]) in its field's metadata and all of them under `units`,
    /// with `metadata` (JSON texts) on the schema; and the schema's bytes.
    ///
    /// # Errors
    /// 500 if Arrow refuses the schema (it does not).
    pub fn new(
        columns: &[Column<'_>],
        metadata: Vec<(&str, String)>,
    ) -> Result<(Self, Vec<u8>), ApiError> {
        let (fields, units) = fields_of(columns);
        let schema = Arc::new(schema_of(fields, units, metadata));
        let mut writer = StreamWriter::try_new(Vec::new(), &schema).map_err(internal)?;
        let head = std::mem::take(writer.get_mut());
        Ok((Self { schema, writer }, head))
    }

    /// The bytes of one record batch of `columns` (of one length, as the schema has them).
    ///
    /// # Errors
    /// 500 if Arrow refuses the batch (columns of other kinds or lengths: a bug).
    pub fn batch(&mut self, columns: Vec<Column<'_>>) -> Result<Vec<u8>, ApiError> {
        let batch = record_batch(&self.schema, columns)?;
        let bytes: usize = batch
            .columns()
            .iter()
            .map(|a| a.get_array_memory_size())
            .sum();
        // Room for the batch at once (no regrowth while it is written).
        self.writer.get_mut().reserve(bytes + 512);
        self.writer.write(&batch).map_err(internal)?;
        Ok(std::mem::take(self.writer.get_mut()))
    }

    /// The end of the stream's bytes.
    ///
    /// # Errors
    /// 500 if Arrow cannot end it (it can).
    pub fn finish(mut self) -> Result<Vec<u8>, ApiError> {
        self.writer.finish().map_err(internal)?;
        Ok(std::mem::take(self.writer.get_mut()))
    }
}

/// The record batch of `columns` (of one length) on `schema`, as [`TableStream`] writes it.
///
/// # Errors
/// 500 if Arrow refuses the batch (columns of other kinds or lengths than the schema's: a
/// bug).
pub fn record_batch(schema: &SchemaRef, columns: Vec<Column<'_>>) -> Result<RecordBatch, ApiError> {
    let arrays: Vec<ArrayRef> = columns.into_iter().map(Column::into_array).collect();
    RecordBatch::try_new(schema.clone(), arrays).map_err(internal)
}

/// The schema of a fleet table's answer ([`fleet_columns`]), as the Arrow stream of
/// `POST /v1/fleet/predictions` has it.
pub fn fleet_schema() -> SchemaRef {
    static SCHEMA: LazyLock<SchemaRef> = LazyLock::new(|| {
        let (fields, units) = fields_of(&fleet_columns(&[]));
        Arc::new(schema_of(fields, units, Vec::new()))
    });
    SCHEMA.clone()
}

/// The IPC stream of one record batch of `columns` (of one length), as [`TableStream`] writes
/// it.
///
/// # Errors
/// 500 if Arrow refuses the batch (columns of different lengths: a bug).
pub fn table_body(
    columns: Vec<Column<'_>>,
    metadata: Vec<(&str, String)>,
) -> Result<Vec<u8>, ApiError> {
    let (mut stream, head) = TableStream::new(&columns, metadata)?;
    // One buffer for the whole stream: the batch is written after the schema, not copied.
    *stream.writer.get_mut() = head;
    let mut out = stream.batch(columns)?;
    out.extend_from_slice(&stream.finish()?);
    Ok(out)
}

/// A fleet table's answer rows as Arrow columns, named and ordered as the CSV header: text, numbers (null
/// where the CSV cell is empty), the same values as the CSV's cells.
pub fn fleet_columns<'a>(cells: &[crate::table::Cells<'a>]) -> Vec<Column<'a>> {
    let names: Vec<&'static str> = crate::table::header().split(',').collect();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::encode::testing::run_of;
    use crate::http::scenario::GradeRequest;
    use accel_model::dynamics::Limit;

    /// The run's columns as arrays, rounded with `f64::round` (the formula before
    /// [`Rounding`]), and the stream arrow's own writer makes of them ([`table_body`]).
    fn by_arrows_writer(vehicle: &VehicleRef, run: &Run, d: Option<u8>) -> Vec<u8> {
        let t = &run.trajectory;
        let columns = TRAJECTORY_COLUMNS
            .iter()
            .map(|column| match column.values(t) {
                Values::Numbers { values, scale } => {
                    let digits = match column.max_decimals {
                        Some(max) => Some(d.unwrap_or(max).min(max)),
                        None => d,
                    };
                    let rounded = values
                        .iter()
                        .map(|&v| match digits {
                            None => v * scale,
                            Some(d) => {
                                let p = 10f64.powi(i32::from(d));
                                let r = (v * scale * p).round() / p;
                                if r.is_finite() {
                                    r
                                } else {
                                    v * scale
                                }
                            }
                        })
                        .collect();
                    Column::Numbers(column.name, rounded)
                }
                Values::Limits(limits) => {
                    Column::Text(column.name, limits.iter().map(|&l| l.word()).collect())
                }
            })
            .collect();
        let metadata = vec![
            ("vehicle", serde_json::to_string(vehicle).unwrap()),
            ("summary", serde_json::to_string(&summary(run, d)).unwrap()),
        ];
        table_body(columns, metadata).unwrap()
    }

    #[test]
    fn the_run_written_straight_is_the_stream_arrows_writer_makes() {
        let flat = GradeRequest::Constant { grade_percent: 0.0 };
        let (vehicle, mut run) = run_of("dodge-intrepid-1995", flat);
        for d in [None, Some(0), Some(3), Some(12)] {
            assert_eq!(
                arrow_body(&vehicle, &run, d, None).unwrap(),
                by_arrows_writer(&vehicle, &run, d),
                "{d:?}"
            );
        }
        // Every limit's name, of other lengths than the run's own.
        let n = run.trajectory.limit.len();
        for (i, l) in run.trajectory.limit.iter_mut().enumerate() {
            *l = [Limit::Power, Limit::Friction, Limit::Shift][i * 3 / n];
        }
        assert_eq!(
            arrow_body(&vehicle, &run, None, None).unwrap(),
            by_arrows_writer(&vehicle, &run, None)
        );
        // A varying grade; and a vehicle that cannot move (one row).
        let (vehicle, run) = run_of("geo-metro-1996", GradeRequest::SmartRoad {});
        assert_eq!(
            arrow_body(&vehicle, &run, Some(2), None).unwrap(),
            by_arrows_writer(&vehicle, &run, Some(2))
        );
        let steep = GradeRequest::Constant {
            grade_percent: 50.0,
        };
        let (vehicle, run) = run_of("geo-metro-1996", steep);
        assert_eq!(run.trajectory.len(), 1);
        assert_eq!(
            arrow_body(&vehicle, &run, None, None).unwrap(),
            by_arrows_writer(&vehicle, &run, None)
        );
    }
}
