//! One nonlinear case, end to end on an assembled system: transient run →
//! analysis ([`crate::analysis`]) → the optional evidence for the verdict
//! (its certificate, [`crate::certify()`]; the largest Lyapunov exponent).
//! Shared by `rotordyn run`, `sweep` and `paper`, and by [`crate::Case`].

use crate::analysis::analyse;
use crate::certify::Certify;
use crate::error::{Error, Result};
use crate::observe::Observe;
use crate::settings::{add_probes, rpm_to_rad_s, start_state};
use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use rotordyn_signals::certificate::Certificate;
use rotordyn_signals::chaos::LyapunovExponent;
use rotordyn_signals::classify::{Classification, Motion};
use rotordyn_signals::poincare::PoincareSection;
use rotordyn_signals::spectrum::{OrderTable, Spectrum};
use rotordyn_transient::{
    elements_from_faults, lyapunov_with_plan, simulate_reference, simulate_with_plan,
    LyapunovSettings, NonlinearElement, Plan, ReferenceSettings, Start, TimeResponse,
    TransientError, TransientSettings, ValidityBreach,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Everything computed for one case.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseOutcome {
    /// Spin speed (rpm).
    pub speed_rpm: f64,
    /// Observation.
    pub observe: Observe,
    /// The transient response (probes, Poincaré section, summary).
    pub response: TimeResponse,
    /// Observed displacement series (m) after the discard.
    pub y: Vec<f64>,
    /// Orbit horizontal series (m).
    pub x: Vec<f64>,
    /// Observed velocity series (m/s).
    pub vy: Vec<f64>,
    /// Poincaré section of the observed DOF (displacement, velocity).
    pub section: PoincareSection,
    /// One-sided amplitude spectrum of the observed DOF (rectangular window:
    /// the record is an integer number of revolutions).
    pub spectrum: Option<Spectrum>,
    /// Order amplitudes (1X, 2X, 3X, ½X, ⅓X, ¼X).
    pub orders: Option<OrderTable>,
    /// Motion classification at Δt (None outside model validity).
    pub classification: Option<Classification>,
    /// The verdict's certificate (when `VerdictChecks::certify` asks for
    /// one and the case has a verdict).
    pub certificate: Option<Certificate>,
}

impl CaseOutcome {
    /// The verdict at the second convergence level (Δt/2), when it ran.
    pub fn half_dt_verdict(&self) -> Option<Motion> {
        self.certificate
            .as_ref()?
            .convergence
            .as_ref()?
            .verdicts
            .get(1)
            .copied()
    }

    /// The force laws the run used outside their range over the kept
    /// window (`TimeResponse::validity`); `None` when within the model's
    /// validity. Such a case has no motion verdict.
    pub fn outside_validity(&self) -> Option<&[ValidityBreach]> {
        let v = &self.response.validity;
        (!v.is_empty()).then_some(v.as_slice())
    }
}
/// Which integrator a case runs on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum CaseIntegrator {
    /// Newmark-β / HHT-α with event location (the settings' scheme).
    #[default]
    Newmark,
    /// The adaptive reference integrator (`rotordyn_transient::reference`)
    /// on the same grid; its convergence levels are rtol/100 and rtol/10⁴.
    Reference(ReferenceSettings),
}

/// Optional evidence for a case's motion verdict, each costing runs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VerdictChecks {
    /// How much of the verdict's certificate runs ([`crate::certify()`]).
    pub certify: Certify,
    /// Estimate the largest Lyapunov exponent over the kept revolutions
    /// (two trajectories, see [`lyapunov_of`]) and give it to the
    /// classifier (one more pair of runs, at Δt).
    pub lyapunov: bool,
    /// The integrator of the case's runs.
    pub integrator: CaseIntegrator,
}

