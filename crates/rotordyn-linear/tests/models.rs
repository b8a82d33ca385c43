//! Linear analyses of assembled models (rotordyn-model + rotordyn-fe):
//! VALIDATION.md L3 (Friswell et al. 2010, Ch. 5 examples), L4 (ROSS, preset
//! `paper-ross` and variants) and the paper preset's critical speeds.

mod common;
use common::*;
use rotordyn_linear::*;
use rotordyn_model::{presets, Model};
use std::f64::consts::PI;

fn rpm(r: f64) -> f64 {
    r * PI / 30.0
}

fn system(text: &str, name: &str) -> rotordyn_fe::RotorSystem {
    let model = Model::from_toml_str(text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
    rotordyn_fe::assemble(&model).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Friswell's two-disk rotor: 1.5 m steel shaft d = 50 mm, 6 Timoshenko elements,
/// E = 211 GPa, G = 81.2 GPa, ρ = 7810; annular disks (bore 50, width 70 mm).
fn friswell(bearings: &str, disks: &str) -> String {
    format!(
        r#"
title = "Friswell Ch. 5"
[operating]
speed_rpm = 0.0
[[materials]]
name = "steel"
E = 211e9
G = 81.2e9
rho = 7810.0
[shaft]
material = "steel"
theory = "timoshenko"
[[shaft.sections]]
length = 1.5
outer_diameter = 0.05
elements = 6
{disks}
{bearings}
"#
    )
}

const TWO_DISKS: &str = r#"
[[disks]]
z = 0.5
width = 0.07
bore = 0.05
outer_diameter = 0.28
[[disks]]
z = 1.0
width = 0.07
bore = 0.05
outer_diameter = 0.35
"#;

/// First `n` damped natural frequencies (rad/s) at a speed.
fn freqs(sys: &rotordyn_fe::RotorSystem, speed_rpm: f64, n: usize) -> Vec<f64> {
    let r = modal(sys, rpm(speed_rpm), Linearization::Closed).unwrap();
    r.modes.iter().take(n).map(|m| m.wd_hz * 2.0 * PI).collect()
}

fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?}");
    let mut worst: f64 = 0.0;
    for (g, w) in got.iter().zip(want) {
        worst = worst.max(rel(*g, *w));
        assert!(rel(*g, *w) < tol, "{what}: {g} vs {w} (got {got:?})");
    }
    println!("{what}: worst relative error {worst:.2e}");
}

// The book's lists for 5.9.1 and 5.9.2 contain 650.41 rad/s at both speeds and
// for both bearing sets: a mode independent of speed and of the lateral bearing
// stiffness, i.e. not a lateral one. It is the torsional mode of the two disks on
// the shaft (two-inertia estimate: Ip = 0.347 and 0.805 kg·m², GJ/0.5 m =
// 9.96e4 N·m/rad → ω = √(k(1/I₁ + 1/I₂)) ≈ 641 rad/s, plus shaft inertia). Our
// model is lateral only, so that entry is left out of the comparison below.

/// L3 Ex 5.9.1: isotropic k = 1 MN/m, undamped; 0 and 4000 rpm (rel 1e-3); the
/// torsional 650.41 rad/s is excluded (see above).
#[test]
fn l3_friswell_5_9_1() {
    let b = "[[bearings]]\nz = 0.0\nk = 1e6\n[[bearings]]\nz = 1.5\nk = 1e6\n";
    let sys = system(&friswell(b, TWO_DISKS), "ex591.toml");
    let f0 = freqs(&sys, 0.0, 5);
    assert_close(
        &f0,
        &[86.66, 86.66, 274.31, 274.31, 716.78],
        1e-3,
        "5.9.1 0 rpm",
    );
    let f4 = freqs(&sys, 4000.0, 5);
    assert_close(
        &f4,
        &[85.39, 87.80, 251.78, 294.71, 600.18],
        1e-3,
        "5.9.1 4000 rpm",
    );
}

/// L3 Ex 5.9.2: kxx = 1e6, kyy = 8e5 N/m (rel 1e-3); torsional 650.41 excluded.
#[test]
fn l3_friswell_5_9_2() {
    let b = "[[bearings]]\nz = 0.0\nkxx = 1e6\nkyy = 8e5\n[[bearings]]\nz = 1.5\nkxx = 1e6\nkyy = 8e5\n";
    let sys = system(&friswell(b, TWO_DISKS), "ex592.toml");
    let f0 = freqs(&sys, 0.0, 5);
    assert_close(
        &f0,
        &[82.65, 86.66, 254.52, 274.31, 679.49],
        1e-3,
        "5.9.2 0 rpm",
    );
    let f4 = freqs(&sys, 4000.0, 5);
    assert_close(
        &f4,
        &[82.33, 86.86, 239.64, 287.25, 583.49],
        1e-3,
        "5.9.2 4000 rpm",
    );
}

