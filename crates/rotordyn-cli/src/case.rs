//! One nonlinear case, end to end: model → assembly → transient run →
//! Poincaré section, spectrum, order table, motion classification, and the
//! optional evidence for the verdict (the Δt/2 check, the largest Lyapunov
//! exponent). Shared by `run`, `sweep` and `paper`.

use crate::certify::Certify;
use crate::commands::common::rpm_to_rad_s;
use crate::error::{CliError, CliResult};
pub use crate::validity::{validity_label, ModelValidity};
use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use rotordyn_signals::certificate::Certificate;
use rotordyn_signals::chaos::LyapunovExponent;
use rotordyn_signals::classify::{
    classify, Classification, ClassifyInput, ClassifyOptions, Motion, Quantity, SectionCoordinate,
};
use rotordyn_signals::poincare::PoincareSection;
use rotordyn_signals::spectrum::{
    amplitude_spectra, order_table_of_spectrum, standard_orders, OrderTable, Spectrum, Window,
};
use rotordyn_transient::{
    elements_from_faults, lyapunov_with_plan, simulate_reference, simulate_with_plan,
    LyapunovSettings, NewtonSettings, NonlinearElement, Plan, Probe, ProbeQuantity,
    ReferenceSettings, Scheme, Start, TimeResponse, TransientError, TransientSettings,
    ValidityBreach,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Where a case is observed: the Poincaré/spectrum DOF and the orbit pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observe {
    /// DOF whose waveform, spectrum and Poincaré section are analysed (e.g. `node4.y`).
    pub dof: String,
    /// Horizontal DOF of the orbit (x-axis), e.g. `node4.x`, or `node3.x` for node 6.
    pub orbit_x: String,
}

impl Observe {
    /// The paper's observation at a node: node 6 (pedestal, y only) is
    /// observed as (x3, y6), a shaft node N as (xN, yN).
    pub fn node(sys: &RotorSystem, node: usize) -> CliResult<Observe> {
        let y = format!("node{node}.y");
        if sys.dofs.index_by_name(&y).is_none() {
            return Err(CliError::input(format!(
                "observation node {node} has no y DOF (nodes: {:?})",
                sys.dofs.nodes()
            )));
        }
        let own_x = format!("node{node}.x");
        let orbit_x = if sys.dofs.index_by_name(&own_x).is_some() {
            own_x
        } else {
            // A pedestal: pair it with the x of the bearing's shaft node above it.
            let bearing_node = sys
                .bearings
                .iter()
                .find(|b| {
                    b.outer
                        .1
                        .is_some_and(|i| sys.dofs.get(i).map(|d| d.node) == Some(node))
                })
                .map(|b| b.node)
                .ok_or_else(|| {
                    CliError::input(format!(
                        "node {node}: no x DOF and no bearing above it to pair for the orbit"
                    ))
                })?;
            format!("node{bearing_node}.x")
        };
        Ok(Observe { dof: y, orbit_x })
    }

    /// Parses `node4`, `node4.y`, `4` or `node6`.
    pub fn parse(sys: &RotorSystem, text: &str) -> CliResult<Observe> {
        let t = text.trim().to_ascii_lowercase();
        let base = t.strip_prefix("node").unwrap_or(&t);
        if let Ok(n) = base.parse::<usize>() {
            return Observe::node(sys, n);
        }
        let idx = sys.dofs.index_by_name(&t).ok_or_else(|| {
            CliError::input(format!(
                "--observe `{text}`: no such DOF (e.g. node4.y, node6.y, or a node like node4)"
            ))
        })?;
        let dof = sys
            .dofs
            .get(idx)
            .ok_or_else(|| CliError::input(format!("--observe `{text}`: no such DOF")))?;
        let mut o = Observe::node(sys, dof.node)?;
        o.dof = dof.to_string();
        Ok(o)
    }
}

/// Transient settings from the model's `[integrator]`, with the probes needed
/// by the observation added.
pub fn settings_from_model(model: &Model) -> TransientSettings {
    let i = &model.integrator;
    let scheme = match i.scheme {
        rotordyn_model::Scheme::Newmark => Scheme::Newmark {
            gamma: i.gamma(),
            beta: i.beta(),
        },
        rotordyn_model::Scheme::Hht => Scheme::Hht { alpha: i.alpha },
    };
    TransientSettings {
        scheme,
        steps_per_period: i.steps_per_rev,
        periods: i.revs,
        discard_periods: i.discard_revs,
        newton: NewtonSettings {
            tol_residual: i.tol_residual,
            tol_increment: i.tol_increment,
            max_iterations: i.max_iterations,
        },
        event_location: i.event_location,
        ..TransientSettings::default()
    }
}

/// Checks `settings.reduction` (`--modes N`) against the system: at most
/// n − m_b fixed-interface modes, m_b the boundary DOFs kept physically (the
/// nonlinear elements' and the bearing dampers' DOFs).
pub fn check_modes(
    sys: &RotorSystem,
    speed_rpm: f64,
    settings: &TransientSettings,
) -> CliResult<()> {
    let Some(modes) = settings.reduction else {
        return Ok(());
    };
    let omega = crate::commands::common::rpm_to_rad_s(speed_rpm);
    let max = rotordyn_transient::reduction::max_modes(sys, omega)
        .map_err(|e| CliError::input(e.to_string()))?;
    if modes == 0 || modes > max {
        let n = sys.dofs.len();
        return Err(CliError::input(format!(
            "--modes {modes}: must be in [1, {max}] for this model ({n} DOFs, of which {} are kept physically: the nonlinear elements' and the bearing dampers' DOFs)",
            n - max
        )));
    }
    Ok(())
}

/// Checks a run's size given on the command line (the model file's values
/// are checked by the model validation with the same bounds).
pub fn check_run_size(steps_per_rev: usize, revs: usize, discard: usize) -> CliResult<()> {
    use rotordyn_model::validate::{MAX_REVS, MAX_STEPS_PER_REV, MAX_TOTAL_STEPS};
    if !(1..=MAX_STEPS_PER_REV).contains(&steps_per_rev) {
        return Err(CliError::input(format!(
            "--steps-per-rev {steps_per_rev}: must be in [1, {MAX_STEPS_PER_REV}]"
        )));
    }
    if !(1..=MAX_REVS).contains(&revs) {
        return Err(CliError::input(format!(
            "--revs {revs}: must be in [1, {MAX_REVS}]"
        )));
    }
    if steps_per_rev.saturating_mul(revs) > MAX_TOTAL_STEPS {
        return Err(CliError::input(format!(
            "--revs {revs} × --steps-per-rev {steps_per_rev}: more than {MAX_TOTAL_STEPS} time steps in one run"
        )));
    }
    if discard >= revs {
        return Err(CliError::input(format!(
            "--discard {discard}: must be < revs = {revs}"
        )));
    }
    Ok(())
}

/// Adds displacement and velocity probes for the named DOFs (no duplicates).
pub fn add_probes(
    settings: &mut TransientSettings,
    sys: &RotorSystem,
    names: &[&str],
) -> CliResult<()> {
    for name in names {
        let dof = sys.dofs.index_by_name(name).ok_or_else(|| {
            CliError::input(format!(
                "probe `{name}`: no such DOF (nodes: {:?})",
                sys.dofs.nodes()
            ))
        })?;
        for quantity in [ProbeQuantity::Displacement, ProbeQuantity::Velocity] {
            let p = Probe { dof, quantity };
            if !settings.probes.contains(&p) {
                settings.probes.push(p);
            }
        }
    }
    Ok(())
}

/// Initial state for a run: rest, or the linear steady state (faults ignored).
pub fn start_state(model: &Model, sys: &RotorSystem, omega: f64) -> CliResult<Start> {
    match model.integrator.start {
        rotordyn_model::Start::Rest => Ok(Start::Rest),
        rotordyn_model::Start::LinearSteady => {
            let lin = rotordyn_fe::linearization_of(model);
            let q = rotordyn_linear::harmonic_response(sys, omega, lin)
                .map_err(|e| CliError::runtime(format!("linear steady state: {e}")))?;
            Ok(Start::State {
                t0_s: 0.0,
                q: q.iter().map(|z| z.re).collect(),
                // d/dt Re(q e^{iΩt}) at t = 0 = Re(iΩ q) = −Ω Im q.
                v: q.iter().map(|z| -omega * z.im).collect(),
            })
        }
    }
}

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

fn series<'a>(r: &'a TimeResponse, name: &str) -> CliResult<&'a [f64]> {
    r.probes
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.values.as_slice())
        .ok_or_else(|| CliError::runtime(format!("probe `{name}` missing from the response")))
}

