//! [`Case`]: a model at one speed, observed at one DOF, ready to run — the
//! path from a model file to a verdict, in one place:
//!
//! ```no_run
//! use rotordyn_study::{Case, VerdictChecks};
//! let checks = VerdictChecks::default();
//! let run = rotordyn_study::Case::from_file("rotor.toml")?.observe("node4")?.run(&checks)?;
//! println!("{:?} {}", run.verdict(), run.probe("node4.y").map_or(0, <[f64]>::len));
//! # Ok::<(), rotordyn_study::Error>(())
//! ```
//!
//! A case is the model (validated, assembled once), its transient
//! settings (the model's `[integrator]` with [`RunOverrides`] and the
//! model's `[output] probes`), the speed (the model's operating speed
//! unless set) and the observation (the first `.y` probe's node unless
//! set). [`Case::run`] runs it as `rotordyn run` does — the model's `start`
//! (rest or the linear steady state) honoured — and gives a [`CaseRun`]:
//! the outcome, its verdict and certificate, the probes by name, and the
//! summary `rotordyn run` writes to `summary.json`, byte for byte.

use crate::error::{Error, Result};
use crate::load::{assemble, LoadedModel};
use crate::observe::Observe;
use crate::run::{run_case, CaseOutcome, SolverFailure, VerdictChecks};
use crate::sanity::Warning;
use crate::settings::{add_probes, check_modes, settings_from_model, RunOverrides};
use crate::validity::ModelValidity;
use crate::windows::Windows;
use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use rotordyn_signals::certificate::Certificate;
use rotordyn_signals::classify::{Classification, Motion};
use rotordyn_transient::TransientSettings;
use serde::Serialize;

/// A model at one speed, observed at one DOF (see the module doc).
#[derive(Clone, Debug)]
pub struct Case {
    loaded: LoadedModel,
    sys: RotorSystem,
    overrides: RunOverrides,
    settings: TransientSettings,
    speed_rpm: f64,
    observe: Observe,
}

impl Case {
    /// The case of a loaded model, at its operating speed, observed at its
    /// first `.y` probe (or its first probe; without probes at its first
    /// active fault, [`crate::observe::default_observation`]).
    pub fn new(loaded: LoadedModel) -> Result<Case> {
        Case::configure(loaded, &CaseConfig::default())
    }

    /// The case of a loaded model as `config` sets it up, in the order
    /// `rotordyn run` checks its input: faults off, assembly, overrides,
    /// probes, observation.
    pub fn configure(mut loaded: LoadedModel, config: &CaseConfig<'_>) -> Result<Case> {
        if config.no_faults {
            loaded.model = loaded.model.without_faults();
        }
        let sys = assemble(&loaded.model, &loaded.name)?;
        let settings = case_settings(&loaded, &sys, &config.overrides)?;
        let probes = &loaded.model.output.probes;
        let first_y = probes.iter().find(|p| p.ends_with(".y")).or(probes.first());
        let observe = match (config.observe, first_y) {
            (Some(o), _) => Observe::parse_in(&loaded.model, &sys, o)?,
            (None, Some(p)) => Observe::parse_in(&loaded.model, &sys, p)?,
            (None, None) => crate::observe::default_observation(&loaded.model, &sys)?,
        };
        Ok(Case {
            speed_rpm: config.speed_rpm.unwrap_or(loaded.model.operating.speed_rpm),
            loaded,
            sys,
            overrides: config.overrides.clone(),
            settings,
            observe,
        })
    }

