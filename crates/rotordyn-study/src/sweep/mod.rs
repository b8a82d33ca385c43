//! Parameter sweeps: grid → chains → parallel runs → journal → tables.
//!
//! A sweep sets one or more numeric model fields by dotted path
//! (`faults.rub[0].k_r`, `speed`, …) to every combination of their values
//! ([`grid`]), runs each point as a case ([`point`]: assembly, transient
//! run, classification) on a rayon pool ([`runner`]) and stores one
//! [`PointRecord`] per point ([`record`]).
//!
//! The sweep folder holds `sweep.json` (model, grid and settings: the sweep's
//! identity, [`SweepManifest`]), `journal.jsonl` (finished points, the resume
//! record, [`journal`]), `sweep.parquet` (one row per point, Poincaré points
//! as list columns) and `poincare.parquet` (one row per Poincaré point; both
//! [`output`]). The program adds figures.
//!
//! [`SweepSpec`] → [`Sweep::new`] (checks the first point, builds the
//! manifest) → either [`Sweep::open`] a folder and [`SweepFolder::run`]
//! (resumable, the files above) or [`Sweep::run_in_memory`] (no files).
//! Progress and warnings go to a [`SweepObserver`]; the library prints
//! nothing.

pub mod grid;
pub mod journal;
pub mod output;
pub mod point;
pub mod record;
pub mod runner;

pub use grid::{Direction, Grid, IcPolicy, Param, Shard};
pub use journal::Journal;
pub use output::SweepManifest;
pub use point::PointSetup;
pub use record::{PointRecord, PointStatus};
pub use runner::{PointEvaluator, RunPlan, Silent, SweepObserver};

use crate::error::{Error, Result};
use crate::{Certify, LoadedModel, RunOverrides, VerdictChecks};
use std::path::{Path, PathBuf};

/// Everything a sweep's results depend on: the model, the grid, the
/// initial-condition policy and direction, the observation and the run
/// settings (how it is run — shard, threads — is not part of it).
#[derive(Clone, Debug)]
pub struct SweepSpec {
    /// The model as loaded (its text is what every point overrides).
    pub model: LoadedModel,
    /// Values set at every point before the swept ones (dotted path,
    /// value), e.g. the Python `Model.with_values` overrides; recorded in
    /// the manifest when not empty.
    pub fixed: Vec<(String, f64)>,
    /// The swept parameters.
    pub grid: Grid,
    /// Initial-condition policy.
    pub ic: IcPolicy,
    /// Direction along the first parameter.
    pub direction: Direction,
    /// Observed DOF or node (see [`crate::Observe::parse`]).
    pub observe: String,
    /// Integrator overrides (revolutions, discard, steps per revolution,
    /// modes, propagator).
    pub overrides: RunOverrides,
    /// The Δt/2 check asked for as such (the program's `--verify-dt`,
    /// the same as `certify = Some(Certify::Dt)`; kept apart for the
    /// manifest).
    pub verify_dt: bool,
    /// The certificate level asked for (None: not given).
    pub certify: Option<Certify>,
    /// Every point's largest Lyapunov exponent.
    pub lyapunov: bool,
    /// Every fault switched off at every point.
    pub no_faults: bool,
}

impl SweepSpec {
    /// A cold, upward sweep of `model` over `grid`, observing `node4.y`
    /// with the model's integrator settings and no checks.
    pub fn new(model: LoadedModel, grid: Grid) -> SweepSpec {
        SweepSpec {
            model,
            fixed: Vec::new(),
            grid,
            ic: IcPolicy::Cold,
            direction: Direction::Up,
            observe: "node4.y".to_string(),
            overrides: RunOverrides::default(),
            verify_dt: false,
            certify: None,
            lyapunov: false,
            no_faults: false,
        }
    }

    /// The certificate level of `verify_dt` and `certify`: `verify_dt`
    /// alone is [`Certify::Dt`]; with `certify = none` it is a contradiction.
    pub fn certify_level(&self) -> Result<Certify> {
        match (self.verify_dt, self.certify) {
            (true, Some(Certify::None)) => Err(Error::input(
                "verify-dt with certify none: drop one of the two (verify-dt is certify dt)",
            )),
            (_, Some(c)) => Ok(c),
            (true, None) => Ok(Certify::Dt),
            (false, None) => Ok(Certify::None),
        }
    }

