//! A run as an Apache Arrow IPC stream (`application/vnd.apache.arrow.stream`): one record
//! batch, one column per entry of [`TRAJECTORY_COLUMNS`] (f64, the limit as utf8), the same
//! values as the JSON answer (scaled and rounded the same way, so a reader gets the very
//! same f64s), and the vehicle, the summary and the units as schema metadata. pyarrow,
//! polars and DuckDB read it in one call.

use std::collections::HashMap;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt32Array};
use arrow_ipc::writer::StreamWriter;
use arrow_schema::{DataType, Field, Schema};

use super::trajectory::summary;
use super::{limit_name, Values, TRAJECTORY_COLUMNS};
use crate::http::common::{round, VehicleRef};
use crate::http::error::ApiError;
use crate::model::dynamics::Run;

/// The unit of each column, by its name's suffix.
pub fn unit_of(name: &str) -> &'static str {
    match name.rsplit('_').next() {
        Some("s") => "s",
        Some("m") => "m",
        Some("kmh") => "km/h",
        Some("mps2") => "m/s²",
        Some("percent") => "%",
        Some("n") => "N",
        _ => "",
    }
}

fn internal(e: impl std::fmt::Display) -> ApiError {
    ApiError::Internal(e.to_string())
}

/// The IPC stream of a run.
///
/// # Errors
/// 500 if Arrow refuses the batch (it does not: the columns are of one length).
pub fn arrow_body(vehicle: &VehicleRef, run: &Run, d: Option<u8>) -> Result<Vec<u8>, ApiError> {
    let t = &run.trajectory;
    let mut fields = Vec::with_capacity(TRAJECTORY_COLUMNS.len());
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(TRAJECTORY_COLUMNS.len());
    let mut units = serde_json::Map::new();
    for column in &TRAJECTORY_COLUMNS {
        let unit = unit_of(column.name);
        units.insert(column.name.into(), unit.into());
        let meta = HashMap::from([("unit".to_owned(), unit.to_owned())]);
        match column.values(t) {
            Values::Numbers { values, scale } => {
                // As the JSON writer rounds: a column's own cap (times: 9 decimals) first.
                let digits = match column.max_decimals {
                    Some(max) => Some(d.unwrap_or(max).min(max)),
                    None => d,
                };
                let col: Float64Array = values
                    .iter()
                    .map(|&v| Some(round(v * scale, digits)))
                    .collect();
                fields.push(Field::new(column.name, DataType::Float64, false).with_metadata(meta));
                arrays.push(Arc::new(col));
            }
            Values::Limits(limits) => {
                let col: StringArray = limits.iter().map(|&l| Some(limit_name(l))).collect();
                fields.push(Field::new(column.name, DataType::Utf8, false).with_metadata(meta));
                arrays.push(Arc::new(col));
            }
        }
    }
    let metadata = HashMap::from([
        (
            "vehicle".to_owned(),
            serde_json::to_string(vehicle).map_err(internal)?,
        ),
        (
            "summary".to_owned(),
            serde_json::to_string(&summary(run, d)).map_err(internal)?,
        ),
        (
            "units".to_owned(),
            serde_json::Value::Object(units).to_string(),
        ),
    ]);
    let schema = Arc::new(Schema::new_with_metadata(fields, metadata));
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(internal)?;
    let mut out = Vec::with_capacity(512 + t.len() * TRAJECTORY_COLUMNS.len() * 8);
    let mut writer = StreamWriter::try_new(&mut out, &schema).map_err(internal)?;
    writer.write(&batch).map_err(internal)?;
    writer.finish().map_err(internal)?;
    drop(writer);
    Ok(out)
}

/// A column of a table answered as Arrow.
pub enum Column<'a> {
    /// f64 values.
    Numbers(&'a str, Vec<f64>),
    /// Non-negative integers (an index).
    Index(&'a str, Vec<u32>),
    /// Strings.
    Text(&'a str, Vec<&'a str>),
}

/// The IPC stream of one record batch of `columns` (of one length), each column's unit (by
/// its name, [`unit_of`]) in its field's metadata and all of them under `units`, with
/// `metadata` (JSON texts) on the schema.
///
/// # Errors
/// 500 if Arrow refuses the batch (columns of different lengths: a bug).
pub fn table_body(
    columns: Vec<Column<'_>>,
    metadata: Vec<(&str, String)>,
) -> Result<Vec<u8>, ApiError> {
    let mut fields = Vec::with_capacity(columns.len());
    let mut arrays: Vec<ArrayRef> = Vec::with_capacity(columns.len());
    let mut units = serde_json::Map::new();
    let mut bytes = 512;
    for column in columns {
        let (name, data_type, array): (&str, DataType, ArrayRef) = match column {
            Column::Numbers(name, v) => {
                bytes += v.len() * 8;
                (name, DataType::Float64, Arc::new(Float64Array::from(v)))
            }
            Column::Index(name, v) => {
                bytes += v.len() * 4;
                (name, DataType::UInt32, Arc::new(UInt32Array::from(v)))
            }
            Column::Text(name, v) => {
                bytes += v.iter().map(|s| s.len() + 4).sum::<usize>();
                (name, DataType::Utf8, Arc::new(StringArray::from(v)))
            }
        };
        let unit = unit_of(name);
        units.insert(name.into(), unit.into());
        let meta = HashMap::from([("unit".to_owned(), unit.to_owned())]);
        fields.push(Field::new(name, data_type, false).with_metadata(meta));
        arrays.push(array);
    }
    let mut meta: HashMap<String, String> = metadata
        .into_iter()
        .map(|(k, v)| (k.to_owned(), v))
        .collect();
    meta.insert(
        "units".to_owned(),
        serde_json::Value::Object(units).to_string(),
    );
    let schema = Arc::new(Schema::new_with_metadata(fields, meta));
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(internal)?;
    let mut out = Vec::with_capacity(bytes);
    let mut writer = StreamWriter::try_new(&mut out, &schema).map_err(internal)?;
    writer.write(&batch).map_err(internal)?;
    writer.finish().map_err(internal)?;
    drop(writer);
    Ok(out)
}
