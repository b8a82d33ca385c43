//! `Model.sweep` and `rotordyn.SweepResult`: a parameter sweep of the
//! library ([`rotordyn_study::sweep`]) from Python, in memory or into the
//! folder `rotordyn sweep --out` writes (resumable from its journal).
//!
//! The sweep runs on a worker thread with the GIL released; the calling
//! thread wakes after each finished point (or every 100 ms), takes the GIL
//! for a moment to move the progress bar and to check for Ctrl-C, and
//! releases it again. On Ctrl-C the workers finish the points they are on,
//! start no new one (the journal keeps the finished ones) and the call
//! raises `KeyboardInterrupt`.

use crate::{py_err, to_py, InputError, RotordynError};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rotordyn_io::{ColumnData, Table};
use rotordyn_study::sweep::{
    Direction, Grid, IcPolicy, Param, PointRecord, Shard, Sweep, SweepObserver, SweepSpec,
};
use rotordyn_study::{Certify, LoadedModel, RunOverrides};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Mutex;
use std::time::Duration;

/// The arguments of `Model.sweep`, as Python gave them.
pub struct SweepArgs {
    pub params: Vec<(String, Vec<f64>)>,
    pub speed: Option<f64>,
    pub overrides: RunOverrides,
    pub observe: String,
    pub ic: String,
    pub direction: String,
    pub certify: String,
    pub lyapunov: bool,
    pub no_faults: bool,
    pub threads: usize,
    pub shard: Option<(usize, usize)>,
    pub out: Option<std::path::PathBuf>,
    pub progress: bool,
}

/// Counts the finished points, wakes the calling thread, collects the
/// model's warnings and carries the stop request of a Ctrl-C.
struct Watch {
    done: AtomicUsize,
    stop: AtomicBool,
    warnings: Mutex<Vec<String>>,
    wake: Mutex<Sender<()>>,
}

impl Watch {
    fn ping(&self) {
        if let Ok(tx) = self.wake.lock() {
            // the receiver lives until the sweep thread has ended
            let _ = tx.send(());
        }
    }
}

impl SweepObserver for Watch {
    fn point_done(&self, done: usize, _total: usize, _record: &PointRecord) {
        self.done.fetch_max(done, Ordering::SeqCst);
        self.ping();
    }

    fn should_stop(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }

    fn warning(&self, message: &str) {
        if let Ok(mut w) = self.warnings.lock() {
            // every point of a sweep over the same rotor repeats it
            if !w.iter().any(|m| m == message) {
                w.push(message.to_string());
            }
        }
    }
}

fn policy(ic: &str) -> PyResult<IcPolicy> {
    match ic {
        "cold" => Ok(IcPolicy::Cold),
        "continue" => Ok(IcPolicy::Continue),
        other => Err(InputError::new_err(format!(
            "ic = {other:?}: must be \"cold\" or \"continue\""
        ))),
    }
}

fn direction(d: &str) -> PyResult<Direction> {
    match d {
        "up" => Ok(Direction::Up),
        "down" => Ok(Direction::Down),
        other => Err(InputError::new_err(format!(
            "direction = {other:?}: must be \"up\" or \"down\""
        ))),
    }
}

/// A column as numpy: float64, int64 and bool arrays; strings as a numpy
/// `str` array; a list column as a list of float64 arrays.
fn column_to_py(py: Python<'_>, data: ColumnData) -> PyResult<Py<PyAny>> {
    Ok(match data {
        ColumnData::F64(v) => PyArray1::from_vec(py, v).into_any().unbind(),
        ColumnData::I64(v) => PyArray1::from_vec(py, v).into_any().unbind(),
        ColumnData::Bool(v) => PyArray1::from_vec(py, v).into_any().unbind(),
        ColumnData::Str(v) => {
            let list = PyList::new(py, v)?;
            py.import("numpy")?
                .call_method1("array", (list, "str"))?
                .unbind()
        }
        ColumnData::ListF64(v) => {
            let arrays: Vec<Bound<'_, PyArray1<f64>>> =
                v.into_iter().map(|x| PyArray1::from_vec(py, x)).collect();
            PyList::new(py, arrays)?.into_any().unbind()
        }
    })
}

/// A table as a dict column name → values (in the table's column order).
fn table_to_py(py: Python<'_>, table: Table) -> PyResult<Py<PyDict>> {
    let d = PyDict::new(py);
    for c in table.columns {
        d.set_item(c.name, column_to_py(py, c.data)?)?;
    }
    Ok(d.unbind())
}

