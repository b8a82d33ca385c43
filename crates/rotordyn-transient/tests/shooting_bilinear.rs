//! The bilinear oscillator of VALIDATION.md T2(a) (m = 1.1 kg, k₁ = 8e5 N/m
//! for y ≥ 0, k₂ = 1e9 N/m for y < 0: the library's looseness element),
//! damped (ζ = 0.02 of the soft side) and forced by F cos Ωt (a test-only
//! element). The law is homogeneous (no gap, no gravity): the dynamics do
//! not depend on F, and the resonance sits at the bilinear frequency
//! ω_b = 2ω₁ω₂/(ω₁ + ω₂) = 1658 rad/s. Above it the period-1 orbit loses
//! stability by a period doubling (a multiplier through −1).
//!
//! Event location splits the steps at y = 0 (second order, VALIDATION.md
//! T2); the exact step tangents do not cover split steps, so the monodromy
//! is by central differences of the map here (`Jacobian::FiniteDifference`).
//! A first test shows why: without event location the propagated tangent
//! equals central differences of the map to their truncation error; with
//! event location it does not (and shooting refuses the combination).

use rotordyn_fe::LoosenessForm;
use rotordyn_transient::{
    continue_branch, elements_from_faults, shoot, BifurcationKind, ContinuationSettings,
    ForcedProblem, Jacobian, NonlinearElement, OutputSpec, PeriodMap, ShootingError,
    ShootingSettings, TransientSettings,
};

mod common;
use common::looseness_oscillator;

const MASS: f64 = 1.1;
const K1: f64 = 8e5;
const K2: f64 = 1e9;
const ZETA: f64 = 0.02;
const FORCE: f64 = 1.0;
/// The upper switching surface of the three-piece law, far above the motion
/// (|y| ~ F/k₁ ~ 1e-6 m): the law is bilinear.
const GAP: f64 = 1.0;

/// Test-only element: the harmonic force F cos Ωt on one DOF (no state).
#[derive(Debug)]
struct Harmonic {
    dofs: [usize; 1],
}

impl NonlinearElement for Harmonic {
    fn name(&self) -> &str {
        "harmonic"
    }
    fn dofs(&self) -> &[usize] {
        &self.dofs
    }
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &self,
        t: f64,
        omega: f64,
        _q: &[f64],
        _v: &[f64],
        force: &mut [f64],
        dfdq: &mut [f64],
        dfdv: &mut [f64],
    ) {
        force[0] = FORCE * (omega * t).cos();
        dfdq[0] = 0.0;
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
        0.0
    }
}

fn problem(omega: f64) -> Result<ForcedProblem, ShootingError> {
    let mut sys = looseness_oscillator(MASS, LoosenessForm::Continuous, GAP, K1, K2, K1);
    sys.c[(0, 0)] = 2.0 * ZETA * (K1 * MASS).sqrt();
    let mut elements = elements_from_faults(&sys.faults, &sys.dofs)?;
    elements.push(Box::new(Harmonic { dofs: [0] }));
    Ok(ForcedProblem {
        sys,
        omega,
        elements,
    })
}

fn shooting(steps: usize, events: bool) -> ShootingSettings {
    ShootingSettings {
        transient: TransientSettings {
            steps_per_period: steps,
            event_location: events,
            event_tolerance: 1e-9,
            ..Default::default()
        },
        tolerance: 1e-8,
        jacobian: Jacobian::FiniteDifference,
        ..Default::default()
    }
}

/// Exact (propagated) monodromy against central differences of the same
/// map without event location: the step map is the plain trapezoidal one,
/// piecewise smooth, and the two agree to the central differences'
/// truncation O(ε²): the difference falls ≥ 30× from ε = 1e-2 to 1e-3 of
/// the state scale (100× for a pure ε² error) and is below 1e-7 of ‖Φ‖.
/// (Smaller ε meet the noise floor δ/ε of the step solves' Newton
/// tolerance, δ ≈ 1e-11 relative: 1.3e-7 at ε = 1e-4.) With event location the propagated tangent would miss the
/// split steps: shooting refuses it.
#[test]
fn exact_monodromy_matches_finite_differences_without_event_location() {
    let pr = problem(1500.0).expect("problem");
    let s = shooting(256, false);
    let map = PeriodMap::new(&pr.sys, pr.omega, &pr.elements, &s.transient, 1, 0.0).expect("map");
    let z = [1e-6, 0.0];
    let phi = map.eval(&z, true).expect("eval").monodromy.expect("Φ");
    let scale = (0..2)
        .flat_map(|i| (0..2).map(move |j| (i, j)))
        .fold(0.0_f64, |a, (i, j)| a.max(phi[(i, j)].abs()));
    let err = |eps: f64| {
        let fd = map.fd_monodromy(&z, &[1e-6, 1e-3], eps).expect("fd");
        (0..2)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .fold(0.0_f64, |a, (i, j)| a.max((phi[(i, j)] - fd[(i, j)]).abs()))
            / scale
    };
    let (e2, e3) = (err(1e-2), err(1e-3));
    println!("‖Φ − Φ_fd‖/‖Φ‖: ε = 1e-2: {e2:.2e}, ε = 1e-3: {e3:.2e}");
    // second order: ×100 per decade of ε (allow the noise floor: ×30)
    assert!(e3 < e2 / 30.0 && e3 < 1e-7, "{e2:e}, {e3:e}");
    let mut with_events = shooting(256, true);
    with_events.jacobian = Jacobian::Exact;
    let err = shoot(&pr.sys, pr.omega, &pr.elements, &z, &with_events).unwrap_err();
    assert!(matches!(err, ShootingError::Unsupported(_)), "{err}");
}