/// L3 Ex 5.9.5: as 5.9.1 with c = 3e3 N·s/m; 0 rpm |λ|/2π = 13.91, 48.18, 137.06 Hz
/// and damped 13.89, 46.54, 103.22 Hz, each twice (rel 1e-2).
#[test]
fn l3_friswell_5_9_5() {
    let b = "[[bearings]]\nz = 0.0\nk = 1e6\nc = 3e3\n[[bearings]]\nz = 1.5\nk = 1e6\nc = 3e3\n";
    let sys = system(&friswell(b, TWO_DISKS), "ex595.toml");
    let r = modal(&sys, 0.0, Linearization::Closed).unwrap();
    let wn: Vec<f64> = r.modes.iter().take(6).map(|m| m.wn_hz).collect();
    let wd: Vec<f64> = r.modes.iter().take(6).map(|m| m.wd_hz).collect();
    assert_close(
        &wn,
        &[13.91, 13.91, 48.18, 48.18, 137.06, 137.06],
        1e-2,
        "5.9.5 |λ|",
    );
    assert_close(
        &wd,
        &[13.89, 13.89, 46.54, 46.54, 103.22, 103.22],
        1e-2,
        "5.9.5 ω_d",
    );
}

/// L3 Ex 5.9.9: overhung, bearings at 0 and 1.0 m (k = 10 MN/m), disk 350 mm at
/// 1.5 m; 0 rpm pairs 90.14, 630.73, 830.43 rad/s; 4000 rpm six values (rel 1e-3).
#[test]
fn l3_friswell_5_9_9() {
    let b = "[[bearings]]\nz = 0.0\nk = 1e7\n[[bearings]]\nz = 1.0\nk = 1e7\n";
    let d = "[[disks]]\nz = 1.5\nwidth = 0.07\nbore = 0.05\nouter_diameter = 0.35\n";
    let sys = system(&friswell(b, d), "ex599.toml");
    let f0 = freqs(&sys, 0.0, 6);
    assert_close(
        &f0,
        &[90.14, 90.14, 630.73, 630.73, 830.43, 830.43],
        1e-3,
        "5.9.9 0 rpm",
    );
    let f4 = freqs(&sys, 4000.0, 6);
    assert_close(
        &f4,
        &[76.19, 103.91, 565.99, 634.23, 647.75, 1174.2],
        1e-3,
        "5.9.9 4000 rpm",
    );
}

/// L4 through the model pipeline: preset `paper-ross` (and variants by editing the
/// preset text) against ROSS's modal results, rel 1e-4 on f_d and f_n (VALIDATION
/// L4), ζ to 1e-4 absolute, whirl at 4500 rpm; modes matched by whirl and frequency.
#[test]
fn l4_paper_ross_preset() {
    let Some(r) = reference_json("paper_rotor_modal_n4.json") else {
        return;
    };
    let base = presets::toml("paper-ross").expect("preset paper-ross");
    let variants: [(&str, String); 4] = [
        ("n4_damped", base.to_string()),
        (
            "n4_damped_soliddisk",
            base.replace("bore = 0.010", "bore = 0.0"),
        ),
        (
            "n4_damped_rayleigh",
            base.replace("theory = \"timoshenko\"", "theory = \"rayleigh\""),
        ),
        (
            "n4_damped_ross_default_steel",
            base.replace("nu = 0.3", "G = 81.2e9"),
        ),
    ];
    let mut worst: f64 = 0.0;
    for (case, text) in &variants {
        let sys = system(text, case);
        for (sys, case) in [
            (sys.clone(), case.to_string()),
            (undamped(&sys), case.replace("damped", "undamped")),
        ] {
            // every variant built here has a ROSS case: a missing one is a
            // broken reference file, not a case to pass over
            let refcase = r["cases"]
                .get(&case)
                .unwrap_or_else(|| panic!("reference lacks case {case}"));
            for (key, speed) in [("0rpm", 0.0), ("4500rpm", 4500.0)] {
                let res = modal(&sys, rpm(speed), Linearization::Closed).unwrap();
                let mut used = vec![false; res.modes.len()];
                for rm in refcase[key]["modes"].as_array().unwrap() {
                    let wd = rm["wd_hz"].as_f64().unwrap();
                    let want = match rm["whirl"].as_str().unwrap() {
                        "Forward" => Some(Whirl::Forward),
                        "Backward" => Some(Whirl::Backward),
                        _ => None,
                    };
                    let (i, m) = res
                        .modes
                        .iter()
                        .enumerate()
                        .filter(|(i, m)| !used[*i] && want.is_none_or(|w| m.whirl == w))
                        .min_by(|a, b| (a.1.wd_hz - wd).abs().total_cmp(&(b.1.wd_hz - wd).abs()))
                        .unwrap();
                    used[i] = true;
                    let e = rel(m.wd_hz, wd).max(rel(m.wn_hz, rm["wn_hz"].as_f64().unwrap()));
                    worst = worst.max(e);
                    assert!(e < 1e-4, "{case} {key}: {} vs {wd} Hz", m.wd_hz);
                    let z = rm["damping_ratio"].as_f64().unwrap();
                    assert!(
                        (m.damping_ratio - z).abs() < 1e-4,
                        "{case} {key}: ζ {} vs {z}",
                        m.damping_ratio
                    );
                }
            }
        }
    }
    println!("L4 paper-ross preset: worst relative frequency error {worst:.2e}");
}

