//! The runs behind a verdict's certificate (`rotordyn_signals::certificate`):
//! the case re-run at Δt/2 and Δt/4, continued for a second kept window
//! from its final state, and re-run on the reference integrator; each run
//! analysed like the case itself. The judgement is the library's.
//!
//! Levels: `dt` is the case at Δt and Δt/2 (one more run at twice the
//! steps: the old `--verify-dt`); `full` adds Δt/4 (four times the steps),
//! the persistence continuation (the kept revolutions once more, no
//! discard) and the reference integrator. The reference run starts from
//! the Newmark run's final state (the same attractor basin), at rtol
//! [`REFERENCE_RTOL`], with [`REFERENCE_DISCARD`] revolutions to settle onto
//! its own attractor, then [`REFERENCE_KEPT_PERIODIC`] kept revolutions for
//! a periodic verdict (enough for any period ≤ 32) or
//! [`REFERENCE_KEPT_APERIODIC`] otherwise (the 0-1 test needs 200). It is
//! explicit and locates every switching event; on a force jump it can rest
//! on (the secant looseness law's stop) the dying bounces come to rest
//! there, so it runs; on one it cannot rest on (an exact friction sign:
//! a velocity-level jump) the chattering contact would make it follow
//! every event, so it is skipped there and the certificate says so. With the reference integrator as the case's integrator the
//! levels are its tolerance rtol/100 and rtol/10⁴ on the same grid, and the
//! independent check is Newmark.
//!
//! The certificate's runs are independent and run side by side on rayon's
//! pool; each is deterministic, so the result does not depend on the
//! thread count.

use crate::analysis::analyse;
use crate::observe::Observe;
use crate::run::{CaseIntegrator, CaseOutcome, FailedRun};
use rotordyn_fe::RotorSystem;
use rotordyn_signals::certificate::{
    judge_convergence, judge_persistence, Certificate, Features, Independence, Outcome, Persistence,
};
use rotordyn_signals::classify::{ClassifyOptions, Motion};
use rotordyn_transient::{
    simulate_reference, simulate_with_plan, NonlinearElement, Plan, ReferenceSettings, Start,
    TimeResponse, TransientError, TransientSettings,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How much of the certificate runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Certify {
    /// No certificate: the verdict at Δt only.
    #[default]
    None,
    /// Convergence at Δt and Δt/2 (one more run at twice the steps).
    Dt,
    /// Convergence at Δt, Δt/2, Δt/4, persistence and the reference
    /// integrator (about 7.5 runs' worth of steps plus the reference run).
    Full,
}

/// Revolutions the reference integrator runs before its kept window: the
/// Newmark attractor differs from the exact one by O(Δt²) ≈ 1e-4 of the
/// motion at 512 steps/rev; contracting that below the classifier's 1e-6
/// at the paper rotor's slowest contraction (λ ≈ −0.18 per revolution at
/// 4500 rpm) takes ln(100)/0.18 ≈ 26 revolutions.
pub const REFERENCE_DISCARD: usize = 30;
/// Kept revolutions of the reference run for a periodic verdict (the
/// classifier's minimum for any period ≤ 32).
pub const REFERENCE_KEPT_PERIODIC: usize = 64;
/// Local relative tolerance of the independence run: 100 times below the
/// classifier's period tolerance (1e-6 of the motion) and 1.8× cheaper than
/// the reference integrator's default 1e-10 on the paper model.
pub const REFERENCE_RTOL: f64 = 1e-8;
/// Kept revolutions of the reference run otherwise.
pub const REFERENCE_KEPT_APERIODIC: usize = 200;

/// What the certificate's runs share with the case.
pub struct Context<'a> {
    /// The case's plan (speed, elements).
    pub plan: &'a Arc<Plan>,
    /// The system.
    pub sys: &'a RotorSystem,
    /// The nonlinear elements.
    pub elements: &'a [Box<dyn NonlinearElement>],
    /// The case's settings (probes included).
    pub settings: &'a TransientSettings,
    /// The case's start.
    pub start: &'a Start,
    /// The observation.
    pub observe: &'a Observe,
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// The case's integrator.
    pub integrator: CaseIntegrator,
}