    /// The manifest: the sweep's identity. `base_settings` are the model's
    /// transient settings with the overrides applied.
    fn manifest(
        &self,
        hash: String,
        base_settings: &rotordyn_transient::TransientSettings,
    ) -> SweepManifest {
        let mut settings = serde_json::json!({
            "revs": self.overrides.revs,
            "discard": self.overrides.discard,
            "steps_per_rev": self.overrides.steps_per_rev,
            "verify_dt": self.verify_dt,
            "transient": base_settings,
        });
        if let Some(obj) = settings.as_object_mut() {
            // each only when given, so the manifests of earlier sweeps
            // (and their identities) are unchanged
            if let Some(c) = self.certify {
                obj.insert("certify".into(), serde_json::json!(c));
            }
            if self.lyapunov {
                obj.insert("lyapunov".into(), true.into());
            }
            if let Some(m) = self.overrides.modes {
                obj.insert("modes".into(), m.into());
            }
            if self.no_faults {
                obj.insert("no_faults".into(), true.into());
            }
            if !self.fixed.is_empty() {
                obj.insert("fixed".into(), serde_json::json!(self.fixed));
            }
        }
        SweepManifest {
            program: concat!("rotordyn ", env!("CARGO_PKG_VERSION")).to_string(),
            model_name: self.model.name.clone(),
            model_hash: hash,
            model_toml: self.model.text.clone(),
            grid: self.grid.clone(),
            ic: self.ic,
            direction: self.direction,
            observe: self.observe.clone(),
            settings,
        }
    }
}

/// A checked sweep: its first point builds, its record memory fits, its
/// manifest is known.
#[derive(Clone, Debug)]
pub struct Sweep {
    spec: SweepSpec,
    setup: PointSetup,
    manifest: SweepManifest,
    id: String,
}

/// A running sweep's evaluator: the setup, warnings to the observer.
struct Evaluate<'a, O: ?Sized> {
    setup: &'a PointSetup,
    observer: &'a O,
}

impl<O: SweepObserver + ?Sized> PointEvaluator for Evaluate<'_, O> {
    fn evaluate(&self, index: usize, values: &[f64], initial: Option<&[f64]>) -> PointRecord {
        self.setup
            .evaluate_with(index, values, initial, &|w| self.observer.warning(w))
    }
}

impl Sweep {
    /// Checks the sweep before any run: the first point's model (paths,
    /// values, the observation) builds and its record memory fits; the
    /// model's warnings go to `observer`.
    pub fn new<O: SweepObserver + ?Sized>(spec: SweepSpec, observer: &O) -> Result<Sweep> {
        let certify = spec.certify_level()?;
        let setup = PointSetup {
            text: spec.model.text.clone(),
            source: spec.model.name.clone(),
            fixed: spec.fixed.clone(),
            paths: spec.grid.params.iter().map(|p| p.path.clone()).collect(),
            run: spec.overrides.clone(),
            observe: spec.observe.clone(),
            no_faults: spec.no_faults,
            checks: VerdictChecks {
                certify,
                lyapunov: spec.lyapunov,
                ..Default::default()
            },
        };
        let first: Vec<f64> = spec
            .grid
            .params
            .iter()
            .map(|p| p.values.first().copied().unwrap_or(f64::NAN))
            .collect();
        let first_point = setup.prepare_with(&first, &|w| observer.warning(w))?;
        // the record memory of one point (each worker thread holds one)
        let mut point_settings = first_point.settings.clone();
        crate::add_probes(
            &mut point_settings,
            &first_point.sys,
            &[&first_point.observe.dof, &first_point.observe.orbit_x],
        )?;
        crate::limits::check_record_memory(
            &first_point.sys,
            &point_settings,
            certify != Certify::None,
        )?;
        let mut base_settings = crate::settings_from_model(&spec.model.model);
        spec.overrides.apply(&mut base_settings, &spec.model.name)?;
        let hash = spec
            .model
            .model
            .model_hash()
            .map_err(|e| Error::runtime(e.to_string()))?;
        let manifest = spec.manifest(hash, &base_settings);
        let id = manifest.id();
        Ok(Sweep {
            spec,
            setup,
            manifest,
            id,
        })
    }

    /// The sweep's specification.
    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// The manifest (`sweep.json`).
    pub fn manifest(&self) -> &SweepManifest {
        &self.manifest
    }