/// 1X critical speeds (rpm) of the first lateral mode pairs from the ROSS
/// reference (`paper_rotor_modal_n4.json`, the same rotor with the middle
/// bearing to ground): ω(Ω) of each track is interpolated linearly between
/// the 0 and 4500 rpm frequencies and ω(Ω) = Ω solved. The tracks change by
/// < 0.06 % over that range, so the interpolation's error at a crossing
/// near 4000–4500 rpm is far below 1e-4. Returned sorted by speed: the two
/// undamped pairs (≈ 4015, 4019, 4108, 4112 rpm) and the first damped pair
/// (≈ 4502 rpm; the second damped pair, 111.5 Hz at 0 rpm, would need an
/// extrapolation to ≈ 6700 rpm and is not used).
/// The paper preset's pedestal puts kf3 = 1e9 N/m in series with the middle
/// bearing's 2e5 N/m (a 2e-4 relative softening of one of three bearings)
/// and adds 1.1 kg that rings at 4.8 kHz, so its criticals agree with these
/// to ~1e-4 (measured: worst 2.7e-5, undamped pair 1); tolerance 1e-4.
fn ross_first_criticals() -> Option<(Vec<f64>, Vec<f64>)> {
    let r = reference_json("paper_rotor_modal_n4.json")?;
    let cross = |case: &str, tracks: &[usize], key: &str| -> Vec<f64> {
        let modes = |speed: &str| r["cases"][case][speed]["modes"].as_array().unwrap().clone();
        let (m0, m1) = (modes("0rpm"), modes("4500rpm"));
        let mut out: Vec<f64> = tracks
            .iter()
            .map(|&i| {
                let f0 = m0[i][key].as_f64().unwrap();
                let f1 = m1[i][key].as_f64().unwrap();
                // f(n) = f0 + (f1 − f0)·n/4500 with n in rpm; crossing f = n/60
                let slope = (f1 - f0) / 4500.0;
                f0 / (1.0 / 60.0 - slope)
            })
            .collect();
        out.sort_by(f64::total_cmp);
        out
    };
    Some((
        cross("n4_undamped", &[0, 1, 2, 3], "wn_hz"),
        cross("n4_damped", &[0, 1], "wd_hz"),
    ))
}

