//! The driver of a transient run: an [`Integrator`] over the time grid with
//! the observers of [`crate::observe`] (probe recording, Poincaré sampling,
//! divergence watch, whirl tracking, kept-window extrema for model
//! validity), assembled into a [`TimeResponse`].

use crate::elements::{elements_from_faults, NonlinearElement};
use crate::error::TransientError;
use crate::integrator::{Integrator, Plan};
use crate::observe::{
    diagnose, drive, validity_breaches, DivergenceWatch, KeptExtrema, KeptWindowExtrema, Observer,
    PoincareSampler, ProbeRecorder, Stepper, WhirlTracker,
};
use crate::reference::{ReferenceIntegrator, ReferenceSettings};
use crate::response::{
    Divergence, OutputExtremum, PoincareSection, ProbeSeries, StateTime, StateVector, Summary,
    TimeResponse,
};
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
    let bound = divergence_bound(settings, elements, integ.length_scale);
    let run = observed_run(&mut integ, sys, elements, settings, bound)?;
    let validity = validity_breaches(elements, &run.kept);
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
        state_time: state_times(elements, &integ.state_time),
        output_extrema: output_extrema(elements, &integ.extrema),
        energy: integ.energy_balance(),
        reduction: integ.model.physical.as_ref().map(|p| p.basis.summary()),
        surfaces: crate::elements::jump_surface_stats(elements, |ei, j| {
            let (rests, rest_time) = integ.rest_count(ei, j);
            (integ.surface_crossing_count(ei, j), rests, rest_time)
        }),
    };
    Ok(run.response(plan.omega(), summary, validity, &integ))
}

/// As [`simulate_with_plan`] with the [`ReferenceIntegrator`] (adaptive
/// Dormand–Prince 5(4) with event location, see [`crate::reference`])
/// instead of Newmark: the same grid, observers and outputs. The summary's
/// `propagator` names the integrator and its tolerance; `substeps` counts
/// its accepted internal steps, `step_cuts` its rejected ones; no Newton
/// iterations and no energy balance.
pub fn simulate_reference(
    plan: &Arc<Plan>,
    sys: &RotorSystem,
    elements: &[Box<dyn NonlinearElement>],
    settings: &TransientSettings,
    start: &Start,
    reference: &ReferenceSettings,
) -> Result<TimeResponse, TransientError> {
    let mut integ = ReferenceIntegrator::with_plan(plan, elements, settings, start, reference)?;
    let scale = elements
        .iter()
        .map(|e| e.length_scale())
        .fold(0.0_f64, f64::max);
    let bound = divergence_bound(settings, elements, if scale > 0.0 { scale } else { 1.0 });
    let run = observed_run(&mut integ, sys, elements, settings, bound)?;
    let validity = validity_breaches(elements, &run.kept);
    let st = integ.stats();
    let summary = Summary {
        steps: st.grid_steps,
        substeps: st.accepted,
        step_cuts: st.rejected,
        events: st.events,
        crossings: st.events,
        lattice_events: false,
        propagator: format!(
            "reference: Dormand–Prince 5(4), rtol {:e}, event location",
            reference.rtol
        ),
        newton_iterations: 0,
        newton_max: 0,
        newton_mean: 0.0,
        dt_s: integ.dt(),
        duration_s: Stepper::time(&integ) - integ.start_time(),
        state_time: state_times(elements, &integ.state_time),
        output_extrema: output_extrema(elements, &integ.extrema),
        energy: None,
        reduction: None,
        surfaces: crate::elements::jump_surface_stats(elements, |ei, j| integ.surface_count(ei, j)),
    };
    Ok(run.response(plan.omega(), summary, validity, &integ))
}

/// The divergence bound: the settings' or 1e3 element length scales
/// (1 m without elements).
fn divergence_bound(
    settings: &TransientSettings,
    elements: &[Box<dyn NonlinearElement>],
    length_scale: f64,
) -> f64 {
    settings.divergence_bound.unwrap_or(if elements.is_empty() {
        1.0
    } else {
        1e3 * length_scale
    })
}

/// What the observers of a run kept.
struct ObservedRun {
    times: Vec<f64>,
    series: Vec<ProbeSeries>,
    poincare: PoincareSection,
    diverged: Option<Divergence>,
    kept: Vec<KeptExtrema>,
}

impl ObservedRun {
    /// The response with the stepper's final state.
    fn response<S: Stepper>(
        self,
        omega: f64,
        summary: Summary,
        validity: Vec<crate::ValidityBreach>,
        s: &S,
    ) -> TimeResponse {
        TimeResponse {
            omega_rad_s: omega,
            t: self.times,
            probes: self.series,
            poincare: self.poincare,
            summary,
            final_state: StateVector {
                t_s: s.time(),
                q: s.q().to_vec(),
                v: s.v().to_vec(),
            },
            diverged: self.diverged,
            kept_extrema: self.kept,
            validity,
        }
    }
}

/// Drives `s` over the run's grid with the divergence watch, the whirl
/// tracker, the probe recorder and the Poincaré sampler (in that order),
/// and leaves the whole physical state current.
fn observed_run<S: Stepper>(
    s: &mut S,
    sys: &RotorSystem,
    elements: &[Box<dyn NonlinearElement>],
    settings: &TransientSettings,
    bound: f64,
) -> Result<ObservedRun, TransientError> {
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
        pc_dofs = s.nonlinear_dofs().to_vec();
    }
    let n_pc = settings.periods - settings.discard_periods + 1;
    let mut poincare = PoincareSampler::new(pc_dofs, &sys.dofs, spp, discard, n_pc);
    let mut watch = DivergenceWatch::new(bound, spp);
    let mut whirl = WhirlTracker::new(&*s, elements, spp);
    let mut kept = KeptWindowExtrema::new(elements, discard);
    {
        let observers: &mut [&mut dyn Observer<S>] = &mut [
            &mut watch,
            &mut whirl,
            &mut recorder,
            &mut poincare,
            &mut kept,
        ];
        drive(s, total, observers)?;
    }
    let omega = s.omega();
    let diverged = watch
        .trigger()
        .map(|t| diagnose(t, &whirl, elements, &sys.dofs, omega));
    let (times, series) = recorder.into_parts();
    s.sync();
    Ok(ObservedRun {
        times,
        series,
        poincare: poincare.into_section(),
        diverged,
        kept: kept.into_extrema(),
    })
}

/// The summary's per-element state times.
fn state_times(elements: &[Box<dyn NonlinearElement>], times: &[Vec<f64>]) -> Vec<StateTime> {
    elements
        .iter()
        .zip(times)
        .map(|(e, times)| StateTime {
            element: e.name().to_string(),
            time_s: e
                .state_labels()
                .iter()
                .zip(times)
                .map(|(l, &t)| (l.to_string(), t))
                .collect(),
        })
        .collect()
}

/// The summary's output extrema.
fn output_extrema(
    elements: &[Box<dyn NonlinearElement>],
    extrema: &[Vec<(f64, f64)>],
) -> Vec<OutputExtremum> {
    elements
        .iter()
        .zip(extrema)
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
        .collect()
}
