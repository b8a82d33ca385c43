//! Mode shapes against a closed form: the overhung disk on a massless
//! cantilever (`common::overhung`, one node [x, y, rx = α, ry = β]).
//!
//! In z = x + iy, φ = β − iα with z, φ ∝ e^{iωt} (ω > 0 forward, ω < 0
//! backward) the undamped equations are
//!
//! ```text
//! (k11 − mω²) z + k12 φ = 0,
//! k12 z + (k22 − Id ω² + Ip Ω ω) φ = 0,
//! ```
//!
//! so every mode's tilt-to-displacement ratio is
//! Φ/Z = −k12/(k22 − Id ω² + Ip Ω ω) = −(k11 − mω²)/k12.
//! For a mode reported with phasors (X̂, Ŷ, α̂, β̂) and λ = i|ω|: a forward
//! mode has z = X̂e^{iωt}, φ = β̂e^{iωt}, so Φ/Z = β̂/X̂; a backward one has
//! z = conj(X̂e^{i|ω|t}) and likewise φ, so Φ/Z = conj(β̂/X̂). The ratio is
//! real (undamped), so β̂/X̂ = Φ/Z in both cases; and α̂/Ŷ = −Φ/Z (forward:
//! Ŷ = −iX̂, α̂ = iβ̂; backward: the conjugates).

mod common;
use common::*;
use rotordyn_linear::*;

fn ratio(a: &ComplexValue, b: &ComplexValue) -> (f64, f64) {
    // a / b
    let d = b.re * b.re + b.im * b.im;
    (
        (a.re * b.re + a.im * b.im) / d,
        (a.im * b.re - a.re * b.im) / d,
    )
}

/// All four modes of the overhung disk at Ω = 0 (degenerate pairs) and at
/// Ω = 300, 800 rad/s (split by gyroscopics): β̂/X̂ equals
/// −k12/(k22 − Id ω² + Ip Ω ω), ω = ±2π f (sign from the reported whirl),
/// to 1e-10 relative (rounding of a 4-DOF eigenvector with well separated
/// roots; measured imaginary parts ≤ 1e-14 of the ratio), its imaginary
/// part vanishes to 1e-10, and α̂/Ŷ = −β̂/X̂ to the same. The second closed form
/// −(k11 − mω²)/k12 agrees, which checks ω as well.
#[test]
fn overhung_mode_shape_closed_form() {
    let p = OVERHUNG;
    let sys = overhung(p);
    let idx = |n: &str| sys.dofs.index_by_name(n).unwrap();
    let (ix, iy, irx, iry) = (
        idx("node1.x"),
        idx("node1.y"),
        idx("node1.rx"),
        idx("node1.ry"),
    );
    let mut checked = 0;
    for spin in [0.0, 300.0, 800.0] {
        let res = modal(&sys, spin, Linearization::Closed).unwrap();
        assert_eq!(res.modes.len(), 4, "Ω={spin}: {:?}", res.modes.len());
        for m in &res.modes {
            let sign = match m.whirl {
                Whirl::Forward => 1.0,
                Whirl::Backward => -1.0,
                Whirl::Mixed => panic!("isotropic rotor: whirl must be definite"),
            };
            let w = sign * m.wd_rad_s;
            let want = -p.k12 / (p.k22 - p.id * w * w + p.ip * spin * w);
            let want2 = -(p.k11 - p.m * w * w) / p.k12;
            let s = &m.dof_shape;
            let (re, im) = ratio(&s[iry], &s[ix]);
            let (re_a, im_a) = ratio(&s[irx], &s[iy]);
            println!(
                "Ω={spin} {:?} ω={w:.4}: β/X = {re:.10e} {im:+.1e}i, closed form {want:.10e} / {want2:.10e}",
                m.whirl
            );
            assert!(
                (re - want).abs() < 1e-10 * want.abs(),
                "Ω={spin} {:?}: {re} vs {want}",
                m.whirl
            );
            assert!(
                (want2 - want).abs() < 1e-10 * want.abs(),
                "{want2} vs {want}"
            );
            assert!(
                im.abs() < 1e-10 * want.abs(),
                "Ω={spin}: imaginary part {im}"
            );
            assert!(
                (re_a + want).abs() < 1e-10 * want.abs() && im_a.abs() < 1e-10 * want.abs(),
                "Ω={spin} {:?}: α/Y = {re_a} {im_a}i vs {}",
                m.whirl,
                -want
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 12);
}