/// Paper preset (pedestal on kf3 = 1e9): static-free modal checks and the 1X
/// critical speeds around the 4500 rpm operating point, the first ones against
/// the ROSS tracks ([`ross_first_criticals`], 1e-4).
/// Checks: closed (kf3) and open (kf2) linearisations differ only through the
/// pedestal, so the closed rotor is stiffer (lowest undamped critical higher:
/// Rayleigh's principle, K_closed − K_open = (kf3 − kf2) e e ᵀ ≥ 0), and the system
/// as given is stable.
#[test]
fn paper_preset_critical_speeds() {
    let text = presets::toml("paper").expect("preset paper");
    let model = Model::from_toml_str(text, "paper").unwrap();
    let sys = rotordyn_fe::assemble(&model).unwrap();
    let range = (rpm(100.0), rpm(30000.0));
    let Some((undamped_want, damped_want)) = ross_first_criticals() else {
        return;
    };
    let mut first_fwd = Vec::new();
    for lin in [Linearization::Closed, Linearization::Open] {
        let cs = critical_speeds(&sys, range, lin, 1).unwrap();
        for (label, list) in [("damped", &cs.damped), ("undamped", &cs.undamped)] {
            let s: Vec<String> = list
                .iter()
                .map(|c| format!("{:.1} rpm {:?}", c.speed_rpm, c.whirl))
                .collect();
            println!("paper {lin:?} {label}: {}", s.join(", "));
        }
        first_fwd.push(cs.undamped.first().map(|c| c.speed_rpm).unwrap());
        if lin == Linearization::Closed {
            for (label, list, want) in [
                ("undamped", &cs.undamped, &undamped_want[..]),
                ("damped", &cs.damped, &damped_want[..]),
            ] {
                for (w, c) in want.iter().zip(list.iter()) {
                    println!(
                        "paper closed {label}: {:.2} rpm vs ROSS {w:.2} rpm",
                        c.speed_rpm
                    );
                    assert!(
                        rel(c.speed_rpm, *w) < 1e-4,
                        "{label}: {} vs {w} rpm",
                        c.speed_rpm
                    );
                }
                assert!(list.len() >= want.len(), "{label}: {list:?}");
            }
        }
        let m = modal(&sys, model.omega_rad_s(), lin).unwrap();
        assert!(m.max_real_part < 0.0, "{lin:?}: unstable");
    }
    assert!(
        first_fwd[0] > first_fwd[1],
        "closed stiffer than open: {first_fwd:?}"
    );
}

/// Static deflection of `paper-ross` with gravity on: the three bearings to ground
/// carry the whole weight, Σ F_y = −m_total·g with m_total = 1.55189179300192 kg
/// from the ROSS reference (`n4_damped.total_mass`), to 1e-10 relative; the rotor is
/// symmetric, so the two end bearings carry equal loads (1e-9), and the disks sag
/// (negative y) while nothing moves along x.
#[test]
fn static_paper_ross_gravity() {
    let Some(r) = reference_json("paper_rotor_modal_n4.json") else {
        return;
    };
    let m_total = r["cases"]["n4_damped"]["total_mass"].as_f64().unwrap();
    let text = presets::toml("paper-ross")
        .unwrap()
        .replace("enabled = false", "enabled = true");
    let model = Model::from_toml_str(&text, "paper-ross-g").unwrap();
    let g = model.gravity.g;
    let sys = rotordyn_fe::assemble(&model).unwrap();
    let res = static_deflection(&sys, Linearization::Closed).unwrap();
    assert_eq!(res.reactions.len(), 3);
    let fy: f64 = res
        .reactions
        .iter()
        .filter(|r| r.to_ground)
        .map(|r| r.fy_n)
        .sum();
    let fx: f64 = res.reactions.iter().map(|r| r.fx_n.abs()).sum();
    assert!(
        rel(fy, -m_total * g) < 1e-10,
        "Σ F_y = {fy} vs {}",
        -m_total * g
    );
    assert!(rel(res.total_load_n[1], -m_total * g) < 1e-12);
    assert!(fx < 1e-12);
    assert!(rel(res.reactions[0].fy_n, res.reactions[2].fy_n) < 1e-9);
    let y2 = sys.dofs.index_by_name("node2.y").unwrap();
    assert!(res.deflection[y2] < 0.0);
    println!(
        "paper-ross static: reactions {:?} N, disk sag {:.3e} m",
        res.reactions.iter().map(|r| r.fy_n).collect::<Vec<_>>(),
        res.deflection[y2]
    );
}

