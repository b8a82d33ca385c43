//! Event location inside a step.
//!
//! Over a step of length `L` from `(q₀, v₀)` to the converged `(q₁, v₁)` the
//! state is interpolated by the cubic Hermite polynomial, θ ∈ [0, 1]:
//!
//! ```text
//! q(θ) = h₀₀ q₀ + h₁₀ L v₀ + h₀₁ q₁ + h₁₁ L v₁
//! h₀₀ = 2θ³ − 3θ² + 1, h₁₀ = θ³ − 2θ² + θ, h₀₁ = −2θ³ + 3θ², h₁₁ = θ³ − θ²
//! ```
//!
//! and `v(θ) = dq/dt`. A switching function whose sign differs at θ = 0 and
//! θ = 1 has its zero located by the Illinois variant of regula falsi on the
//! interpolant (superlinear, always bracketed).

/// Hermite interpolation of one DOF: returns (q(θ), v(θ)).
#[inline]
pub(crate) fn hermite(theta: f64, len: f64, q0: f64, v0: f64, q1: f64, v1: f64) -> (f64, f64) {
    let t = theta;
    let t2 = t * t;
    let t3 = t2 * t;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let d00 = 6.0 * t2 - 6.0 * t;
    let d10 = 3.0 * t2 - 4.0 * t + 1.0;
    let d01 = -6.0 * t2 + 6.0 * t;
    let d11 = 3.0 * t2 - 2.0 * t;
    let q = h00 * q0 + h10 * len * v0 + h01 * q1 + h11 * len * v1;
    let v = (d00 * q0 + d01 * q1) / len + d10 * v0 + d11 * v1;
    (q, v)
}

/// Zero of `g` on [0, 1] given `g(0) = g0`, `g(1) = g1` of opposite signs
/// (Illinois regula falsi, to |Δθ| < 1e-14 or 60 iterations).
pub(crate) fn illinois(mut g: impl FnMut(f64) -> f64, g0: f64, g1: f64) -> f64 {
    let (mut a, mut fa, mut b, mut fb) = (0.0_f64, g0, 1.0_f64, g1);
    let mut c = b;
    for _ in 0..60 {
        let denom = fb - fa;
        c = if denom != 0.0 {
            (a * fb - b * fa) / denom
        } else {
            0.5 * (a + b)
        };
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let fc = g(c);
        if fc == 0.0 {
            return c;
        }
        if fc * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5;
        }
        b = c;
        fb = fc;
        if (b - a).abs() < 1e-14 {
            break;
        }
    }
    c
}

/// Grazing inside a step: the smallest θ ∈ (0, 1) at which the cubic
/// Hermite S(θ) through the end values `s0`, `s1` (of one sign) and end
/// slopes `m0`, `m1` (dS/dθ = ṡ·L) has an extremum of the other sign, i.e.
/// a switching function that dips through zero and back within the step.
/// `None` when S keeps its sign (or a slope is not finite).
///
/// S′(θ) = aθ² + bθ + c with a = 6(s0 − s1) + 3(m0 + m1),
/// b = 6(s1 − s0) − 4m0 − 2m1, c = m0; its roots in (0, 1) are S's
/// interior extrema.
pub(crate) fn graze_extremum(s0: f64, s1: f64, m0: f64, m1: f64) -> Option<f64> {
    if s0 * s1 <= 0.0 || s0.is_nan() || s1.is_nan() || !m0.is_finite() || !m1.is_finite() {
        return None;
    }
    // quick rejection: S(θ) = chord + θ(1−θ)[(1−θ)(m0 − Δ) − θ(m1 − Δ)]
    // with Δ = s1 − s0 stays on s0's side when min(|s0|, |s1|) exceeds
    // ¼·max(0, (Δ − m0)σ, (m1 − Δ)σ), σ = sign(s0)
    let sg = s0.signum();
    let d = s1 - s0;
    let reach = 0.25 * ((d - m0) * sg).max((m1 - d) * sg).max(0.0);
    if (s0 * sg).min(s1 * sg) > reach {
        return None;
    }
    let a = 6.0 * (s0 - s1) + 3.0 * (m0 + m1);
    let b = 6.0 * (s1 - s0) - 4.0 * m0 - 2.0 * m1;
    let c = m0;
    let mut roots = [f64::NAN; 2];
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return None;
    }
    if a.abs() <= 1e-12 * scale {
        if b != 0.0 {
            roots[0] = -c / b;
        }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        // the stable pair of quadratic roots
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        roots = [q / a, if q != 0.0 { c / q } else { f64::NAN }];
        if roots[1] < roots[0] {
            roots.swap(0, 1);
        }
    }
    roots.into_iter().find(|&t| {
        t > 0.0 && t < 1.0 && {
            let (s, _) = hermite(t, 1.0, s0, m0, s1, m1);
            s * s0 < 0.0
        }
    })
}

