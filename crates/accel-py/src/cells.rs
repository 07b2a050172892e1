//! An Arrow table's rows as the fleet table's CSV records: each cell the text its CSV cell
//! would hold, so that the service's own reader ([`accel_profiles::table::parse_row`]) reads
//! it, bounds, words and refusals included.
//!
//! A number is written as the shortest text that reads back to the same value (Rust's `{}` of
//! its own width: a `float32` 1.76 is `1.76`, not the `f64` nearest to the `f32`); a null is
//! an empty cell (a missing value); a boolean is `true` or `false` (the `turbo` column's
//! words); a list of numbers is its numbers separated by spaces (the `gear_ratios` form);
//! any other type is cast to text by arrow-cast (integers, strings, string views,
//! dictionaries: pandas' and polars' categoricals).

use std::fmt::Display;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float16Type, Float32Type, Float64Type};
use arrow_array::{Array, ArrayRef, RecordBatch};
use arrow_schema::DataType;

/// One column of a batch as text cells, none for a null.
pub struct TextColumn(Vec<Option<String>>);

impl TextColumn {
    /// The cell of row `i` (empty where null).
    pub fn get(&self, i: usize) -> &str {
        self.0[i].as_deref().unwrap_or("")
    }
}

/// Every column of `batch` as text.
///
/// # Errors
/// The name of a column whose Arrow type has no cell text, with its type.
pub fn text_columns(batch: &RecordBatch) -> Result<Vec<TextColumn>, String> {
    batch
        .schema()
        .fields()
        .iter()
        .zip(batch.columns())
        .map(|(field, array)| {
            text_of(array).map_err(|e| {
                format!(
                    "column {:?}: an Arrow {} cannot be read as a cell ({e})",
                    field.name(),
                    field.data_type()
                )
            })
        })
        .collect()
}

fn shortest<T: Display>(values: impl Iterator<Item = Option<T>>) -> TextColumn {
    TextColumn(values.map(|v| v.map(|v| v.to_string())).collect())
}

fn text_of(array: &ArrayRef) -> Result<TextColumn, String> {
    Ok(match array.data_type() {
        DataType::Float64 => shortest(array.as_primitive::<Float64Type>().iter()),
        DataType::Float32 => shortest(array.as_primitive::<Float32Type>().iter()),
        DataType::Float16 => shortest(array.as_primitive::<Float16Type>().iter()),
        DataType::List(_) | DataType::LargeList(_) | DataType::FixedSizeList(..) => {
            TextColumn(list_cells(array)?)
        }
        _ => {
            let text = arrow_cast::cast(array, &DataType::Utf8).map_err(|e| e.to_string())?;
            TextColumn(
                text.as_string::<i32>()
                    .iter()
                    .map(|v| v.map(str::to_owned))
                    .collect(),
            )
        }
    })
}

/// A list column's cells: each list's values as text, separated by spaces.
fn list_cells(array: &ArrayRef) -> Result<Vec<Option<String>>, String> {
    let row = |values: Option<ArrayRef>| -> Result<Option<String>, String> {
        let Some(values) = values else {
            return Ok(None);
        };
        let inner = text_of(&values)?;
        Ok(Some(
            (0..values.len())
                .map(|i| inner.get(i).to_owned())
                .collect::<Vec<_>>()
                .join(" "),
        ))
    };
    match array.data_type() {
        DataType::List(_) => array.as_list::<i32>().iter().map(row).collect(),
        DataType::LargeList(_) => array.as_list::<i64>().iter().map(row).collect(),
        _ => array.as_fixed_size_list().iter().map(row).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::{BooleanArray, Float32Array, Float64Array, Int64Array, ListArray};
    use std::sync::Arc;

    fn cells(array: ArrayRef) -> Vec<String> {
        let c = text_of(&array).expect("a readable type");
        (0..array.len()).map(|i| c.get(i).to_owned()).collect()
    }

    #[test]
    fn numbers_are_the_shortest_text_of_their_own_width() {
        assert_eq!(
            cells(Arc::new(Float64Array::from(vec![
                Some(1300.0),
                Some(1.76),
                None
            ]))),
            ["1300", "1.76", ""]
        );
        // The f32 nearest 1.76 is 1.7599999904632568 as an f64: its own width writes 1.76.
        assert_eq!(
            cells(Arc::new(Float32Array::from(vec![1.76_f32]))),
            ["1.76"]
        );
        assert_eq!(cells(Arc::new(Int64Array::from(vec![1225]))), ["1225"]);
        assert_eq!(
            cells(Arc::new(BooleanArray::from(vec![true, false]))),
            ["true", "false"]
        );
    }

    #[test]
    fn a_list_of_ratios_is_the_space_separated_form() {
        let list = ListArray::from_iter_primitive::<Float64Type, _, _>(vec![
            Some(vec![Some(3.55), Some(1.9)]),
            None,
        ]);
        assert_eq!(cells(Arc::new(list)), ["3.55 1.9", ""]);
    }
}
