//! Checkpoints: the integrator's state as a value, saved and restored
//! without touching its plan or operators.
//!
//! A [`Checkpoint`] holds everything a step reads that a step changes: the
//! time and grid index, [q; q̇; q̈], the nonlinear forces and switching
//! functions of the state, the force history of the Newton predictor, the
//! tangents with their generation, the modal coordinates, and the run's
//! accumulators (counters, state times, output extrema, energy integrals).
//! Restoring it and stepping gives the same bits as stepping on from the
//! moment it was taken, in the same integrator or in another one made from
//! the same [`Plan`] with the same settings: what shooting (integrate one
//! period again from a corrected start) and continued sweeps need.
//! Cached factors keyed by the tangent generation are dropped on restore
//! and rebuilt from the restored tangents (the same bits).

use super::accept::EnergyAcc;
use super::*;
use crate::modal::ModalState;

/// A saved integrator state (see the module docs). Cheap to clone: a few
/// vectors of the model's size.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    plan: Arc<Plan>,
    h: f64,
    t_origin: f64,
    k: u64,
    t: f64,
    x: Vec<f64>,
    f0: Vec<f64>,
    sw0: Vec<f64>,
    f_prev: Vec<f64>,
    f_prev_len: f64,
    fq0: Vec<f64>,
    fv0: Vec<f64>,
    tangents_ok: bool,
    tangent_gen: u64,
    branch_affine: bool,
    stats: Stats,
    energy: EnergyAcc,
    state_time: Vec<Vec<f64>>,
    surface_crossings: Vec<u64>,
    rest_counts: Vec<super::rest::RestCount>,
    rest: Option<super::rest::Rest>,
    extrema: Vec<Vec<(f64, f64)>>,
    trig: [(f64, f64, f64); 2],
    trig_next: usize,
    modal: Option<ModalState>,
}

impl Checkpoint {
    /// Time of the saved state (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Grid steps taken from the run's start to the saved state.
    pub fn step_index(&self) -> u64 {
        self.k
    }
}

impl Integrator<'_> {
    /// The current state as a [`Checkpoint`].
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            plan: self.plan.clone(),
            h: self.h,
            t_origin: self.t_origin,
            k: self.k,
            t: self.t,
            x: self.x.clone(),
            f0: self.f0.clone(),
            sw0: self.sw0.clone(),
            f_prev: self.f_prev.clone(),
            f_prev_len: self.f_prev_len,
            fq0: self.fq0.clone(),
            fv0: self.fv0.clone(),
            tangents_ok: self.tangents_ok,
            tangent_gen: self.tangent_gen,
            branch_affine: self.branch_affine,
            stats: self.stats.clone(),
            energy: self.energy.clone(),
            state_time: self.state_time.clone(),
            surface_crossings: self.surface_crossings.clone(),
            rest_counts: self.rest_counts.clone(),
            rest: self.rest,
            extrema: self.extrema.clone(),
            trig: self.trig,
            trig_next: self.trig_next,
            modal: self.linear.modal().map(ModalEngine::save),
        }
    }

    /// Makes `cp` the current state. Errors when `cp` was taken on an
    /// integrator of another plan, step or propagator.
    pub fn restore(&mut self, cp: &Checkpoint) -> Result<(), TransientError> {
        if !Arc::ptr_eq(&cp.plan, &self.plan)
            || cp.h.to_bits() != self.h.to_bits()
            || cp.modal.is_some() != self.linear.is_modal()
            || cp.x.len() != self.x.len()
        {
            return Err(TransientError::InvalidSetting {
                field: "checkpoint",
                value: format!("taken at Δt = {:e} s on another plan or propagator", cp.h),
                allowed: "a checkpoint of an integrator of the same plan, Δt and propagator",
            });
        }
        self.t_origin = cp.t_origin;
        self.k = cp.k;
        self.t = cp.t;
        self.x.copy_from_slice(&cp.x);
        self.f0.copy_from_slice(&cp.f0);
        self.sw0.copy_from_slice(&cp.sw0);
        self.f_prev.copy_from_slice(&cp.f_prev);
        self.f_prev_len = cp.f_prev_len;
        self.fq0.copy_from_slice(&cp.fq0);
        self.fv0.copy_from_slice(&cp.fv0);
        self.tangents_ok = cp.tangents_ok;
        self.tangent_gen = cp.tangent_gen;
        self.branch_affine = cp.branch_affine;
        self.stats.clone_from(&cp.stats);
        self.energy.clone_from(&cp.energy);
        self.state_time.clone_from(&cp.state_time);
        self.surface_crossings.clone_from(&cp.surface_crossings);
        self.rest_counts.clone_from(&cp.rest_counts);
        self.rest = cp.rest;
        self.extrema.clone_from(&cp.extrema);
        self.trig = cp.trig;
        self.trig_next = cp.trig_next;
        self.affine.key = None;
        self.sw1_ready = false;
        self.xb_tangents = Tangents::None;
        self.step_events.clear();
        if let (Some(md), Some(s)) = (self.linear.modal_mut(), &cp.modal) {
            md.restore(s);
        }
        self.model.sync_physical(&self.x);
        Ok(())
    }
}
