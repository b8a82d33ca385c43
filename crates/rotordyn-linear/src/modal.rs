//! Modal analysis at one speed: complex eigenvalues, frequencies, damping, whirl
//! and mode shapes of the linearised rotor.
//!
//! For a root λ = σ + iω_d (Im λ > 0) of the state-space problem (see `eig`):
//! - damped natural frequency f_d = ω_d / 2π (Hz);
//! - undamped-like natural frequency f_n = |λ| / 2π (Hz);
//! - damping ratio ζ = −σ / |λ|;
//! - logarithmic decrement δ = 2πζ / √(1 − ζ²);
//! - whirl from the forward share of the shaft translations (see `whirl`).
//!
//! Roots with ζ ≥ [`OVERDAMPED_ZETA`] (as in the ROSS reference) and real roots
//! are listed apart as overdamped. Repeated roots (an isotropic rotor at rest) are
//! split into their maximal-forward and maximal-backward combinations, so that
//! every reported shape has a definite whirl and Campbell tracking can start at
//! Ω = 0.

use crate::complex::ComplexValue;
use crate::eig::{EigenMethod, EigenOptions, EigenWorkspace, RawMode};
use crate::error::LinearError;
use crate::whirl::{self, Whirl};
use faer::c64;
use rotordyn_fe::{Direction, Linearization, NodeKind, RotorSystem};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Roots with a damping ratio at or above this are reported as overdamped
/// (the filter used by the ROSS reference data).
pub const OVERDAMPED_ZETA: f64 = 0.9;

/// Two roots closer than this (relative to |λ|) are treated as one repeated root.
pub const DEGENERATE_REL_TOL: f64 = 1e-8;

/// Complex mode shape at one node (normalised: the largest shaft translation of
/// the mode is 1 + 0i). `None` where the node has no such DOF.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NodeShape {
    /// Node number.
    pub node: usize,
    /// Shaft or pedestal node.
    pub kind: NodeKind,
    /// Horizontal displacement phasor X (x(t) = Re(X e^{λt})).
    pub x: Option<ComplexValue>,
    /// Vertical displacement phasor Y.
    pub y: Option<ComplexValue>,
}

/// One oscillatory mode (Im λ > 0, ζ < [`OVERDAMPED_ZETA`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Position in the list, sorted by damped frequency (0-based).
    pub index: usize,
    /// Eigenvalue λ = σ + iω_d (1/s).
    pub eigenvalue: ComplexValue,
    /// Damped natural frequency Im λ / 2π (Hz).
    pub wd_hz: f64,
    /// Undamped-like natural frequency |λ| / 2π (Hz).
    pub wn_hz: f64,
    /// Damped natural frequency Im λ (rad/s).
    #[serde(default)]
    pub wd_rad_s: f64,
    /// Undamped-like natural frequency |λ| (rad/s).
    #[serde(default)]
    pub wn_rad_s: f64,
    /// Damped natural frequency in cycles per minute, 60·f_d: the spin speed
    /// (rpm) whose 1X equals it.
    #[serde(default)]
    pub wd_rpm: f64,
    /// Undamped-like natural frequency in cycles per minute, 60·f_n.
    #[serde(default)]
    pub wn_rpm: f64,
    /// Damping ratio ζ = −Re λ / |λ| (–); negative means unstable.
    pub damping_ratio: f64,
    /// Logarithmic decrement 2πζ/√(1−ζ²) (–).
    pub log_dec: f64,
    /// Whirl sense relative to the spin.
    pub whirl: Whirl,
    /// Forward share Σ|X+iY|² / (Σ|X+iY|² + Σ|X−iY|²) over shaft nodes (–).
    pub forward_share: f64,
    /// True when the root is repeated and this shape was chosen as the
    /// maximal-forward or maximal-backward member of its eigenspace.
    pub degenerate: bool,
    /// Translations per node.
    pub shape: Vec<NodeShape>,
    /// Full displacement shape, one phasor per DOF in `ModalResult::dof_names` order.
    pub dof_shape: Vec<ComplexValue>,
}

/// A non-oscillatory (real) or overdamped root.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OverdampedRoot {
    /// Eigenvalue λ (1/s).
    pub eigenvalue: ComplexValue,
    /// |λ| / 2π (Hz).
    pub wn_hz: f64,
    /// Im λ / 2π (Hz).
    pub wd_hz: f64,
    /// ζ = −Re λ / |λ| (0 for λ = 0).
    pub damping_ratio: f64,
}

