//! `rotordyn.RunResult`: a finished run. The probes are numpy arrays that
//! own the solver's buffers (moved, not copied); the summary is the dict
//! of `summary.json`.

use crate::{json_to_py, py_err};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotordyn_signals::classify::Motion;
use rotordyn_study::CaseRun;

/// A finished transient run.
#[pyclass(name = "RunResult", module = "rotordyn", frozen)]
pub struct RunResult {
    verdict: Option<String>,
    summary: Py<PyAny>,
    probes: Py<PyDict>,
    time: Py<PyArray1<f64>>,
    warnings: Py<PyAny>,
}

/// `period-n`, `quasi-periodic`, `chaos`, `undetermined` (as the sweep's
/// `verdict` column spells them).
fn verdict_label(m: Motion) -> String {
    match m {
        Motion::Period(n) => format!("period-{n}"),
        Motion::QuasiPeriodic => "quasi-periodic".into(),
        Motion::Chaos => "chaos".into(),
        Motion::Undetermined => "undetermined".into(),
    }
}

impl RunResult {
    /// Takes the run apart: the summary is encoded first, then each
    /// probe's samples move into a numpy array.
    pub fn new(py: Python<'_>, mut run: CaseRun) -> PyResult<RunResult> {
        let summary = json_to_py(py, &run.summary_json().map_err(py_err)?)?;
        let warnings = crate::to_py(py, &run.warnings)?;
        let verdict = run.verdict().map(verdict_label);
        let response = &mut run.outcome.response;
        let probes = PyDict::new(py);
        for p in &mut response.probes {
            let values = std::mem::take(&mut p.values);
            probes.set_item(&p.name, PyArray1::from_vec(py, values))?;
        }
        let time = PyArray1::from_vec(py, std::mem::take(&mut response.t)).unbind();
        Ok(RunResult {
            verdict,
            summary,
            probes: probes.unbind(),
            time,
            warnings,
        })
    }
}

#[pymethods]
impl RunResult {
    /// The motion verdict at the observation (`period-1`, `period-3`,
    /// `quasi-periodic`, `chaos`, `undetermined`); None when the run
    /// diverged or left the model's validity (see `summary`).
    #[getter]
    fn verdict(&self) -> Option<&str> {
        self.verdict.as_deref()
    }

    /// The summary: the dict `rotordyn run` writes to `summary.json`.
    #[getter]
    fn summary(&self, py: Python<'_>) -> Py<PyAny> {
        self.summary.clone_ref(py)
    }

    /// The verdict's certificate (dict), when one was asked for.
    #[getter]
    fn certificate(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(self.summary.bind(py).get_item("certificate")?.unbind())
    }

    /// The probes after the discard: name (`node4.y` in m, `node4.y.vel`
    /// in m/s) → numpy array (float64, owning the solver's buffer).
    #[getter]
    fn probes(&self, py: Python<'_>) -> Py<PyDict> {
        self.probes.clone_ref(py)
    }

    /// Sample times after the discard (s).
    #[getter]
    fn t(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.time.clone_ref(py)
    }

    /// The pre-flight warnings (code, message, value, limit).
    #[getter]
    fn warnings(&self, py: Python<'_>) -> Py<PyAny> {
        self.warnings.clone_ref(py)
    }

    /// The probes as a pandas DataFrame indexed by time `t [s]` (the
    /// columns share the arrays' memory where pandas allows).
    fn to_pandas(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let pd = py.import("pandas")?;
        let index = pd.call_method1("Index", (self.time.bind(py),))?;
        index.setattr("name", "t [s]")?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("index", index)?;
        kwargs.set_item("copy", false)?;
        Ok(pd
            .call_method("DataFrame", (self.probes.bind(py),), Some(&kwargs))?
            .unbind())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "rotordyn.RunResult(verdict={:?}, probes={})",
            self.verdict,
            self.probes.bind(py).len()
        )
    }
}
