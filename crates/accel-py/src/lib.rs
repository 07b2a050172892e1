//! `accel_profiles._native`: the service's physics for Python, tables in and out as Arrow.
//!
//! Every function runs the very code of the HTTP service (the `accel-profiles` library):
//! [`predict`] reads a table's rows with the fleet endpoint's reader and answers them with its
//! Arrow columns; [`trajectory`] is `POST /v1/trajectories`'s Arrow answer; [`catalogue`] its
//! `GET /v1/vehicles` lines. The physics runs with the GIL released.
#![forbid(unsafe_code)]

mod cells;
mod fleet;

use std::collections::HashMap;
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::{Arc, LazyLock, Mutex};

use accel_model::dynamics::road::Surface;
use accel_model::specs::Physics;
use accel_model::vocabulary;
use accel_profiles::catalogue::Catalogue;
use accel_profiles::config::DEFAULT_MAX_STEPS;
use accel_profiles::http::endpoints::trajectories::arrow_run;
use accel_profiles::http::endpoints::vehicles::summary;
use accel_profiles::http::error::ApiError;
use accel_profiles::http::extract::parse_json;
use accel_profiles::http::scenario::{Limits, ScenarioRequest};
use accel_profiles::table::{self, catalogue::with_tables};
use arrow_array::RecordBatch;
use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use pyo3_arrow::input::AnyRecordBatch;
use pyo3_arrow::PyTable;

use fleet::{Job, OnError};

fn invalid(text: impl Into<String>) -> PyErr {
    PyValueError::new_err(text.into())
}

/// A word of `T`'s vocabulary, or the refusal naming `field` and the words it takes.
fn word<T: vocabulary::Words>(field: &str, w: &str) -> PyResult<T> {
    vocabulary::read(w).map_err(|rule| invalid(format!("{field}: {rule}")))
}

/// Predicts every row of a fleet table.
///
/// `table` is any Arrow table with the columns of `POST /v1/fleet/predictions` (a
/// `pyarrow.Table` or `RecordBatch`, or a polars or pandas frame through the Arrow PyCapsule
/// interface); the answer is a `pyarrow.Table` of the endpoint's answer columns, the very
/// values of its Arrow answer, one row per input row, in order.
#[pyfunction]
#[pyo3(signature = (table, *, physics = "extended", surface = None, threads = 1, on_error = "raise"))]
fn predict(
    py: Python<'_>,
    table: AnyRecordBatch,
    physics: &str,
    surface: Option<&str>,
    threads: usize,
    on_error: &str,
) -> PyResult<Py<PyAny>> {
    let physics: Physics = word("physics", physics)?;
    let surface: Option<Surface> = surface.map(|s| word("surface", s)).transpose()?;
    let on_error = match on_error {
        "raise" => OnError::Raise,
        "null" => OnError::Null,
        other => {
            return Err(invalid(format!(
                "on_error: must be one of raise, null (got {other:?})"
            )))
        }
    };
    if !(1..=1024).contains(&threads) {
        return Err(invalid(format!(
            "threads: must be a whole number in [1, 1024] (got {threads})"
        )));
    }
    let reader = table.into_reader()?;
    let schema = reader.schema();
    let batches: Vec<RecordBatch> = reader
        .collect::<Result<_, _>>()
        .map_err(|e| invalid(format!("the table could not be read: {e}")))?;
    let (cols, ignored) = fleet::header(&schema).map_err(|r| invalid(r.text()))?;
    if !ignored.is_empty() {
        let text = format!("columns not read: {}", ignored.join(", "));
        let text = CString::new(text).unwrap_or_default();
        // At the caller of `accel_profiles.predict`, above its Python wrapper.
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 2)?;
    }
    let job = Job {
        physics,
        road: table::road(physics, surface).map_err(|e| invalid(e.to_string()))?,
        max_steps: DEFAULT_MAX_STEPS,
        on_error,
    };
    let answer = py.detach(|| fleet::predict(&batches, &cols, &job, threads));
    let batches = answer.map_err(|r| invalid(r.text()))?;
    let out = PyTable::try_new(batches, fleet::schema(on_error))?;
    Ok(out.into_pyarrow(py)?.unbind())
}

/// The catalogues already read, by the folder of their tables (none: Table 1 alone).
static CATALOGUES: LazyLock<Mutex<HashMap<Option<PathBuf>, Arc<Catalogue>>>> =
    LazyLock::new(Mutex::default);

/// The paper's 13 vehicles, and the cars of the development tables in `tables` if given
/// (the folder the service reads them from, its `vehicles/`), read once.
fn catalogue_of(tables: Option<&Path>) -> PyResult<Arc<Catalogue>> {
    let key = tables.map(Path::to_path_buf);
    let mut known = CATALOGUES.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(c) = known.get(&key) {
        return Ok(c.clone());
    }
    let builtin = Catalogue::builtin();
    let c = match tables {
        None => builtin,
        Some(dir) => with_tables(builtin, dir).map_err(|e| invalid(e.to_string()))?,
    };
    let c = Arc::new(c);
    known.insert(key, c.clone());
    Ok(c)
}

/// A refusal of the service as one text: its detail, then each field with its rule.
fn refusal(e: &ApiError) -> PyErr {
    let p = e.problem();
    let mut text = p.detail;
    for f in p.errors {
        text.push_str(&format!("\n{}: {}", f.pointer, f.detail));
    }
    invalid(text)
}

/// The IPC bytes of a scenario's run (JSON text of `POST /v1/trajectories`' body).
#[pyfunction]
#[pyo3(signature = (scenario, *, decimals = None, tables = None))]
fn trajectory_ipc(
    py: Python<'_>,
    scenario: &str,
    decimals: Option<u8>,
    tables: Option<PathBuf>,
) -> PyResult<Py<PyBytes>> {
    let catalogue = catalogue_of(tables.as_deref())?;
    let req: ScenarioRequest = parse_json(scenario.as_bytes()).map_err(|e| refusal(&e))?;
    let ipc = py
        .detach(|| arrow_run(&catalogue, Limits::new(DEFAULT_MAX_STEPS), &req, decimals))
        .map_err(|e| refusal(&e))?;
    Ok(PyBytes::new(py, &ipc).unbind())
}

/// The catalogue's lines as JSON text, as `GET /v1/vehicles` lists them.
#[pyfunction]
#[pyo3(signature = (*, tables = None))]
fn catalogue_json(tables: Option<PathBuf>) -> PyResult<String> {
    let catalogue = catalogue_of(tables.as_deref())?;
    let lines: Vec<_> = catalogue.entries().iter().map(summary).collect();
    serde_json::to_string(&lines).map_err(|e| invalid(e.to_string()))
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(predict, m)?)?;
    m.add_function(wrap_pyfunction!(trajectory_ipc, m)?)?;
    m.add_function(wrap_pyfunction!(catalogue_json, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