/// The largest Lyapunov exponent of a case: two trajectories from the
/// run's start with the run's settings (`rotordyn_transient::
/// lyapunov_two_trajectory`: separation 1e-6 of the elements' length
/// scale, renormalised every revolution), averaged over the kept
/// revolutions. None when the estimate is not finite or a trajectory
/// diverges (the run's own divergence is reported by the run).
pub fn lyapunov_of(
    plan: &Arc<Plan>,
    elements: &[Box<dyn NonlinearElement>],
    settings: &TransientSettings,
    start: &Start,
) -> Option<LyapunovExponent> {
    let omega = plan.omega();
    let kept = settings.periods.saturating_sub(settings.discard_periods);
    if kept == 0 {
        return None;
    }
    let lyap = LyapunovSettings {
        periods: kept,
        ..LyapunovSettings::default()
    };
    let r = lyapunov_with_plan(plan, elements, settings, start, &lyap).ok()?;
    let period = settings
        .period_s
        .unwrap_or(2.0 * std::f64::consts::PI / omega);
    // averaged over the renormalisation blocks completed (fewer than `kept`
    // when the separation stopped being finite)
    let averaged = r.running.len() as f64 * lyap.renormalize_every as f64 * period;
    r.exponent_per_s
        .is_finite()
        .then(|| LyapunovExponent::two_trajectory(r.exponent_per_s, averaged))
}

/// Which run of a case failed: the case's own or one of its certificate's
/// (serialised as the labels the summaries have always carried).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FailedRun {
    /// The case's run at its own step Δt.
    #[serde(rename = "Δt")]
    Dt,
    /// The certificate's re-run at Δt/2.
    #[serde(rename = "Δt/2")]
    HalfDt,
    /// The certificate's re-run at Δt/4.
    #[serde(rename = "Δt/4")]
    QuarterDt,
    /// The certificate's continuation over a second kept window.
    #[serde(rename = "persistence")]
    Persistence,
    /// The certificate's run on the other integrator.
    #[serde(rename = "reference")]
    Reference,
}

impl FailedRun {
    /// The label: `Δt`, `Δt/2`, `Δt/4`, `persistence`, `reference`.
    pub fn label(self) -> &'static str {
        match self {
            FailedRun::Dt => "Δt",
            FailedRun::HalfDt => "Δt/2",
            FailedRun::QuarterDt => "Δt/4",
            FailedRun::Persistence => "persistence",
            FailedRun::Reference => "reference",
        }
    }
}

impl std::fmt::Display for FailedRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

/// A transient run that stopped on the way (Newton failure, a singular
/// step matrix): what failed, and what to change.
#[derive(Clone, Debug, Serialize)]
pub struct SolverFailure {
    /// Which run failed: the case's own (`Δt`) or a certificate run
    /// (`Δt/2`, `Δt/4`, `persistence`, `reference`).
    pub run: FailedRun,
    /// The solver's message.
    pub message: String,
    /// What to change in the model or the flags, when known.
    pub hint: Option<String>,
    /// Time at which the solver stopped (s), when it says.
    pub t_s: Option<f64>,
    /// Element with the largest force residual (Newton failure).
    pub element: Option<String>,
}

impl SolverFailure {
    /// The failure of run `run` of a case of `model` with the solver's error `e`.
    pub fn new(model: &Model, run: FailedRun, e: &TransientError) -> SolverFailure {
        let (t_s, element) = match e {
            TransientError::NewtonFailed { t, element, .. } => (Some(*t), Some(element.clone())),
            _ => (None, None),
        };
        SolverFailure {
            run,
            message: e.to_string(),
            hint: solver_hint(model, e),
            t_s,
            element,
        }
    }

    /// One line: the speed, the run, the message and the hint.
    pub fn line(&self, speed_rpm: f64) -> String {
        let at = if self.run == FailedRun::Dt {
            String::new()
        } else {
            format!(" at {}", self.run)
        };
        let hint = self
            .hint
            .as_ref()
            .map(|h| format!("; {h}"))
            .unwrap_or_default();
        format!("{speed_rpm} rpm{at}: {}{hint}", self.message)
    }
}

