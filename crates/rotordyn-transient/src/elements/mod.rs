//! Nonlinear force elements: one trait, one file per element.
//!
//! An element acts on a few global DOFs `q_e = (q[d₀], q[d₁], …)` and returns
//! the force it applies to them, `f_e(t, Ω, q_e, q̇_e)` (N, or N·m on a
//! rotation DOF; positive along the DOF), together with its exact tangents
//! `∂f_e/∂q_e` and `∂f_e/∂q̇_e` (row-major `k × k`, row = force component,
//! column = DOF). The solver adds `f_e` to the right-hand side of
//! `M q̈ + (C + ΩG) q̇ + K q = F(t) + Σ_e P_e f_e` and knows nothing else
//! about the element.
//!
//! Branch switches (gap opening or closing, a looseness piece boundary, slip
//! reversal) are described by *switching functions*: continuous scalar
//! functions of the element state whose sign changes mark a switch. The
//! integrator locates their zero crossings inside a step and splits the step
//! there.
//!
//! To add an element (misalignment, crack, nonlinear bearing): write one file
//! implementing [`NonlinearElement`] and add one match arm in
//! [`elements_from_faults`].

mod looseness;
mod rub;
mod validity;

pub use looseness::LoosenessElement;
pub use rub::RubElement;
pub use validity::{ElementWindow, ValidityBreach};

use crate::error::TransientError;
use rotordyn_fe::{DofMap, FaultSpec};
use serde::{Deserialize, Serialize};
use std::fmt::Debug;

/// Name and unit of one scalar output of an element (for probes and extrema).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutputSpec {
    /// Short name, e.g. `normal_force`.
    pub name: &'static str,
    /// SI unit, e.g. `N`.
    pub unit: &'static str,
}

/// A nonlinear force element acting on a few global DOFs.
///
/// All slices passed in and out have the element's local size `k =
/// self.dofs().len()` (`k × k`, row-major, for tangents). Implementations must
/// not allocate in [`evaluate`](Self::evaluate), [`switching`](Self::switching),
/// [`state_code`](Self::state_code) or [`outputs`](Self::outputs), and must
/// return finite values for every finite input.
pub trait NonlinearElement: Debug + Send + Sync {
    /// Human-readable name used in probes, summaries and errors
    /// (e.g. `rub@node4`).
    fn name(&self) -> &str;

    /// Global DOF indices the element acts on, in local order.
    fn dofs(&self) -> &[usize];

    /// Force on the element DOFs and its exact tangents.
    ///
    /// * `t` time (s), `omega` spin speed Ω (rad/s, positive from x to y);
    /// * `q`, `v`: local displacements and velocities;
    /// * `force[i]`: force on local DOF `i` (positive along the DOF);
    /// * `dfdq[i·k + j] = ∂force[i]/∂q[j]`, `dfdv[i·k + j] = ∂force[i]/∂v[j]`.
    fn evaluate(
        &self,
        t: f64,
        omega: f64,
        q: &[f64],
        v: &[f64],
        force: &mut [f64],
        dfdq: &mut [f64],
        dfdv: &mut [f64],
    );

    /// Number of switching functions.
    fn n_switching(&self) -> usize;

    /// Switching functions at a state; a sign change marks a branch switch.
    /// Must be continuous in `q`, `v` (units are the element's choice).
    fn switching(&self, omega: f64, q: &[f64], v: &[f64], out: &mut [f64]);

    /// Rates ṡ = (∂s/∂q)·q̇ of the switching functions along the motion
    /// (units of [`switching`](Self::switching) per second), for the
    /// functions that depend on the displacements only; NaN for the others
    /// (default: all NaN).
    ///
    /// With the rates at both ends of a sub-step, the integrators see a
    /// switching function that keeps its sign at both ends but dips through
    /// zero inside (two crossings in one step: a grazing contact, a short
    /// excursion past a stop): the cubic Hermite of s through the end
    /// values and rates has an interior extremum on the other side of
    /// zero, and the crossing is located there. For s linear in q (a stop
    /// at y = δ) that cubic is exactly s along the step's interpolant.
    fn switching_rate(&self, _omega: f64, _q: &[f64], _v: &[f64], out: &mut [f64]) {
        out.fill(f64::NAN);
    }

