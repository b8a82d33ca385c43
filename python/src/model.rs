//! `rotordyn.Model`: a validated model (file, preset or TOML text), its
//! overrides by dotted path, and what can be computed from it.

use crate::result::RunResult;
use crate::{py_err, to_py, InputError, RotordynError};
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotordyn_study::{Case, CaseConfig, Certify, LoadedModel, RunOverrides, VerdictChecks};

/// A validated rotor model.
#[pyclass(name = "Model", module = "rotordyn", frozen)]
pub struct Model {
    loaded: LoadedModel,
    /// The values set by `with_values` so far (dotted path, value), in
    /// order: a sweep sets them at every point before its own.
    fixed: Vec<(String, f64)>,
}

impl Model {
    fn new(loaded: LoadedModel) -> Model {
        Model {
            loaded,
            fixed: Vec::new(),
        }
    }
}

/// A preset model by name (`rotordyn.presets()` lists them).
#[pyfunction]
pub fn preset(name: &str) -> PyResult<Model> {
    Ok(Model::new(LoadedModel::preset(name).map_err(py_err)?))
}

/// The names of the preset models.
#[pyfunction]
pub fn presets() -> Vec<&'static str> {
    rotordyn_model::presets::names().to_vec()
}

fn assemble(m: &LoadedModel) -> PyResult<rotordyn_fe::RotorSystem> {
    rotordyn_study::load::assemble(&m.model, &m.name).map_err(py_err)
}

fn linear_err(name: &str) -> impl Fn(rotordyn_linear::LinearError) -> PyErr + '_ {
    move |e| RotordynError::new_err(format!("{name}: {e}"))
}

fn certify_level(name: &str) -> PyResult<Certify> {
    match name {
        "none" => Ok(Certify::None),
        "dt" => Ok(Certify::Dt),
        "full" => Ok(Certify::Full),
        other => Err(InputError::new_err(format!(
            "certify = {other:?}: must be \"none\", \"dt\" or \"full\""
        ))),
    }
}

