//! The driver: runs an [`Integrator`] over the time grid, records probes and
//! Poincaré samples after the discarded periods, watches for divergence and
//! assembles the [`TimeResponse`].
//!
//! Recording: grid steps `k ∈ [D·N, P·N)` with `(k − D·N) mod decimation = 0`
//! (exactly P − D periods, no duplicated end point, ready for an FFT);
//! Poincaré samples at `k = jN`, `j = D … P`.
//!
//! Divergence: after every step the state is checked for non-finite entries
//! and `|q_i| > bound` (under the modal propagator: the nonlinear DOFs after
//! every step, the rest every 8 steps through a bound of max |q_i| from the
//! modal coordinates, and row by row once that bound is exceeded); once per
//! period the energy `½q̇ᵀMq̇ + ½qᵀKq` is compared with its value over the
//! first periods (growth by 1e12 stops the run). The diagnosis names the time, the DOF, the whirl direction at every
//! lateral element (sign of x ẏ − y ẋ against Ω) and the growth rate of its
//! orbit radius, and asks the elements for a likely cause (dry whip under
//! Eq. 8 friction).

use crate::elements::{elements_from_faults, NonlinearElement};
use crate::error::TransientError;
use crate::integrator::Integrator;
use crate::response::{
    Divergence, OutputExtremum, PoincareSection, ProbeSeries, StateTime, StateVector, Summary,
    TimeResponse,
};
use crate::settings::{ProbeQuantity, Start, TransientSettings};
use rotordyn_fe::RotorSystem;

/// Steps between the modal propagator's bound checks of the whole state
/// (the nonlinear DOFs are checked after every step).
const MODAL_WATCH: u64 = 8;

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

/// Per-element whirl tracking for the divergence diagnosis.
struct WhirlTrack {
    elem: usize,
    dx: usize,
    dy: usize,
    last: [f64; 4],
    r_period: f64,
    t_period: f64,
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
    let mut integ = Integrator::new(sys, omega, elements, settings, start)?;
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
    let dec = settings.decimation as u64;
    let n_rec = (total - discard).div_ceil(dec);
    let cap = n_rec as usize;

    // series layout: DOF probes, then element outputs and states
    let mut series: Vec<ProbeSeries> = Vec::new();
    for p in &settings.probes {
        let base = sys.dofs.name(p.dof);
        let is_rot = matches!(
            sys.dofs.get(p.dof).map(|d| d.dir),
            Some(rotordyn_fe::Direction::Rx | rotordyn_fe::Direction::Ry)
        );
        let (name, unit) = match (p.quantity, is_rot) {
            (ProbeQuantity::Displacement, false) => (base, "m"),
            (ProbeQuantity::Displacement, true) => (base, "rad"),
            (ProbeQuantity::Velocity, false) => (format!("{base}.vel"), "m/s"),
            (ProbeQuantity::Velocity, true) => (format!("{base}.vel"), "rad/s"),
        };
        series.push(ProbeSeries {
            name,
            unit: unit.into(),
            values: Vec::with_capacity(cap),
        });
    }
    if settings.record_elements {
        for e in elements {
            for o in e.output_specs() {
                series.push(ProbeSeries {
                    name: format!("{}.{}", e.name(), o.name),
                    unit: o.unit.into(),
                    values: Vec::with_capacity(cap),
                });
            }
            series.push(ProbeSeries {
                name: format!("{}.state", e.name()),
                unit: "-".into(),
                values: Vec::with_capacity(cap),
            });
        }
    }
    let mut times = Vec::with_capacity(cap);
    let mut pc_dofs: Vec<usize> = Vec::new();
    for p in &settings.probes {
        if !pc_dofs.contains(&p.dof) {
            pc_dofs.push(p.dof);
        }
    }
    if pc_dofs.is_empty() {
        pc_dofs = integ.model.physical_nl_dofs().to_vec();
    }
    let n_pc = settings.periods - settings.discard_periods + 1;
    let mut poincare = PoincareSection {
        t: Vec::with_capacity(n_pc),
        dofs: pc_dofs.iter().map(|&d| sys.dofs.name(d)).collect(),
        q: vec![Vec::with_capacity(n_pc); pc_dofs.len()],
        v: vec![Vec::with_capacity(n_pc); pc_dofs.len()],
    };

