//! Gyroscopic cases with closed forms: an overhung disk on a massless cantilever.
//!
//! In z = x + iy, φ = β − iα with z, φ ∝ e^{iωt} the undamped whirl equation is
//! (k11 − mω²)(k22 − Id ω² + Ip Ω ω) = k12² (derived from the element equations in
//! `common::overhung`; ω > 0 forward, ω < 0 backward). Synchronous critical speeds
//! (ω = ±Ω): (k11 − mΩ²)(k22 − (Id ∓ Ip)Ω²) = k12², a quadratic in Ω².

mod common;
use common::*;
use rotordyn_linear::*;
use std::f64::consts::PI;

/// Positive roots s = Ω² of a s² + b s + c = 0.
fn pos_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let d = (b * b - 4.0 * a * c).sqrt();
    let mut r: Vec<f64> = [(-b + d) / (2.0 * a), (-b - d) / (2.0 * a)]
        .into_iter()
        .filter(|s| *s > 0.0)
        .map(f64::sqrt)
        .collect();
    r.sort_by(f64::total_cmp);
    r
}

fn closed_critical(p: Overhung, sign: f64) -> Vec<f64> {
    // (k11 − m s)(k22 − I s) − k12² with I = Id − sign·Ip (sign = +1 forward).
    let i = p.id - sign * p.ip;
    pos_roots(
        p.m * i,
        -(p.k11 * i + p.m * p.k22),
        p.k11 * p.k22 - p.k12 * p.k12,
    )
}

/// Campbell diagram vs the closed-form whirl roots: every tracked frequency is a
/// root of the whirl equation to 1e-9 relative, with the sign of that root matching
/// the reported whirl; the forward track rises and the backward one falls.
#[test]
fn overhung_campbell_closed_form() {
    let p = OVERHUNG;
    let sys = overhung(p);
    let speeds: Vec<f64> = (0..=40).map(|i| 25.0 * i as f64).collect();
    let res = campbell(&sys, &speeds, 4, Linearization::Closed).unwrap();
    assert_eq!(res.tracks.len(), 4);
    for (k, &w) in speeds.iter().enumerate() {
        let roots = overhung_whirl_roots(p, w);
        assert_eq!(roots.len(), 4);
        for t in &res.tracks {
            let f = t.frequencies_hz[k] * 2.0 * PI;
            let sign = match t.whirl[k] {
                Whirl::Forward => 1.0,
                Whirl::Backward => -1.0,
                Whirl::Mixed => panic!("isotropic rotor: whirl must be definite"),
            };
            let best = roots
                .iter()
                .map(|r| (r - sign * f).abs() / f)
                .fold(f64::INFINITY, f64::min);
            assert!(
                best < 1e-9,
                "Ω={w}: track {} at {f} rad/s ({:?})",
                t.id,
                t.whirl[k]
            );
        }
    }
    // Track 0 = 1st backward (falls), 1 = 1st forward (rises): by shape, not by index.
    let t0 = &res.tracks[0].frequencies_hz;
    let t1 = &res.tracks[1].frequencies_hz;
    assert!(t0.windows(2).all(|w| w[1] < w[0]) && t1.windows(2).all(|w| w[1] > w[0]));
    assert!(res.tracks.iter().all(|t| t.mac.iter().all(|&m| m > 0.9)));
}

/// Undamped critical speeds vs the closed form (1 forward, 2 backward in range),
/// to the root finder's 1e-10 relative tolerance (1e-9 asserted).
#[test]
fn overhung_critical_speeds_closed_form() {
    let p = OVERHUNG;
    let fwd = closed_critical(p, 1.0);
    let bwd = closed_critical(p, -1.0);
    assert_eq!(
        (fwd.len(), bwd.len()),
        (1, 2),
        "Id < Ip: one forward critical"
    );
    let sys = overhung(p);
    let res = critical_speeds(&sys, (0.0, 500.0), Linearization::Closed, 1).unwrap();
    let got_f: Vec<f64> = res
        .undamped
        .iter()
        .filter(|c| c.whirl == Whirl::Forward)
        .map(|c| c.speed_rad_s)
        .collect();
    let got_b: Vec<f64> = res
        .undamped
        .iter()
        .filter(|c| c.whirl == Whirl::Backward)
        .map(|c| c.speed_rad_s)
        .collect();
    assert_eq!(got_f.len(), 1, "{:?}", res.undamped);
    assert_eq!(got_b.len(), 2, "{:?}", res.undamped);
    assert!(rel(got_f[0], fwd[0]) < 1e-9, "{} vs {}", got_f[0], fwd[0]);
    for (g, e) in got_b.iter().zip(&bwd) {
        assert!(rel(*g, *e) < 1e-9, "{g} vs {e}");
    }
    // No damping in this system: damped list equals the undamped one.
    assert_eq!(res.damped.len(), 3);
    for c in res.undamped.iter().chain(&res.damped) {
        assert!(c.residual_rel < 1e-9);
        assert!(rel(c.speed_rpm, c.speed_rad_s * 30.0 / PI) < 1e-15);
    }
}

