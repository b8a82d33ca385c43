//! A general (non-symmetric) real eigen-solve that cannot hang.
//!
//! faer 0.24's real Schur factorisation (`evd_real` → `multishift_qr` →
//! `aggressive_early_deflation`) can loop forever: the bubble sort of the
//! deflation window retries a failing 2×2-block swap (`schur_swap_22`) without
//! shrinking its window, which happens on exactly repeated complex pairs (an
//! isotropic undamped rotor at rest). Matrices of order < 75 never reach that
//! code (faer's `blocking_threshold`: they go straight to the unblocked
//! double-shift QR `lahqr`, whose iteration count is bounded). Larger ones are
//! solved here in a worker thread under a wall-clock limit:
//!
//! 1. the default solve, unchanged (so every result that returned before is
//!    bit-identical);
//! 2. if it does not return within the limit, or reports an error, the
//!    matrix is solved again with the blocked code switched off
//!    (`blocking_threshold = usize::MAX`: plain `lahqr`, O(n³), bounded
//!    iterations, no block swaps); its eigenpairs must pass a residual check
//!    ‖A v − λ v‖ ≤ [`RESIDUAL_MAX`]·‖A‖_F·‖v‖, else the solve fails with
//!    [`LinearError::EigenNoConvergence`].
//!
//! A thread cannot be stopped from outside: the stalled worker keeps one core
//! busy until the process exits. That is the price of never blocking the
//! caller; it only happens for inputs that would otherwise hang forever.

use crate::error::LinearError;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors, EvdParams, SchurParams};
use faer::{c64, Mat, Par, Spec};
use std::sync::mpsc;
use std::time::Duration;

/// Order below which faer's real Schur uses the unblocked QR only (its
/// default `blocking_threshold`); no worker thread is needed there.
pub(crate) const BLOCKED_MIN_ORDER: usize = 75;

/// Largest relative eigenpair residual ‖A v − λ v‖/(‖A‖_F‖v‖) accepted from
/// the fallback solve. The default solve's own residuals on the graded state
/// matrices of a 32–64 element rotor reach 8e-6 (measured: the highest modes'
/// vectors from back-substitution), an unconverged QR leaves O(1) ones.
pub const RESIDUAL_MAX: f64 = 1e-4;

/// Default time limit of one general eigen-solve of order `nn`: 10 s plus
/// 100 ns·nn³ (the solve costs about 2–3 ns·nn³ here: 34 ms at nn = 266,
/// 0.39 s at nn = 520 on a loaded 2-core machine, so this is ≥ 30× that).
pub fn default_time_limit(nn: usize) -> Duration {
    let n3 = (nn as f64).powi(3);
    Duration::from_secs_f64(10.0 + 100e-9 * n3)
}

/// Owned buffers of the general solve (moved into the worker and back).
pub(crate) struct GeneralBuffers {
    /// State matrix A (input, not overwritten).
    pub a: Mat<f64>,
    /// Real parts of the eigenvalues.
    pub s_re: Diag<f64>,
    /// Imaginary parts of the eigenvalues.
    pub s_im: Diag<f64>,
    /// Right eigenvectors (real storage of complex pairs, LAPACK style).
    pub u: Mat<f64>,
    mem: MemBuffer,
}

impl GeneralBuffers {
    /// Buffers for a state matrix of order `nn`.
    pub fn new(nn: usize) -> Self {
        let req = evd::evd_scratch::<f64>(
            nn,
            ComputeEigenvectors::No,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        )
        .or(evd::evd_scratch::<f64>(
            nn,
            ComputeEigenvectors::No,
            ComputeEigenvectors::Yes,
            Par::Seq,
            unblocked(),
        ));
        GeneralBuffers {
            a: Mat::zeros(nn, nn),
            s_re: Diag::zeros(nn),
            s_im: Diag::zeros(nn),
            u: Mat::zeros(nn, nn),
            mem: MemBuffer::new(req),
        }
    }

    fn evd(&mut self, params: Spec<EvdParams, f64>) -> bool {
        evd::evd_real(
            self.a.as_ref(),
            self.s_re.as_mut(),
            self.s_im.as_mut(),
            None,
            Some(self.u.as_mut()),
            Par::Seq,
            MemStack::new(&mut self.mem),
            params,
        )
        .is_ok()
    }
}

