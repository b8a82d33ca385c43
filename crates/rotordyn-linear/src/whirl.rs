//! Whirl direction and mode correlation.
//!
//! For spin Ω positive from x to y, a node's motion x(t) = Re(X e^{λt}),
//! y(t) = Re(Y e^{λt}) with Im λ = ω > 0 splits into a forward circle (turning
//! with the spin, x + iy ∝ e^{+iωt}) of radius |X + iY|/2 and a backward circle
//! (x + iy ∝ e^{−iωt}) of radius |X − iY|/2. The forward share of a mode is
//! Σ|X + iY|² / (Σ|X + iY|² + Σ|X − iY|²) over the shaft nodes' translations.
//! (Check: X = 1, Y = −i gives x = cos ωt, y = sin ωt, pure forward, share 1.)
//!
//! The modal assurance criterion between two complex shapes is
//! MAC(a, b) = |aᴴb|² / (aᴴa · bᴴb), evaluated on the translational DOFs only so
//! that metres and radians are not mixed. Forward and backward circular shapes of
//! the same spatial form are orthogonal (MAC = 0).

use faer::c64;
use rotordyn_fe::{Direction, DofMap, NodeKind};
use serde::{Deserialize, Serialize};

/// Whirl sense of a mode or an orbit relative to the spin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Whirl {
    /// Orbits turn with the spin (forward share > 0.5 + [`MIXED_BAND`]).
    Forward,
    /// Orbits turn against the spin (forward share < 0.5 − [`MIXED_BAND`]).
    Backward,
    /// Forward and backward content within [`MIXED_BAND`] of each other: planar
    /// (straight-line) orbits, or nodes whirling in different senses.
    Mixed,
}

impl Whirl {
    /// The word for it, as serialised: `forward`, `backward`, `mixed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
            Whirl::Mixed => "mixed",
        }
    }
}

/// Half-width of the forward-share band classified as [`Whirl::Mixed`].
pub const MIXED_BAND: f64 = 0.01;

impl Whirl {
    /// Classification of a forward share in [0, 1].
    pub fn from_share(share: f64) -> Whirl {
        if share > 0.5 + MIXED_BAND {
            Whirl::Forward
        } else if share < 0.5 - MIXED_BAND {
            Whirl::Backward
        } else {
            Whirl::Mixed
        }
    }
}

/// Index pairs (x, y) of the shaft nodes that have both translations.
pub(crate) fn shaft_xy_pairs(dofs: &DofMap) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for node in dofs.nodes() {
        let kind = dofs.dofs().iter().find(|d| d.node == node).map(|d| d.kind);
        if kind != Some(NodeKind::Shaft) {
            continue;
        }
        if let (Some(ix), Some(iy)) = (
            dofs.index(node, Direction::X),
            dofs.index(node, Direction::Y),
        ) {
            out.push((ix, iy));
        }
    }
    out
}

/// Indices of all translational DOFs (x or y at any node).
pub(crate) fn translational(dofs: &DofMap) -> Vec<usize> {
    dofs.dofs()
        .iter()
        .enumerate()
        .filter(|(_, d)| matches!(d.dir, Direction::X | Direction::Y))
        .map(|(i, _)| i)
        .collect()
}

/// Forward and backward energies Σ|X + iY|², Σ|X − iY|².
pub(crate) fn fwd_bwd(shape: &[c64], pairs: &[(usize, usize)]) -> (f64, f64) {
    let i = c64::new(0.0, 1.0);
    let mut f = 0.0;
    let mut b = 0.0;
    for &(ix, iy) in pairs {
        let (Some(&x), Some(&y)) = (shape.get(ix), shape.get(iy)) else {
            continue;
        };
        f += (x + i * y).norm_sqr();
        b += (x - i * y).norm_sqr();
    }
    (f, b)
}

/// Forward share in [0, 1] (0.5 when the shape has no shaft translation).
pub(crate) fn forward_share(shape: &[c64], pairs: &[(usize, usize)]) -> f64 {
    let (f, b) = fwd_bwd(shape, pairs);
    if f + b > 0.0 {
        f / (f + b)
    } else {
        0.5
    }
}

