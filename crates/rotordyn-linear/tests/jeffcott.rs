//! VALIDATION.md L1 — Jeffcott rotor (closed form), plus its natural frequency,
//! critical speeds and static deflection.

mod common;
use common::*;
use rotordyn_linear::*;
use std::f64::consts::PI;

fn wn() -> f64 {
    (JK / JM).sqrt()
}

/// Closed form |x|/e = r²/√((1−r²)² + (2ζr)²), lag = atan2(2ζr, 1−r²).
fn closed(r: f64) -> (f64, f64) {
    let a = r * r / ((1.0 - r * r).powi(2) + (2.0 * JZETA * r).powi(2)).sqrt();
    let lag = (2.0 * JZETA * r).atan2(1.0 - r * r).to_degrees();
    (a, lag)
}

/// L1: amplitude and lag at r = 0.5, 0.9, 1, 1.1, 2 against the closed form to 1e-9
/// (frequency-domain tolerance of L1), and against VALIDATION.md's printed values to
/// their rounding (6 significant digits / 4 decimals of a degree); the orbit is circular.
#[test]
fn l1_amplitude_lag_orbit() {
    let sys = jeffcott(JZETA);
    let table = [
        (0.5, 0.332595, 3.8141),
        (0.9, 3.852777, 25.3462),
        (1.0, 10.000000, 90.0),
        (1.1, 5.104077, 152.3540),
        (2.0, 1.330380, 176.1859),
    ];
    let speeds: Vec<f64> = table.iter().map(|t| t.0 * wn()).collect();
    let res = unbalance_response(&sys, &speeds, &[1], Linearization::Closed).unwrap();
    let node = &res.nodes[0];
    for (k, &(r, a_tab, lag_tab)) in table.iter().enumerate() {
        let (a, lag) = closed(r);
        let ax = node.amplitude_x_m[k] / JE;
        let ay = node.amplitude_y_m[k] / JE;
        assert!(rel(ax, a) < 1e-9, "r={r}: |x|/e {ax} vs {a}");
        assert!(rel(ay, a) < 1e-9, "r={r}: |y|/e {ay} vs {a}");
        assert!(
            (node.phase_lag_x_deg[k] - lag).abs() < 1e-9 * 180.0,
            "r={r} lag x"
        );
        assert!(
            (node.phase_lag_y_deg[k] - lag).abs() < 1e-9 * 180.0,
            "r={r} lag y"
        );
        assert!(
            (ax - a_tab).abs() <= 0.6e-6 * a_tab.max(1.0),
            "r={r}: table {a_tab}"
        );
        assert!(
            (node.phase_lag_x_deg[k] - lag_tab).abs() <= 0.6e-4,
            "r={r}: table lag"
        );
        // Circular forward orbit: minor = major = |x|.
        assert!(rel(node.major_m[k], node.amplitude_x_m[k]) < 1e-12);
        assert!(rel(node.minor_m[k], node.major_m[k]) < 1e-12);
        assert_eq!(node.whirl[k], Whirl::Forward);
    }
}

/// L1: peak at r = 1/√(1−2ζ²) = 1.002509, |x|/e = 10.012523 (closed form
/// 1/(2ζ√(1−ζ²))). Golden-section search on the computed response; the maximum is
/// flat, so its location is good to ~√ε ≈ 1e-8 relative, the value to 1e-12.
#[test]
fn l1_peak() {
    let sys = jeffcott(JZETA);
    let amp = |r: f64| {
        let q = harmonic_response(&sys, r * wn(), Linearization::Closed).unwrap();
        q[0].norm() / JE
    };
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (0.95, 1.05);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (amp(c), amp(d));
    while b - a > 1e-10 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = amp(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = amp(d);
        }
    }
    let r_peak = 0.5 * (a + b);
    let r_exact = 1.0 / (1.0 - 2.0 * JZETA * JZETA).sqrt();
    let a_exact = 1.0 / (2.0 * JZETA * (1.0 - JZETA * JZETA).sqrt());
    assert!(rel(r_peak, r_exact) < 1e-7, "peak r {r_peak} vs {r_exact}");
    assert!(rel(amp(r_peak), a_exact) < 1e-12, "peak value");
    assert!((r_exact - 1.002509).abs() < 5e-7 && (a_exact - 10.012523).abs() < 5e-6);
}