/// Runs `work` on a thread of its own with the GIL released; meanwhile
/// moves `bar` to `watch.done` and turns a Ctrl-C into a stop request.
fn drive<T: Send>(
    py: Python<'_>,
    watch: &Watch,
    wake: Receiver<()>,
    start: usize,
    bar: Option<Bound<'_, PyAny>>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let finished = AtomicBool::new(false);
    let mut interrupt: Option<PyErr> = None;
    let mut shown = start;
    let mut rx = wake;
    let result = std::thread::scope(|s| -> PyResult<T> {
        let handle = s.spawn(|| {
            let r = work();
            finished.store(true, Ordering::SeqCst);
            watch.ping();
            r
        });
        loop {
            rx = py.detach(move || {
                let _ = rx.recv_timeout(Duration::from_millis(100));
                rx
            });
            let n = watch.done.load(Ordering::SeqCst);
            if let (Some(b), true) = (&bar, n > shown) {
                b.call_method1("update", (n - shown,))?;
            }
            shown = shown.max(n);
            if finished.load(Ordering::SeqCst) {
                break;
            }
            if interrupt.is_none() {
                if let Err(e) = py.check_signals() {
                    watch.stop.store(true, Ordering::SeqCst);
                    interrupt = Some(e);
                }
            }
        }
        handle
            .join()
            .map_err(|_| RotordynError::new_err("the sweep thread panicked"))
    });
    if let Some(b) = &bar {
        b.call_method0("close")?;
    }
    match interrupt {
        Some(e) => Err(e),
        None => result,
    }
}

/// Runs `Model.sweep`.
pub fn run<'py>(
    py: Python<'py>,
    loaded: &LoadedModel,
    fixed: &[(String, f64)],
    args: SweepArgs,
) -> PyResult<SweepResult> {
    let mut fixed = fixed.to_vec();
    if let Some(s) = args.speed {
        if args
            .params
            .iter()
            .any(|(p, _)| p == "speed" || p == "speed_rpm")
        {
            return Err(InputError::new_err(
                "speed: the speed is swept (a parameter of params); give it there or as speed=, not both",
            ));
        }
        fixed.push(("speed".to_string(), s));
    }
    let grid = Grid::new(
        args.params
            .into_iter()
            .map(|(path, values)| Param { path, values })
            .collect(),
    )
    .map_err(py_err)?;
    let shard = match args.shard {
        Some((k, n)) => Shard::new(k, n).map_err(py_err)?,
        None => Shard::all(),
    };
    let certify = match args.certify.as_str() {
        "none" => None,
        "dt" => Some(Certify::Dt),
        "full" => Some(Certify::Full),
        other => {
            return Err(InputError::new_err(format!(
                "certify = {other:?}: must be \"none\", \"dt\" or \"full\""
            )))
        }
    };
    let spec = SweepSpec {
        fixed,
        ic: policy(&args.ic)?,
        direction: direction(&args.direction)?,
        observe: args.observe,
        overrides: args.overrides,
        certify,
        lyapunov: args.lyapunov,
        no_faults: args.no_faults,
        ..SweepSpec::new(loaded.clone(), grid)
    };
    let (tx, rx) = channel();
    let watch = Watch {
        done: AtomicUsize::new(0),
        stop: AtomicBool::new(false),
        warnings: Mutex::new(Vec::new()),
        wake: Mutex::new(tx),
    };
    let sweep = Sweep::new(spec, &watch).map_err(py_err)?;
    let bar = |total: usize, start: usize| -> PyResult<Option<Bound<'py, PyAny>>> {
        if !args.progress {
            return Ok(None);
        }
        let b = py
            .import("rotordyn._progress")?
            .call_method1("bar", (total, start, "sweep"))?;
        Ok(Some(b))
    };
    let (records, resumed) = match &args.out {
        Some(dir) => {
            let folder = sweep.open(dir, shard).map_err(py_err)?;
            let start = folder.resumed();
            watch.done.store(start, Ordering::SeqCst);
            let b = bar(folder.total(), start)?;
            let threads = args.threads;
            let records =
                drive(py, &watch, rx, start, b, || folder.run(threads, &watch))?.map_err(py_err)?;
            (records, start)
        }
        None => {
            let spec = sweep.spec();
            let total = spec
                .grid
                .shard_chains(spec.ic, spec.direction, shard)
                .iter()
                .map(Vec::len)
                .sum();
            let b = bar(total, 0)?;
            let threads = args.threads;
            let records = drive(py, &watch, rx, 0, b, || {
                sweep.run_in_memory(shard, threads, &watch)
            })?
            .map_err(py_err)?;
            (records, 0)
        }
    };
    let warnings = watch.warnings.lock().map(|w| w.clone()).unwrap_or_default();
    SweepResult::new(py, &sweep, records, resumed, args.out, warnings)
}

