//! Mode shapes as a person draws them: the signed major semi-axis of each
//! shaft node's orbit along the shaft.
//!
//! A shaft node's free motion in a mode, x(t) = Re(X e^{λt}), y(t) =
//! Re(Y e^{λt}), is an ellipse (shrinking with the damping) made of a forward
//! circle of radius r_f = |X + iY|/2 and a backward circle of radius
//! r_b = |X − iY|/2 (see [`crate::whirl`]); its major semi-axis is
//! a = r_f + r_b, its minor semi-axis |r_f − r_b|. The figure draws, per
//! node, the signed major semi-axis s·a / max(a): the sign s is that of
//! Re(W·W̄_ref), W the node's dominant circle phasor (forward X + iY when the
//! mode's forward share is ≥ ½, else backward X − iY) and ref the node of the
//! largest a, so nodes whirling in antiphase with the largest one lie below
//! the axis and a planar bending mode draws as its familiar signed shape
//! (sin(kπz/L) for a pinned-pinned uniform shaft).

use crate::{ComplexValue, Mode};
use rotordyn_fe::{NodeKind, RotorSystem};

/// Signed, normalised major semi-axis of each shaft node's orbit in `mode`
/// (see the module doc), with the nodes' axial positions: `(z_m, value)`.
pub fn signed_major_axis(sys: &RotorSystem, mode: &Mode) -> Vec<(f64, f64)> {
    let forward = mode.forward_share >= 0.5;
    let zero = ComplexValue { re: 0.0, im: 0.0 };
    let mut rows: Vec<(f64, f64, (f64, f64))> = Vec::new();
    for s in &mode.shape {
        if s.kind != NodeKind::Shaft {
            continue;
        }
        let Some(info) = sys.nodes.iter().find(|n| n.number == s.node) else {
            continue;
        };
        let (x, y) = (s.x.unwrap_or(zero), s.y.unwrap_or(zero));
        // X + iY and X − iY
        let f = (x.re - y.im, x.im + y.re);
        let b = (x.re + y.im, x.im - y.re);
        let a = 0.5 * (f.0.hypot(f.1) + b.0.hypot(b.1));
        rows.push((info.z_m, a, if forward { f } else { b }));
    }
    let Some(&(_, a_max, w_ref)) = rows.iter().max_by(|p, q| p.1.total_cmp(&q.1)) else {
        return Vec::new();
    };
    if a_max <= 0.0 || !a_max.is_finite() {
        return Vec::new();
    }
    let mut out: Vec<(f64, f64)> = rows
        .iter()
        .map(|&(z, a, w)| {
            let dot = w.0 * w_ref.0 + w.1 * w_ref.1;
            let s = if dot < 0.0 { -1.0 } else { 1.0 };
            (z, s * a / a_max)
        })
        .collect();
    out.sort_by(|p, q| p.0.total_cmp(&q.0));
    out
}