/// Natural frequency: λ = −ζωn ± iωn√(1−ζ²), a repeated pair split into one forward
/// and one backward circular mode (closed form, to 1e-12).
#[test]
fn jeffcott_modal() {
    let sys = jeffcott(JZETA);
    let res = modal(&sys, 0.0, Linearization::Closed).unwrap();
    assert_eq!(res.modes.len(), 2);
    let wd = wn() * (1.0 - JZETA * JZETA).sqrt();
    let mut whirls = Vec::new();
    for m in &res.modes {
        assert!(rel(m.wd_hz, wd / (2.0 * PI)) < 1e-12);
        assert!(rel(m.wn_hz, wn() / (2.0 * PI)) < 1e-12);
        assert!(rel(m.damping_ratio, JZETA) < 1e-10);
        assert!(rel(m.log_dec, 2.0 * PI * JZETA / (1.0 - JZETA * JZETA).sqrt()) < 1e-10);
        assert!(m.degenerate);
        whirls.push((m.whirl, m.forward_share));
    }
    assert_eq!(whirls[0].0, Whirl::Backward);
    assert_eq!(whirls[1].0, Whirl::Forward);
    assert!(whirls[0].1 < 1e-12 && whirls[1].1 > 1.0 - 1e-12);
    assert!(res.max_real_part < 0.0);
    assert_eq!(res.linearization, Linearization::Closed);
}

/// Critical speeds (no gyroscopics: ω_d does not depend on Ω, so the forward and
/// backward critical speeds coincide): damped Ω = ωn√(1−ζ²), undamped Ω = ωn,
/// closed form to the root-finder's 1e-10 relative; 2X at half of these.
#[test]
fn jeffcott_critical_speeds() {
    let sys = jeffcott(JZETA);
    let wd = wn() * (1.0 - JZETA * JZETA).sqrt();
    let res = critical_speeds(&sys, (0.0, 2.0 * wn()), Linearization::Closed, 1).unwrap();
    assert_eq!(res.damped.len(), 2, "{:?}", res.damped);
    assert_eq!(res.undamped.len(), 2, "{:?}", res.undamped);
    let mut w = Vec::new();
    for c in &res.damped {
        assert!(rel(c.speed_rad_s, wd) < 2e-10, "{} vs {wd}", c.speed_rad_s);
        assert!(rel(c.speed_rpm, wd * 30.0 / PI) < 2e-10);
        w.push(c.whirl);
    }
    w.sort_by_key(|w| format!("{w:?}"));
    assert_eq!(w, vec![Whirl::Backward, Whirl::Forward]);
    for c in &res.undamped {
        assert!(
            rel(c.speed_rad_s, wn()) < 2e-10,
            "{} vs {}",
            c.speed_rad_s,
            wn()
        );
        assert!(c.damping_ratio.abs() < 1e-12);
    }
    // 2X: the excitation 2Ω meets ω_n at Ω = ω_n/2 (undamped) and ω_d at
    // Ω = ω_d/2 (damped), once per whirl direction: two of each in (0, 2ω_n).
    let res2 = critical_speeds(&sys, (0.0, 2.0 * wn()), Linearization::Closed, 2).unwrap();
    assert_eq!(res2.undamped.len(), 2, "{:?}", res2.undamped);
    assert_eq!(res2.damped.len(), 2, "{:?}", res2.damped);
    for c in &res2.damped {
        assert!(
            rel(c.speed_rad_s, 0.5 * wd) < 2e-10,
            "{} vs {}",
            c.speed_rad_s,
            0.5 * wd
        );
    }
    for c in &res2.undamped {
        assert!(rel(c.speed_rad_s, 0.5 * wn()) < 2e-10);
        assert!(rel(c.frequency_hz, wn() / (2.0 * PI)) < 1e-9);
    }
}

/// Static deflection under a 98.1 N load in −y: u = F/k, and the spring carries
/// the whole load (equilibrium, exact up to rounding).
#[test]
fn jeffcott_static() {
    let sys = jeffcott(JZETA);
    let f = [0.0, -JM * 9.81];
    let res = static_deflection_under(&sys, Linearization::Closed, &f).unwrap();
    assert!(rel(res.deflection[1], -JM * 9.81 / JK) < 1e-14);
    assert_eq!(res.deflection[0], 0.0);
    assert_eq!(res.reactions.len(), 1);
    assert!(rel(res.reactions[0].fy_n, -JM * 9.81) < 1e-14);
    assert!(res.reactions[0].to_ground);
    assert_eq!(res.dof_names, vec!["node1.x", "node1.y"]);
}
