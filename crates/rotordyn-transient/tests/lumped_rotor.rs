//! Lumped rotors (issue 16 item 5): disks on springs without a beam shaft,
//! from the model file through assembly, modal, unbalance and shooting,
//! against closed forms.
//!
//! - lumped Jeffcott (VALIDATION.md L1: m = 10 kg, k = 1e6 N/m, ζ = 0.05):
//!   M = m I, K = k I, C = c I exactly (2 DOFs, x and y); the modal natural
//!   frequency √(k/m) and damped frequency √(k/m)·√(1 − ζ²) to 1e-12; the
//!   unbalance response X = meΩ²/(k − mΩ² + icΩ), Y = −iX to 1e-12;
//! - two disks m₁, m₂ joined by a coupling k₁₂, m₁ on a bearing k₁: the
//!   undamped frequencies solve det(K − ω²M) = 0,
//!   ω² = [b ∓ √(b² − 4m₁m₂k₁k₁₂)]/(2m₁m₂), b = m₂(k₁ + k₁₂) + m₁k₁₂ (each
//!   twice: x and y), to 1e-12;
//! - with a rub in the model file the assembled system equals the exact
//!   2-DOF Jeffcott of the hand-built tests entry by entry, so its periodic
//!   orbit is the full-rub closed form of `continuation_jeffcott_rub`
//!   (checked here at one speed: |D_h(r)| r = meΩ² to 1e-9);
//! - bad lumped input is refused with the field's path and line.

use rotordyn_linear::{harmonic_response, modal, Linearization};
use rotordyn_model::Model;
use rotordyn_transient::{elements_from_faults, shoot};
use std::f64::consts::PI;

mod common;
use common::{jeffcott, rub, JE, JK, JM, JZETA};

fn c_l1() -> f64 {
    2.0 * JZETA * (JK * JM).sqrt()
}