    /// The sweep's identity (hex SHA-256 of the manifest).
    pub fn id(&self) -> &str {
        &self.id
    }

    /// The evaluator of one point, as the runner calls it.
    pub fn setup(&self) -> &PointSetup {
        &self.setup
    }

    fn plan(&self, shard: Shard, threads: usize) -> RunPlan {
        RunPlan {
            ic: self.spec.ic,
            direction: self.spec.direction,
            shard,
            threads,
        }
    }

    /// Opens `dir` for this sweep: refuses a file, a folder that is not a
    /// sweep folder, one another process is writing (its lock) or one that
    /// holds another sweep; writes `sweep.json` and opens the journal (the
    /// points it holds are not run again). The folder stays locked until
    /// the returned [`SweepFolder`] is dropped.
    pub fn open(&self, dir: &Path, shard: Shard) -> Result<SweepFolder<'_>> {
        output::prepare_dir(dir)?;
        // one writer per folder: a second sweep into it is refused, naming the first
        let lock = rotordyn_io::FolderLock::acquire(dir)?;
        if dir.join("sweep.json").exists() && output::read_manifest(dir)?.id() != self.id {
            return Err(Error::input(format!(
                "{}: holds a different sweep (other model, parameters or settings); use a new --out folder or delete it",
                dir.display()
            )));
        }
        rotordyn_io::write_json(&dir.join("sweep.json"), &self.manifest)?;
        let journal = Journal::open(&dir.join("journal.jsonl"), &self.id)?;
        let chains = self
            .spec
            .grid
            .shard_chains(self.spec.ic, self.spec.direction, shard);
        let total = chains.iter().map(Vec::len).sum();
        let resumed = chains
            .iter()
            .flatten()
            .filter(|i| journal.done().contains_key(i))
            .count();
        Ok(SweepFolder {
            sweep: self,
            dir: dir.to_path_buf(),
            shard,
            journal,
            total,
            resumed,
            _lock: lock,
        })
    }

    /// Runs shard `shard` on `threads` worker threads (0: all cores)
    /// without files; returns its records by index.
    pub fn run_in_memory<O: SweepObserver + ?Sized>(
        &self,
        shard: Shard,
        threads: usize,
        observer: &O,
    ) -> Result<Vec<PointRecord>> {
        let eval = Evaluate {
            setup: &self.setup,
            observer,
        };
        runner::run(
            &self.spec.grid,
            &self.plan(shard, threads),
            None,
            &self.id,
            &eval,
            observer,
        )
    }

    /// The per-point and Poincaré tables of `records` (what the folder's
    /// `sweep.parquet` and `poincare.parquet` hold).
    pub fn tables(&self, records: &[PointRecord]) -> (rotordyn_io::Table, rotordyn_io::Table) {
        output::tables(&self.manifest, records)
    }
}

/// A sweep folder opened for one shard: locked, with its journal.
pub struct SweepFolder<'a> {
    sweep: &'a Sweep,
    dir: PathBuf,
    shard: Shard,
    journal: Journal,
    total: usize,
    resumed: usize,
    _lock: rotordyn_io::FolderLock,
}

impl SweepFolder<'_> {
    /// Points of the shard.
    pub fn total(&self) -> usize {
        self.total
    }

    /// Points of the shard the journal already holds.
    pub fn resumed(&self) -> usize {
        self.resumed
    }

    /// The journal's warning about lines it skipped, if any.
    pub fn journal_warning(&self) -> Option<&str> {
        self.journal.skipped_warning()
    }

    /// Runs the shard's points the journal does not hold, journaling each,
    /// then writes `sweep.parquet` and `poincare.parquet` (of the shard's
    /// points); returns the shard's records by index.
    pub fn run<O: SweepObserver + ?Sized>(
        &self,
        threads: usize,
        observer: &O,
    ) -> Result<Vec<PointRecord>> {
        let eval = Evaluate {
            setup: &self.sweep.setup,
            observer,
        };
        let records = runner::run(
            &self.sweep.spec.grid,
            &self.sweep.plan(self.shard, threads),
            Some(&self.journal),
            &self.sweep.id,
            &eval,
            observer,
        )?;
        output::write_tables(&self.dir, &self.sweep.manifest, &records)?;
        Ok(records)
    }
}