/// A certificate run that failed: which one, and why.
pub struct CheckFailure {
    /// `Δt/2`, `Δt/4`, `persistence` or `reference`.
    pub run: FailedRun,
    /// The solver's error.
    pub error: TransientError,
}

fn fail(run: FailedRun) -> impl Fn(TransientError) -> CheckFailure {
    move |error| CheckFailure { run, error }
}

impl Context<'_> {
    fn simulate(
        &self,
        integrator: CaseIntegrator,
        s: &TransientSettings,
        start: &Start,
    ) -> Result<TimeResponse, TransientError> {
        match integrator {
            CaseIntegrator::Newmark => {
                simulate_with_plan(self.plan, self.sys, self.elements, s, start)
            }
            CaseIntegrator::Reference(r) => {
                simulate_reference(self.plan, self.sys, self.elements, s, start, &r)
            }
        }
    }

    /// The features of a run at `s` (None: not classifiable there).
    fn features(&self, r: &TimeResponse, s: &TransientSettings) -> Option<Features> {
        let a = analyse(r, self.observe, s, self.speed_rpm, None).ok()?;
        let c = a.classification?;
        Some(Features::of(
            s.steps_per_period,
            &c,
            a.orders.as_ref(),
            &a.section,
        ))
    }
}

/// The settings and integrator of refinement level `i` (1: Δt/2, 2: Δt/4).
fn level(ctx: &Context<'_>, i: u32) -> (TransientSettings, CaseIntegrator) {
    let mut s = ctx.settings.clone();
    match ctx.integrator {
        CaseIntegrator::Newmark => {
            let f = 1usize << i;
            s.steps_per_period *= f;
            s.decimation = ctx.settings.decimation.max(1) * f;
            (s, CaseIntegrator::Newmark)
        }
        CaseIntegrator::Reference(r) => {
            let rtol = (r.rtol / 100f64.powi(i as i32)).max(1e-13);
            (
                s,
                CaseIntegrator::Reference(ReferenceSettings { rtol, ..r }),
            )
        }
    }
}

/// Runs the certificate of `case` at `how` (not `None`). `case` must be
/// classified and within model validity.
pub fn certify(
    ctx: &Context<'_>,
    case: &CaseOutcome,
    how: Certify,
) -> Result<Certificate, CheckFailure> {
    let c = case
        .classification
        .as_ref()
        .expect("certify runs on a classified case");
    let base = Features::of(
        ctx.settings.steps_per_period,
        c,
        case.orders.as_ref(),
        &case.section,
    );
    let full = how == Certify::Full;
    // the certificate's runs are independent: run them side by side
    let level_run = |i: u32| -> Result<Option<Features>, CheckFailure> {
        let (s, integ) = level(ctx, i);
        let r = ctx.simulate(integ, &s, ctx.start).map_err(fail(if i == 1 {
            FailedRun::HalfDt
        } else {
            FailedRun::QuarterDt
        }))?;
        Ok(ctx.features(&r, &s))
    };
    let ((l1, l2), (pers, indep)) = rayon::join(
        || {
            rayon::join(
                || level_run(1),
                || if full { level_run(2) } else { Ok(None) },
            )
        },
        || {
            rayon::join(
                || {
                    if full {
                        persistence_of(ctx, case)
                    } else {
                        Ok(None)
                    }
                },
                || {
                    if full {
                        independence_of(ctx, case)
                    } else {
                        Ok(Independent::NotRun)
                    }
                },
            )
        },
    );
    let mut levels = vec![base];
    if let Some(f1) = l1? {
        levels.push(f1);
        if let Some(f2) = l2? {
            levels.push(f2);
        }
    }
    let convergence = Some(judge_convergence(&levels));
    let persistence = pers?;
    let (independence, skipped) = match indep? {
        Independent::Ran(i) => (Some(i), Vec::new()),
        Independent::Skipped(why) => (None, vec![why]),
        Independent::NotRun => (None, Vec::new()),
    };
    let mut cert = Certificate::combine(c.verdict, convergence, persistence, independence);
    cert.skipped = skipped;
    Ok(cert)
}

