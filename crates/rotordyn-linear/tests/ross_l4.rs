//! VALIDATION.md L4 — the seed rotor in ROSS, from ROSS's own global matrices
//! (`paper_rotor_matrices_n4.json`, damped bearings c = 2e3 N·s/m) against ROSS's
//! modal results (`paper_rotor_modal_n4.json`, cases `n4_damped` and
//! `n4_undamped`, 0 and 4500 rpm). The matrices are the same, so only the
//! eigen-solver and the post-processing are compared: frequencies to 1e-8 relative
//! (16-digit JSON, well-separated roots: far inside L4's 1e-4), damping ratio to
//! 1e-8 absolute, whirl and forward share at 4500 rpm. Reference modes are matched
//! by frequency and whirl, not by index (the README's warning: damped and undamped
//! modes differ in order and shape).

mod common;
use common::*;
use rotordyn_linear::*;
use std::f64::consts::PI;

fn modal_reference() -> Option<serde_json::Value> {
    reference_json("paper_rotor_modal_n4.json")
}

fn check_case(sys: &rotordyn_fe::RotorSystem, refcase: &serde_json::Value, rpm: f64, key: &str) {
    let omega = rpm * PI / 30.0;
    let res = modal(sys, omega, Linearization::Closed).unwrap();
    let modes = refcase[key]["modes"].as_array().unwrap();
    let mut used = vec![false; res.modes.len()];
    for rm in modes {
        let wd = rm["wd_hz"].as_f64().unwrap();
        let wn = rm["wn_hz"].as_f64().unwrap();
        let zeta = rm["damping_ratio"].as_f64().unwrap();
        let logdec = rm["log_dec"].as_f64().unwrap();
        let whirl = rm["whirl"].as_str().unwrap();
        let share = rm["fwd_ratio"].as_f64().unwrap();
        // Closest unused mode in frequency with the same whirl (when defined).
        let want = match whirl {
            "Forward" => Some(Whirl::Forward),
            "Backward" => Some(Whirl::Backward),
            _ => None,
        };
        let best = res
            .modes
            .iter()
            .enumerate()
            .filter(|(i, m)| !used[*i] && want.is_none_or(|w| m.whirl == w))
            .min_by(|a, b| (a.1.wd_hz - wd).abs().total_cmp(&(b.1.wd_hz - wd).abs()))
            .map(|(i, m)| (i, m.clone()))
            .unwrap_or_else(|| panic!("{key}: no mode for {wd} Hz {whirl}"));
        used[best.0] = true;
        let m = best.1;
        println!(
            "{key} {wd:.6} Hz: rel err wd {:.1e}, dzeta {:.1e}",
            rel(m.wd_hz, wd),
            (m.damping_ratio - zeta).abs()
        );
        assert!(rel(m.wd_hz, wd) < 1e-8, "{key}: wd {} vs {wd}", m.wd_hz);
        assert!(rel(m.wn_hz, wn) < 1e-8, "{key}: wn {} vs {wn}", m.wn_hz);
        assert!(
            (m.damping_ratio - zeta).abs() < 1e-8,
            "{key}: zeta {} vs {zeta}",
            m.damping_ratio
        );
        assert!(
            (m.log_dec - logdec).abs() < 1e-7 * logdec.abs().max(1e-3),
            "{key}: log dec {} vs {logdec}",
            m.log_dec
        );
        if want.is_some() {
            assert!(
                (m.forward_share - share).abs() < 1e-6,
                "{key}: share {} vs {share}",
                m.forward_share
            );
        }
    }
}

/// Damped rotor (c = 2e3): the 75.03 Hz and 111.5 Hz modes, 0 and 4500 rpm.
#[test]
fn l4_damped_modes() {
    let (Some(sys), Some(r)) = (ross_paper_system(), modal_reference()) else {
        return;
    };
    let case = &r["cases"]["n4_damped"];
    check_case(&sys, case, 0.0, "0rpm");
    check_case(&sys, case, 4500.0, "4500rpm");
}