/// The signals of a response at the observation, and what they show.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// Observed displacement (m).
    pub y: Vec<f64>,
    /// Orbit horizontal displacement (m).
    pub x: Vec<f64>,
    /// Observed velocity (m/s).
    pub vy: Vec<f64>,
    /// Once-per-revolution section (displacement, velocity).
    pub section: PoincareSection,
    /// Amplitude spectrum (None when diverged or too short).
    pub spectrum: Option<Spectrum>,
    /// Order amplitudes.
    pub orders: Option<OrderTable>,
    /// Motion classification.
    pub classification: Option<Classification>,
}

/// Analyses a finished response at the observation (`lyapunov`: the
/// run's largest Lyapunov exponent, when estimated, for the classifier).
pub fn analyse(
    r: &TimeResponse,
    observe: &Observe,
    settings: &TransientSettings,
    speed_rpm: f64,
    lyapunov: Option<&LyapunovExponent>,
) -> CliResult<Analysis> {
    let y = series(r, &observe.dof)?.to_vec();
    let x = series(r, &observe.orbit_x)?.to_vec();
    let vy = series(r, &format!("{}.vel", observe.dof))?.to_vec();
    let spr = settings.steps_per_period / settings.decimation.max(1);
    let take = |v: &[f64]| -> Vec<f64> { v.iter().step_by(spr.max(1)).copied().collect() };
    let section = PoincareSection {
        x: take(&y),
        v: Some(take(&vy)),
    };
    if r.diverged.is_some() || y.len() < 2 * spr {
        return Ok(Analysis {
            y,
            x,
            vy,
            section,
            spectrum: None,
            orders: None,
            classification: None,
        });
    }
    let rev_hz = speed_rpm / 60.0;
    let fs = rev_hz * spr as f64;
    // The last multiple of 12 whole revolutions: a coherent record on which
    // 1X, 2X, 3X, ½X, ⅓X and ¼X all fall on exact bins (rectangular window).
    let revs = (y.len() / spr / 12 * 12).max((y.len() / spr).min(12));
    let rec = &y[y.len() - revs * spr..];
    // rectangular (orders on exact bins) and Hann (the classifier judges
    // discreteness on it: no leakage floor for incommensurate lines) from
    // one FFT
    let (spectrum, hann) =
        match amplitude_spectra(rec, fs, rev_hz, &[Window::Rectangular, Window::Hann]) {
            Ok(mut s) => {
                let hann = s.pop();
                (s.pop(), hann)
            }
            Err(_) => (None, None),
        };
    let orders = spectrum.as_ref().and_then(|spec| {
        order_table_of_spectrum(
            rec,
            spec,
            fs,
            rev_hz,
            &standard_orders(),
            Window::Rectangular,
        )
        .ok()
    });
    // Tolerances are relative to the attractor's size (the whole recorded
    // waveforms), per quantity over both axes of the orbit, not to the
    // spread of the section itself.
    let span = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        hi - lo
    };
    let vx = series(r, &format!("{}.vel", observe.orbit_x))
        .map(<[f64]>::to_vec)
        .unwrap_or_default();
    let (sx, svx) = (take(&x), take(&vx));
    let extra = [
        SectionCoordinate {
            values: &sx,
            quantity: Quantity::Displacement,
            span: Some(span(&x)),
        },
        SectionCoordinate {
            values: &svx,
            quantity: Quantity::Velocity,
            span: (!vx.is_empty()).then(|| span(&vx)),
        },
    ];
    let extra = if observe.orbit_x == observe.dof {
        &extra[..0]
    } else {
        &extra[..]
    };
    let opts = accuracy_floor(settings, &[&y, &x], [span(&y).max(span(&x)), span(&vy)]);
    let classification = Some(classify(
        &ClassifyInput {
            section: &section,
            spectrum: hann.as_ref(),
            lyapunov,
            rev_hz,
            attractor_span: Some([span(&y), span(&vy)]),
            extra,
        },
        &opts,
    ));
    Ok(Analysis {
        y,
        x,
        vy,
        section,
        spectrum,
        orders,
        classification,
    })
}