    /// The case of a model file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Case> {
        Case::new(LoadedModel::from_file(&path.as_ref().to_string_lossy())?)
    }

    /// The case of a preset (`paper`, …).
    pub fn preset(name: &str) -> Result<Case> {
        Case::new(LoadedModel::preset(name)?)
    }

    /// The case of a model given as TOML text, named `name` in messages.
    pub fn from_toml(text: &str, name: &str) -> Result<Case> {
        Case::new(LoadedModel::from_toml(text, name)?)
    }

    /// Observes the case at `what`: a node (`node4`, `4`; a pedestal node
    /// pairs with the x of the shaft node above it) or a DOF (`node4.y`).
    pub fn observe(mut self, what: &str) -> Result<Case> {
        self.observe = Observe::parse_in(&self.loaded.model, &self.sys, what)?;
        Ok(self)
    }

    /// Runs the case at `speed_rpm` (rpm) instead of the model's speed.
    pub fn speed(mut self, speed_rpm: f64) -> Case {
        self.speed_rpm = speed_rpm;
        self
    }

    /// Overrides the model's `[integrator]` (revolutions, discard, steps
    /// per revolution, reduction, propagator); checked at once.
    pub fn with_overrides(mut self, overrides: RunOverrides) -> Result<Case> {
        let decimation = self.settings.decimation;
        self.settings = case_settings(&self.loaded, &self.sys, &overrides)?;
        self.overrides = overrides;
        self.record_every(decimation)
    }

    /// Records the probes at every `n`-th step of the kept window only
    /// (`TransientSettings::decimation`; 1, the default, records every
    /// step). The Poincaré section, the energy balance and the summary's
    /// extrema still see every step; the spectrum and the figure see the
    /// record, at steps_per_rev / n samples per revolution, so `n` must
    /// divide the steps per revolution.
    pub fn record_every(mut self, n: usize) -> Result<Case> {
        let spr = self.settings.steps_per_period;
        if n == 0 || spr % n != 0 {
            return Err(Error::input(format!(
                "record every {n} steps: allowed a divisor of the {spr} steps per revolution (1 records every step)"
            )));
        }
        self.settings.decimation = n;
        Ok(self)
    }

    /// The case with every fault switched off before assembly
    /// ([`Model::without_faults`]); speed, overrides and observation kept.
    pub fn without_faults(self) -> Result<Case> {
        let loaded = LoadedModel {
            model: self.loaded.model.without_faults(),
            ..self.loaded
        };
        let sys = assemble(&loaded.model, &loaded.name)?;
        let mut settings = case_settings(&loaded, &sys, &self.overrides)?;
        settings.decimation = self.settings.decimation;
        let mut observe = Observe::parse(&sys, &self.observe.dof)?;
        observe.label = self.observe.label.clone();
        Ok(Case {
            loaded,
            sys,
            settings,
            observe,
            ..self
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.loaded.model
    }

    /// The model as loaded (name, text).
    pub fn loaded(&self) -> &LoadedModel {
        &self.loaded
    }

    /// The assembled system.
    pub fn system(&self) -> &RotorSystem {
        &self.sys
    }

    /// The transient settings (the model's probes, not yet the
    /// observation's: [`run_case`] adds those).
    pub fn settings(&self) -> &TransientSettings {
        &self.settings
    }

    /// Speed (rpm).
    pub fn speed_rpm(&self) -> f64 {
        self.speed_rpm
    }

    /// The observation.
    pub fn observation(&self) -> &Observe {
        &self.observe
    }

    /// The pre-flight physics warnings at this speed and step
    /// ([`crate::sanity::check`]: time step against the stiffest mode and
    /// the contact frequencies, conditioning, sag, speed past the mesh).
    pub fn preflight(&self) -> Vec<Warning> {
        crate::sanity::check(
            &self.loaded.model,
            &self.sys,
            self.speed_rpm,
            self.settings.steps_per_period,
        )
    }

    /// The checks a run must pass before it starts: the reduction's mode
    /// count at this speed, and the record memory (the observation's
    /// probes included, a third copy with a certificate).
    pub fn check(&self, checks: &VerdictChecks) -> Result<()> {
        check_modes(&self.sys, self.speed_rpm, &self.settings)?;
        let mut with_observe = self.settings.clone();
        add_probes(
            &mut with_observe,
            &self.sys,
            &[&self.observe.dof, &self.observe.orbit_x],
        )?;
        crate::limits::check_record_memory(
            &self.sys,
            &with_observe,
            checks.certify != crate::Certify::None,
        )?;
        Ok(())
    }

    /// Runs the case with the verdict `checks` (see [`Case::run_with_warnings`]).
    pub fn run(&self, checks: &VerdictChecks) -> Result<CaseRun> {
        self.run_with_warnings(checks, self.preflight())
    }

    /// Runs the case, the pre-flight `warnings` already computed (and
    /// shown) by the caller. The Δt run failing is [`Error::Solver`] (its
    /// [`Case::failed_summary`] is what `rotordyn run` writes then); a
    /// certificate run failing gives the Δt run's [`CaseRun`] with
    /// [`CaseRun::failure`] set and no certificate.
    pub fn run_with_warnings(
        &self,
        checks: &VerdictChecks,
        warnings: Vec<Warning>,
    ) -> Result<CaseRun> {
        self.check(checks)?;
        let result = run_case(
            &self.loaded.model,
            &self.sys,
            self.speed_rpm,
            &self.settings,
            &self.observe,
            None,
            *checks,
        );
        let (outcome, failure) = match result {
            Ok(o) => (o, None),
            Err(Error::Solver {
                failure,
                partial: Some(o),
                ..
            }) => (*o, Some(failure)),
            Err(e) => return Err(e),
        };
        Ok(CaseRun {
            model_name: self.loaded.name.clone(),
            model_hash: self.model_hash(),
            settings: self.settings.clone(),
            outcome,
            failure,
            warnings,
        })
    }

    /// The model's hash as the summaries record it (empty when the model
    /// cannot be serialised).
    pub fn model_hash(&self) -> String {
        self.loaded.model.model_hash().unwrap_or_default()
    }

    /// The summary of a run whose own transient failed (`failure` from
    /// [`Error::Solver`]): no probes, no classification.
    pub fn failed_summary<'a>(&'a self, failure: &'a SolverFailure) -> FailedRunSummary<'a> {
        FailedRunSummary {
            model: &self.loaded.name,
            model_hash: self.model_hash(),
            speed_rpm: self.speed_rpm,
            settings: &self.settings,
            observe: &self.observe,
            failure,
        }
    }
}

/// How a case is set up from a loaded model ([`Case::configure`]).
#[derive(Clone, Debug, Default)]
pub struct CaseConfig<'a> {
    /// Overrides of the model's `[integrator]`.
    pub overrides: RunOverrides,
    /// Observed node or DOF (None: the first `.y` probe's, see [`Case::new`]).
    pub observe: Option<&'a str>,
    /// Speed (rpm; None: the model's operating speed).
    pub speed_rpm: Option<f64>,
    /// Every fault switched off before assembly.
    pub no_faults: bool,
}

