//! The stroboscopic (period) map P: z(t₀) ↦ z(t₀ + nT) of the integrator,
//! with its exact Jacobian (the monodromy matrix of the discrete map).

use super::tangent::{NlTangents, StepTangent};
use super::ShootingError;
use crate::elements::NonlinearElement;
use crate::integrator::{Integrator, Plan};
use crate::settings::{Start, TransientSettings};
use faer::Mat;
use rotordyn_fe::RotorSystem;
use std::sync::Arc;

/// One evaluation of the period map.
#[derive(Clone, Debug)]
pub struct MapValue {
    /// P(z) = [q; v] after the n periods.
    pub z_end: Vec<f64>,
    /// ∂P/∂z (2n × 2n) when asked for.
    pub monodromy: Option<Mat<f64>>,
    /// Per DOF: (min, max) of q over the n periods at the grid points (m or rad).
    pub q_range: Vec<(f64, f64)>,
    /// Switching crossings the integrator located over the n periods.
    pub events: u64,
    /// Newton iterations of the step solves over the n periods.
    pub step_newton_iterations: u64,
    /// Effective-matrix factorisations of the tangent propagation.
    pub tangent_factorisations: u64,
}

/// The period map of a forced system at one speed (see the module docs of
/// [`crate::shooting`]).
pub struct PeriodMap<'e> {
    plan: Arc<Plan>,
    elements: &'e [Box<dyn NonlinearElement>],
    settings: TransientSettings,
    periods: usize,
    t0: f64,
}

impl<'e> PeriodMap<'e> {
    /// The map over `periods` forcing periods from time `t0_s`, with the
    /// integrator `settings` (their `steps_per_period`, `period_s`,
    /// Newton and event settings; recording settings are ignored).
    ///
    /// Errors: a Craig–Bampton reduction or a scheme other than average
    /// acceleration (the exact tangent is the trapezoidal rule's), zero
    /// periods, and the integrator's own set-up errors.
    pub fn new(
        sys: &RotorSystem,
        omega: f64,
        elements: &'e [Box<dyn NonlinearElement>],
        settings: &TransientSettings,
        periods: usize,
        t0_s: f64,
    ) -> Result<Self, ShootingError> {
        let (g, b, a) = settings.scheme.coefficients();
        if !(g == 0.5 && b == 0.25 && a == 0.0) {
            return Err(ShootingError::Unsupported(
                "scheme: shooting needs average acceleration (Newmark γ = 0.5, β = 0.25)".into(),
            ));
        }
        if settings.reduction.is_some() {
            return Err(ShootingError::Unsupported(
                "reduction: shooting runs on the full model (reduction = none)".into(),
            ));
        }
        if periods == 0 || !t0_s.is_finite() {
            return Err(ShootingError::Unsupported(format!(
                "periods = {periods}, t0 = {t0_s}: need periods >= 1 and a finite t0"
            )));
        }
        settings.validate()?;
        let mut settings = settings.clone();
        settings.probes.clear();
        settings.record_elements = false;
        settings.energy_check = false;
        settings.periods = periods;
        settings.discard_periods = 0;
        let plan = Plan::new(sys, omega, elements, None)?;
        Ok(Self {
            plan,
            elements,
            settings,
            periods,
            t0: t0_s,
        })
    }

    /// Whether the integrator splits steps at located switching crossings
    /// (event location on and some element has switching functions).
    pub fn splits_steps(&self) -> bool {
        self.settings.event_location && self.elements.iter().any(|e| e.n_switching() > 0)
    }

    /// Number of state entries 2n.
    pub fn dim(&self) -> usize {
        2 * self.plan.coordinates()
    }

    /// The time span nT of the map (s).
    pub fn span(&self) -> Result<f64, ShootingError> {
        Ok(self.settings.period(self.plan.omega())? * self.periods as f64)
    }

    /// Start time t₀ (s).
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// Grid steps over the map's span.
    pub fn steps(&self) -> usize {
        self.settings.steps_per_period * self.periods
    }

    /// The element length scale (m) used to scale residuals (1 without
    /// elements stating one).
    pub fn length_scale(&self) -> f64 {
        crate::elements::length_scale(self.elements).unwrap_or(1.0)
    }

    /// P(z), and ∂P/∂z when `monodromy`.
    pub fn eval(&self, z: &[f64], monodromy: bool) -> Result<MapValue, ShootingError> {
        let n = self.plan.coordinates();
        if z.len() != 2 * n {
            return Err(ShootingError::Transient(
                crate::TransientError::DimensionMismatch {
                    what: "shooting state z = [q; v]",
                    expected: 2 * n,
                    got: z.len(),
                },
            ));
        }
        let start = Start::State {
            t0_s: self.t0,
            q: z[..n].to_vec(),
            v: z[n..].to_vec(),
        };
        let mut it = Integrator::with_plan(&self.plan, self.elements, &self.settings, &start)?;
        let mut tangent = monodromy.then(|| StepTangent::new(&it.model, it.dt()));
        let mut phi = monodromy.then(|| Mat::<f64>::identity(2 * n, 2 * n));
        let mut tan0 = monodromy.then(|| NlTangents::at(&it.model, self.elements, it.t, &it.x));
        let mut q_range: Vec<(f64, f64)> = z[..n].iter().map(|&q| (q, q)).collect();
        let (mut events, mut iters) = (0, 0);
        for _ in 0..self.steps() {
            let out = it.step()?;
            events += out.events;
            iters += out.newton_iterations;
            for (r, &q) in q_range.iter_mut().zip(&it.x[..n]) {
                r.0 = r.0.min(q);
                r.1 = r.1.max(q);
            }
            if let (Some(tg), Some(phi), Some(t0)) = (&mut tangent, &mut phi, &mut tan0) {
                let t1 = NlTangents::at(&it.model, self.elements, it.t, &it.x);
                tg.step(phi, t0, &t1);
                *t0 = t1;
            }
        }
        if let (Some(tg), Some(phi)) = (&mut tangent, &mut phi) {
            tg.flush(phi);
        }
        let z_end = it.x[..2 * n].to_vec();
        if z_end.iter().any(|x| !x.is_finite()) {
            return Err(ShootingError::NotFinite);
        }
        Ok(MapValue {
            z_end,
            monodromy: phi,
            q_range,
            events,
            step_newton_iterations: iters,
            tangent_factorisations: tangent.map_or(0, |t| t.factorisations),
        })
    }

    /// ∂P/∂z by central differences of the map, relative step `eps` on
    /// each entry (scaled by `scale[j]`, the typical size of z_j): the
    /// independent check of the exact monodromy (4n map evaluations).
    pub fn fd_monodromy(
        &self,
        z: &[f64],
        scale: &[f64],
        eps: f64,
    ) -> Result<Mat<f64>, ShootingError> {
        let d = z.len();
        let mut out = Mat::<f64>::zeros(d, d);
        for j in 0..d {
            let dz = eps * scale[j];
            let mut zp = z.to_vec();
            zp[j] += dz;
            let fp = self.eval(&zp, false)?.z_end;
            zp[j] = z[j] - dz;
            let fm = self.eval(&zp, false)?.z_end;
            for i in 0..d {
                out[(i, j)] = (fp[i] - fm[i]) / (2.0 * dz);
            }
        }
        Ok(out)
    }
}
