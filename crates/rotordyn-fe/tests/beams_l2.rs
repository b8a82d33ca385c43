//! VALIDATION.md L2: beam natural frequencies against closed forms, with the
//! convergence orders of the elements.
//!
//! Steel E = 2.1e11 Pa, ν = 0.3, ρ = 7850 kg/m³, Cowper κ = 0.886364.
//! Simply supported ends: x and y removed at both end nodes (rotations free),
//! a proper constraint, not a penalty. Gyroscopic terms play no role at Ω = 0.
//! Tolerances are those stated in L2 (EB mode 1 < 1e-4 with 8 elements,
//! Timoshenko mode 1 < 1e-5 and mode 4 < 2e-3 with 32 elements); the closed
//! forms are given to 7–8 digits, so 1e-7 is the floor of any comparison.

mod common;
use common::*;
use rotordyn_fe::assemble;
use rotordyn_model::Model;

fn beam(theory: &str, d: f64, l: f64, n: usize, bearings: &str) -> Model {
    let text = format!(
        r#"
[operating]
speed_rpm = 0.0
[[materials]]
name = "steel"
E = 2.1e11
rho = 7850.0
nu = 0.3
[shaft]
material = "steel"
theory = "{theory}"
shear_coefficient = "cowper"
[[shaft.sections]]
length = {l}
outer_diameter = {d}
elements = {n}
{bearings}
"#
    );
    Model::from_toml_str(&text, "beam.toml").unwrap()
}