/// A finished sweep: the per-point table (the columns of `sweep.parquet`)
/// and the Poincaré table (those of `poincare.parquet`).
#[pyclass(name = "SweepResult", module = "rotordyn", frozen)]
pub struct SweepResult {
    params: Vec<String>,
    table: Py<PyDict>,
    poincare: Py<PyDict>,
    manifest: Py<PyAny>,
    out: Option<std::path::PathBuf>,
    resumed: usize,
    points: usize,
    warnings: Vec<String>,
}

impl SweepResult {
    fn new(
        py: Python<'_>,
        sweep: &Sweep,
        records: Vec<PointRecord>,
        resumed: usize,
        out: Option<std::path::PathBuf>,
        warnings: Vec<String>,
    ) -> PyResult<SweepResult> {
        let (main, pc) = sweep.tables(&records);
        Ok(SweepResult {
            params: sweep
                .manifest()
                .grid
                .params
                .iter()
                .map(|p| p.path.clone())
                .collect(),
            table: table_to_py(py, main)?,
            poincare: table_to_py(py, pc)?,
            manifest: to_py(py, sweep.manifest())?,
            out,
            resumed,
            points: records.len(),
            warnings,
        })
    }
}

fn frame(py: Python<'_>, table: &Py<PyDict>) -> PyResult<Py<PyAny>> {
    let pd = py.import("pandas")?;
    Ok(pd.call_method1("DataFrame", (table.bind(py),))?.unbind())
}

#[pymethods]
impl SweepResult {
    /// The swept parameter paths, first varying fastest.
    #[getter]
    fn params(&self) -> Vec<String> {
        self.params.clone()
    }

    /// Column name → values, one row per point by index (the columns of
    /// `sweep.parquet`: `index`, the parameters, `status`, `verdict`,
    /// `period`, `k_01`, `lyapunov [1/s]`, `amp_1X [m]` …, and the list
    /// columns `poincare [m]`, `poincare_velocity [m/s]`, `spectrum_order`,
    /// `spectrum_amp [m]` as lists of arrays).
    #[getter]
    fn table(&self, py: Python<'_>) -> Py<PyDict> {
        self.table.clone_ref(py)
    }

    /// The verdict of each point (`period-1`, `chaos`, `outside-validity`,
    /// `diverged`, `failed`, …), by index.
    #[getter]
    fn verdicts(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(self.table.bind(py).as_any().get_item("verdict")?.unbind())
    }

    /// One row per Poincaré point (the columns of `poincare.parquet`:
    /// `index`, `revolution`, the parameters, `poincare [m]`,
    /// `poincare_velocity [m/s]`).
    #[getter]
    fn poincare(&self, py: Python<'_>) -> Py<PyDict> {
        self.poincare.clone_ref(py)
    }

    /// The manifest (the dict of `sweep.json`: model, grid, settings).
    #[getter]
    fn manifest(&self, py: Python<'_>) -> Py<PyAny> {
        self.manifest.clone_ref(py)
    }

    /// The output folder, or None for an in-memory sweep.
    #[getter]
    fn out(&self) -> Option<std::path::PathBuf> {
        self.out.clone()
    }

    /// Points read back from the folder's journal instead of computed.
    #[getter]
    fn resumed(&self) -> usize {
        self.resumed
    }

    /// The model's warnings (each once).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn __len__(&self) -> usize {
        self.points
    }

    /// The per-point table as a pandas DataFrame.
    fn to_pandas(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        frame(py, &self.table)
    }

    /// The Poincaré table as a pandas DataFrame.
    fn poincare_to_pandas(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        frame(py, &self.poincare)
    }

    fn __repr__(&self) -> String {
        format!(
            "rotordyn.SweepResult(params={:?}, points={})",
            self.params, self.points
        )
    }
}