    /// The force jump across switching surface `j`, for a law whose force
    /// is discontinuous there (a set-valued law on the surface): the
    /// surface must be `q[dof] = const` (s_j = q[dof] − const), and
    /// [`ForceJump`] gives the force on that DOF on either side at a state
    /// on it (the other DOFs' forces continuous). The reference integrator
    /// rests the motion on such a surface when the bounces accumulate
    /// (see `crate::reference`). Default `None` (no jump).
    fn force_jump(&self, _j: usize, _omega: f64, _q: &[f64], _v: &[f64]) -> Option<ForceJump> {
        None
    }

    /// Branch or contact state at a state, an index into
    /// [`state_labels`](Self::state_labels).
    fn state_code(&self, q: &[f64], v: &[f64]) -> usize;

    /// Labels of the state codes (e.g. `["free", "contact"]`).
    fn state_labels(&self) -> &'static [&'static str];

    /// Scalar outputs recorded as probes (forces, penetration, …).
    fn output_specs(&self) -> &'static [OutputSpec];

    /// Values of the outputs at a state, in the order of
    /// [`output_specs`](Self::output_specs).
    fn outputs(&self, t: f64, omega: f64, q: &[f64], v: &[f64], out: &mut [f64]);

    /// The switching functions (into `sw`), the outputs (into `out`) and
    /// the state code at one state in one call: what the solver reads of
    /// every accepted step. Must equal [`switching`](Self::switching),
    /// [`outputs`](Self::outputs) and [`state_code`](Self::state_code)
    /// (the default calls them; an element whose three share work, e.g. a
    /// radius, computes it once).
    #[allow(clippy::too_many_arguments)]
    fn observe(
        &self,
        t: f64,
        omega: f64,
        q: &[f64],
        v: &[f64],
        sw: &mut [f64],
        out: &mut [f64],
    ) -> usize {
        self.switching(omega, q, v, sw);
        self.outputs(t, omega, q, v, out);
        self.state_code(q, v)
    }
    /// Characteristic length of the element (m): clearance, gap. Used to
    /// scale Newton tolerances and the runaway bound.
    fn length_scale(&self) -> f64;

    /// Whether the force is an affine function of (q, v), independent of t,
    /// on the whole branch with state code `code` (the region between
    /// switching surfaces where [`state_code`](Self::state_code) returns
    /// `code`). On such a branch the solver reuses the tangents of the
    /// current state and solves the step's equation in one linear solve,
    /// without evaluating the element. Default `false` (always evaluate).
    fn affine_on_state(&self, _code: usize) -> bool {
        false
    }

    /// Whether the force jumps across one of the switching surfaces (a
    /// located event then re-initialises the start force on the new side).
    /// The automatic propagator choice ([`crate::Propagator::Auto`]) takes
    /// the physical propagator's event lattice for such laws: on the paper
    /// model with the secant looseness law it is the more accurate of the
    /// two at the same step (time in rub contact 0.111 s against 0.063 s at
    /// 1024 steps/rev, both → 0.13 s at 4096). Default `false`.
    fn has_force_jump(&self) -> bool {
        false
    }

    /// Local indices (x, y) of a lateral pair whose whirl direction is
    /// meaningful for divergence diagnosis, if any.
    fn whirl_pair(&self) -> Option<(usize, usize)> {
        None
    }

    /// A likely cause of divergence given the whirl direction at the element
    /// (`backward`: the orbit turns against Ω) and the growth rate of its
    /// orbit radius (1/s). `None` when the element has nothing to say.
    fn divergence_hint(&self, _backward_whirl: bool, _growth_rate: f64) -> Option<String> {
        None
    }

    /// Whether the force law was used outside the range in which it is
    /// meaningful, judged from the extrema of the element's local state and
    /// outputs over the kept (analysed) window of a run (see
    /// [`ElementWindow`]). `None`: within its range, or the element states
    /// no range (the default).
    fn validity(&self, _window: &ElementWindow<'_>) -> Option<ValidityBreach> {
        None
    }
}

/// Builds the nonlinear elements of a system from its resolved fault specs.
///
/// `dofs` is the system's DOF map: it validates the indices and names the
/// elements (`looseness@node6.y`, `rub@node4`).
pub fn elements_from_faults(
    faults: &[FaultSpec],
    dofs: &DofMap,
) -> Result<Vec<Box<dyn NonlinearElement>>, TransientError> {
    let n_dofs = dofs.len();
    let mut out: Vec<Box<dyn NonlinearElement>> = Vec::with_capacity(faults.len());
    for f in faults {
        let e: Box<dyn NonlinearElement> = match f {
            FaultSpec::Looseness(s) => Box::new(LoosenessElement::from_spec(
                s,
                format!("looseness@{}", dofs.name(s.dof)),
            )?),
            FaultSpec::Rub(s) => Box::new(RubElement::from_spec(s, format!("rub@node{}", s.node))?),
        };
        for &d in e.dofs() {
            if d >= n_dofs {
                return Err(TransientError::DofOutOfRange {
                    what: format!("element `{}`", e.name()),
                    index: d,
                    n: n_dofs,
                });
            }
        }
        out.push(e);
    }
    Ok(out)
}

