//! The forced Duffing oscillator m ẍ + c ẋ + k x + k₃ x³ = F cos Ωt,
//! continued in Ω by pseudo-arclength over the hardening resonance, against
//! the first-harmonic (harmonic-balance) closed form of its two cyclic
//! folds.
//!
//! Harmonic balance with x ≈ a cos(Ωt − φ), A = a², ω₀² = k/m, κ = k₃/m,
//! c' = c/m, f = F/m gives the frequency-response equation
//! G(A, u) = [(ω₀² − u + ¾κA)² + c'²u] A − f² = 0 (u = Ω²), a cubic in A:
//! (9/16)κ²A³ + (3/2)κ d A² + (d² + c'²u) A − f² = 0 with d = ω₀² − u. The
//! folds are where two of its roots merge: its discriminant vanishes
//! (located here by bisection in u).
//!
//! Tolerance (the harmonic-balance truncation, plus the grid): the one-term
//! balance misses the third harmonic; for the free oscillation its
//! frequency is off by (3/256)(κa²/ω₀²)² relative to the two-term
//! (Lindstedt second-order) value, and the trapezoidal grid adds
//! (ΩΔt)²/12 of phase: the fold frequencies must agree within twice their
//! sum. The fold amplitude is compared through max|x| = a + a₃ with the
//! third harmonic a₃ ≈ κa³/(32Ω²) (the HB correction), within 3× the
//! frequency tolerance of the amplitude plus a₃ itself.

use rotordyn_transient::{
    continue_branch, BifurcationKind, ContinuationSettings, ForcedProblem, NonlinearElement,
    OutputSpec, ShootingError, ShootingSettings, TransientSettings,
};

mod common;
use common::{mat, system, y_dof};

const M: f64 = 1.0;
const K: f64 = 1.0;
const ZETA: f64 = 0.02;
const K3: f64 = 0.4;
const F: f64 = 0.03;

/// Test-only element: cubic spring −k₃x³ plus the harmonic force F cos Ωt.
#[derive(Debug)]
struct Duffing {
    dofs: [usize; 1],
}

impl NonlinearElement for Duffing {
    fn name(&self) -> &str {
        "duffing"
    }
    fn dofs(&self) -> &[usize] {
        &self.dofs
    }
    fn evaluate(
        &self,
        t: f64,
        omega: f64,
        q: &[f64],
        _v: &[f64],
        force: &mut [f64],
        dfdq: &mut [f64],
        dfdv: &mut [f64],
    ) {
        force[0] = -K3 * q[0].powi(3) + F * (omega * t).cos();
        dfdq[0] = -3.0 * K3 * q[0] * q[0];
        dfdv[0] = 0.0;
    }
    fn n_switching(&self) -> usize {
        0
    }
    fn switching(&self, _: f64, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn state_code(&self, _: &[f64], _: &[f64]) -> usize {
        0
    }
    fn state_labels(&self) -> &'static [&'static str] {
        &["on"]
    }
    fn output_specs(&self) -> &'static [OutputSpec] {
        &[]
    }
    fn outputs(&self, _: f64, _: f64, _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn length_scale(&self) -> f64 {
        1.0
    }
}

fn family(omega: f64) -> Result<ForcedProblem, ShootingError> {
    let c = 2.0 * ZETA * (K * M).sqrt();
    let sys = system(
        y_dof(),
        mat(1, &[(0, 0, M)]),
        mat(1, &[(0, 0, c)]),
        mat(1, &[(0, 0, K)]),
        mat(1, &[]),
    );
    Ok(ForcedProblem {
        sys,
        omega,
        elements: vec![Box::new(Duffing { dofs: [0] })],
    })
}

/// The cubic's discriminant at u = Ω².
fn discriminant(u: f64) -> f64 {
    let (w2, kap, cp, f) = (K / M, K3 / M, 2.0 * ZETA * (K / M).sqrt(), F / M);
    let d = w2 - u;
    let a = 9.0 / 16.0 * kap * kap;
    let b = 1.5 * kap * d;
    let c = d * d + cp * cp * u;
    let e = -f * f;
    18.0 * a * b * c * e - 4.0 * b.powi(3) * e + b * b * c * c
        - 4.0 * a * c.powi(3)
        - 27.0 * a * a * e * e
}