/// The crossing fraction θ of `g` (a switching function along a step's
/// dense path, end values `s0`, `s1`) over the step: the Illinois zero for
/// a sign change, else, given the end slopes `slopes`, the crossing of a
/// grazing dip ([`graze_crossing`]); `None` when neither.
pub(crate) fn switching_crossing(
    mut g: impl FnMut(f64) -> f64,
    (s0, s1): (f64, f64),
    slopes: Option<(f64, f64)>,
    start_tol: f64,
) -> Option<f64> {
    if s0 * s1 < 0.0 {
        Some(illinois(g, s0, s1))
    } else {
        graze_crossing(&mut g, (s0, s1), slopes?, start_tol)
    }
}

/// The crossing fraction of a grazing dip of `g` (the switching function
/// along a step's dense path, θ ∈ [0, 1], with end values `s0`, `s1` of
/// one sign and end slopes `m0`, `m1`, see [`graze_extremum`]): the first
/// crossing, between the start and the dip, or the return crossing, between
/// the dip and the end, when the first lies within `start_tol` of the start
/// (the crossing an event just handled). `None` when the true `g` does not
/// cross at the cubic's dip.
pub(crate) fn graze_crossing(
    mut g: impl FnMut(f64) -> f64,
    (s0, s1): (f64, f64),
    (m0, m1): (f64, f64),
    start_tol: f64,
) -> Option<f64> {
    let te = graze_extremum(s0, s1, m0, m1)?;
    let se = g(te);
    if se * s0 >= 0.0 || se.is_nan() {
        return None;
    }
    let first = te * illinois(|u| g(u * te), s0, se);
    Some(if first > start_tol {
        first
    } else {
        te + (1.0 - te) * illinois(|u| g(te + u * (1.0 - te)), se, s1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grazing extremum of cubics against a dense scan: found exactly
    /// when the cubic changes sign inside, at its first interior minimum
    /// below zero (or maximum above).
    #[test]
    fn graze_extremum_finds_every_interior_sign_change() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut found = 0;
        for _ in 0..20_000 {
            let (s0, s1) = (rnd().abs() + 1e-3, rnd().abs() + 1e-3);
            let (m0, m1) = (4.0 * rnd(), 4.0 * rnd());
            let scan = (1..4000)
                .map(|i| i as f64 / 4000.0)
                .find(|&t| hermite(t, 1.0, s0, m0, s1, m1).0 < 0.0);
            let got = graze_extremum(s0, s1, m0, m1);
            match (scan, got) {
                (None, None) => {}
                (Some(ts), Some(tg)) => {
                    found += 1;
                    assert!(tg > ts - 1e-3, "extremum {tg} before the crossing {ts}");
                    let (s, v) = hermite(tg, 1.0, s0, m0, s1, m1);
                    assert!(s < 0.0 && v.abs() < 1e-9, "{s} {v}");
                }
                // a dip thinner than the scan's spacing
                (None, Some(tg)) => {
                    assert!(hermite(tg, 1.0, s0, m0, s1, m1).0 > -1e-6);
                }
                (Some(ts), None) => panic!("missed the dip at {ts}: {s0} {s1} {m0} {m1}"),
            }
        }
        assert!(found > 1000, "{found} dips in the sample");
    }

    /// The Hermite interpolant reproduces a cubic exactly (its defining
    /// property): q = 1 + 2t − t² + 0.5t³ on [0, 0.3]; tolerance 1e-14 (rounding).
    #[test]
    fn hermite_exact_for_cubics() {
        let f = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t * t * t;
        let df = |t: f64| 2.0 - 2.0 * t + 1.5 * t * t;
        let len = 0.3;
        for k in 0..=10 {
            let th = k as f64 / 10.0;
            let (q, v) = hermite(th, len, f(0.0), df(0.0), f(len), df(len));
            assert!((q - f(th * len)).abs() < 1e-14);
            assert!((v - df(th * len)).abs() < 1e-13);
        }
    }

    /// Illinois finds the root of cos(θ) − θ (0.7390851332151607) to 1e-13.
    #[test]
    fn illinois_root() {
        let g = |t: f64| t.cos() - t;
        let r = illinois(g, g(0.0), g(1.0));
        assert!((r - 0.739_085_133_215_160_7).abs() < 1e-13);
    }
}
