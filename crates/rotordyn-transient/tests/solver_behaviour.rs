//! HHT-α damping of a stiff mode, divergence detection and diagnosis,
//! quadratic Newton convergence, Lyapunov exponent of a linear system.

mod common;

use common::*;
use rotordyn_fe::{FrictionLaw, NormalLaw};
use rotordyn_transient::{
    elements_from_faults, lyapunov_two_trajectory, simulate, Integrator, LyapunovSettings,
    NewtonSettings, Scheme, Start, TransientSettings,
};

/// Independent SDOF implementation of the HHT-α recurrence (m = 1, no
/// damping): a₁ from `a₁ + (1+α)ω²q₁ − αω²q₀ = 0` with the Newmark updates.
fn hht_sdof(w: f64, h: f64, alpha: f64, steps: usize, q: f64, v: f64) -> (f64, f64) {
    let (g, b) = (0.5 - alpha, 0.25 * (1.0 - alpha) * (1.0 - alpha));
    let (mut q, mut v, mut a) = (q, v, -w * w * q);
    for _ in 0..steps {
        let pred = q + h * v + h * h * (0.5 - b) * a;
        let a1 = (-(1.0 + alpha) * w * w * pred + alpha * w * w * q)
            / (1.0 + (1.0 + alpha) * w * w * b * h * h);
        let q1 = pred + b * h * h * a1;
        v += h * ((1.0 - g) * a + g * a1);
        q = q1;
        a = a1;
    }
    (q, v)
}

/// Two uncoupled modes: soft ω = 2π (T = 1 s) and stiff ω = 2000π, 20 steps
/// per soft period (stiff ωΔt = 314). Average acceleration keeps the stiff
/// mode's energy exactly (|λ| = 1, to 1e-9 after 200 steps of rounding);
/// HHT-α = −0.1 (spectral radius (1+α)/(1−α) = 0.818 at ωΔt → ∞) removes it
/// (< 1e-12 after 200 steps) while the soft mode keeps > 90 %. Both modes
/// must also equal an independent SDOF implementation of the recurrence to 1e-9.
#[test]
fn hht_damps_stiff_mode() {
    let (w1, w2) = (2.0 * std::f64::consts::PI, 2000.0 * std::f64::consts::PI);
    let sys = system(
        xy_dofs(1),
        mat(2, &[(0, 0, 1.0), (1, 1, 1.0)]),
        mat(2, &[]),
        mat(2, &[(0, 0, w1 * w1), (1, 1, w2 * w2)]),
        mat(2, &[]),
    );
    let start = Start::State {
        t0_s: 0.0,
        q: vec![1.0, 1e-3],
        v: vec![0.0, 0.0],
    };
    let energy = |q: &[f64], v: &[f64]| {
        (
            0.5 * (v[0] * v[0] + w1 * w1 * q[0] * q[0]),
            0.5 * (v[1] * v[1] + w2 * w2 * q[1] * q[1]),
        )
    };
    let (e1_0, e2_0) = energy(&[1.0, 1e-3], &[0.0, 0.0]);
    for (scheme, stiff_kept) in [
        (Scheme::default(), true),
        (Scheme::Hht { alpha: -0.1 }, false),
    ] {
        let settings = TransientSettings {
            scheme,
            period_s: Some(1.0),
            steps_per_period: 20,
            periods: 10,
            discard_periods: 0,
            ..Default::default()
        };
        let r = simulate(&sys, 0.0, &settings, &start).unwrap();
        let (e1, e2) = energy(&r.final_state.q, &r.final_state.v);
        println!(
            "{scheme:?}: soft energy ratio {:.6}, stiff energy ratio {:e}",
            e1 / e1_0,
            e2 / e2_0
        );
        assert!(e1 / e1_0 > 0.9);
        let alpha = scheme.coefficients().2;
        let (qs, vs) = hht_sdof(w1, 0.05, alpha, 200, 1.0, 0.0);
        assert!(
            (qs - r.final_state.q[0]).abs() < 1e-9 && (vs - r.final_state.v[0]).abs() < 1e-9 * w1
        );
        let (qs, vs) = hht_sdof(w2, 0.05, alpha, 200, 1e-3, 0.0);
        assert!(
            (qs - r.final_state.q[1]).abs() < 1e-12 && (vs - r.final_state.v[1]).abs() < 1e-12 * w2
        );
        if stiff_kept {
            assert!((e2 / e2_0 - 1.0).abs() < 1e-9);
        } else {
            assert!(e2 / e2_0 < 1e-12);
        }
    }
}

