//! The driver of a transient run: an [`Integrator`] over the time grid with
//! the observers of [`crate::observe`] (probe recording, Poincaré sampling,
//! divergence watch, whirl tracking), assembled into a [`TimeResponse`].

use crate::elements::{elements_from_faults, NonlinearElement};
use crate::error::TransientError;
use crate::integrator::{Integrator, Plan};
use crate::observe::{
    diagnose, drive, DivergenceWatch, Observer, PoincareSampler, ProbeRecorder, Stepper,
    WhirlTracker,
};
use crate::response::{OutputExtremum, StateTime, StateVector, Summary, TimeResponse};
use crate::settings::{Start, TransientSettings};
use rotordyn_fe::RotorSystem;
use std::sync::Arc;

/// Runs a transient simulation of `sys` at spin speed `omega` (rad/s).
///
/// Returns the recorded response; a detected divergence stops the run and is
/// reported in [`TimeResponse::diverged`] with everything computed so far.
/// Errors: invalid settings or start state, singular matrices, and Newton
/// failure after the maximum number of step cuts.
pub fn simulate(
    sys: &RotorSystem,
    omega: f64,
    settings: &TransientSettings,
    start: &Start,
) -> Result<TimeResponse, TransientError> {
    let elements = elements_from_faults(&sys.faults, &sys.dofs)?;
    simulate_with_elements(sys, omega, &elements, settings, start)
}

/// As [`simulate`], with caller-built elements (e.g. a custom
/// [`NonlinearElement`] not described by a `FaultSpec`).
pub fn simulate_with_elements(
    sys: &RotorSystem,
    omega: f64,
    elements: &[Box<dyn NonlinearElement>],
    settings: &TransientSettings,
    start: &Start,
) -> Result<TimeResponse, TransientError> {
    settings.validate()?;
    let plan = Plan::new(sys, omega, elements, settings.reduction)?;
    simulate_with_plan(&plan, sys, elements, settings, start)
}

/// As [`simulate_with_elements`] on a prepared [`Plan`] of `sys` at its
/// speed with these `elements` (runs sharing a plan pay its set-up once:
/// a Δt/2 re-run, sweep points at the same speed).
pub fn simulate_with_plan(
    plan: &Arc<Plan>,
    sys: &RotorSystem,
    elements: &[Box<dyn NonlinearElement>],
    settings: &TransientSettings,
    start: &Start,
) -> Result<TimeResponse, TransientError> {
    let mut integ = Integrator::with_plan(plan, elements, settings, start)?;
    let omega = plan.omega();
    let n = sys.dofs.len();
    for p in &settings.probes {
        if p.dof >= n {
            return Err(TransientError::DofOutOfRange {
                what: "probe".into(),
                index: p.dof,
                n,
            });
        }
    }
    let spp = settings.steps_per_period as u64;
    let total = settings.periods as u64 * spp;
    let discard = settings.discard_periods as u64 * spp;

    let mut recorder = ProbeRecorder::new(settings, elements, &sys.dofs);
    let mut pc_dofs: Vec<usize> = Vec::new();
    for p in &settings.probes {
        if !pc_dofs.contains(&p.dof) {
            pc_dofs.push(p.dof);
        }
    }
    if pc_dofs.is_empty() {
        pc_dofs = integ.nonlinear_dofs().to_vec();
    }
    let n_pc = settings.periods - settings.discard_periods + 1;
    let mut poincare = PoincareSampler::new(pc_dofs, &sys.dofs, spp, discard, n_pc);
    let bound = settings.divergence_bound.unwrap_or(if elements.is_empty() {
        1.0
    } else {
        1e3 * integ.length_scale
    });
    let mut watch = DivergenceWatch::new(bound, spp);
    let mut whirl = WhirlTracker::new(&integ, elements, spp);
    {
        let observers: &mut [&mut dyn Observer<Integrator<'_>>] =
            &mut [&mut watch, &mut whirl, &mut recorder, &mut poincare];
        drive(&mut integ, total, observers)?;
    }
    let diverged = watch
        .trigger()
        .map(|t| diagnose(t, &whirl, elements, &sys.dofs, omega));
    let (times, series) = recorder.into_parts();
    let poincare = poincare.into_section();

    integ.sync();
    let st = &integ.stats;
    let summary = Summary {
        steps: st.steps,
        substeps: st.substeps,
        step_cuts: st.cuts,
        events: st.events,
        crossings: st.crossings,
        lattice_events: integ.uses_lattice(),
        propagator: integ.propagator().to_string(),
        newton_iterations: st.newton_iterations,
        newton_max: st.newton_max,
        newton_mean: if st.newton_solves > 0 {
            st.newton_iterations as f64 / st.newton_solves as f64
        } else {
            0.0
        },
        dt_s: integ.dt(),
        duration_s: integ.time() - integ.t_origin,
        state_time: elements
            .iter()
            .zip(&integ.state_time)
            .map(|(e, times)| StateTime {
                element: e.name().to_string(),
                time_s: e
                    .state_labels()
                    .iter()
                    .zip(times)
                    .map(|(l, &t)| (l.to_string(), t))
                    .collect(),
            })
            .collect(),
        output_extrema: elements
            .iter()
            .zip(&integ.extrema)
            .flat_map(|(e, ex)| {
                e.output_specs()
                    .iter()
                    .zip(ex)
                    .map(|(o, &(mn, mx))| OutputExtremum {
                        element: e.name().to_string(),
                        output: o.name.to_string(),
                        unit: o.unit.to_string(),
                        max: mx,
                        min: mn,
                    })
            })
            .collect(),
        energy: integ.energy_balance(),
        reduction: integ.model.physical.as_ref().map(|p| p.basis.summary()),
    };
    Ok(TimeResponse {
        omega_rad_s: omega,
        t: times,
        probes: series,
        poincare,
        summary,
        final_state: StateVector {
            t_s: integ.time(),
            q: integ.q().to_vec(),
            v: integ.v().to_vec(),
        },
        diverged,
    })
}
