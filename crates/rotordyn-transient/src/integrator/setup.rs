//! Set-up of a run: the start state, its consistent acceleration and
//! forces, the drift operators of the event lattice, and the choice of the
//! linear propagator.

use super::*;

/// Operators of the explicit central-difference drift (column-major):
/// `a = M⁻¹F(t) − M⁻¹K q − M⁻¹C_Ω q̇ + M⁻¹P f`.
pub(super) struct DriftOps {
    /// [−M⁻¹K | −M⁻¹C_Ω] (n × 2n), applied to [q; q̇].
    pub(super) neg_mkc: Vec<f64>,
    /// M⁻¹Fc, M⁻¹Fs, M⁻¹F_g (n each).
    pub(super) mfc: Vec<f64>,
    pub(super) mfs: Vec<f64>,
    pub(super) mfg: Vec<f64>,
}

impl Integrator<'_> {
    /// Sets the start state (rest or a given q, q̇ at t₀), its forces, the
    /// consistent acceleration `M a₀ = F(t₀) + P f(q₀, q̇₀) − C_Ω q̇₀ − K q₀`,
    /// the switching functions and the energy integrals' origin, and
    /// decides whether the event lattice is used at this Δt.
    pub(super) fn set_start(&mut self, start: &Start) -> Result<(), TransientError> {
        self.f_prev_len = f64::NAN;
        self.tangents_ok = false;
        self.branch_affine = false;
        let n = self.model.n;
        match start {
            Start::Rest => {
                self.t_origin = 0.0;
                self.x.fill(0.0);
            }
            Start::State { t0_s, q, v } => {
                for (what, vec) in [("start q", q), ("start v", v)] {
                    if vec.len() != n {
                        return Err(TransientError::DimensionMismatch {
                            what: if what == "start q" {
                                "start displacement q"
                            } else {
                                "start velocity v"
                            },
                            expected: n,
                            got: vec.len(),
                        });
                    }
                }
                if !t0_s.is_finite() || q.iter().chain(v.iter()).any(|x| !x.is_finite()) {
                    return Err(TransientError::InvalidSetting {
                        field: "start",
                        value: "non-finite entry".into(),
                        allowed: "finite t0, q, v",
                    });
                }
                self.t_origin = *t0_s;
                self.x[..n].copy_from_slice(q);
                self.x[n..2 * n].copy_from_slice(v);
            }
        }
        self.t = self.t_origin;
        self.k = 0;
        self.gather_start();
        self.eval_forces(self.t, false);
        let m = self.model.nl_dofs.len();
        self.f0[..m].copy_from_slice(&self.fb[..m]);
        self.equilibrium_acceleration();
        self.lattice = false;
        if self.event_drift && m > 0 && !self.linear.is_modal() {
            let rho = self.plan.drift().map_or(f64::NAN, |d| d.rho);
            let mut cells = CELLS;
            while cells < MAX_CELLS && (rho.is_nan() || rho * self.h / cells as f64 > DRIFT_LIMIT) {
                cells *= 2;
            }
            if rho.is_finite() && rho * self.h / cells as f64 <= DRIFT_LIMIT {
                if let Linear::Physical(p) = &mut self.linear {
                    self.lattice = true;
                    if p.cells != cells {
                        p.cells = cells;
                        p.lattice_idx = vec![0; cells as usize];
                        p.ops.truncate(2);
                    }
                }
            }
        }
        let x = std::mem::take(&mut self.x);
        let mut sw = std::mem::take(&mut self.sw0);
        self.switching_at(&x, &mut sw);
        self.x = x;
        self.sw0 = sw;
        let (t0, v0) = self.model.energies(&self.x[..n], &self.x[n..2 * n]);
        let acc = &mut self.energy;
        (acc.work_unb, acc.work_nl, acc.dissipated) = (0.0, 0.0, 0.0);
        (acc.t0, acc.v0) = (t0, v0);
        acc.q_start = self.x[..n].to_vec();
        self.project_modal();
        self.model.sync_physical(&self.x);
        Ok(())
    }

    /// The modal coordinates of the current physical state (modal
    /// propagator only; the state's accelerations are then consistent).
    pub(super) fn project_modal(&mut self) {
        if let Some(md) = self.linear.modal_mut() {
            let n = self.model.n;
            md.project(&self.x[..2 * n]);
            md.accel_ok = true;
        }
    }
}

/// Spectral radius of the state matrix `A = [0 I; B]` with `B = [−M⁻¹K | −M⁻¹C_Ω]`
/// (n × 2n, column-major) from faer's eigenvalues; NaN if they fail.
pub(super) fn spectral_radius(neg_mkc: &[f64], n: usize) -> f64 {
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        if i < n {
            if j == n + i {
                1.0
            } else {
                0.0
            }
        } else {
            neg_mkc[(i - n) + j * n]
        }
    });
    match a.eigenvalues() {
        Ok(ev) => ev.iter().fold(0.0_f64, |r, l| r.max(l.norm())),
        Err(_) => f64::NAN,
    }
}

/// The modal propagator when `settings.propagator` and the model allow it,
/// with the summary's description of what runs.
pub(super) fn choose_propagator(
    plan: &Plan,
    elements: &[Box<dyn NonlinearElement>],
    settings: &TransientSettings,
    h: f64,
) -> Result<(Option<Box<ModalEngine>>, String), TransientError> {
    if settings.propagator == Propagator::Physical {
        return Ok((None, "physical (requested)".into()));
    }
    if settings.propagator == Propagator::Auto
        && settings.event_location
        && elements.iter().any(|e| e.has_force_jump())
    {
        return Ok((
            None,
            "physical (a force law jumps: its event lattice is the more accurate at the same step)"
                .into(),
        ));
    }
    let model = &plan.model;
    let (gamma, beta, alpha) = settings.scheme.coefficients();
    let why_not = if !(gamma == 0.5 && beta == 0.25 && alpha == 0.0) {
        "the scheme is not average acceleration (γ = ½, β = ¼, α = 0)".to_string()
    } else if model.physical.is_some() {
        "a Craig–Bampton reduced model".to_string()
    } else {
        match plan
            .modal_basis()
            .and_then(|basis| ModalEngine::new(basis, model, h, settings.energy_check))
        {
            Ok(md) => {
                let note = format!(
                    "modal ({} coordinates, eigenvector condition {:.1e})",
                    md.basis.nc, md.basis.condition
                );
                return Ok((Some(Box::new(md)), note));
            }
            Err(e) => e,
        }
    };
    if settings.propagator == Propagator::Modal {
        return Err(TransientError::InvalidSetting {
            field: "propagator",
            value: format!("modal ({why_not})"),
            allowed:
                "modal needs average acceleration, no reduction and a diagonalisable state matrix",
        });
    }
    Ok((None, format!("physical (modal not used: {why_not})")))
}