pub(crate) fn check_positive(
    element: &str,
    field: &'static str,
    value: f64,
    allow_zero: bool,
) -> Result<(), TransientError> {
    let ok = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
    if ok {
        Ok(())
    } else {
        Err(TransientError::InvalidElement {
            element: element.to_string(),
            field,
            value: format!("{value}"),
            allowed: if allow_zero {
                "finite, >= 0"
            } else {
                "finite, > 0"
            },
        })
    }
}

/// Per element, zeroed time in each state (s): the accumulators of
/// [`crate::Summary::state_time`].
pub(crate) fn state_time_slots(elements: &[Box<dyn NonlinearElement>]) -> Vec<Vec<f64>> {
    elements
        .iter()
        .map(|e| vec![0.0; e.state_labels().len()])
        .collect()
}

/// The one-sided limits of an element's force across a switching surface
/// `q[dof] = const` (see [`NonlinearElement::force_jump`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceJump {
    /// The element DOF normal to the surface.
    pub dof: usize,
    /// Force on that DOF on the side s < 0 (N or N·m).
    pub below: f64,
    /// Force on that DOF on the side s > 0.
    pub above: f64,
}

/// The summary's per-surface statistics of every switching function at
/// which an element's force jumps (see [`NonlinearElement::force_jump`]),
/// from `count(element, function)` = (crossings, rests, rest time in s).
pub(crate) fn jump_surface_stats(
    elements: &[Box<dyn NonlinearElement>],
    count: impl Fn(usize, usize) -> (u64, u64, f64),
) -> Vec<crate::SurfaceStats> {
    let mut out = Vec::new();
    for (ei, e) in elements.iter().enumerate() {
        let zero = vec![0.0; e.dofs().len()];
        for j in 0..e.n_switching() {
            if e.force_jump(j, 0.0, &zero, &zero).is_none() {
                continue;
            }
            let (crossings, rests, rest_time_s) = count(ei, j);
            out.push(crate::SurfaceStats {
                element: e.name().to_string(),
                surface: j,
                crossings,
                rests,
                rest_time_s,
            });
        }
    }
    out
}

/// Per element and output, the empty (min, max) range: the accumulators of
/// [`crate::Summary::output_extrema`].
pub(crate) fn extrema_slots(elements: &[Box<dyn NonlinearElement>]) -> Vec<Vec<(f64, f64)>> {
    elements
        .iter()
        .map(|e| vec![(f64::INFINITY, f64::NEG_INFINITY); e.output_specs().len()])
        .collect()
}

/// Offsets of each element's switching functions in the concatenated list
/// (`elements.len() + 1` entries, the last one the total).
pub(crate) fn switching_offsets(elements: &[Box<dyn NonlinearElement>]) -> Vec<usize> {
    let mut off = Vec::with_capacity(elements.len() + 1);
    let mut acc = 0;
    for e in elements {
        off.push(acc);
        acc += e.n_switching();
    }
    off.push(acc);
    off
}

/// The largest of the elements' length scales (m), `None` when no element
/// states one.
pub(crate) fn length_scale(elements: &[Box<dyn NonlinearElement>]) -> Option<f64> {
    let l = elements
        .iter()
        .map(|e| e.length_scale())
        .fold(0.0_f64, f64::max);
    (l > 0.0).then_some(l)
}

/// Every element's switching functions at the model state `x` = [q; q̇; …]
/// into `out` (at the offsets `sw_off` of [`switching_offsets`]); `eq`,
/// `ev` are work space of the largest element's size.
pub(crate) fn switching_into(
    elements: &[Box<dyn NonlinearElement>],
    model: &crate::model::LinearModel,
    sw_off: &[usize],
    x: &[f64],
    (eq, ev): (&mut [f64], &mut [f64]),
    out: &mut [f64],
) {
    for (ei, e) in elements.iter().enumerate() {
        let k = model.element_state(ei, x, eq, ev);
        let (o0, o1) = (sw_off[ei], sw_off[ei + 1]);
        e.switching(model.omega, &eq[..k], &ev[..k], &mut out[o0..o1]);
    }
}