/// Frequencies (Hz) with x, y pinned at both ends.
fn simply_supported(theory: &str, d: f64, l: f64, n: usize) -> Vec<f64> {
    let sys = assemble(&beam(theory, d, l, n, "")).unwrap();
    let last = n + 1;
    let pinned = [
        sys.dofs.index_by_name("node1.x").unwrap(),
        sys.dofs.index_by_name("node1.y").unwrap(),
        sys.dofs.index_by_name(&format!("node{last}.x")).unwrap(),
        sys.dofs.index_by_name(&format!("node{last}.y")).unwrap(),
    ];
    let keep: Vec<usize> = (0..sys.n_dofs()).filter(|i| !pinned.contains(i)).collect();
    paired_frequencies_hz(&reduce(&sys.k, &keep), &reduce(&sys.m, &keep), 0)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

/// EB error bound at 32 elements for modes 1–4: the measured h⁴ law
/// e ≈ 1.65e-5·(8κ/n)⁴ (κ = mode wavenumber in units of π/L; κ ≤ 4.5 for
/// free–free mode 4) gives ≤ 2.6e-5; bound 3e-5. Consistent-mass EB is a
/// Rayleigh–Ritz method, so every error is positive (from above).
const EB32_TOL: f64 = 3e-5;

const SS10_EB: [f64; 4] = [49.58779, 198.35116, 446.29011, 793.40465];
const SS10_TIM: [f64; 4] = [49.57311, 198.11670, 445.10641, 789.67796];

#[test]
fn ss_euler_bernoulli_h4_from_above() {
    let f8 = simply_supported("euler-bernoulli", 0.01, 0.64, 8);
    let e8 = rel(f8[0], SS10_EB[0]);
    println!("EB SS mode 1, 8 elements: rel err {e8:e}");
    assert!(e8 > 0.0 && e8 < 1e-4, "{e8:e}");
    // h⁴: halving h divides the error by 16 (asymptotic; accept 14–18)
    let e4 = rel(
        simply_supported("euler-bernoulli", 0.01, 0.64, 4)[0],
        SS10_EB[0],
    );
    let e16 = rel(
        simply_supported("euler-bernoulli", 0.01, 0.64, 16)[1],
        SS10_EB[1],
    );
    let e8b = rel(f8[1], SS10_EB[1]);
    println!("EB SS ratios: mode1 {:.3}, mode2 {:.3}", e4 / e8, e8b / e16);
    assert!((14.0..18.0).contains(&(e4 / e8)), "{}", e4 / e8);
    assert!((14.0..18.0).contains(&(e8b / e16)), "{}", e8b / e16);
    // modes 1–4 at 32 elements: error ≈ e8·(8m/32)⁴ ≤ e8 ≈ 1.6e-5 for m ≤ 4
    let f32 = simply_supported("euler-bernoulli", 0.01, 0.64, 32);
    for (f, r) in f32.iter().zip(SS10_EB) {
        let e = rel(*f, r);
        assert!(e > 0.0 && e < EB32_TOL, "{f} vs {r}");
    }
}

#[test]
fn ss_timoshenko_d10() {
    let f = simply_supported("timoshenko", 0.01, 0.64, 32);
    let errs: Vec<f64> = f.iter().zip(SS10_TIM).map(|(a, b)| rel(*a, b)).collect();
    println!("Timoshenko SS d=10mm, 32 el: {errs:?}");
    assert!(errs[0].abs() < 1e-5, "{errs:?}");
    assert!(errs[3].abs() < 2e-3, "{errs:?}");
}

/// d = 50 mm, L = 0.5 m (shear matters): the theories differ by 1 %, so each
/// switch is tested against its own closed form at 32 elements.
#[test]
fn ss_theories_d50() {
    let eb = simply_supported("euler-bernoulli", 0.05, 0.5, 32);
    let ray = simply_supported("rayleigh", 0.05, 0.5, 32);
    let tim = simply_supported("timoshenko", 0.05, 0.5, 32);
    println!(
        "d50: EB {:e}, Rayleigh {:e}",
        rel(eb[0], 406.22318),
        rel(ray[0], 404.97605)
    );
    assert!(rel(eb[0], 406.22318).abs() < 1e-6);
    assert!(rel(ray[0], 404.97605).abs() < 1e-6);
    let want = [401.40438, 1552.50924, 3322.41043, 5558.42408];
    let errs: Vec<f64> = tim.iter().zip(want).map(|(a, b)| rel(*a, b)).collect();
    println!("d50 Timoshenko 32 el: {errs:?}");
    assert!(errs[0].abs() < 1e-5, "{errs:?}");
    assert!(errs[3].abs() < 2e-3, "{errs:?}");
}

/// The Timoshenko element converges as h² or better: the mode-4 error
/// falls by ≥ 3.5 when h halves (16 → 32 elements).
#[test]
fn timoshenko_convergence_order() {
    let want = 5558.42408;
    let e16 = rel(simply_supported("timoshenko", 0.05, 0.5, 16)[3], want).abs();
    let e32 = rel(simply_supported("timoshenko", 0.05, 0.5, 32)[3], want).abs();
    println!(
        "Timoshenko mode 4: e16 {e16:e}, e32 {e32:e}, ratio {:.2}",
        e16 / e32
    );
    assert!(e16 / e32 > 3.5, "{}", e16 / e32);
}

#[test]
fn free_free_euler_bernoulli() {
    let sys = assemble(&beam("euler-bernoulli", 0.01, 0.64, 32, "")).unwrap();
    // 2 rigid-body pairs (translation, rotation per plane)
    let f = paired_frequencies_hz(&sys.k, &sys.m, 2);
    let want = [112.40996, 309.86237, 607.45414, 1004.15255];
    for (a, b) in f.iter().zip(want) {
        let e = rel(*a, b);
        assert!(e > 0.0 && e < EB32_TOL, "{a} vs {b}");
    }
}

#[test]
fn euler_bernoulli_on_end_springs() {
    let bearings = "[[bearings]]\nnode = 1\nk = 2e5\n[[bearings]]\nz = 0.64\nk = 2e5\n";
    let sys = assemble(&beam("euler-bernoulli", 0.01, 0.64, 32, bearings)).unwrap();
    let f = paired_frequencies_hz(&sys.k, &sys.m, 0);
    let want = [47.73895, 169.76388, 314.29198, 469.99654];
    for (a, b) in f.iter().zip(want) {
        let e = rel(*a, b);
        assert!(e > 0.0 && e < EB32_TOL, "{a} vs {b}");
    }
}