/// Result of [`modal`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModalResult {
    /// Spin speed Ω (rad/s).
    pub omega_rad_s: f64,
    /// Spin speed (rpm).
    pub speed_rpm: f64,
    /// How nonlinear supports were linearised (printed with every linear result).
    pub linearization: Linearization,
    /// DOF names (`node4.y`), the order of `Mode::dof_shape`.
    pub dof_names: Vec<String>,
    /// Oscillatory modes, sorted by damped frequency.
    pub modes: Vec<Mode>,
    /// Real and overdamped roots, sorted by |λ|.
    pub overdamped: Vec<OverdampedRoot>,
    /// Largest real part over all roots (1/s); > 0 means the linear system is unstable.
    pub max_real_part: f64,
}

/// Internal mode record shared by modal, Campbell and critical-speed code.
#[derive(Clone, Debug)]
pub(crate) struct ModeCore {
    pub lambda: c64,
    pub shape: Vec<c64>,
    pub share: f64,
    pub degenerate: bool,
}

impl ModeCore {
    pub fn wd_hz(&self) -> f64 {
        self.lambda.im / (2.0 * PI)
    }
    pub fn zeta(&self) -> f64 {
        zeta_of(self.lambda)
    }
}

fn zeta_of(l: c64) -> f64 {
    let a = l.norm();
    if a > 0.0 {
        // + 0.0 turns the −0 of an exactly undamped root (Re λ = 0) into 0.
        -l.re / a + 0.0
    } else {
        0.0
    }
}

/// Repeated modal solves of one system (one mass factorisation, reused buffers).
pub struct ModalSolver<'a> {
    sys: &'a RotorSystem,
    lin: Linearization,
    ws: EigenWorkspace,
    pairs: Vec<(usize, usize)>,
    trans: Vec<usize>,
}

impl<'a> ModalSolver<'a> {
    /// Validates the system and factors M (fails with
    /// [`LinearError::SingularMass`] for a massless DOF).
    pub fn new(sys: &'a RotorSystem, lin: Linearization) -> Result<Self, LinearError> {
        Self::with_options(sys, lin, EigenOptions::default())
    }

    /// As [`new`](Self::new) with explicit eigen-solver options (route of the
    /// conservative case, time limit of the general solve).
    pub fn with_options(
        sys: &'a RotorSystem,
        lin: Linearization,
        options: EigenOptions,
    ) -> Result<Self, LinearError> {
        let ws = EigenWorkspace::new(sys, lin, options)?;
        Ok(ModalSolver {
            sys,
            lin,
            ws,
            pairs: whirl::shaft_xy_pairs(&sys.dofs),
            trans: whirl::translational(&sys.dofs),
        })
    }

    /// The eigen-solver route taken by the last solve.
    pub fn last_method(&self) -> EigenMethod {
        self.ws.last_method()
    }

    /// Translational DOF indices used for MAC.
    pub(crate) fn translational(&self) -> &[usize] {
        &self.trans
    }

    /// Oscillatory modes (sorted by ω_d) and overdamped roots at Ω (rad/s).
    pub(crate) fn cores(
        &mut self,
        omega: f64,
    ) -> Result<(Vec<ModeCore>, Vec<c64>, f64), LinearError> {
        let raw = self.ws.solve(self.sys, omega)?;
        let mut max_re = f64::NEG_INFINITY;
        let mut osc: Vec<RawMode> = Vec::new();
        let mut over: Vec<c64> = Vec::new();
        for r in raw {
            max_re = max_re.max(r.lambda.re);
            if r.lambda.im > 0.0 && zeta_of(r.lambda) < OVERDAMPED_ZETA {
                osc.push(r);
            } else {
                over.push(r.lambda);
            }
        }
        over.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        osc.sort_by(|a, b| a.lambda.im.total_cmp(&b.lambda.im));
        let mut cores: Vec<ModeCore> = osc
            .into_iter()
            .map(|r| {
                let shape = normalise(r.shape, &self.pairs, &self.trans);
                ModeCore {
                    share: whirl::forward_share(&shape, &self.pairs),
                    lambda: r.lambda,
                    shape,
                    degenerate: false,
                }
            })
            .collect();
        // Split repeated roots into forward / backward members.
        let mut k = 0;
        while k + 1 < cores.len() {
            let (l1, l2) = (cores[k].lambda, cores[k + 1].lambda);
            let repeated = (l1 - l2).norm() <= DEGENERATE_REL_TOL * l1.norm().max(l2.norm());
            let triple = k + 2 < cores.len()
                && (cores[k + 2].lambda - l1).norm() <= DEGENERATE_REL_TOL * l1.norm();
            if repeated && !triple {
                if let Some((f, b)) =
                    whirl::split_degenerate(&cores[k].shape, &cores[k + 1].shape, &self.pairs)
                {
                    let b = normalise(b, &self.pairs, &self.trans);
                    let f = normalise(f, &self.pairs, &self.trans);
                    cores[k].share = whirl::forward_share(&b, &self.pairs);
                    cores[k].shape = b;
                    cores[k + 1].share = whirl::forward_share(&f, &self.pairs);
                    cores[k + 1].shape = f;
                }
                cores[k].degenerate = true;
                cores[k + 1].degenerate = true;
                k += 2;
            } else {
                k += 1;
            }
        }
        Ok((cores, over, max_re))
    }