/// Paper preset with gravity on: bearings on the pedestal pass their load to the
/// looseness support (linearised closed, kf3), so the supports to ground (end
/// bearings + looseness support) carry rotor + pedestal weight, to 1e-10.
#[test]
fn static_paper_gravity_through_pedestal() {
    let text = presets::toml("paper")
        .unwrap()
        .replace("enabled = false", "enabled = true");
    let model = Model::from_toml_str(&text, "paper-g").unwrap();
    let sys = rotordyn_fe::assemble(&model).unwrap();
    let res = static_deflection(&sys, Linearization::Closed).unwrap();
    let ground: f64 = res
        .reactions
        .iter()
        .filter(|r| r.to_ground)
        .map(|r| r.fy_n)
        .sum();
    assert!(
        rel(ground, res.total_load_n[1]) < 1e-10,
        "{ground} vs {}",
        res.total_load_n[1]
    );
    assert!(res.reactions.iter().any(|r| r.name.contains("looseness")));
    // Total weight from the preset's geometry and densities, not from M:
    // shaft ρπd²/4·L = 7810·π·0.010²/4·0.64, two steel annular disks
    // ρπ(D² − d²)/4·w = 7810·π(0.080² − 0.010²)/4·0.015, pedestal 1.1 kg.
    let rho = 7810.0;
    let shaft = rho * PI * 0.010f64.powi(2) / 4.0 * 0.64;
    let disk = rho * PI * (0.080f64.powi(2) - 0.010f64.powi(2)) / 4.0 * 0.015;
    let weight = model.gravity.g * (shaft + 2.0 * disk + 1.1);
    assert!(
        rel(res.total_load_n[1], -weight) < 1e-12,
        "load {} vs −g·m = {}",
        res.total_load_n[1],
        -weight
    );
    assert!(rel(ground, -weight) < 1e-10, "{ground} vs {}", -weight);
    println!("paper static reactions: {:?}", res.reactions);
}

/// Paper preset (closed): the rotor is mirror-symmetric about the middle bearing
/// (pedestal included, it sits at the plane of symmetry) and both unbalances are in
/// phase, so disks 1 and 2 respond identically (1e-9 relative: rounding of a
/// 21-DOF complex solve) and the antisymmetric modes are not excited. The response
/// peak over 1000–9000 rpm lies at the first symmetric mode's unbalance peak
/// (single-mode estimate from ROSS, 1 %).
#[test]
fn paper_unbalance_symmetry_and_peak() {
    let model = Model::from_toml_str(presets::toml("paper").unwrap(), "paper").unwrap();
    let sys = rotordyn_fe::assemble(&model).unwrap();
    let speeds: Vec<f64> = (0..=160).map(|i| rpm(1000.0 + 50.0 * i as f64)).collect();
    let res = unbalance_response(&sys, &speeds, &[2, 4], Linearization::Closed).unwrap();
    let (d1, d2) = (&res.nodes[0], &res.nodes[1]);
    for k in 0..speeds.len() {
        assert!(rel(d1.amplitude_x_m[k], d2.amplitude_x_m[k]) < 1e-9);
        assert!(rel(d1.amplitude_y_m[k], d2.amplitude_y_m[k]) < 1e-9);
    }
    let (kmax, amax) = d2
        .amplitude_x_m
        .iter()
        .enumerate()
        .fold((0, 0.0), |a, (k, &v)| if v > a.1 { (k, v) } else { a });
    // Independent estimate of the peak: in-phase unbalances on a rotor
    // symmetric about the middle bearing excite only the symmetric modes; the
    // first is ROSS's second pair (n4_damped, 4500 rpm forward: f_n =
    // 112.614 Hz, ζ = 0.13206; the first pair is antisymmetric, its node at
    // the middle bearing). A single mode under a force ∝ Ω² peaks at
    // Ω = ω_n/√(1 − 2ζ²) = 6877.9 rpm. Tolerance 1 % (69 rpm): the 50 rpm
    // grid (±25) plus the other modes' quasi-static share and the track's
    // 0.06 % gyroscopic drift between 4500 and 6900 rpm. Measured 6850 rpm.
    if let Some(r) = reference_json("paper_rotor_modal_n4.json") {
        let m = &r["cases"]["n4_damped"]["4500rpm"]["modes"][3];
        assert_eq!(m["whirl"].as_str(), Some("Forward"));
        let (fn_hz, z) = (
            m["wn_hz"].as_f64().unwrap(),
            m["damping_ratio"].as_f64().unwrap(),
        );
        let want = fn_hz * 60.0 / (1.0 - 2.0 * z * z).sqrt();
        assert!(
            rel(res.speeds_rpm[kmax], want) < 0.01,
            "peak at {} rpm vs single-mode estimate {want:.1} rpm",
            res.speeds_rpm[kmax]
        );
    }
    println!(
        "paper unbalance response at disk 2: peak {:.3e} m at {:.0} rpm; at 4500 rpm {:.3e} m, lag {:.1} deg",
        amax,
        res.speeds_rpm[kmax],
        d2.amplitude_x_m[70],
        d2.phase_lag_x_deg[70]
    );
    assert!((res.speeds_rpm[70] - 4500.0).abs() < 1e-9);
}
