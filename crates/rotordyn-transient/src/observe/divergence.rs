//! The divergence watch: stops a run whose state runs away and says why.
//!
//! After every step the state is checked for non-finite entries and
//! `|q_i| > bound` (on a lean stepper: the nonlinear DOFs after every step,
//! the rest every [`MODAL_WATCH`] steps through a bound of max |q_i| from the
//! modal coordinates, and row by row once that bound is exceeded); once per
//! period the energy `½q̇ᵀMq̇ + ½qᵀKq` is compared with its largest value over
//! the first three periods (growth by 1e12 stops the run). The diagnosis
//! names the time, the DOF, the whirl direction at every lateral element
//! (sign of x ẏ − y ẋ against Ω) and the growth rate of its orbit radius,
//! and asks the elements for a likely cause (dry whip under Eq. 8 friction).

use super::{Control, Observer, Phase, Stepper, WhirlTracker};
use crate::elements::NonlinearElement;
use crate::response::Divergence;
use rotordyn_fe::DofMap;

/// Steps between a lean stepper's bound checks of the whole state (the
/// nonlinear DOFs are checked after every step).
const MODAL_WATCH: u64 = 8;

/// Energy growth over the first periods' level that counts as divergence.
const ENERGY_GROWTH: f64 = 1e12;

/// What stopped the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Trigger {
    /// `non-finite state`, `runaway |q| > bound …`, `energy growth …`.
    pub what: String,
    /// Time of detection (s).
    pub t: f64,
    /// DOF with the largest |q| (the first non-finite one) and its value.
    pub dof: usize,
    pub value: f64,
}

/// The divergence watch (see the module docs).
pub struct DivergenceWatch {
    bound: f64,
    spp: u64,
    phase: Phase,
    e_ref: f64,
    trigger: Option<Trigger>,
}

impl DivergenceWatch {
    /// A watch with the displacement `bound` (m) for a run of `spp` steps
    /// per period.
    pub fn new(bound: f64, spp: u64) -> Self {
        Self {
            bound,
            spp,
            phase: Phase::new(spp),
            e_ref: 0.0,
            trigger: None,
        }
    }

    /// What stopped the run, if it was stopped.
    pub fn trigger(&self) -> Option<&Trigger> {
        self.trigger.as_ref()
    }
}

impl<S: Stepper + ?Sized> Observer<S> for DivergenceWatch {
    fn observe(&mut self, s: &mut S, k: u64) -> Control {
        let period_end = self.phase.tick();
        if k == 0 {
            return Control::Continue;
        }
        let bound = self.bound;
        // one branch-free pass in the common case, the details when
        // something is off (NaN fails `<=`) and once per period for the
        // energy check's diagnosis
        let suspect = if s.is_lean() {
            !s.nonlinear_rows_within(bound)
                || (k % MODAL_WATCH == 0 && {
                    let qb = s.q_bound();
                    qb.is_nan() || qb > bound
                })
        } else {
            !s.q().iter().fold(true, |ok, &x| ok & (x.abs() <= bound))
                || !s.v().iter().fold(true, |ok, &x| ok & x.is_finite())
        };
        let mut worst = 0usize;
        let mut worst_val: f64 = 0.0;
        let mut nonfinite = false;
        if suspect || period_end {
            s.sync();
            for (i, &qi) in s.q().iter().enumerate() {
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
            nonfinite |= s.v().iter().any(|x| !x.is_finite());
        }
        let mut what: Option<String> = None;
        if nonfinite {
            what = Some("non-finite state".into());
        } else if worst_val.abs() > bound {
            what = Some(format!("runaway |q| > bound {bound:.3e}"));
        }
        if what.is_none() && period_end {
            let e = s.energy();
            if k <= 3 * self.spp {
                self.e_ref = self.e_ref.max(e);
            } else if self.e_ref > 0.0 && e > ENERGY_GROWTH * self.e_ref {
                what = Some(format!(
                    "energy growth ×{:.1e} since the first periods",
                    e / self.e_ref
                ));
            }
        }
        match what {
            Some(what) => {
                self.trigger = Some(Trigger {
                    what,
                    t: s.time(),
                    dof: worst,
                    value: worst_val,
                });
                Control::Stop
            }
            None => Control::Continue,
        }
    }
}

/// The divergence diagnosis for `trigger` with the whirl state of
/// `whirl` (see the module docs); `dofs` names the DOFs, `omega` (rad/s)
/// sets the forward sense.
pub fn diagnose(
    trigger: &Trigger,
    whirl: &WhirlTracker,
    elements: &[Box<dyn NonlinearElement>],
    dofs: &DofMap,
    omega: f64,
) -> Divergence {
    let t = trigger.t;
    let mut rows = Vec::new();
    let mut cause: Option<String> = None;
    for w in whirl.tracks() {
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
        if trigger.what.starts_with("non-finite") {
            "numerical blow-up (non-finite state): try a smaller step or HHT-α".to_string()
        } else {
            "unbounded growth: a linear instability (negative effective damping, \
             cross-coupled stiffness) or an energy-feeding nonlinear force"
                .to_string()
        }
    });
    Divergence {
        t_s: t,
        dof: dofs.name(trigger.dof),
        value: trigger.value,
        trigger: trigger.what.clone(),
        cause,
        whirl: rows,
    }
}
