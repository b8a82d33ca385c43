//! Studies over the rotordyn crates: what turns a model file into a
//! verdict, as a library (no terminal code) that the `rotordyn` program
//! and the Python package are thin over.
//!
//! - [`Case`] ([`case`]): model → settings → transient run → analysis →
//!   certificate; `Case::from_file(path)?.observe("node4")?.run(&checks)?`
//!   gives the verdict, the probes by name and the summary `rotordyn run`
//!   writes.
//! - [`run_case`] ([`run`]): one case on an assembled system (sweeps run
//!   their points through it); [`analysis`]: the Poincaré section, spectra,
//!   orders and classification of a response; [`certify()`]: the runs
//!   behind a verdict's certificate; [`validity`]: model validity.
//! - [`critical`]: the critical speeds over the default range (to 1.25 ×
//!   60·f of the highest followed mode at rest).
//! - [`windows`]: element extrema and state times over the whole run and
//!   over the kept window, labelled (`summary.json`'s `windows`).
//! - [`sanity`]: pre-flight physics checks (time step against the stiffest
//!   mode and contact frequencies, conditioning, sag, speed past the mesh).
//! - [`sweep`]: parameter sweeps by dotted path over a grid, on all
//!   cores, resumable from a journal, sharded, merged; the sweep folder's
//!   files (`sweep.json`, `journal.jsonl`, `sweep.parquet`,
//!   `poincare.parquet`).
//! - [`load`]: models from files, presets, TOML text, dotted-path
//!   overrides; [`settings`]: transient settings from the model and their
//!   overrides; [`limits`]: a run's record memory.
//!
//! One error type, [`Error`], wraps the lower layers' errors with context.

pub mod analysis;
pub mod case;
pub mod certify;
pub mod critical;
pub mod end_state;
pub mod error;
pub mod limits;
pub mod load;
pub mod observe;
pub mod run;
pub mod sanity;
pub mod settings;
pub mod sweep;
pub mod validity;
pub mod windows;

pub use analysis::{accuracy_floor, analyse, Analysis};
pub use case::{Case, CaseConfig, CaseRun, FailedRunSummary, RunSummary};
pub use certify::{certify, Certify};
pub use critical::{critical_range, critical_speeds, CriticalRange};
pub use end_state::EndState;
pub use error::{Error, ErrorKind, Result};
pub use load::LoadedModel;
pub use observe::Observe;
pub use run::{
    lyapunov_of, run_case, solver_hint, CaseIntegrator, CaseOutcome, FailedRun, SolverFailure,
    VerdictChecks,
};
pub use settings::{
    add_probes, check_modes, check_run_size, rpm_to_rad_s, settings_from_model, speeds_as_given,
    start_state, RunOverrides,
};
pub use validity::{validity_label, ModelValidity};
pub use windows::{WindowStats, Windows};