    /// Full modal result at Ω (rad/s).
    pub fn modal(&mut self, omega_rad_s: f64) -> Result<ModalResult, LinearError> {
        let (cores, over, max_re) = self.cores(omega_rad_s)?;
        let dofs = &self.sys.dofs;
        let nodes = dofs.nodes();
        let modes = cores
            .into_iter()
            .enumerate()
            .map(|(index, c)| {
                let zeta = c.zeta();
                let shape = nodes
                    .iter()
                    .map(|&node| {
                        let kind = dofs
                            .dofs()
                            .iter()
                            .find(|d| d.node == node)
                            .map_or(NodeKind::Shaft, |d| d.kind);
                        let get = |dir| {
                            dofs.index(node, dir)
                                .and_then(|i| c.shape.get(i))
                                .map(|&z| ComplexValue::from(z))
                        };
                        NodeShape {
                            node,
                            kind,
                            x: get(Direction::X),
                            y: get(Direction::Y),
                        }
                    })
                    .collect();
                Mode {
                    index,
                    eigenvalue: c.lambda.into(),
                    wd_hz: c.lambda.im / (2.0 * PI),
                    wn_hz: c.lambda.norm() / (2.0 * PI),
                    wd_rad_s: c.lambda.im,
                    wn_rad_s: c.lambda.norm(),
                    wd_rpm: 60.0 * (c.lambda.im / (2.0 * PI)),
                    wn_rpm: 60.0 * (c.lambda.norm() / (2.0 * PI)),
                    damping_ratio: zeta,
                    log_dec: log_dec(zeta),
                    whirl: Whirl::from_share(c.share),
                    forward_share: c.share,
                    degenerate: c.degenerate,
                    shape,
                    dof_shape: c.shape.iter().map(|&z| z.into()).collect(),
                }
            })
            .collect();
        let overdamped = over
            .into_iter()
            .map(|l| OverdampedRoot {
                eigenvalue: l.into(),
                wn_hz: l.norm() / (2.0 * PI),
                wd_hz: l.im / (2.0 * PI),
                damping_ratio: zeta_of(l),
            })
            .collect();
        Ok(ModalResult {
            omega_rad_s,
            speed_rpm: omega_rad_s * 30.0 / PI,
            linearization: self.lin,
            dof_names: (0..dofs.len()).map(|i| dofs.name(i)).collect(),
            modes,
            overdamped,
            max_real_part: max_re,
        })
    }
}

/// Logarithmic decrement 2πζ/√(1−ζ²); infinite for ζ ≥ 1.
pub fn log_dec(zeta: f64) -> f64 {
    if zeta.abs() < 1.0 {
        2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt()
    } else {
        f64::INFINITY * zeta.signum()
    }
}

/// Divides a shape by its largest shaft translation (or largest translation, or
/// largest entry), making that component 1 + 0i.
fn normalise(mut v: Vec<c64>, pairs: &[(usize, usize)], trans: &[usize]) -> Vec<c64> {
    let pick = |idx: &mut dyn Iterator<Item = usize>| -> Option<c64> {
        let mut best: Option<c64> = None;
        for i in idx {
            if let Some(&z) = v.get(i) {
                if best.is_none_or(|b| z.norm() > b.norm()) {
                    best = Some(z);
                }
            }
        }
        best.filter(|b| b.norm() > 0.0)
    };
    let pivot = pick(&mut pairs.iter().flat_map(|&(a, b)| [a, b]))
        .or_else(|| pick(&mut trans.iter().copied()))
        .or_else(|| pick(&mut (0..v.len())));
    if let Some(p) = pivot {
        let inv = 1.0 / p;
        for z in &mut v {
            *z *= inv;
        }
    }
    v
}

/// Modal analysis at spin speed Ω (rad/s): every oscillatory mode sorted by damped
/// frequency, overdamped roots apart, nonlinear supports linearised as `lin`.
///
/// Errors: [`LinearError::SingularMass`] for a massless DOF, size/finiteness
/// errors for a malformed system, [`LinearError::EigenNoConvergence`].
pub fn modal(
    sys: &RotorSystem,
    omega_rad_s: f64,
    lin: Linearization,
) -> Result<ModalResult, LinearError> {
    ModalSolver::new(sys, lin)?.modal(omega_rad_s)
}