    let bound = settings.divergence_bound.unwrap_or(if elements.is_empty() {
        1.0
    } else {
        1e3 * integ.length_scale
    });
    let mut whirl: Vec<WhirlTrack> = Vec::new();
    for (ei, e) in elements.iter().enumerate() {
        if let Some((a, b)) = e.whirl_pair() {
            if let (Some(&dx), Some(&dy)) = (e.dofs().get(a), e.dofs().get(b)) {
                let (x, y) = (integ.q()[dx], integ.q()[dy]);
                whirl.push(WhirlTrack {
                    elem: ei,
                    dx,
                    dy,
                    last: [x, y, integ.v()[dx], integ.v()[dy]],
                    r_period: x.hypot(y),
                    t_period: integ.time(),
                });
            }
        }
    }
    let mut out_buf = vec![
        0.0;
        elements
            .iter()
            .map(|e| e.output_specs().len())
            .max()
            .unwrap_or(0)
    ];
    let mut eq = vec![0.0; elements.iter().map(|e| e.dofs().len()).max().unwrap_or(0)];
    let mut ev = eq.clone();
    let mut e_ref: f64 = 0.0;
    let mut diverged: Option<Divergence> = None;
    // Under the modal propagator only the nonlinear DOFs' rows are current
    // after a step: the recorded probes' rows are reconstructed when
    // recorded, the whole state once per period (Poincaré sample, energy
    // check) and at the end.
    let lean = integ.is_modal();
    let mut rec_rows: Vec<usize> = settings
        .probes
        .iter()
        .map(|p| match p.quantity {
            ProbeQuantity::Displacement => p.dof,
            ProbeQuantity::Velocity => n + p.dof,
        })
        .collect();
    if settings.record_elements {
        for e in elements {
            rec_rows.extend(e.dofs().iter().flat_map(|&d| [d, n + d]));
        }
    }
    rec_rows.sort_unstable();
    rec_rows.dedup();
    let nl_rows: Vec<usize> = integ
        .model
        .nl_dofs
        .iter()
        .flat_map(|&d| [d, n + d])
        .collect();