fn jeffcott_toml(c: f64, extra: &str) -> String {
    format!(
        r#"title = "lumped Jeffcott"
[operating]
speed_rpm = 0.0

[[disks]]
z = 0.0
m = {JM:?}
unbalance = {:?}

[[bearings]]
z = 0.0
k = {JK:?}
c = {c:?}
{extra}"#,
        JM * JE
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn lumped_jeffcott_matrices_modal_and_unbalance() {
    let c = c_l1();
    let model = Model::from_toml_str(&jeffcott_toml(c, ""), "jeffcott.toml").expect("valid");
    assert!(model.is_lumped());
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    assert_eq!(sys.dofs.len(), 2, "x and y only");
    assert_eq!(sys.dofs.name(0), "node1.x");
    assert_eq!(sys.dofs.name(1), "node1.y");
    for i in 0..2 {
        for j in 0..2 {
            let d = f64::from(u8::from(i == j));
            assert_eq!(sys.m[(i, j)], JM * d);
            assert_eq!(sys.k[(i, j)], JK * d);
            assert_eq!(sys.c[(i, j)], c * d);
            assert_eq!(sys.g[(i, j)], 0.0);
        }
    }
    let wn = (JK / JM).sqrt();
    let res = modal(&sys, 0.0, Linearization::Closed).expect("modal");
    assert_eq!(res.modes.len(), 2);
    for m in &res.modes {
        assert!(rel(m.wn_hz, wn / (2.0 * PI)) < 1e-12, "wn {}", m.wn_hz);
        assert!(
            rel(m.wd_hz, wn * (1.0 - JZETA * JZETA).sqrt() / (2.0 * PI)) < 1e-12,
            "wd {}",
            m.wd_hz
        );
    }
    // undamped: the natural frequency itself
    let undamped = Model::from_toml_str(&jeffcott_toml(0.0, ""), "u.toml").expect("valid");
    let sys0 = rotordyn_fe::assemble(&undamped).expect("assembles");
    let res0 = modal(&sys0, 0.0, Linearization::Closed).expect("modal");
    for m in &res0.modes {
        assert!(rel(m.wd_hz, wn / (2.0 * PI)) < 1e-12);
    }
    // unbalance response at r = 0.5, 0.9, 1, 1.1, 2 (L1's ratios)
    for ratio in [0.5, 0.9, 1.0, 1.1, 2.0] {
        let om = ratio * wn;
        let q = harmonic_response(&sys, om, Linearization::Closed).expect("response");
        let x = faer::c64::new(JM * JE * om * om, 0.0) / faer::c64::new(JK - JM * om * om, c * om);
        let y = x * faer::c64::new(0.0, -1.0);
        assert!((q[0] - x).norm() <= 1e-12 * x.norm(), "x at r = {ratio}");
        assert!((q[1] - y).norm() <= 1e-12 * x.norm(), "y at r = {ratio}");
    }
}

#[test]
fn two_disk_lumped_rotor_frequencies() {
    let (m1, m2, k1, k12): (f64, f64, f64, f64) = (4.0, 1.5, 2e6, 5e5);
    let text = format!(
        r#"[operating]
speed_rpm = 0.0

[[disks]]
name = "inner"
z = 0.0
m = {m1:?}

[[disks]]
name = "outer"
z = 0.3
m = {m2:?}

[[bearings]]
z = 0.0
k = {k1:?}

[[couplings]]
nodes = [1, 2]
k = {k12:?}
"#
    );
    let model = Model::from_toml_str(&text, "two.toml").expect("valid");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    assert_eq!(sys.dofs.len(), 4);
    let b = m2 * (k1 + k12) + m1 * k12;
    let disc = (b * b - 4.0 * m1 * m2 * k1 * k12).sqrt();
    let w1 = ((b - disc) / (2.0 * m1 * m2)).sqrt();
    let w2 = ((b + disc) / (2.0 * m1 * m2)).sqrt();
    let res = modal(&sys, 0.0, Linearization::Closed).expect("modal");
    let mut f: Vec<f64> = res.modes.iter().map(|m| m.wd_hz * 2.0 * PI).collect();
    f.sort_by(f64::total_cmp);
    assert_eq!(f.len(), 4, "{f:?}");
    for (got, want) in f.iter().zip([w1, w1, w2, w2]) {
        assert!(rel(*got, want) < 1e-12, "ω {got} vs {want}");
    }
    // probe names: disks by name and nodes; no tilt DOFs
    let probe = |p: &str| {
        let t = text.clone() + &format!("\n[output]\nprobes = [\"{p}\"]\n");
        Model::from_toml_str(&t, "probe.toml")
    };
    assert!(probe("outer.y").is_ok() && probe("node2.x").is_ok());
    let err = probe("node2.rx").expect_err("no tilt DOF").to_string();
    assert!(
        err.contains("output.probes[0]") && err.contains("x, y"),
        "{err}"
    );
}

#[test]
fn bad_lumped_input_is_refused_with_path_and_line() {
    let check = |text: &str, path: &str, words: &str| {
        let err = Model::from_toml_str(text, "bad.toml")
            .expect_err("refused")
            .to_string();
        assert!(
            err.contains("bad.toml") && err.contains(path) && err.contains(words),
            "{err}"
        );
    };
    // tilt inertia on a lumped node
    check(
        &jeffcott_toml(0.0, "").replace("m = 10.0", "m = 10.0\nId = 0.1"),
        "disks[0].Id",
        "no tilt DOFs",
    );
    // a second disk with no path to ground
    check(
        &jeffcott_toml(0.0, "\n[[disks]]\nz = 0.5\nm = 1.0\n"),
        "disks[1]",
        "no stiffness path to ground",
    );
    // a coupling to a node that does not exist
    check(
        &jeffcott_toml(0.0, "\n[[couplings]]\nnodes = [1, 3]\nk = 1e5\n"),
        "couplings[0].nodes",
        "1 <= node <= 1",
    );
    // a lumped disk by node number
    check(
        &jeffcott_toml(0.0, "").replace("z = 0.0\nm", "node = 1\nm"),
        "disks[0]",
        "give the disk's `z`",
    );
    // couplings on a shaft model
    let paper = rotordyn_model::presets::toml("paper").expect("preset");
    check(
        &format!("{paper}\n[[couplings]]\nnodes = [1, 2]\nk = 1e5\n"),
        "couplings",
        "lumped rotor",
    );
}

#[test]
fn existing_models_keep_their_canonical_text() {
    let paper = rotordyn_model::presets::toml("paper").expect("preset");
    let m = Model::from_toml_str(paper, "paper.toml").expect("valid");
    assert!(!m.is_lumped());
    let canon = m.to_toml_string().expect("canonical");
    assert!(!canon.contains("couplings"));
    assert!(canon.contains("[shaft]"));
    // a lumped model round-trips without a [shaft]
    let l = Model::from_toml_str(&jeffcott_toml(c_l1(), ""), "l.toml").expect("valid");
    let text = l.to_toml_string().expect("canonical");
    assert!(!text.contains("shaft"), "{text}");
    let back = Model::from_toml_str(&text, "back.toml").expect("valid");
    assert_eq!(back, l);
    assert_eq!(back.model_hash().unwrap(), l.model_hash().unwrap());
}

#[test]
fn lumped_jeffcott_with_rub_is_the_exact_two_dof_rotor() {
    let (delta, kr, mu) = (5e-4, 1e6, 0.1);
    let extra = format!(
        r#"
[[faults.rub]]
z = 0.0
clearance = {delta:?}
normal = "linear"
k_r = {kr:?}
friction_coefficient = {mu:?}
friction = "eq8"
contact_radius = 0.04
"#
    );
    let model = Model::from_toml_str(&jeffcott_toml(c_l1(), &extra), "rub.toml").expect("valid");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let mut hand = jeffcott();
    hand.faults.push(rub(
        delta,
        rotordyn_fe::NormalLaw::Linear { k_r: kr },
        mu,
        rotordyn_fe::FrictionLaw::Eq8,
    ));
    for (a, b) in [
        (&sys.m, &hand.m),
        (&sys.c, &hand.c),
        (&sys.k, &hand.k),
        (&sys.g, &hand.g),
    ] {
        for i in 0..2 {
            for j in 0..2 {
                assert_eq!(a[(i, j)], b[(i, j)]);
            }
        }
    }
    assert_eq!(sys.faults, hand.faults);
    assert_eq!(sys.unbalance, hand.unbalance);
    // the periodic orbit at Ω = 330 rad/s (upper contact branch) satisfies
    // the grid's full-rub closed form |D_h(r)| r = meΩ² (see
    // continuation_jeffcott_rub): D_h = k + κ − mΩ̃² + i(cΩ̃ + μκ)
    let om = 330.0;
    let n = 128;
    let settings = common::exact_shooting(n);
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    // start on the contact branch: a circle of radius 1.2 δ in phase with
    // the forcing lag of the linear rotor
    let start = [1.2 * delta, 0.0, 0.0, om * 1.2 * delta];
    let orbit = shoot(&sys, om, &elements, &start, &settings).expect("orbit");
    let r = orbit.z[0].hypot(orbit.z[1]);
    assert!(r > delta, "in contact: r = {r}");
    let wt = om * (PI / n as f64).tan() / (PI / n as f64);
    let kap = kr * (1.0 - delta / r);
    let d = faer::c64::new(JK + kap - JM * wt * wt, c_l1() * wt + mu * kap);
    let g = (d.norm() * r - JM * JE * om * om) / (JM * JE * om * om);
    assert!(g.abs() <= 1e-9, "closed-form residual {g:e} at r = {r}");
}