/// Undamped rotor (C = 0 via `undamped`): 66.95 / 68.50 Hz families.
#[test]
fn l4_undamped_modes() {
    let (Some(sys), Some(r)) = (ross_paper_system(), modal_reference()) else {
        return;
    };
    let und = undamped(&sys);
    let case = &r["cases"]["n4_undamped"];
    check_case(&und, case, 0.0, "0rpm");
    check_case(&und, case, 4500.0, "4500rpm");
    // Undamped: every root is purely imaginary (ζ = 0 to rounding).
    let res = modal(&und, 4500.0 * PI / 30.0, Linearization::Closed).unwrap();
    assert!(res.modes.iter().all(|m| m.damping_ratio.abs() < 1e-9));
    assert_eq!(res.modes.len(), 20, "ROSS n_lateral_found = 20");
}

/// Damped rotor at 4500 rpm: ROSS lists 6 overdamped roots (ζ ≥ 0.9) and 14
/// oscillatory lateral modes; the overdamped eigenvalues agree to 1e-6 relative
/// (the largest are ~2.4e5 1/s, set by the stiff rotational DOFs).
#[test]
fn l4_overdamped_roots() {
    let (Some(sys), Some(r)) = (ross_paper_system(), modal_reference()) else {
        return;
    };
    let res = modal(&sys, 4500.0 * PI / 30.0, Linearization::Closed).unwrap();
    let refc = &r["cases"]["n4_damped"]["4500rpm"];
    assert_eq!(
        res.modes.len(),
        refc["n_lateral_found"].as_u64().unwrap() as usize
    );
    let over = refc["overdamped"].as_array().unwrap();
    // Our list also holds real roots (both members of each overdamped real pair).
    for o in over {
        let ev = o["eigenvalue"].as_array().unwrap();
        let (re, im) = (ev[0].as_f64().unwrap(), ev[1].as_f64().unwrap());
        let found = res.overdamped.iter().any(|z| {
            let d = ((z.eigenvalue.re - re).powi(2) + (z.eigenvalue.im - im).powi(2)).sqrt();
            d < 1e-6 * re.hypot(im)
        });
        assert!(found, "overdamped root {re} + {im}i not found");
    }
    assert!(res.max_real_part < 0.0, "damped rotor is stable");
}

/// Campbell tracking from rest to 4500 rpm on the ROSS matrices (damped). At rest
/// the modes come in repeated pairs (529.24 Hz, 598.23 Hz); with speed each pair
/// splits into a backward and a forward branch. Tracking by shape must end each
/// pair's tracks on its own branches — 529.24 → 482.16 B / 580.33 F and
/// 598.23 → 546.64 B / 654.26 F (ROSS, 4500 rpm) — whereas ordering by frequency
/// would pair 529.24 with 546.64. Frequencies to 1e-8 (same matrices).
#[test]
fn campbell_follows_split_pairs() {
    let Some(sys) = ross_paper_system() else {
        return;
    };
    let speeds: Vec<f64> = (0..=30).map(|i| 150.0 * i as f64 * PI / 30.0).collect();
    let res = campbell(&sys, &speeds, 8, Linearization::Closed).unwrap();
    let last = speeds.len() - 1;
    let end = |t: usize| {
        (
            res.tracks[t].frequencies_hz[last],
            res.tracks[t].whirl[last],
        )
    };
    let want = [
        (75.026704, Whirl::Backward),
        (75.035989, Whirl::Forward),
        (111.395323, Whirl::Backward),
        (111.627908, Whirl::Forward),
        (482.158454, Whirl::Backward),
        (580.330642, Whirl::Forward),
        (546.643032, Whirl::Backward),
        (654.259301, Whirl::Forward),
    ];
    for (t, (f, w)) in want.iter().enumerate() {
        let (gf, gw) = end(t);
        assert!(
            rel(gf, *f) < 1e-7,
            "track {t}: {gf} Hz vs {f} (6-digit reference)"
        );
        assert_eq!(gw, *w, "track {t}");
        // The whirl of a track does not change along the way (speeds > 0).
        assert!(
            res.tracks[t].whirl[1..].iter().all(|x| x == w),
            "track {t} whirl"
        );
        assert!(res.tracks[t].mac.iter().all(|&m| m > 0.5), "track {t} MAC");
    }
}