fn settings(steps: usize) -> ContinuationSettings {
    ContinuationSettings {
        shooting: shooting(steps, true),
        p_start: 1500.0,
        p_end: 3000.0,
        ds_initial: 0.02,
        ds_max: 0.1,
        max_points: 300,
        max_corrector_iterations: 12,
        locate_tolerance: 1e-8,
        switch_at_period_doubling: false,
        ..Default::default()
    }
}

/// The period doubling, located at N = 256 and 512 steps per period.
///
/// Tolerance of the Δt-halving move: the grid error of the orbit is that of
/// the stiff contact piece, whose duration π/ω₂ the trapezoidal rule gets
/// wrong by (ω₂Δt)²/12 relative; it lasts (π/ω₂)/T of the period, so the
/// period-1 orbit, and with it the bifurcation parameter, moves by about
/// (ω₂Δt)²/12 · (π/ω₂)/T relative from Δt to 0: the halving moves it by ¾
/// of that; allowed: twice the full amount. The location itself is to
/// 1e-8 of the range (bracket checked).
///
/// Independent check by plain integration (the same integrator, 400
/// periods from the period-1 orbit perturbed by 1e-3): 1 % below the
/// located value the motion returns to period 1 (‖P(z) − z‖ < 1e-6 of the
/// amplitude), 1 % above it does not (> 1e-2) and is period 2 instead
/// (‖P²(z) − z‖ < 1e-6 of the amplitude).
#[test]
fn period_doubling_located_and_stable_under_dt_halving() {
    let mut located = Vec::new();
    for steps in [256, 512] {
        let b = continue_branch(&problem, None, &settings(steps)).expect("branch");
        let pds: Vec<_> = b[0]
            .bifurcations
            .iter()
            .filter(|x| x.kind == BifurcationKind::PeriodDoubling)
            .collect();
        println!(
            "N = {steps}: {} points, {} map evaluations, period doublings at {:?}",
            b[0].points.len(),
            b[0].map_evaluations,
            pds.iter()
                .map(|x| (x.p, x.multiplier.re, x.p_bracket))
                .collect::<Vec<_>>()
        );
        assert_eq!(pds.len(), 1, "one period doubling on [1500, 3000] rad/s");
        let pd = pds[0];
        assert!((pd.multiplier.re + 1.0).abs() < 1e-3, "{:?}", pd.multiplier);
        assert!(
            pd.p_bracket <= 1e-8 * 1500.0 * 10.0,
            "bracket {}",
            pd.p_bracket
        );
        located.push((pd.p, pd.point.z.clone()));
    }
    let (p1, p2) = (located[0].0, located[1].0);
    let omega2 = (K2 / MASS).sqrt();
    let h = 2.0 * std::f64::consts::PI / p1 / 256.0;
    let period = 2.0 * std::f64::consts::PI / p1;
    let tol = 2.0 * (omega2 * h).powi(2) / 12.0 * (std::f64::consts::PI / omega2) / period;
    let moved = (p2 - p1).abs() / p1;
    println!("PD at {p1:.4} (N = 256), {p2:.4} (N = 512): moved {moved:.2e} relative, tolerance {tol:.2e}");
    assert!(moved < tol, "moved {moved:e} > {tol:e}");

    // plain integration on either side of the located point (N = 512)
    let s = shooting(512, true);
    for (factor, period_one) in [(0.99, true), (1.01, false)] {
        let pr = problem(p2 * factor).expect("problem");
        let map =
            PeriodMap::new(&pr.sys, pr.omega, &pr.elements, &s.transient, 1, 0.0).expect("map");
        let mut z: Vec<f64> = located[1].1.iter().map(|x| x * 1.001).collect();
        let amp = z[0].abs().max(1e-12);
        for _ in 0..400 {
            z = map.eval(&z, false).expect("period").z_end;
        }
        let next = map.eval(&z, false).expect("period").z_end;
        let next2 = map.eval(&next, false).expect("period").z_end;
        let d1 = (next[0] - z[0]).abs() / amp;
        let d2 = (next2[0] - z[0]).abs() / amp;
        println!(
            "Ω = {:.2}: |P(z) − z|/a = {d1:.2e}, |P²(z) − z|/a = {d2:.2e}",
            p2 * factor
        );
        if period_one {
            assert!(d1 < 1e-6, "below the PD the motion is period 1: {d1:e}");
        } else {
            assert!(d1 > 1e-2, "above the PD the period-1 orbit is lost: {d1:e}");
            // a supercritical doubling: the motion settles on period 2
            assert!(d2 < 1e-6, "above the PD the motion is period 2: {d2:e}");
        }
    }
}