/// The settings of a case: the model's `[integrator]`, the overrides, the
/// model's `[output] probes`.
fn case_settings(
    loaded: &LoadedModel,
    sys: &RotorSystem,
    overrides: &RunOverrides,
) -> Result<TransientSettings> {
    let mut settings = settings_from_model(&loaded.model);
    overrides.apply(&mut settings, &loaded.name)?;
    // physical names (`disk2.y`) stand for a DOF of this mesh; without
    // probes the model records its faults' DOFs
    let model = &loaded.model;
    let listed = if model.output.probes.is_empty() {
        model.fault_probes()
    } else {
        model.output.probes.clone()
    };
    let probes = listed
        .iter()
        .map(|p| {
            loaded
                .model
                .probe_dof_name(p)
                .map_err(|why| Error::input(format!("probe `{p}`: {why}")))
        })
        .collect::<Result<Vec<String>>>()?;
    let probes: Vec<&str> = probes.iter().map(String::as_str).collect();
    add_probes(&mut settings, sys, &probes)?;
    Ok(settings)
}

/// A finished case.
#[derive(Clone, Debug)]
pub struct CaseRun {
    /// Model display name (file path or `preset:NAME`).
    pub model_name: String,
    /// The model's hash.
    pub model_hash: String,
    /// The case's settings (as [`Case::settings`]).
    pub settings: TransientSettings,
    /// Everything computed.
    pub outcome: CaseOutcome,
    /// A certificate run that failed (the verdict is the Δt run's, with no
    /// certificate).
    pub failure: Option<SolverFailure>,
    /// The pre-flight warnings.
    pub warnings: Vec<Warning>,
}

