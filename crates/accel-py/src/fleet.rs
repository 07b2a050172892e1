//! A fleet table's predictions, a chunk of rows at a time on `threads` threads: each row read
//! by the service's own reader, predicted by its own `predict`, its answer row's cells made
//! into the service's own Arrow columns ([`fleet_columns`] on [`fleet_schema`]). The values
//! are those of `POST /v1/fleet/predictions` with `Accept: application/vnd.apache.arrow.stream`.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use accel_model::dynamics::road::Road;
use accel_model::specs::Physics;
use accel_profiles::http::encode::arrow::{fleet_columns, fleet_schema, record_batch};
use accel_profiles::table::{self, parse_row, BadCell, Columns, PredictionRow};
use arrow_array::{new_null_array, Array, ArrayRef, RecordBatch, RecordBatchOptions, StringArray};
use arrow_schema::{Field, Schema, SchemaRef};

use crate::cells::{text_columns, TextColumn};

/// Rows read and predicted at a time by one thread (an answer's record batch).
pub const CHUNK_ROWS: usize = 4096;

/// Most bad cells listed in the error (as the service lists, [`table::MAX_LISTED`]).
const MAX_LISTED: usize = table::MAX_LISTED;

/// What to do with a bad row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OnError {
    /// Refuse the table, every bad cell named.
    Raise,
    /// Nulls for the row, its refusal in `note`; the other rows computed.
    Null,
}

/// One call's settings.
pub struct Job {
    /// The model variant.
    pub physics: Physics,
    /// The flat road of the predictions ([`table::road`]).
    pub road: Road,
    /// Most integration steps of one prediction (the service's default).
    pub max_steps: usize,
    /// What to do with a bad row.
    pub on_error: OnError,
}

/// A table refused: every bad cell (the first [`MAX_LISTED`]), then how many more.
#[derive(Debug, Default)]
pub struct Refusal {
    /// Each bad cell's row, and `row i, column c: rule` for people.
    pub cells: Vec<(u64, String)>,
    /// Bad cells past those listed.
    pub more: usize,
}

impl Refusal {
    fn push(&mut self, row: u64, text: String) {
        if self.cells.len() < MAX_LISTED {
            self.cells.push((row, text));
        } else {
            self.more += 1;
        }
    }

    /// The whole refusal as one text.
    pub fn text(&self) -> String {
        let mut t = self
            .cells
            .iter()
            .map(|(_, text)| text.as_str())
            .collect::<Vec<_>>()
            .join("\n");
        if self.more > 0 {
            t.push_str(&format!("\nand {} more bad cells, not listed", self.more));
        }
        t
    }
}

/// A bad cell, named by its row (the table's 0-based index, across batches) and column.
fn name(row: u64, cell: &BadCell) -> String {
    if cell.column.is_empty() {
        format!("row {row}: {}", cell.rule)
    } else {
        format!("row {row}, column {}: {}", cell.column, cell.rule)
    }
}

/// The answer's schema: the service's, every field nullable when a bad row gives nulls.
pub fn schema(on_error: OnError) -> SchemaRef {
    let service = fleet_schema();
    match on_error {
        OnError::Raise => service,
        OnError::Null => {
            let fields: Vec<Field> = service
                .fields()
                .iter()
                .map(|f| f.as_ref().clone().with_nullable(true))
                .collect();
            Arc::new(Schema::new_with_metadata(
                fields,
                service.metadata().clone(),
            ))
        }
    }
}

/// The header record of a table's columns, and where the service reads each.
///
/// # Errors
/// The header's refusal (a required column missing, a column twice), as the service's.
pub fn header(schema: &Schema) -> Result<(Arc<Columns>, Vec<String>), Refusal> {
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    let header = csv::StringRecord::from(names);
    table::columns(&header, &[])
        .map(|(cols, ignored)| (Arc::new(cols), ignored))
        .map_err(|cells| {
            let mut r = Refusal::default();
            for c in &cells {
                r.push(
                    1,
                    match c.column.as_str() {
                        "" => format!("header: {}", c.rule),
                        col => format!("header, column {col}: {}", c.rule),
                    },
                );
            }
            r
        })
}

/// A slice of the input: its first row's index in the table, and its rows.
struct Chunk {
    first: u64,
    batch: RecordBatch,
}

/// The input cut into chunks of at most [`CHUNK_ROWS`] rows (zero-copy slices).
fn chunks(batches: &[RecordBatch]) -> Vec<Chunk> {
    let mut out = Vec::new();
    let mut first = 0u64;
    for b in batches {
        let mut at = 0;
        while at < b.num_rows() {
            let n = CHUNK_ROWS.min(b.num_rows() - at);
            out.push(Chunk {
                first: first + at as u64,
                batch: b.slice(at, n),
            });
            at += n;
        }
        first += b.num_rows() as u64;
    }
    out
}