fn bisect(mut lo: f64, mut hi: f64) -> f64 {
    let flo = discriminant(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if discriminant(mid) * flo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The double root A of the cubic at a fold u (the root of G_A = 0 with
/// G = 0: D² + 1.5κAD + c'²u = 0 and G = 0, solved by scanning A).
fn fold_amplitude(u: f64) -> f64 {
    let (w2, kap, cp, f) = (K / M, K3 / M, 2.0 * ZETA * (K / M).sqrt(), F / M);
    // G(A) has a double root: minimise |G| over a fine A grid, then refine
    let g = |a2: f64| {
        let dd = w2 - u + 0.75 * kap * a2;
        (dd * dd + cp * cp * u) * a2 - f * f
    };
    let gp = |a2: f64| {
        let dd = w2 - u + 0.75 * kap * a2;
        dd * dd + cp * cp * u + 1.5 * kap * a2 * dd
    };
    // the double root is a root of G' where G ≈ 0
    let mut best = (f64::INFINITY, 0.0);
    let n = 200_000;
    for i in 1..n {
        let a2 = 4.0 * i as f64 / n as f64;
        if g(a2).abs() < best.0 {
            best = (g(a2).abs(), a2);
        }
    }
    // Newton on G' from the grid minimum
    let mut a2 = best.1;
    for _ in 0..50 {
        let h = 1e-7;
        let d = (gp(a2 + h) - gp(a2 - h)) / (2.0 * h);
        a2 -= gp(a2) / d;
    }
    a2.sqrt()
}

#[test]
fn duffing_folds_match_harmonic_balance() {
    // the two folds: where the three-root band [u1, u2] begins and ends
    let us: Vec<f64> = (0..4000).map(|i| 0.8 + 1.2 * i as f64 / 4000.0).collect();
    let mut folds = Vec::new();
    for w in us.windows(2) {
        if discriminant(w[0]) * discriminant(w[1]) < 0.0 {
            folds.push(bisect(w[0], w[1]));
        }
    }
    assert_eq!(folds.len(), 2, "harmonic balance folds {folds:?}");
    let hb: Vec<(f64, f64)> = folds
        .iter()
        .map(|&u| (u.sqrt(), fold_amplitude(u)))
        .collect();
    println!("harmonic-balance folds (Ω, a): {hb:?}");

    let steps = 128;
    let settings = ContinuationSettings {
        shooting: ShootingSettings {
            transient: TransientSettings {
                steps_per_period: steps,
                event_location: false,
                ..Default::default()
            },
            tolerance: 1e-10,
            ..Default::default()
        },
        p_start: 0.8,
        p_end: 1.6,
        ds_initial: 0.02,
        ds_max: 0.5,
        max_points: 300,
        locate_tolerance: 1e-7,
        ..Default::default()
    };
    let branches = continue_branch(&family, None, &settings).expect("branch");
    let main = &branches[0];
    println!(
        "points {}, stop: {}, map evaluations {}",
        main.points.len(),
        main.stop,
        main.map_evaluations
    );
    let found: Vec<_> = main
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Fold)
        .collect();
    for b in &found {
        let (lo, hi) = b.point.q_range[0];
        println!(
            "fold at Ω = {:.8}, max|x| = {:.6}, μ = {:?}, bracket {:e}",
            b.p,
            hi.max(-lo),
            b.multiplier,
            b.p_bracket
        );
    }
    assert_eq!(found.len(), 2, "folds found: {found:?}");
    // the continuation meets the upper (jump-down) fold first, at the larger Ω
    let mut num: Vec<(f64, f64)> = found
        .iter()
        .map(|b| (b.p, b.point.q_range[0].1.max(-b.point.q_range[0].0)))
        .collect();
    num.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (&(om_n, amp_n), &(om_h, a_h)) in num.iter().zip(&hb) {
        let kap = K3 / M;
        let eps = kap * a_h * a_h / (K / M);
        let grid = (2.0 * std::f64::consts::PI / steps as f64).powi(2) / 12.0;
        let tol_f = 2.0 * (3.0 / 256.0 * eps * eps + grid);
        let a3 = kap * a_h.powi(3) / (32.0 * om_h * om_h);
        let tol_a = 3.0 * tol_f * a_h + a3;
        println!(
            "Ω: {om_n:.6} vs HB {om_h:.6} (rel {:.2e}, tol {tol_f:.2e}); amplitude {amp_n:.6} vs HB {a_h:.6} (diff {:.2e}, tol {tol_a:.2e})",
            (om_n - om_h).abs() / om_h,
            (amp_n - a_h).abs()
        );
        assert!(
            (om_n - om_h).abs() <= tol_f * om_h,
            "fold Ω {om_n} vs {om_h}"
        );
        assert!(
            (amp_n - a_h).abs() <= tol_a,
            "fold amplitude {amp_n} vs {a_h}"
        );
    }
    // between the folds the middle branch is unstable (a multiplier > 1)
    let unstable = main.points.iter().filter(|p| !p.floquet.stable).count();
    assert!(unstable > 0, "the middle branch has unstable points");
}