/// What to change after a solver failure `e` of `model`, when it is known.
pub fn solver_hint(model: &Model, e: &TransientError) -> Option<String> {
    match e {
        TransientError::NewtonFailed { element, .. } => {
            let exact_sign = model.faults.rub.iter().any(|r| r.v_reg == 0.0);
            if element.starts_with("rub") && exact_sign {
                Some(
                    "the rub friction has an exact sign (v_reg = 0), whose set-valued force at rolling contact has no Newton solution: set v_reg > 0 in [[faults.rub]] (the paper preset uses 0.01 m/s)"
                        .into(),
                )
            } else {
                Some("try more steps_per_rev, or a larger max_iterations in [integrator]".into())
            }
        }
        _ => None,
    }
}

/// Runs one case on an assembled system, with the verdict `checks`.
pub fn run_case(
    model: &Model,
    sys: &RotorSystem,
    speed_rpm: f64,
    settings: &TransientSettings,
    observe: &Observe,
    start: Option<Start>,
    checks: VerdictChecks,
) -> Result<CaseOutcome> {
    let omega = rpm_to_rad_s(speed_rpm);
    if omega.is_nan() || omega <= 0.0 {
        return Err(Error::input(format!(
            "speed {speed_rpm} rpm: must be > 0 for a transient run"
        )));
    }
    let mut settings = settings.clone();
    add_probes(&mut settings, sys, &[&observe.dof, &observe.orbit_x])?;
    let start = match start {
        Some(s) => s,
        None => start_state(model, sys, omega)?,
    };
    let failed =
        |run: FailedRun, e: &TransientError, partial: Option<Box<CaseOutcome>>| Error::Solver {
            failure: SolverFailure::new(model, run, e),
            speed_rpm,
            partial,
        };
    // one plan for the run, its Δt/2 twin and their Lyapunov pairs
    let elements = elements_from_faults(&sys.faults, &sys.dofs)
        .map_err(|e| failed(FailedRun::Dt, &e, None))?;
    let plan = settings
        .validate()
        .and_then(|()| Plan::new(sys, omega, &elements, settings.reduction))
        .map_err(|e| failed(FailedRun::Dt, &e, None))?;
    let response = match checks.integrator {
        CaseIntegrator::Newmark => simulate_with_plan(&plan, sys, &elements, &settings, &start),
        CaseIntegrator::Reference(r) => {
            simulate_reference(&plan, sys, &elements, &settings, &start, &r)
        }
    }
    .map_err(|e| failed(FailedRun::Dt, &e, None))?;
    // a run outside the model's validity gets no verdict: no evidence for one
    let valid = response.validity.is_empty();
    // the exponent only of a run that stayed bounded
    let lam = (checks.lyapunov && valid && response.diverged.is_none())
        .then(|| lyapunov_of(&plan, &elements, &settings, &start))
        .flatten();
    let mut a = analyse(&response, observe, &settings, speed_rpm, lam.as_ref())?;
    if !valid {
        a.classification = None;
    }
    let mut outcome = CaseOutcome {
        speed_rpm,
        observe: observe.clone(),
        response,
        y: a.y,
        x: a.x,
        vy: a.vy,
        section: a.section,
        spectrum: a.spectrum,
        orders: a.orders,
        classification: a.classification,
        certificate: None,
    };
    if outcome.classification.is_some() && checks.certify != Certify::None {
        let ctx = crate::certify::Context {
            plan: &plan,
            sys,
            elements: &elements,
            settings: &settings,
            start: &start,
            observe,
            speed_rpm,
            integrator: checks.integrator,
        };
        match crate::certify::certify(&ctx, &outcome, checks.certify) {
            Ok(c) => outcome.certificate = Some(c),
            Err(f) => return Err(failed(f.run, &f.error, Some(Box::new(outcome)))),
        }
    }
    Ok(outcome)
}