/// MAC on a subset of DOFs; 0 when either shape vanishes there.
pub(crate) fn mac(a: &[c64], b: &[c64], idx: &[usize]) -> f64 {
    let mut ab = c64::new(0.0, 0.0);
    let mut aa = 0.0;
    let mut bb = 0.0;
    for &k in idx {
        let (Some(&x), Some(&y)) = (a.get(k), b.get(k)) else {
            continue;
        };
        ab += x.conj() * y;
        aa += x.norm_sqr();
        bb += y.norm_sqr();
    }
    if aa > 0.0 && bb > 0.0 {
        ab.norm_sqr() / (aa * bb)
    } else {
        0.0
    }
}

/// Rotates a basis (u1, u2) of a double eigenvalue's eigenspace into the
/// combinations of maximal and minimal forward share (circular forward and
/// backward modes for an isotropic rotor at rest). Returns `None` when the share
/// is the same for every combination (nothing to separate).
///
/// Maximises R(a) = aᴴPa / aᴴSa over a ∈ ℂ², with P_kl = f_kᴴ f_l (forward parts),
/// S = P + Q (Q from the backward parts): the 2×2 generalised Hermitian problem
/// P a = μ S a, solved in closed form.
pub(crate) fn split_degenerate(
    u1: &[c64],
    u2: &[c64],
    pairs: &[(usize, usize)],
) -> Option<(Vec<c64>, Vec<c64>)> {
    let i = c64::new(0.0, 1.0);
    let zero = c64::new(0.0, 0.0);
    let (mut p11, mut p12, mut p22) = (zero, zero, zero);
    let (mut q11, mut q12, mut q22) = (zero, zero, zero);
    for &(ix, iy) in pairs {
        let (Some(&x1), Some(&y1), Some(&x2), Some(&y2)) =
            (u1.get(ix), u1.get(iy), u2.get(ix), u2.get(iy))
        else {
            continue;
        };
        let f1 = x1 + i * y1;
        let f2 = x2 + i * y2;
        let b1 = x1 - i * y1;
        let b2 = x2 - i * y2;
        p11 += f1.conj() * f1;
        p12 += f1.conj() * f2;
        p22 += f2.conj() * f2;
        q11 += b1.conj() * b1;
        q12 += b1.conj() * b2;
        q22 += b2.conj() * b2;
    }
    let (s11, s12, s22) = (p11 + q11, p12 + q12, p22 + q22);
    let det_s = s11 * s22 - s12 * s12.conj();
    if det_s.norm() <= 1e-14 * (s11.norm() * s22.norm()) || det_s.norm() == 0.0 {
        return None;
    }
    // T = S⁻¹ P.
    let inv = 1.0 / det_s;
    let t11 = (s22 * p11 - s12 * p12.conj()) * inv;
    let t12 = (s22 * p12 - s12 * p22) * inv;
    let t21 = (-s12.conj() * p11 + s11 * p12.conj()) * inv;
    let t22 = (-s12.conj() * p12 + s11 * p22) * inv;
    let tr = (t11 + t22).re;
    let det = (t11 * t22 - t12 * t21).re;
    let disc = (0.25 * tr * tr - det).max(0.0);
    if disc.sqrt() < 1e-9 {
        return None;
    }
    let mu_max = 0.5 * tr + disc.sqrt();
    let mu_min = 0.5 * tr - disc.sqrt();
    let vec_for = |mu: f64| -> (c64, c64) {
        let a = (t12, c64::new(mu, 0.0) - t11);
        let b = (c64::new(mu, 0.0) - t22, t21);
        if a.0.norm_sqr() + a.1.norm_sqr() >= b.0.norm_sqr() + b.1.norm_sqr() {
            a
        } else {
            b
        }
    };
    let combine = |(a1, a2): (c64, c64)| -> Vec<c64> {
        u1.iter().zip(u2).map(|(&x, &y)| a1 * x + a2 * y).collect()
    };
    Some((combine(vec_for(mu_max)), combine(vec_for(mu_min))))
}