impl CaseRun {
    /// The motion verdict at the observation; None when the run diverged,
    /// was too short, or left the model's validity.
    pub fn verdict(&self) -> Option<Motion> {
        self.outcome.classification.as_ref().map(|c| c.verdict)
    }

    /// The classification (verdict, reason, numbers).
    pub fn classification(&self) -> Option<&Classification> {
        self.outcome.classification.as_ref()
    }

    /// The verdict's certificate (with `checks.certify` other than none).
    pub fn certificate(&self) -> Option<&Certificate> {
        self.outcome.certificate.as_ref()
    }

    /// Sample times after the discard (s).
    pub fn time(&self) -> &[f64] {
        &self.outcome.response.t
    }

    /// A probe's series after the discard by name: `node4.y` (m),
    /// `node4.y.vel` (m/s); see [`CaseRun::probe_names`].
    pub fn probe(&self, name: &str) -> Option<&[f64]> {
        self.outcome
            .response
            .probes
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.values.as_slice())
    }

    /// The probes' names, in the order of `probes.parquet`'s columns.
    pub fn probe_names(&self) -> Vec<&str> {
        let probes = &self.outcome.response.probes;
        probes.iter().map(|p| p.name.as_str()).collect()
    }

    /// The summary `rotordyn run` writes to `summary.json`.
    pub fn summary(&self) -> RunSummary<'_> {
        let r = &self.outcome.response;
        RunSummary {
            model: &self.model_name,
            model_hash: self.model_hash.clone(),
            speed_rpm: self.outcome.speed_rpm,
            settings: &self.settings,
            solver: &r.summary,
            windows: Windows::of(
                r,
                self.settings.period(r.omega_rad_s).unwrap_or(f64::NAN),
                self.settings.discard_periods,
            ),
            diverged: &r.diverged,
            observe: &self.outcome.observe,
            model_validity: ModelValidity::of(&self.outcome),
            classification: &self.outcome.classification,
            orders: &self.outcome.orders,
            certificate: &self.outcome.certificate,
            failure: self.failure.as_ref(),
        }
    }

    /// [`CaseRun::summary`] as the text of `summary.json` (pretty JSON and
    /// a final newline).
    pub fn summary_json(&self) -> Result<String> {
        let mut text = serde_json::to_string_pretty(&self.summary())
            .map_err(|e| Error::runtime(format!("cannot encode JSON: {e}")))?;
        text.push('\n');
        Ok(text)
    }
}

/// The summary of a finished run (`summary.json`).
#[derive(Serialize)]
pub struct RunSummary<'a> {
    /// Model display name.
    pub model: &'a str,
    /// The model's hash.
    pub model_hash: String,
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// Transient settings.
    pub settings: &'a TransientSettings,
    /// The solver's summary. Its `output_extrema` and `state_time` cover
    /// the whole run, the discarded start-up transient included; `windows`
    /// gives them for the whole run and for the kept window, labelled.
    pub solver: &'a rotordyn_transient::Summary,
    /// Element extrema and state times per time window ([`Windows`]).
    pub windows: Windows,
    /// Divergence, when the run diverged.
    pub diverged: &'a Option<rotordyn_transient::Divergence>,
    /// Observation.
    pub observe: &'a Observe,
    /// Whether the force laws stayed within their range over the kept
    /// window; outside it there is no motion verdict.
    pub model_validity: ModelValidity,
    /// Motion classification.
    pub classification: &'a Option<Classification>,
    /// Order amplitudes.
    pub orders: &'a Option<rotordyn_signals::spectrum::OrderTable>,
    /// The verdict's certificate (`--certify dt|full`): convergence under
    /// Δt halving, persistence, the reference integrator.
    pub certificate: &'a Option<Certificate>,
    /// The certificate run that failed (only then present).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<&'a SolverFailure>,
}

/// The summary of a run whose own transient failed: no probes, no
/// classification, the failure and what to change.
#[derive(Serialize)]
pub struct FailedRunSummary<'a> {
    /// Model display name.
    pub model: &'a str,
    /// The model's hash.
    pub model_hash: String,
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// Transient settings.
    pub settings: &'a TransientSettings,
    /// Observation.
    pub observe: &'a Observe,
    /// What failed.
    pub failure: &'a SolverFailure,
}