fn square(py: Python<'_>, m: &faer::Mat<f64>) -> PyResult<Py<PyAny>> {
    let (r, c) = (m.nrows(), m.ncols());
    let flat: Vec<f64> = (0..r)
        .flat_map(|i| (0..c).map(move |j| m[(i, j)]))
        .collect();
    let a = Array2::from_shape_vec((r, c), flat)
        .map_err(|e| RotordynError::new_err(format!("matrix shape: {e}")))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

/// `speeds` (rpm) as rad/s, refused unless each is finite and ≥ 0 and
/// there is at least one.
fn rad_s_of(speeds: &[f64]) -> PyResult<Vec<f64>> {
    if speeds.is_empty() || speeds.iter().any(|s| !(s.is_finite() && *s >= 0.0)) {
        return Err(InputError::new_err(
            "speeds: give at least one speed, each finite and ≥ 0 rpm",
        ));
    }
    Ok(speeds
        .iter()
        .map(|&s| rotordyn_study::rpm_to_rad_s(s))
        .collect())
}

/// The critical speeds over the default or the given range (the error
/// boxed: it crosses the GIL release by value).
fn critical_of(
    sys: &rotordyn_fe::RotorSystem,
    lin: rotordyn_fe::Linearization,
    max_rpm: Option<f64>,
    name: &str,
) -> Result<rotordyn_linear::CriticalSpeedsResult, Box<rotordyn_study::Error>> {
    let range = rotordyn_study::critical_range(sys, lin, max_rpm, name).map_err(Box::new)?;
    rotordyn_study::critical_speeds(sys, lin, &range, name).map_err(Box::new)
}

/// The case of `loaded` as `config` sets it up, run with `checks` (the
/// error boxed: it crosses the GIL release by value).
fn configure_and_run(
    loaded: LoadedModel,
    config: &CaseConfig<'_>,
    checks: &VerdictChecks,
) -> Result<rotordyn_study::CaseRun, Box<rotordyn_study::Error>> {
    let case = Case::configure(loaded, config).map_err(Box::new)?;
    case.run(checks).map_err(Box::new)
}

#[pymethods]
impl Model {
    /// A model file (TOML; see docs/model-file.md).
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Model> {
        Ok(Model::new(
            LoadedModel::from_file(&path.to_string_lossy()).map_err(py_err)?,
        ))
    }

    /// A model from TOML text; `name` stands for the file in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml(text: &str, name: &str) -> PyResult<Model> {
        Ok(Model::new(
            LoadedModel::from_toml(text, name).map_err(py_err)?,
        ))
    }

    /// The model with numeric values set by dotted path, e.g.
    /// `{"faults.rub[0].k_r": 8e7, "operating.speed_rpm": 4000}` (the
    /// paths of `rotordyn sweep --param`), validated again.
    fn with_values(&self, values: &Bound<'_, PyDict>) -> PyResult<Model> {
        let mut pairs: Vec<(String, f64)> = Vec::with_capacity(values.len());
        for (k, v) in values.iter() {
            pairs.push((k.extract()?, v.extract()?));
        }
        let mut fixed = self.fixed.clone();
        fixed.extend(pairs.iter().cloned());
        // the text stays the original: all values so far apply to it
        Ok(Model {
            loaded: self.loaded.with_values(&fixed).map_err(py_err)?,
            fixed,
        })
    }

    /// Display name: the file path, `preset:NAME` or the TOML's name.
    #[getter]
    fn name(&self) -> &str {
        &self.loaded.name
    }

    /// The model's TOML text as given.
    #[getter]
    fn toml(&self) -> &str {
        &self.loaded.text
    }

    /// The operating speed (rpm).
    #[getter]
    fn speed_rpm(&self) -> f64 {
        self.loaded.model.operating.speed_rpm
    }

    /// The model's hash (as the summaries record it).
    #[getter]
    fn model_hash(&self) -> String {
        self.loaded.model.model_hash().unwrap_or_default()
    }

    fn __repr__(&self) -> String {
        format!("rotordyn.Model({:?})", self.loaded.name)
    }

    /// One nonlinear transient run, as `rotordyn run` does it: speed (rpm;
    /// default the model's), revolutions in total and discarded, steps
    /// per revolution (defaults the model's `[integrator]`), the observed
    /// node or DOF (default the first `.y` probe's node), the verdict's
    /// certificate (`"none"`, `"dt"`, `"full"`), the Lyapunov exponent,
    /// every fault off. Releases the GIL while it runs.
    #[pyo3(signature = (speed = None, revs = None, discard = None, steps_per_rev = None, observe = None, certify = "none", lyapunov = false, no_faults = false))]
    fn run(
        &self,
        py: Python<'_>,
        speed: Option<f64>,
        revs: Option<usize>,
        discard: Option<usize>,
        steps_per_rev: Option<usize>,
        observe: Option<&str>,
        certify: &str,
        lyapunov: bool,
        no_faults: bool,
    ) -> PyResult<RunResult> {
        let checks = VerdictChecks {
            certify: certify_level(certify)?,
            lyapunov,
            ..VerdictChecks::default()
        };
        let config = CaseConfig {
            overrides: RunOverrides {
                revs,
                discard,
                steps_per_rev,
                ..RunOverrides::default()
            },
            observe,
            speed_rpm: speed,
            no_faults,
        };
        let loaded = self.loaded.clone();
        let run = py
            .detach(|| configure_and_run(loaded, &config, &checks))
            .map_err(|e| py_err(*e))?;
        RunResult::new(py, run)
    }

    /// A parameter sweep, as `rotordyn sweep` runs it: `params` maps
    /// dotted model paths (`"faults.rub[0].k_r"`, `"speed"`) to their
    /// values (the first varies fastest); `speed` (rpm) fixes the
    /// operating speed of every point; `revs`, `discard`, `steps_per_rev`
    /// override the model's `[integrator]`; `observe` is the observed DOF
    /// or node (default the program's, `node4.y`); `ic` `"cold"` or
    /// `"continue"`, `direction` `"up"` or `"down"`; `certify`,
    /// `lyapunov`, `no_faults` as for `run`; `threads` worker threads (0:
    /// all cores; the results do not depend on it); `shard` `(k, n)`;
    /// `out` the folder `rotordyn sweep --out` writes (resumable), None
    /// for an in-memory sweep; `progress` a bar (tqdm when installed, else
    /// a line on stderr). Releases the GIL while it runs.
    #[pyo3(signature = (params, *, speed = None, revs = None, discard = None, steps_per_rev = None, observe = "node4.y", ic = "cold", direction = "up", certify = "none", lyapunov = false, no_faults = false, threads = 0, shard = None, out = None, progress = true))]
    fn sweep(
        &self,
        py: Python<'_>,
        params: &Bound<'_, PyDict>,
        speed: Option<f64>,
        revs: Option<usize>,
        discard: Option<usize>,
        steps_per_rev: Option<usize>,
        observe: &str,
        ic: &str,
        direction: &str,
        certify: &str,
        lyapunov: bool,
        no_faults: bool,
        threads: usize,
        shard: Option<(usize, usize)>,
        out: Option<std::path::PathBuf>,
        progress: bool,
    ) -> PyResult<crate::sweep::SweepResult> {
        let mut grid: Vec<(String, Vec<f64>)> = Vec::with_capacity(params.len());
        for (k, v) in params.iter() {
            let path: String = k.extract()?;
            let values: Vec<f64> = v.extract().map_err(|_| {
                InputError::new_err(format!(
                    "params[{path:?}]: give a sequence of numbers (a list, a tuple, a numpy array)"
                ))
            })?;
            grid.push((path, values));
        }
        let args = crate::sweep::SweepArgs {
            params: grid,
            speed,
            overrides: RunOverrides {
                revs,
                discard,
                steps_per_rev,
                ..RunOverrides::default()
            },
            observe: observe.to_string(),
            ic: ic.to_string(),
            direction: direction.to_string(),
            certify: certify.to_string(),
            lyapunov,
            no_faults,
            threads,
            shard,
            out,
            progress,
        };
        crate::sweep::run(py, &self.loaded, &self.fixed, args)
    }

    /// The assembled matrices at `speed` (rpm; K with the looseness
    /// tangent of the model's linearisation, K and C at that speed), as
    /// numpy arrays, with the DOF table: `{"M", "K", "C", "G": n×n arrays,
    /// "gravity": F_g (N), "dofs": [{index, name, node, direction, kind}],
    /// "speed_rpm", "linearization"}` — the arrays of `rotordyn matrices`.
    #[pyo3(signature = (speed = 0.0))]
    fn matrices(&self, py: Python<'_>, speed: f64) -> PyResult<Py<PyDict>> {
        let sys = assemble(&self.loaded)?;
        let lin = rotordyn_fe::linearization_of(&self.loaded.model);
        let omega = rotordyn_study::rpm_to_rad_s(speed);
        let k = sys.k_linearized(omega, lin);
        let c = sys.c_at(omega);
        let d = PyDict::new(py);
        d.set_item("M", square(py, &sys.m)?)?;
        d.set_item("K", square(py, &k)?)?;
        d.set_item("C", square(py, &c)?)?;
        d.set_item("G", square(py, &sys.g)?)?;
        d.set_item("gravity", sys.gravity.clone().into_pyarray(py))?;
        let dofs = sys.dofs.table();
        d.set_item("dofs", to_py(py, &dofs)?)?;
        d.set_item("speed_rpm", speed)?;
        d.set_item("linearization", to_py(py, &lin)?)?;
        Ok(d.unbind())
    }

    /// Modal analysis at `speed` (rpm; default the operating speed): the
    /// dict `rotordyn modal --json` prints.
    #[pyo3(signature = (speed = None))]
    fn modal(&self, py: Python<'_>, speed: Option<f64>) -> PyResult<Py<PyAny>> {
        let sys = assemble(&self.loaded)?;
        let lin = rotordyn_fe::linearization_of(&self.loaded.model);
        let rpm = speed.unwrap_or(self.loaded.model.operating.speed_rpm);
        let omega = rotordyn_study::rpm_to_rad_s(rpm);
        let r = py
            .detach(|| rotordyn_linear::modal(&sys, omega, lin))
            .map_err(linear_err(&self.loaded.name))?;
        to_py(py, &r)
    }

    /// Campbell diagram over `speeds` (rpm, ≥ 0) tracking `modes` modes:
    /// the dict `rotordyn campbell --json` prints.
    #[pyo3(signature = (speeds, modes = 8))]
    fn campbell(&self, py: Python<'_>, speeds: Vec<f64>, modes: usize) -> PyResult<Py<PyAny>> {
        let omegas = rad_s_of(&speeds)?;
        let sys = assemble(&self.loaded)?;
        let lin = rotordyn_fe::linearization_of(&self.loaded.model);
        let mut r = py
            .detach(|| rotordyn_linear::campbell(&sys, &omegas, modes, lin))
            .map_err(linear_err(&self.loaded.name))?;
        rotordyn_study::speeds_as_given(&mut r.speeds_rpm, &speeds);
        to_py(py, &r)
    }

    /// Steady unbalance response over `speeds` (rpm, ≥ 0) at `nodes`
    /// (node numbers; default every node): the dict `rotordyn unbalance
    /// --json` prints (per node the x/y amplitudes in m, phase lags in
    /// degrees, orbit axes and whirl at each speed).
    #[pyo3(signature = (speeds, nodes = None))]
    fn unbalance(
        &self,
        py: Python<'_>,
        speeds: Vec<f64>,
        nodes: Option<Vec<usize>>,
    ) -> PyResult<Py<PyAny>> {
        let omegas = rad_s_of(&speeds)?;
        let sys = assemble(&self.loaded)?;
        let nodes = nodes.unwrap_or_default();
        let all = sys.dofs.nodes();
        if let Some(n) = nodes.iter().find(|n| !all.contains(n)) {
            return Err(InputError::new_err(format!(
                "nodes: node {n} does not exist (nodes: {all:?})"
            )));
        }
        let lin = rotordyn_fe::linearization_of(&self.loaded.model);
        let mut r = py
            .detach(|| rotordyn_linear::unbalance_response(&sys, &omegas, &nodes, lin))
            .map_err(linear_err(&self.loaded.name))?;
        rotordyn_study::speeds_as_given(&mut r.speeds_rpm, &speeds);
        to_py(py, &r)
    }

    /// The 1X critical speeds from rest to `max_rpm` (rpm; default 1.25 ×
    /// 60·f of the highest of the 8 followed modes at rest), with damped
    /// and undamped bearings: the dict `rotordyn critical --json` prints.
    #[pyo3(signature = (max_rpm = None))]
    fn critical(&self, py: Python<'_>, max_rpm: Option<f64>) -> PyResult<Py<PyAny>> {
        let sys = assemble(&self.loaded)?;
        let lin = rotordyn_fe::linearization_of(&self.loaded.model);
        let name = &self.loaded.name;
        let r = py
            .detach(|| critical_of(&sys, lin, max_rpm, name))
            .map_err(|e| py_err(*e))?;
        to_py(py, &r)
    }

    /// Static deflection under gravity (the model's `[gravity]`) and the
    /// bearing reactions (N): the dict `rotordyn static --json` prints.
    #[pyo3(name = "static")]
    fn static_deflection(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let sys = assemble(&self.loaded)?;
        let lin = rotordyn_fe::linearization_of(&self.loaded.model);
        let r =
            rotordyn_linear::static_deflection(&sys, lin).map_err(linear_err(&self.loaded.name))?;
        to_py(py, &r)
    }

    /// A saved ROSS 2.x rotor (the text `Rotor.save(path)` writes; `name`
    /// stands for its file in messages) as a model: the file `rotordyn
    /// import-ross` writes, read back, with `speed` (rpm) as its operating
    /// speed (ROSS rotors have none). Returns the model and the conversion's warnings (what was
    /// approximated); what cannot be converted is an `InputError`.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<ross rotor>", speed = 0.0))]
    fn from_ross_text(text: &str, name: &str, speed: f64) -> PyResult<(Model, Vec<String>)> {
        let options = rotordyn_ross::ImportOptions { speed_rpm: speed };
        let imported = rotordyn_ross::import_str(text, name, &options)
            .map_err(|e| InputError::new_err(e.to_string()))?;
        let toml = rotordyn_ross::model_file_text(&imported, name)
            .map_err(|e| RotordynError::new_err(e.to_string()))?;
        let warnings = imported.warnings.iter().map(|w| w.to_string()).collect();
        Ok((
            Model::new(LoadedModel::from_toml(&toml, name).map_err(py_err)?),
            warnings,
        ))
    }
}