/// The start of a continuation from the case run's final state.
fn continuation(case: &CaseOutcome) -> Start {
    let fs = &case.response.final_state;
    Start::State {
        t0_s: fs.t_s,
        q: fs.q.clone(),
        v: fs.v.clone(),
    }
}

/// Persistence: the kept window once more, from the run's final state.
fn persistence_of(
    ctx: &Context<'_>,
    case: &CaseOutcome,
) -> Result<Option<(Option<Outcome>, Persistence)>, CheckFailure> {
    let Some(c) = case.classification.as_ref() else {
        return Ok(None);
    };
    let mut s = ctx.settings.clone();
    let kept = s.periods - s.discard_periods;
    s.periods = kept;
    s.discard_periods = 0;
    let r = ctx
        .simulate(ctx.integrator, &s, &continuation(case))
        .map_err(fail(FailedRun::Persistence))?;
    let Ok(a) = analyse(&r, ctx.observe, &s, ctx.speed_rpm, None) else {
        return Ok(None);
    };
    let Some(last) = &a.classification else {
        return Ok(None);
    };
    let mut section = case.section.x.clone();
    section.extend_from_slice(&a.section.x);
    let (finding, mut p) = judge_persistence(
        c,
        last,
        (kept, kept),
        &section,
        c.numbers.span,
        ClassifyOptions::default().rel_tol,
    );
    let first = Features::of(
        ctx.settings.steps_per_period,
        c,
        case.orders.as_ref(),
        &case.section,
    );
    let last_f = Features::of(s.steps_per_period, last, a.orders.as_ref(), &a.section);
    p.order_amplitudes = Some([first.orders, last_f.orders]);
    Ok(Some((finding, p)))
}

/// What the independence check did.
enum Independent {
    Ran(Independence),
    Skipped(String),
    NotRun,
}

/// Independence: the other integrator from the run's final state.
fn independence_of(ctx: &Context<'_>, case: &CaseOutcome) -> Result<Independent, CheckFailure> {
    let Some(c) = case.classification.as_ref() else {
        return Ok(Independent::NotRun);
    };
    let other = match ctx.integrator {
        CaseIntegrator::Newmark => CaseIntegrator::Reference(ReferenceSettings {
            rtol: REFERENCE_RTOL,
            ..ReferenceSettings::default()
        }),
        CaseIntegrator::Reference(_) => CaseIntegrator::Newmark,
    };
    // a jump the reference integrator cannot rest on (a velocity-level one,
    // the exact friction sign) makes it follow every chatter event
    let unrestable = ctx.elements.iter().find(|e| {
        let zero = vec![0.0; e.dofs().len()];
        e.has_force_jump()
            && (0..e.n_switching()).all(|j| e.force_jump(j, 0.0, &zero, &zero).is_none())
    });
    if let (CaseIntegrator::Reference(_), Some(e)) = (other, unrestable) {
        return Ok(Independent::Skipped(format!(
            "reference integrator (the force of `{}` jumps where it cannot rest: it would locate every chatter event)",
            e.name()
        )));
    }
    let mut s = ctx.settings.clone();
    let kept = if matches!(c.verdict, Motion::Period(_)) {
        REFERENCE_KEPT_PERIODIC
    } else {
        REFERENCE_KEPT_APERIODIC
    };
    s.discard_periods = REFERENCE_DISCARD;
    s.periods = REFERENCE_DISCARD + kept;
    let r = ctx
        .simulate(other, &s, &continuation(case))
        .map_err(fail(FailedRun::Reference))?;
    let verdict = ctx
        .features(&r, &s)
        .map_or(Motion::Undetermined, |f| f.verdict);
    Ok(Independent::Ran(Independence::of(c.verdict, verdict)))
}