/// Parameters with the blocked multishift QR switched off.
fn unblocked() -> Spec<EvdParams, f64> {
    let mut p: EvdParams = faer::auto!(f64);
    let mut s: SchurParams = faer::auto!(f64);
    s.blocking_threshold = usize::MAX;
    p.schur = s;
    Spec::new(p)
}

/// How a general solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum GeneralOutcome {
    /// The default solve returned.
    Default,
    /// The default solve stalled or failed; the unblocked QR was used.
    Unblocked,
}

/// Solves the eigenproblem of `buf.a` (eigenvalues into `s_re`, `s_im`,
/// vectors into `u`), never blocking longer than `limit` plus one unblocked
/// solve. `spare` is scratch of A's size (it keeps a copy of A while the
/// worker runs); on a stall the buffers are replaced by fresh ones.
pub(crate) fn solve_general(
    buf: &mut GeneralBuffers,
    spare: &mut Mat<f64>,
    omega: f64,
    limit: Duration,
) -> Result<GeneralOutcome, LinearError> {
    let nn = buf.a.nrows();
    let fail = || LinearError::EigenNoConvergence { omega_rad_s: omega };
    if nn < BLOCKED_MIN_ORDER {
        return if buf.evd(Default::default()) {
            Ok(GeneralOutcome::Default)
        } else {
            Err(fail())
        };
    }
    spare.copy_from(&buf.a);
    let (tx, rx) = mpsc::channel();
    let mut work = std::mem::replace(buf, GeneralBuffers::empty());
    let spawned = std::thread::Builder::new()
        .name("rotordyn-eig".into())
        .spawn(move || {
            let ok = work.evd(Default::default());
            let _ = tx.send((ok, work));
        });
    let returned = match spawned {
        Ok(_) => rx.recv_timeout(limit).ok(),
        Err(_) => None,
    };
    match returned {
        Some((true, work)) => {
            *buf = work;
            return Ok(GeneralOutcome::Default);
        }
        Some((false, work)) => *buf = work,
        // Stalled, or the worker could not start or died: its buffers are lost.
        None => *buf = GeneralBuffers::new(nn),
    }
    buf.a.copy_from(&*spare);
    if buf.evd(unblocked()) && max_residual(buf) <= RESIDUAL_MAX {
        Ok(GeneralOutcome::Unblocked)
    } else {
        Err(fail())
    }
}

impl GeneralBuffers {
    fn empty() -> Self {
        GeneralBuffers {
            a: Mat::zeros(0, 0),
            s_re: Diag::zeros(0),
            s_im: Diag::zeros(0),
            u: Mat::zeros(0, 0),
            mem: MemBuffer::new(faer::dyn_stack::StackReq::EMPTY),
        }
    }
}

/// Relative residual max_j ‖A v_j − λ_j v_j‖ / (‖A‖_F ‖v_j‖) of the pairs in `buf`.
pub(crate) fn max_residual(buf: &GeneralBuffers) -> f64 {
    let nn = buf.a.nrows();
    let a = &buf.a;
    let norm_a = a.norm_l2().max(f64::MIN_POSITIVE);
    let mut worst: f64 = 0.0;
    let mut j = 0;
    while j < nn {
        let im = buf.s_im[j];
        let lam = c64::new(buf.s_re[j], im);
        let pair = im != 0.0 && j + 1 < nn;
        let v: Vec<c64> = (0..nn)
            .map(|i| {
                if pair {
                    c64::new(buf.u[(i, j)], buf.u[(i, j + 1)] * im.signum())
                } else {
                    c64::new(buf.u[(i, j)], 0.0)
                }
            })
            .collect();
        let vn = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        let mut r2 = 0.0;
        for i in 0..nn {
            let mut s = c64::new(0.0, 0.0);
            for k in 0..nn {
                s += v[k] * a[(i, k)];
            }
            s -= lam * v[i];
            r2 += s.norm_sqr();
        }
        let res = if vn > 0.0 {
            r2.sqrt() / (norm_a * vn)
        } else {
            f64::INFINITY
        };
        worst = worst.max(if res.is_nan() { f64::INFINITY } else { res });
        j += if pair { 2 } else { 1 };
    }
    worst
}
