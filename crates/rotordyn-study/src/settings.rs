//! A case's transient settings: the model's `[integrator]`, overrides of
//! it (`--revs`, `--discard`, `--steps-per-rev`, `--modes`, `--propagator`),
//! the checks of a run's size and of the reduction's mode count, the probes
//! and the start state.

use crate::error::{Error, Result};
use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use rotordyn_transient::{NewtonSettings, Probe, ProbeQuantity, Scheme, Start, TransientSettings};
use serde::{Deserialize, Serialize};

/// Transient settings from the model's `[integrator]`, with the probes needed
/// by the observation added by the run ([`add_probes`]).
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
        rest_capture: i
            .rest_capture
            .unwrap_or(TransientSettings::default().rest_capture),
        ..TransientSettings::default()
    }
}

/// Checks `settings.reduction` (`--modes N`) against the system: at most
/// n − m_b fixed-interface modes, m_b the boundary DOFs kept physically (the
/// nonlinear elements' and the bearing dampers' DOFs).
pub fn check_modes(sys: &RotorSystem, speed_rpm: f64, settings: &TransientSettings) -> Result<()> {
    let Some(modes) = settings.reduction else {
        return Ok(());
    };
    let omega = rpm_to_rad_s(speed_rpm);
    let max = rotordyn_transient::reduction::max_modes(sys, omega).map_err(Error::Reduction)?;
    if modes == 0 || modes > max {
        let n = sys.dofs.len();
        return Err(Error::input(format!(
            "--modes {modes}: must be in [1, {max}] for this model ({n} DOFs, of which {} are kept physically: the nonlinear elements' and the bearing dampers' DOFs)",
            n - max
        )));
    }
    Ok(())
}

/// Checks a run's size given on the command line (the model file's values
/// are checked by the model validation with the same bounds).
pub fn check_run_size(steps_per_rev: usize, revs: usize, discard: usize) -> Result<()> {
    use rotordyn_model::validate::{MAX_REVS, MAX_STEPS_PER_REV, MAX_TOTAL_STEPS};
    if !(1..=MAX_STEPS_PER_REV).contains(&steps_per_rev) {
        return Err(Error::input(format!(
            "--steps-per-rev {steps_per_rev}: must be in [1, {MAX_STEPS_PER_REV}]"
        )));
    }
    if !(1..=MAX_REVS).contains(&revs) {
        return Err(Error::input(format!(
            "--revs {revs}: must be in [1, {MAX_REVS}]"
        )));
    }
    if steps_per_rev.saturating_mul(revs) > MAX_TOTAL_STEPS {
        return Err(Error::input(format!(
            "--revs {revs} × --steps-per-rev {steps_per_rev}: more than {MAX_TOTAL_STEPS} time steps in one run"
        )));
    }
    if discard >= revs {
        return Err(Error::input(format!(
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
) -> Result<()> {
    for name in names {
        let dof = sys.dofs.index_by_name(name).ok_or_else(|| {
            Error::input(format!(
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

/// Initial state for a run: rest, the linear steady state (faults
/// ignored), or a given state (`start_values`, or `start_file` read and
/// checked, see [`crate::end_state`]).
pub fn start_state(model: &Model, sys: &RotorSystem, omega: f64) -> Result<Start> {
    match model.integrator.start {
        rotordyn_model::Start::Rest => Ok(Start::Rest),
        rotordyn_model::Start::State => match &model.integrator.start_file {
            Some(f) => {
                let path = f.resolved();
                crate::end_state::EndState::read(&path)?.to_start(model, sys, &path)
            }
            None => crate::end_state::start_from_values(model, sys),
        },
        rotordyn_model::Start::LinearSteady => {
            let lin = rotordyn_fe::linearization_of(model);
            let q = rotordyn_linear::harmonic_response(sys, omega, lin).map_err(|error| {
                Error::Linear {
                    context: "linear steady state",
                    error,
                }
            })?;
            Ok(Start::State {
                t0_s: 0.0,
                q: q.iter().map(|z| z.re).collect(),
                // d/dt Re(q e^{iΩt}) at t = 0 = Re(iΩ q) = −Ω Im q.
                v: q.iter().map(|z| -omega * z.im).collect(),
            })
        }
    }
}

/// rpm → rad/s (Ω = 2π·n/60).
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// Puts back the speeds (rpm) as the user gave them (`0.3`) into a result's
/// speed list computed from rad/s (Ω·30/π = `0.30000000000000004`): the
/// results are computed at exactly those Ω, one per speed, in order, so
/// only the printed rpm changes. Lists of another length are left alone.
pub fn speeds_as_given(back: &mut [f64], asked: &[f64]) {
    if back.len() == asked.len() {
        back.copy_from_slice(asked);
    }
}

/// Command-line overrides of the model's `[integrator]` (None keeps the model's).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunOverrides {
    /// Revolutions simulated in total.
    pub revs: Option<usize>,
    /// Revolutions discarded as transient.
    pub discard: Option<usize>,
    /// Time steps per revolution.
    pub steps_per_rev: Option<usize>,
    /// Craig–Bampton reduction with this many fixed-interface modes
    /// (`TransientSettings::reduction`; None: the full model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<usize>,
    /// Linear propagator (`TransientSettings::propagator`; None: automatic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propagator: Option<rotordyn_transient::Propagator>,
}

impl RunOverrides {
    /// Applies the overrides and validates the settings.
    pub fn apply(&self, settings: &mut TransientSettings, source: &str) -> Result<()> {
        if let Some(r) = self.revs {
            settings.periods = r;
        }
        if let Some(d) = self.discard {
            settings.discard_periods = d;
        }
        if let Some(s) = self.steps_per_rev {
            if s == 0 {
                return Err(Error::input("--steps-per-rev 0: must be ≥ 1 (e.g. 1024)"));
            }
            settings.steps_per_period = s;
        }
        if let Some(m) = self.modes {
            if m == 0 {
                return Err(Error::input(
                    "--modes 0: must be ≥ 1 fixed-interface modes (omit --modes for the full model)",
                ));
            }
            settings.reduction = Some(m);
        }
        if let Some(p) = self.propagator {
            if p == rotordyn_transient::Propagator::Modal {
                if settings.reduction.is_some() {
                    return Err(Error::input(
                        "--propagator modal with --modes: the Craig–Bampton reduced model steps \
                         with the physical propagator (drop one of the two)",
                    ));
                }
                let (gamma, beta, alpha) = settings.scheme.coefficients();
                if !(gamma == 0.5 && beta == 0.25 && alpha == 0.0) {
                    return Err(Error::input(format!(
                        "--propagator modal needs average acceleration (γ = ½, β = ¼, α = 0); \
                         {source} [integrator] has γ = {gamma}, β = {beta}, α = {alpha}"
                    )));
                }
            }
            settings.propagator = p;
        }
        check_run_size(
            settings.steps_per_period,
            settings.periods,
            settings.discard_periods,
        )?;
        settings
            .validate()
            .map_err(|e| Error::input(format!("{source}: {e}")))
    }
}