/// Negative damping (ζ = −0.02) Jeffcott: the response grows as e^{0.02 ωn t};
/// the run must stop with a diagnosis (runaway beyond the bound, named DOF,
/// time before the end) and keep the partial response.
#[test]
fn divergence_negative_damping_is_diagnosed() {
    let mut sys = jeffcott();
    sys.c = mat(
        2,
        &[
            (0, 0, -0.04 * (JK * JM).sqrt()),
            (1, 1, -0.04 * (JK * JM).sqrt()),
        ],
    );
    sys.unbalance.clear();
    let settings = TransientSettings {
        steps_per_period: 32,
        periods: 400,
        discard_periods: 0,
        divergence_bound: Some(1e-3),
        probes: vec![rotordyn_transient::Probe {
            dof: 0,
            quantity: rotordyn_transient::ProbeQuantity::Displacement,
        }],
        ..Default::default()
    };
    let r = simulate(
        &sys,
        300.0,
        &settings,
        &Start::State {
            t0_s: 0.0,
            q: vec![1e-6, 0.0],
            v: vec![0.0, 0.0],
        },
    )
    .unwrap();
    let d = r.diverged.clone().expect("divergence expected");
    println!("{d:?}");
    // growth 1e-6 → 1e-3 at rate ζωn = 6.32 1/s takes ln(1000)/6.32 = 1.09 s
    assert!(d.trigger.starts_with("runaway"));
    assert!((d.t_s - 1.09).abs() < 0.1, "t = {}", d.t_s);
    assert!(d.value.abs() > 1e-3 && d.dof.starts_with("node1."));
    assert!(d.cause.contains("linear instability"));
    assert_eq!(r.t.len(), r.probes[0].values.len());
    assert!(!r.t.is_empty() && *r.t.last().unwrap() <= d.t_s);
}

/// Dry whip: Jeffcott with a stiff rub (k_r = 1e8, clearance 1e-4, f = 0.3,
/// Eq. 8 fixed-sign friction) started in contact on a backward whirl. Eq. 8
/// friction keeps feeding the backward whirl: the solver must stop, name the
/// rub element, report a backward whirl with a positive growth rate, and
/// call it dry whip.
#[test]
fn divergence_dry_whip_is_diagnosed() {
    let mut sys = jeffcott();
    sys.c = mat(
        2,
        &[
            (0, 0, 0.02 * (JK * JM).sqrt()),
            (1, 1, 0.02 * (JK * JM).sqrt()),
        ],
    );
    sys.unbalance.clear();
    let c = 1e-4;
    sys.faults.push(rub(
        c,
        NormalLaw::Linear { k_r: 1e8 },
        0.3,
        FrictionLaw::Eq8,
    ));
    let r0 = 1.02 * c;
    let w = ((JK + 1e8 * 0.02) / JM).sqrt();
    let settings = TransientSettings {
        steps_per_period: 256,
        periods: 300,
        discard_periods: 0,
        ..Default::default()
    };
    let res = simulate(
        &sys,
        300.0,
        &settings,
        &Start::State {
            t0_s: 0.0,
            q: vec![r0, 0.0],
            v: vec![0.0, -w * r0],
        },
    );
    let r = res.unwrap();
    let d = r.diverged.clone().expect("dry whip should diverge");
    println!("{d:?}");
    assert_eq!(d.whirl[0].0, "rub@node1");
    assert_eq!(d.whirl[0].1, "backward");
    assert!(d.whirl[0].2 > 0.0);
    assert!(d.cause.contains("dry whip"), "{}", d.cause);
    assert!(r.summary.steps > 0 && !r.t.is_empty());
}