/// The classifier's options with the integrator's absolute accuracy floor:
/// a section mismatch below what the run resolves is not structure. The
/// displacement floor is the Newton solve's rounding floor 1e3·ε·max|q|
/// plus its increment tolerance accumulated over one revolution,
/// `tol_increment`·(displacement travelled per revolution ≈ 2·span); the
/// velocity floor is the same fraction of the velocity span
/// (`spans` = [displacement, velocity] of the observed motion).
pub fn accuracy_floor(
    settings: &TransientSettings,
    displacements: &[&[f64]],
    spans: [f64; 2],
) -> ClassifyOptions {
    let q_max = displacements
        .iter()
        .flat_map(|d| d.iter())
        .fold(0.0f64, |m, a| m.max(a.abs()));
    let floor = 1e3 * f64::EPSILON * q_max + settings.newton.tol_increment * 2.0 * spans[0];
    let rel = if spans[0] > 0.0 {
        floor / spans[0]
    } else {
        0.0
    };
    ClassifyOptions {
        abs_tol: floor,
        abs_tol_velocity: rel * spans[1],
        ..ClassifyOptions::default()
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
    /// How much of the verdict's certificate runs ([`crate::certify`]).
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

/// A transient run that stopped on the way (Newton failure, a singular
/// step matrix): what failed, and what to change.
#[derive(Clone, Debug, Serialize)]
pub struct SolverFailure {
    /// Which run failed: `Δt` (the case's run) or a certificate run (`Δt/2`,
    /// `Δt/4`, `persistence`, `reference`).
    pub run: &'static str,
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
    fn new(model: &Model, run: &'static str, e: &TransientError) -> SolverFailure {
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
        let at = if self.run == "Δt" {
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

/// Why a case has no complete outcome.
#[derive(Debug)]
pub enum CaseError {
    /// A transient run stopped; `partial` holds the outcome computed
    /// before it (the Δt run, when the Δt/2 check failed).
    Solver {
        /// What failed.
        failure: SolverFailure,
        /// Speed of the case (rpm).
        speed_rpm: f64,
        /// The outcome without the failed check, when the case's own run
        /// finished.
        partial: Option<Box<CaseOutcome>>,
    },
    /// Anything else (bad input, the linear steady start).
    Other(CliError),
}

impl From<CliError> for CaseError {
    fn from(e: CliError) -> Self {
        CaseError::Other(e)
    }
}

impl From<CaseError> for CliError {
    fn from(e: CaseError) -> Self {
        match e {
            CaseError::Solver {
                failure, speed_rpm, ..
            } => CliError::runtime(failure.line(speed_rpm)),
            CaseError::Other(e) => e,
        }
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
) -> Result<CaseOutcome, CaseError> {
    let omega = rpm_to_rad_s(speed_rpm);
    if omega.is_nan() || omega <= 0.0 {
        return Err(CliError::input(format!(
            "speed {speed_rpm} rpm: must be > 0 for a transient run"
        ))
        .into());
    }
    let mut settings = settings.clone();
    add_probes(&mut settings, sys, &[&observe.dof, &observe.orbit_x])?;
    let start = match start {
        Some(s) => s,
        None => start_state(model, sys, omega)?,
    };
    let failed = |run: &'static str, e: &TransientError, partial: Option<Box<CaseOutcome>>| {
        CaseError::Solver {
            failure: SolverFailure::new(model, run, e),
            speed_rpm,
            partial,
        }
    };
    // one plan for the run, its Δt/2 twin and their Lyapunov pairs
    let elements =
        elements_from_faults(&sys.faults, &sys.dofs).map_err(|e| failed("Δt", &e, None))?;
    let plan = settings
        .validate()
        .and_then(|()| Plan::new(sys, omega, &elements, settings.reduction))
        .map_err(|e| failed("Δt", &e, None))?;
    let response = match checks.integrator {
        CaseIntegrator::Newmark => simulate_with_plan(&plan, sys, &elements, &settings, &start),
        CaseIntegrator::Reference(r) => {
            simulate_reference(&plan, sys, &elements, &settings, &start, &r)
        }
    }
    .map_err(|e| failed("Δt", &e, None))?;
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