/// Damped (c = 50 N·s/m at the disk) critical speeds vs an independent fine-grid
/// scan: ω_d,i(Ω) − Ω for every mode i in frequency order on a 1 rad/s grid, each
/// sign change refined on a 1e-3 rad/s grid and interpolated linearly (error
/// ~h²·|g''/g'| < 1e-7 rad/s here). Asserted to 1e-8 relative.
#[test]
fn overhung_damped_critical_vs_scan() {
    let mut p = OVERHUNG;
    p.c = 50.0;
    let sys = overhung(p);
    let res = critical_speeds(&sys, (1.0, 500.0), Linearization::Closed, 1).unwrap();
    let g = |w: f64, i: usize| -> Option<(f64, Whirl)> {
        let m = modal(&sys, w, Linearization::Closed).unwrap();
        m.modes.get(i).map(|m| (m.wd_hz * 2.0 * PI - w, m.whirl))
    };
    let mut scan = Vec::new();
    for i in 0..4 {
        let mut w0 = 1.0;
        let mut g0 = g(w0, i).unwrap().0;
        while w0 < 500.0 {
            let w1 = w0 + 1.0;
            let g1 = g(w1, i).unwrap().0;
            if g0 * g1 < 0.0 {
                let mut a = w0;
                let mut ga = g0;
                loop {
                    let b = a + 1e-3;
                    let (gb, wh) = g(b, i).unwrap();
                    if ga * gb <= 0.0 {
                        scan.push((a + 1e-3 * ga / (ga - gb), wh));
                        break;
                    }
                    a = b;
                    ga = gb;
                }
            }
            w0 = w1;
            g0 = g1;
        }
    }
    scan.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(
        scan.len(),
        res.damped.len(),
        "scan {scan:?} vs {:?}",
        res.damped
    );
    for (s, c) in scan.iter().zip(&res.damped) {
        assert!(
            rel(c.speed_rad_s, s.0) < 1e-8,
            "{} vs scan {}",
            c.speed_rad_s,
            s.0
        );
        assert_eq!(c.whirl, s.1);
    }
    // Damping lowers ω_d below the undamped value, so every damped critical speed
    // differs from its undamped counterpart (and stays within 1 %: ζ is small).
    for (d, u) in res.damped.iter().zip(&res.undamped) {
        assert!(d.speed_rad_s != u.speed_rad_s && rel(d.speed_rad_s, u.speed_rad_s) < 1e-2);
    }
}

/// MAC tracking keeps two crossing modes apart: a Jeffcott rotor (node 1, 300 rad/s,
/// speed independent) beside, and uncoupled from, the overhung disk (node 2) whose
/// 2nd backward mode falls from 549 rad/s through 300 rad/s near Ω = 688 rad/s. The
/// shapes live on different nodes (MAC = 0), so the Jeffcott tracks must stay at
/// exactly 300 rad/s and the disk's track must follow the closed-form root through
/// the crossing, where sorting by frequency would swap them.
#[test]
fn mac_tracking_through_a_crossing() {
    use rotordyn_fe::{Direction, DofMap};
    let p = OVERHUNG;
    let mut map = DofMap::new();
    let j = push_node(&mut map, 1, &[Direction::X, Direction::Y]);
    let d = push_node(
        &mut map,
        2,
        &[Direction::X, Direction::Y, Direction::Rx, Direction::Ry],
    );
    let mut sys = blank(map);
    for &i in &j {
        sys.m[(i, i)] = 1.0;
        sys.k[(i, i)] = 9e4;
    }
    add_overhung(&mut sys, &d, p);
    let speeds: Vec<f64> = (0..=50).map(|i| 20.0 * i as f64).collect();
    let res = campbell(&sys, &speeds, 6, Linearization::Closed).unwrap();
    // Ranks at rest: 99 (b, f), 300 (J: b, f), 549 (b, f) rad/s.
    for t in &res.tracks[2..4] {
        for (k, f) in t.frequencies_hz.iter().enumerate() {
            assert!(
                rel(f * 2.0 * PI, 300.0) < 1e-9,
                "Jeffcott track {} at Ω={}",
                t.id,
                speeds[k]
            );
        }
    }
    let disk_b2 = &res.tracks[4];
    for (k, &w) in speeds.iter().enumerate() {
        assert_eq!(disk_b2.whirl[k], Whirl::Backward);
        let roots = overhung_whirl_roots(p, w);
        let closed = -roots.iter().copied().fold(f64::INFINITY, f64::min); // largest backward
        assert!(
            rel(disk_b2.frequencies_hz[k] * 2.0 * PI, closed) < 1e-9,
            "Ω={w}"
        );
    }
    let first = disk_b2.frequencies_hz[0] * 2.0 * PI;
    let last = disk_b2.frequencies_hz[50] * 2.0 * PI;
    assert!(
        first > 300.0 && last < 300.0,
        "the crossing happened: {first} → {last}"
    );
}

