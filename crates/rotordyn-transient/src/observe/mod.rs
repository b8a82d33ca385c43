//! The driver and its observers: what a run does besides stepping.
//!
//! A run is a [`Stepper`] (anything that advances one grid step at a time
//! and shows its state between steps: the [`crate::Integrator`], or a second
//! integrator) driven over the grid `k = 0 … N` by [`drive`], which calls
//! each [`Observer`] at every grid point, in order, after the step that
//! reached it (at `k = 0` before any step). An observer reads the state,
//! keeps what it needs and may stop the run. The observers of
//! [`crate::simulate`]:
//!
//! | observer | keeps | at |
//! |---|---|---|
//! | [`DivergenceWatch`] | why and where the run ran away (stops it) | every step |
//! | [`WhirlTracker`] | the lateral elements' last state and per-period orbit radius | every step |
//! | [`ProbeRecorder`] | the probe and element-output series | kept steps, decimated |
//! | [`PoincareSampler`] | the once-per-period section | kept periods |
//! | [`KeptWindowExtrema`] | the elements' state and output ranges (model validity) | kept steps |
//!
//! Order matters where an observer reconstructs state rows (the modal
//! propagator keeps only the nonlinear DOFs' rows current between syncs):
//! the divergence watch runs first, as the physical checks must see the
//! state the step left, and the recorder reads only the rows it reconstructs.

mod divergence;
mod kept_window;
mod poincare;
mod probes;
mod whirl;

pub use divergence::{diagnose, DivergenceWatch, Trigger};
pub use kept_window::{validity_breaches, KeptExtrema, KeptWindowExtrema};
pub use poincare::PoincareSampler;
pub use probes::ProbeRecorder;
pub use whirl::{WhirlTrack, WhirlTracker};

use crate::error::TransientError;
use crate::integrator::StepOutcome;

/// What observers read of an integrator between grid steps.
///
/// `q`, `v` and `energy` are physical (recovered for a reduced model); a
/// *lean* stepper keeps only its nonlinear DOFs' rows current after
/// [`Self::advance`] and reconstructs the rest in [`Self::sync`] /
/// [`Self::sync_rows`].
pub trait Stepper {
    /// Advances one grid step.
    fn advance(&mut self) -> Result<StepOutcome, TransientError>;
    /// Current time (s).
    fn time(&self) -> f64;
    /// Spin speed Ω (rad/s).
    fn omega(&self) -> f64;
    /// Displacements q (physical DOFs; current rows only when lean).
    fn q(&self) -> &[f64];
    /// Velocities q̇ (physical DOFs; current rows only when lean).
    fn v(&self) -> &[f64];
    /// Makes the whole physical state current.
    fn sync(&mut self);
    /// Makes the rows `rows` of [q; q̇] (index `i` or `n + i`) current.
    fn sync_rows(&mut self, rows: &[usize]);
    /// Whether only the nonlinear DOFs' rows stay current between syncs.
    fn is_lean(&self) -> bool;
    /// Lean: whether the nonlinear DOFs have |q| ≤ `bound` and a finite q̇.
    fn nonlinear_rows_within(&self, bound: f64) -> bool;
    /// Lean: an upper bound of max |q_i| without a sync (NaN when the state
    /// is not finite or no bound is known).
    fn q_bound(&mut self) -> f64;
    /// ½q̇ᵀMq̇ + ½qᵀKq of the current state (J; synced state).
    fn energy(&self) -> f64;
    /// Physical DOF indices of the nonlinear elements.
    fn nonlinear_dofs(&self) -> &[usize];
}

/// Whether the run goes on after an observer saw a grid point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    Continue,
    Stop,
}

/// Something that watches a run at its grid points (see the module docs).
pub trait Observer<S: Stepper + ?Sized> {
    /// Called at grid point `k` (0: the start) after the step that reached it.
    fn observe(&mut self, s: &mut S, k: u64) -> Control;
}

/// How a driven run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveEnd {
    /// All `steps` grid steps were taken.
    Finished,
    /// Observer `observer` stopped the run at grid point `k`.
    Stopped { observer: usize, k: u64 },
}

/// Advances `s` by `steps` grid steps, calling every observer (in order)
/// at each grid point `k = 0 … steps`.
pub fn drive<S: Stepper + ?Sized>(
    s: &mut S,
    steps: u64,
    observers: &mut [&mut dyn Observer<S>],
) -> Result<DriveEnd, TransientError> {
    for k in 0..=steps {
        if k > 0 {
            s.advance()?;
        }
        for (i, o) in observers.iter_mut().enumerate() {
            if o.observe(s, k) == Control::Stop {
                return Ok(DriveEnd::Stopped { observer: i, k });
            }
        }
    }
    Ok(DriveEnd::Finished)
}

/// Counts `k mod period` without a 64-bit division per step (one cost
/// ~5 % of a step): `tick` advances it by one and says whether it is 0.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Phase {
    at: u64,
    period: u64,
}

impl Phase {
    pub(crate) fn new(period: u64) -> Self {
        Self { at: 0, period }
    }

    /// The current phase is 0; then advances.
    #[inline]
    pub(crate) fn tick(&mut self) -> bool {
        let zero = self.at == 0;
        self.at += 1;
        if self.at == self.period {
            self.at = 0;
        }
        zero
    }
}
