//! Resting on a force jump: the Filippov sliding mode of the reference
//! integrator.
//!
//! At a switching surface `s = q_d − c = 0` where an element's force jumps
//! from `F⁻` (side s < 0) to `F⁺` (side s > 0) (see
//! [`crate::NonlinearElement::force_jump`]), the law is set-valued: on the
//! surface the force may take any value of the interval between them. Let
//! `a₀` be the acceleration of DOF d with that force left out and `μ` the
//! acceleration of a unit force on it (the entry of M⁻¹P); the force that
//! keeps the DOF on the surface (`q̈_d = 0`) is the equivalent force
//!
//! ```text
//! λ = −a₀ / μ.
//! ```
//!
//! When λ lies strictly inside the interval, both sides' fields push the
//! state into the surface (`a₀ + μF⁻ > 0 > a₀ + μF⁺` for μ > 0) and the
//! motion bounces on it with excursions that shrink geometrically under
//! damping (a Zeno sequence) toward resting there with the force λ.
//!
//! Under viscous damping the bounces do not accumulate in finite time: an
//! excursion of speed v loses a fraction ∝ v of its energy and lasts a
//! time ∝ v, so v decays exponentially in time while the bounces come ever
//! faster (their number grows like 1/v). No integrator can follow them all.
//!
//! **Capture rule**: after a located crossing of such a surface, when λ is
//! inside the interval and the next excursion, on the side the motion heads
//! to, would rise less than κ·rtol·ŷ past the surface (its height
//! q̇_d²/(2|q̈_d|) on that side; ŷ the run's displacement scale, κ =
//! `rest_capture`, default 1), i.e. below the run's own displacement
//! accuracy, the state is put on the surface (`q_d = c`, `q̇_d = 0`) and
//! rests: the other DOFs move with the force λ, recomputed at every stage.
//! The threshold falls with rtol, so the reference converges to the exact
//! sliding motion; a test shows κ = 0.01 moves the end of the rest and the
//! motion by less than 1e-6.
//!
//! **Leaving**: when λ reaches an end of the interval during a step, the
//! step is re-taken to end there (λ interpolated linearly over the step)
//! and the motion leaves to that end's side: the force is that side's law
//! again.

use super::ReferenceIntegrator;

/// Crossings and rests of one switching surface (see
/// [`crate::SurfaceStats`]).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SurfaceCount {
    pub crossings: u64,
    pub rests: u64,
    pub rest_time: f64,
}

/// A rest on one surface.
#[derive(Clone, Copy, Debug)]
pub(super) struct Resting {
    /// Element and its switching function.
    pub ei: usize,
    pub j: usize,
    /// The element's DOF normal to the surface (local), its nonlinear index
    /// and its global DOF.
    pub a: usize,
    pub b: usize,
    pub d: usize,
    /// The one-sided forces (F⁻, F⁺).
    pub below: f64,
    pub above: f64,
    /// λ at the current step's start.
    pub lambda0: f64,
}

impl Resting {
    fn inside(&self, lambda: f64) -> bool {
        lambda > self.below.min(self.above) && lambda < self.below.max(self.above)
    }
}

impl ReferenceIntegrator<'_> {
    /// After a located crossing of surface `j` of element `ei` (the state
    /// just before it): starts resting when the capture rule holds.
    pub(super) fn try_capture(&mut self, ei: usize, j: usize) -> bool {
        let model = self.plan.model();
        let n = model.n;
        let k = model.element_state(ei, &self.y, &mut self.eq, &mut self.ev);
        let e = &self.elements[ei];
        let Some(jump) = e.force_jump(j, model.omega, &self.eq[..k], &self.ev[..k]) else {
            return false;
        };
        let b = model.elem_map[ei][jump.dof];
        let d = model.nl_dofs[b];
        let mu = self.plan.minv_p_column(b)[d];
        if mu.is_nan() || mu <= 0.0 {
            return false;
        }
        let mut rest = Resting {
            ei,
            j,
            a: jump.dof,
            b,
            d,
            below: jump.below,
            above: jump.above,
            lambda0: f64::NAN,
        };
        // λ at the current state
        self.rest = Some(rest);
        let (y, mut dy) = (self.y.clone(), vec![0.0; 2 * n]);
        self.rhs(self.t, &y, &mut dy);
        let lambda = self.rest_lambda;
        self.rest = None;
        if !rest.inside(lambda) {
            return false;
        }
        // acceleration on the side the motion heads to
        let v = self.y[n + d];
        let side = if v > 0.0 { jump.above } else { jump.below };
        let acc = mu * (side - lambda);
        let height = v * v / (2.0 * acc.abs());
        let capture = self.rest_capture * self.rtol * self.y_max[0];
        if height.is_nan() || height >= capture {
            return false;
        }
        // onto the surface: s_j = q_d − c (sw0: at the current state)
        let s = self.sw0[self.sw_off[ei] + j];
        self.y[d] -= s;
        self.y[n + d] = 0.0;
        self.rest = Some(rest);
        self.refresh_start();
        rest.lambda0 = self.rest_lambda;
        self.rest = Some(rest);
        self.surfaces[self.sw_off[ei] + j].rests += 1;
        true
    }

    /// Resting: the fraction θ ∈ (0, 1] of the step of length `h` just
    /// tried at which λ (from the step's start value to its end value, the
    /// last stage's) reaches an end of the interval, linearly interpolated;
    /// `None` while it stays inside.
    pub(super) fn rest_exit(&self) -> Option<f64> {
        let r = self.rest.as_ref()?;
        let l1 = self.rest_lambda;
        if r.inside(l1) {
            return None;
        }
        let (lo, hi) = (r.below.min(r.above), r.below.max(r.above));
        let bound = if l1 <= lo { lo } else { hi };
        let theta = (bound - r.lambda0) / (l1 - r.lambda0);
        Some(if theta.is_finite() {
            theta.clamp(0.0, 1.0)
        } else {
            1.0
        })
    }

    /// The step just accepted ended where λ reached `bound`'s end: the
    /// motion leaves the surface to that end's side (placed a rounding
    /// step onto it, so the element's law reads that side).
    pub(super) fn leave_rest(&mut self) {
        let Some(r) = self.rest.take() else {
            return;
        };
        let l = self.rest_lambda;
        let up = (l - r.above).abs() < (l - r.below).abs();
        if up {
            let c = self.y[r.d];
            self.y[r.d] = c + (4.0 * f64::EPSILON * c.abs()).max(f64::MIN_POSITIVE);
        }
        self.refresh_start();
    }

    /// Crossings, rests and rest time (s) of switching function `j` of
    /// element `ei`.
    pub(crate) fn surface_count(&self, ei: usize, j: usize) -> (u64, u64, f64) {
        let c = self.surfaces[self.sw_off[ei] + j];
        (c.crossings, c.rests, c.rest_time)
    }
}