/// Unbalance response of the damped overhung disk vs the closed form. A forward
/// circular orbit z = x + iy = Z e^{iΩt} under F_x + iF_y = UΩ² e^{iΩt} gives
/// (k11 − mΩ² + icΩ) Z + k12 Φ = UΩ², k12 Z + (k22 − (Id − Ip)Ω²) Φ = 0, so
/// Z = UΩ² / (k11 − mΩ² + icΩ − k12²/(k22 − (Id − Ip)Ω²)), X̂ = Z, Ŷ = −iZ.
/// Asserted to 1e-10 relative (a 4×4 complex solve, well conditioned here).
#[test]
fn overhung_unbalance_closed_form() {
    let mut p = OVERHUNG;
    p.c = 50.0;
    let mut sys = overhung(p);
    let u = 1e-4;
    sys.unbalance.push(rotordyn_fe::UnbalanceLoad {
        node: 1,
        dof_x: 0,
        dof_y: 1,
        magnitude_kg_m: u,
        phase_rad: 0.0,
    });
    let speeds = [30.0, 90.0, 110.0, 111.0, 200.0, 400.0];
    let res = unbalance_response(&sys, &speeds, &[1], Linearization::Closed).unwrap();
    let n = &res.nodes[0];
    for (k, &w) in speeds.iter().enumerate() {
        let i = c64::new(0.0, 1.0);
        let den = c64::new(p.k11 - p.m * w * w, p.c * w)
            - p.k12 * p.k12 / (p.k22 - (p.id - p.ip) * w * w);
        let z = c64::new(u * w * w, 0.0) / den;
        let q = harmonic_response(&sys, w, Linearization::Closed).unwrap();
        assert!(
            (q[0] - z).norm() < 1e-10 * z.norm(),
            "Ω={w}: X {} vs {z}",
            q[0]
        );
        assert!((q[1] + i * z).norm() < 1e-10 * z.norm(), "Ω={w}: Y");
        assert!(rel(n.amplitude_x_m[k], z.norm()) < 1e-10);
        let lag = (-z.arg()).to_degrees().rem_euclid(360.0);
        assert!((n.phase_lag_x_deg[k] - lag).abs() < 1e-8);
        assert!((n.phase_lag_y_deg[k] - lag).abs() < 1e-8);
        assert!(rel(n.minor_m[k], n.major_m[k]) < 1e-10);
        assert_eq!(n.whirl[k], Whirl::Forward);
    }
}

/// Non-synchronous forward-rotating force F_x + iF_y = F e^{iωt} at ω ≠ Ω:
/// (k11 − mω² + icω) Z + k12 Φ = F, k12 Z + (k22 − Id ω² + Ip Ω ω) Φ = 0 (closed
/// form, 1e-10); checks the Ω·G term of `forced_response` apart from ω.
#[test]
fn overhung_forced_response_closed_form() {
    let mut p = OVERHUNG;
    p.c = 20.0;
    let sys = overhung(p);
    let f = 3.0;
    let i = c64::new(0.0, 1.0);
    let force = [
        c64::new(f, 0.0),
        c64::new(0.0, -f),
        c64::new(0.0, 0.0),
        c64::new(0.0, 0.0),
    ];
    for (spin, freq) in [(300.0, 80.0), (300.0, 150.0), (0.0, 150.0), (600.0, 20.0)] {
        let den = c64::new(p.k11 - p.m * freq * freq, p.c * freq)
            - p.k12 * p.k12 / (p.k22 - p.id * freq * freq + p.ip * spin * freq);
        let z = c64::new(f, 0.0) / den;
        let q = forced_response(&sys, spin, freq, Linearization::Closed, &force).unwrap();
        assert!((q[0] - z).norm() < 1e-10 * z.norm(), "Ω={spin} ω={freq}");
        assert!((q[1] + i * z).norm() < 1e-10 * z.norm());
    }
}