/// Newton converges quadratically on a smooth (Hertz) contact: starting deep
/// in contact, the scaled residuals of one step satisfy e_{k+1} ≤ C e_k²
/// (order estimate log e_{k+1} / log e_k ≥ 1.8 while above rounding 1e-13).
#[test]
fn newton_converges_quadratically() {
    let mut sys = jeffcott();
    sys.faults.push(rub(
        2e-4,
        NormalLaw::Hertz { a_m: 1.41e-8 },
        0.3,
        FrictionLaw::Eq8,
    ));
    let elements = elements_from_faults(&sys.faults, &sys.dofs).unwrap();
    let settings = TransientSettings {
        steps_per_period: 1024,
        event_location: false,
        newton: NewtonSettings {
            tol_residual: 1e-15,
            tol_increment: 1e-15,
            max_iterations: 30,
        },
        ..Default::default()
    };
    // penetration 1e-6 m growing at 0.05 m/s: the Hertz force changes by O(1) within the step
    let start = Start::State {
        t0_s: 0.0,
        q: vec![2e-4 + 1e-6, 0.0],
        v: vec![0.05, 0.0],
    };
    let mut it = Integrator::new(&sys, 300.0, &elements, &settings, &start).unwrap();
    it.step().unwrap();
    let res = it.last_newton_residuals();
    println!("Newton residuals {res:?}");
    let e: Vec<f64> = res.iter().map(|r| r / res[0]).collect();
    let mut checked = 0;
    for k in 1..e.len() - 1 {
        if e[k] < 0.5 && e[k + 1] > 1e-13 {
            let order = e[k + 1].ln() / e[k].ln();
            assert!(order >= 1.8, "order {order} at iteration {k}: {e:?}");
            checked += 1;
        }
    }
    assert!(checked >= 1, "too few iterations to see the rate: {e:?}");
}

/// The largest Lyapunov exponent of a damped linear system is the decay
/// rate of its slowest mode: Jeffcott, −ζωn = −15.811 1/s (isotropic, both
/// whirl modes decay at the same rate). Tolerance 2 %: Newmark's damping
/// error at 128 steps/rev is O((ωΔt)²) ≈ 1e-3; the once-per-period distance
/// samples oscillate with the phase of the free response, a bounded O(1)
/// error in Σ ln(d/d₀), i.e. ≈ 0.3/t_total = 0.04 1/s over 200 periods.
#[test]
fn lyapunov_of_linear_system_is_modal_decay_rate() {
    let sys = jeffcott();
    let omega = 0.5 * (JK / JM).sqrt();
    let settings = TransientSettings {
        steps_per_period: 128,
        periods: 10,
        discard_periods: 2,
        ..Default::default()
    };
    let l = lyapunov_two_trajectory(
        &sys,
        omega,
        &settings,
        &Start::Rest,
        &LyapunovSettings {
            periods: 200,
            ..Default::default()
        },
    )
    .unwrap();
    let expect = -JZETA * (JK / JM).sqrt();
    println!("Lyapunov {} vs {expect}", l.exponent_per_s);
    assert!(
        (l.exponent_per_s - expect).abs() < 0.02 * expect.abs(),
        "{l:?}"
    );
}

/// Full annular backward rub (paper preset at 6000 rpm): the regularised
/// friction near rolling (slope f·F_n/v_reg ≈ 1e6 N·s/m) makes plain Newton
/// overshoot; without backtracking nearly every step was cut (≈ 1 cut per
/// step measured). With the residual-decrease backtracking, the steps
/// converge without cuts.
#[test]
fn newton_backtracking_avoids_step_cuts_in_full_rub() {
    let model = rotordyn_model::presets::get("paper").expect("paper preset");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let omega = 6000.0 * std::f64::consts::PI / 30.0;
    let settings = TransientSettings {
        steps_per_period: 512,
        periods: 60,
        discard_periods: 59,
        record_elements: false,
        ..Default::default()
    };
    let r = simulate(&sys, omega, &settings, &Start::Rest).unwrap();
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    let contact = r
        .summary
        .state_time
        .iter()
        .find(|s| s.element.starts_with("rub"))
        .map(|s| s.time_s[1].1)
        .unwrap();
    println!(
        "6000 rpm: cuts {} in {} steps, contact {:.1} %, Newton mean {:.2}",
        r.summary.step_cuts,
        r.summary.steps,
        100.0 * contact / r.summary.duration_s,
        r.summary.newton_mean
    );
    // the case is the hard one: in rub contact most of the time
    assert!(contact > 0.5 * r.summary.duration_s);
    assert!(
        r.summary.step_cuts * 100 < r.summary.steps,
        "{} cuts in {} steps",
        r.summary.step_cuts,
        r.summary.steps
    );
}
