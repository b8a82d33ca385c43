//! The `rotordyn` Python package's extension module (`rotordyn._rotordyn`),
//! thin over [`rotordyn_study`] and the library crates: models from a
//! file, a preset or TOML text with dotted-path overrides; transient runs
//! with their verdict, summary (the dict of `summary.json`) and probes as
//! numpy arrays that own the solver's buffers (no copy); the linear
//! analyses; parameter sweeps (`Model.sweep`, the library's sweep with a
//! progress bar); `analyze` and `bands` on numpy arrays.
//!
//! Long calls (a run, a sweep, the linear analyses, the signal analyses)
//! release the GIL. Errors are the exceptions below with the messages the
//! `rotordyn` program prints.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyModule;
use serde::Serialize;

mod model;
mod result;
mod signals;
mod sweep;

create_exception!(
    rotordyn,
    RotordynError,
    PyException,
    "Base class of rotordyn's errors."
);
create_exception!(
    rotordyn,
    InputError,
    RotordynError,
    "Bad input: a model, an override or an argument out of range (the CLI's exit code 2)."
);
create_exception!(
    rotordyn,
    ModelError,
    InputError,
    "A model text the model layer rejected; the message names file, line and key."
);
create_exception!(
    rotordyn,
    SolverError,
    RotordynError,
    "A transient run stopped (Newton failure, singular step matrix); the message says what to change."
);

/// The Python exception of a study error, with its message.
pub(crate) fn py_err(e: rotordyn_study::Error) -> PyErr {
    use rotordyn_study::{Error, ErrorKind};
    let msg = e.to_string();
    match (&e, e.kind()) {
        (Error::Model { .. }, _) => ModelError::new_err(msg),
        (Error::Solver { .. }, _) => SolverError::new_err(msg),
        (_, ErrorKind::Input) => InputError::new_err(msg),
        (_, ErrorKind::Runtime) => RotordynError::new_err(msg),
    }
}

/// A serialisable value as the Python object its JSON gives (`json.loads`
/// of the text the CLI prints with `--json`: the same numbers, NaN as None).
pub(crate) fn to_py<T: Serialize + ?Sized>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| RotordynError::new_err(format!("cannot encode JSON: {e}")))?;
    json_to_py(py, &text)
}

/// `json.loads(text)`.
pub(crate) fn json_to_py(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

#[pymodule]
fn _rotordyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RotordynError", py.get_type::<RotordynError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    m.add_class::<model::Model>()?;
    m.add_class::<result::RunResult>()?;
    m.add_class::<sweep::SweepResult>()?;
    m.add_function(wrap_pyfunction!(model::preset, m)?)?;
    m.add_function(wrap_pyfunction!(model::presets, m)?)?;
    m.add_function(wrap_pyfunction!(signals::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(signals::bands, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