    let mut k: u64 = 0;
    // k mod spp and (k − discard) mod dec, counted (a 64-bit division per
    // test cost ~5 % of a step)
    let mut phase: u64 = 0;
    let mut dec_phase: u64 = 0;
    loop {
        if k >= discard {
            let record = dec_phase == 0;
            dec_phase += 1;
            if dec_phase == dec {
                dec_phase = 0;
            }
            if k < total && record {
                integ.sync_rows(&rec_rows);
                times.push(integ.time());
                let (q, v) = (integ.q(), integ.v());
                let mut si = 0;
                for p in &settings.probes {
                    let val = match p.quantity {
                        ProbeQuantity::Displacement => q[p.dof],
                        ProbeQuantity::Velocity => v[p.dof],
                    };
                    series[si].values.push(val);
                    si += 1;
                }
                if settings.record_elements {
                    for e in elements {
                        let kk = e.dofs().len();
                        for (a, &d) in e.dofs().iter().enumerate() {
                            eq[a] = q[d];
                            ev[a] = v[d];
                        }
                        let no = e.output_specs().len();
                        e.outputs(
                            integ.time(),
                            omega,
                            &eq[..kk],
                            &ev[..kk],
                            &mut out_buf[..no],
                        );
                        for &val in &out_buf[..no] {
                            series[si].values.push(val);
                            si += 1;
                        }
                        series[si]
                            .values
                            .push(e.state_code(&eq[..kk], &ev[..kk]) as f64);
                        si += 1;
                    }
                }
            }
            if phase == 0 {
                poincare.t.push(integ.time());
                for (j, &d) in pc_dofs.iter().enumerate() {
                    poincare.q[j].push(integ.q()[d]);
                    poincare.v[j].push(integ.v()[d]);
                }
            }
        }
        if k >= total {
            break;
        }
        integ.advance()?;
        k += 1;
        phase += 1;
        if phase == spp {
            phase = 0;
        }

        // divergence watch: one branch-free pass in the common case, the
        // details when something is off (NaN fails `<=`) and once per
        // period for the energy check's diagnosis
        let suspect = if lean {
            // the nonlinear DOFs' rows every step, and every MODAL_WATCH
            // steps the modal bound of every |q_i| (NaN for a non-finite
            // state): the state is reconstructed and checked row by row only
            // when they fail (and once per period)
            let nl_bad = !nl_rows.iter().fold(true, |ok, &r| {
                ok & if r < n {
                    integ.x[r].abs() <= bound
                } else {
                    integ.x[r].is_finite()
                }
            });
            nl_bad
                || (k % MODAL_WATCH == 0 && {
                    let qb = integ.q_bound();
                    qb.is_nan() || qb > bound
                })
        } else {
            !integ
                .q()
                .iter()
                .fold(true, |ok, &x| ok & (x.abs() <= bound))
                || !integ.v().iter().fold(true, |ok, &x| ok & x.is_finite())
        };
        let mut worst = 0usize;
        let mut worst_val: f64 = 0.0;
        let mut nonfinite = false;
        if suspect || phase == 0 {
            integ.sync();
            let q = integ.q();
            for (i, &qi) in q.iter().enumerate() {
                if !qi.is_finite() {
                    nonfinite = true;
                    worst = i;
                    worst_val = qi;
                    break;
                }
                if qi.abs() > worst_val.abs() {
                    worst_val = qi;
                    worst = i;
                }
            }
            nonfinite |= integ.v().iter().any(|x| !x.is_finite());
        }
        let mut trigger: Option<String> = None;
        if nonfinite {
            trigger = Some("non-finite state".into());
        } else if worst_val.abs() > bound {
            trigger = Some(format!("runaway |q| > bound {bound:.3e}"));
        }
        if trigger.is_none() && phase == 0 {
            // in the model's coordinates (invariant under q = Tη when reduced)
            let nm = integ.model.n;
            let (t, p) = integ.model.energies(&integ.x[..nm], &integ.x[nm..2 * nm]);
            let e = t + p;
            if k <= 3 * spp {
                e_ref = e_ref.max(e);
            } else if e_ref > 0.0 && e > 1e12 * e_ref {
                trigger = Some(format!(
                    "energy growth ×{:.1e} since the first periods",
                    e / e_ref
                ));
            }
        }
        if let Some(trigger) = trigger {
            diverged = Some(diagnose(
                &integ, elements, &whirl, trigger, worst, worst_val, sys,
            ));
            break;
        }
        let (q, v) = (integ.q(), integ.v());
        for w in &mut whirl {
            w.last = [q[w.dx], q[w.dy], v[w.dx], v[w.dy]];
            if phase == 0 {
                w.r_period = q[w.dx].hypot(q[w.dy]);
                w.t_period = integ.time();
            }
        }
    }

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

fn diagnose(
    integ: &Integrator<'_>,
    elements: &[Box<dyn NonlinearElement>],
    whirl: &[WhirlTrack],
    trigger: String,
    worst: usize,
    worst_val: f64,
    sys: &RotorSystem,
) -> Divergence {
    let omega = integ.model.omega;
    let t = integ.time();
    let mut rows = Vec::new();
    let mut cause: Option<String> = None;
    for w in whirl {
        let [x, y, vx, vy] = w.last;
        let wz = x * vy - y * vx;
        let backward = wz * omega < 0.0;
        let r = x.hypot(y);
        let dt = t - w.t_period;
        let growth = if w.r_period > 0.0 && r > 0.0 && dt > 0.0 {
            (r / w.r_period).ln() / dt
        } else {
            f64::INFINITY
        };
        rows.push((
            elements[w.elem].name().to_string(),
            if backward { "backward" } else { "forward" }.to_string(),
            growth,
        ));
        if cause.is_none() {
            cause = elements[w.elem].divergence_hint(backward, growth);
        }
    }
    let cause = cause.unwrap_or_else(|| {
        if trigger.starts_with("non-finite") {
            "numerical blow-up (non-finite state): try a smaller step or HHT-α".to_string()
        } else {
            "unbounded growth: a linear instability (negative effective damping, \
             cross-coupled stiffness) or an energy-feeding nonlinear force"
                .to_string()
        }
    });
    Divergence {
        t_s: t,
        dof: sys.dofs.name(worst),
        value: worst_val,
        trigger,
        cause,
        whirl: rows,
    }
}