/// Every row of `batches` predicted, in order, as record batches of [`schema`]`(on_error)`.
///
/// # Errors
/// With [`OnError::Raise`], every bad cell of the table; with either, a column of a type
/// that has no cell text.
pub fn predict(
    batches: &[RecordBatch],
    cols: &Arc<Columns>,
    job: &Job,
    threads: usize,
) -> Result<Vec<RecordBatch>, Refusal> {
    let chunks = chunks(batches);
    let out: Vec<Mutex<Option<RecordBatch>>> = chunks.iter().map(|_| Mutex::new(None)).collect();
    let refusal = Mutex::new(Refusal::default());
    let refused = AtomicBool::new(false);
    let next = AtomicUsize::new(0);
    let work = || loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        let Some(chunk) = chunks.get(i) else { break };
        match answer(chunk, cols, job, &refused) {
            Ok(Some(batch)) => *out[i].lock().unwrap_or_else(|p| p.into_inner()) = Some(batch),
            Ok(None) => {}
            Err(bad) => {
                refused.store(true, Ordering::Relaxed);
                let mut r = refusal.lock().unwrap_or_else(|p| p.into_inner());
                bad.into_iter().for_each(|(row, t)| r.push(row, t));
            }
        }
    };
    std::thread::scope(|s| {
        for _ in 1..threads.max(1).min(chunks.len().max(1)) {
            s.spawn(work);
        }
        work();
    });
    let mut refusal = refusal.into_inner().unwrap_or_else(|p| p.into_inner());
    if !refusal.cells.is_empty() {
        // Chunks finish out of order: the listing in the table's order.
        refusal.cells.sort_by_key(|(row, _)| *row);
        return Err(refusal);
    }
    Ok(out
        .into_iter()
        .filter_map(|m| m.into_inner().unwrap_or_else(|p| p.into_inner()))
        .collect())
}

/// One chunk's answer: its record batch, none once the table is refused (the rows are still
/// read, so that every bad cell is named), or its bad cells.
fn answer(
    chunk: &Chunk,
    cols: &Arc<Columns>,
    job: &Job,
    refused: &AtomicBool,
) -> Result<Option<RecordBatch>, Vec<(u64, String)>> {
    let text = text_columns(&chunk.batch).map_err(|e| vec![(chunk.first, e)])?;
    let mut record = csv::StringRecord::new();
    let mut rows = Vec::with_capacity(chunk.batch.num_rows());
    // Each bad row: its place in the chunk, its id and why.
    let mut bad: Vec<(usize, String, String)> = Vec::new();
    for i in 0..chunk.batch.num_rows() {
        record.clear();
        text.iter()
            .for_each(|c: &TextColumn| record.push_field(c.get(i)));
        let at = chunk.first + i as u64;
        match parse_row(&record, cols, at, job.physics) {
            Ok(row) => rows.push((i, row)),
            Err(cells) => {
                let why: Vec<String> = cells.iter().map(|c| name(at, c)).collect();
                bad.push((i, record.get(0).unwrap_or("").to_owned(), why.join("; ")));
            }
        }
    }
    if job.on_error == OnError::Raise {
        if !bad.is_empty() {
            return Err(bad
                .into_iter()
                .map(|(i, _, why)| (chunk.first + i as u64, why))
                .collect());
        }
        if refused.load(Ordering::Relaxed) {
            return Ok(None);
        }
    }
    let predicted: Vec<PredictionRow<'_>> = rows
        .iter()
        .map(|(_, r)| r.predict(&job.road, job.max_steps))
        .collect();
    let cells: Vec<_> = predicted.iter().map(PredictionRow::cells).collect();
    let good = record_batch(&fleet_schema(), fleet_columns(&cells))
        .map_err(|e| vec![(chunk.first, e.to_string())])?;
    if job.on_error == OnError::Raise || bad.is_empty() {
        let schema = schema(job.on_error);
        return RecordBatch::try_new(schema, good.columns().to_vec())
            .map(Some)
            .map_err(|e| vec![(chunk.first, e.to_string())]);
    }
    with_bad_rows(
        &good,
        &rows.iter().map(|(i, _)| *i).collect::<Vec<_>>(),
        &bad,
        job,
    )
    .map(Some)
    .map_err(|e| vec![(chunk.first, e)])
}

/// The chunk's answer with its bad rows in their places: the id, the physics and the
/// refusal in `note`, every other value null.
fn with_bad_rows(
    good: &RecordBatch,
    good_at: &[usize],
    bad: &[(usize, String, String)],
    job: &Job,
) -> Result<RecordBatch, String> {
    let schema = schema(OnError::Null);
    let ids: Vec<&str> = bad.iter().map(|(_, id, _)| id.as_str()).collect();
    let notes: Vec<&str> = bad.iter().map(|(_, _, why)| why.as_str()).collect();
    let physics = vec![accel_model::vocabulary::Words::word(job.physics); bad.len()];
    let bad_columns: Vec<ArrayRef> = schema
        .fields()
        .iter()
        .map(|f| -> ArrayRef {
            match f.name().as_str() {
                "id" => Arc::new(StringArray::from(ids.clone())),
                "physics" => Arc::new(StringArray::from(physics.clone())),
                "note" => Arc::new(StringArray::from(notes.clone())),
                _ => new_null_array(f.data_type(), bad.len()),
            }
        })
        .collect();
    // Where each row of the chunk comes from: (0, i) a good row, (1, j) a bad one.
    let mut from = vec![(0usize, 0usize); good_at.len() + bad.len()];
    for (j, &i) in good_at.iter().enumerate() {
        from[i] = (0, j);
    }
    for (j, (i, _, _)) in bad.iter().enumerate() {
        from[*i] = (1, j);
    }
    let columns = good
        .columns()
        .iter()
        .zip(&bad_columns)
        .map(|(g, b)| {
            arrow_select::interleave::interleave(&[g.as_ref() as &dyn Array, b.as_ref()], &from)
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let options = RecordBatchOptions::new().with_row_count(Some(from.len()));
    RecordBatch::try_new_with_options(schema, columns, &options).map_err(|e| e.to_string())
}
