//! VALIDATION.md L3: Friswell, Penny, Garvey, Lees, *Dynamics of Rotating
//! Machines* (2010), Ch. 5 examples at 0 rpm (undamped, so the speed-
//! dependent examples reduce to K φ = ω² M φ). Steel shaft 1.5 m, d = 50 mm,
//! 6 Timoshenko elements; E = 211 GPa, G = 81.2 GPa, ρ = 7810 kg/m³; disks
//! (annuli, bore 50 mm, width 70 mm) at 0.5 m (outer 280 mm) and 1.0 m
//! (outer 350 mm). The book prints 4–5 digits: tolerance rel 1e-3 (L3).
//!
//! The listed 650.41 rad/s is the same in 5.9.1 and 5.9.2 and at 4000 rpm:
//! it does not depend on the bearings or the speed: it is the torsional mode
//! (two-inertia estimate √(GJ/l·(1/Ip1 + 1/Ip2)) with GJ/l = 9.97e4 N·m/rad,
//! Ip1 = 0.33, Ip2 = 0.81 kg·m² gives ≈ 652 rad/s). A lateral model has no
//! counterpart, so it is left out of the comparison.

mod common;
use common::*;
use rotordyn_fe::assemble;
use rotordyn_model::Model;

fn model(bearings: &str, disks: &str) -> Model {
    let text = format!(
        r#"
[operating]
speed_rpm = 0.0
[[materials]]
name = "steel"
E = 211e9
rho = 7810.0
G = 81.2e9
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
    );
    Model::from_toml_str(&text, "friswell.toml").unwrap()
}

const DISKS: &str = "[[disks]]\nz = 0.5\nwidth = 0.07\nbore = 0.05\nouter_diameter = 0.28\n[[disks]]\nz = 1.0\nwidth = 0.07\nbore = 0.05\nouter_diameter = 0.35\n";

fn rad_s(m: &Model) -> Vec<f64> {
    let s = assemble(m).unwrap();
    eigenvalues(&s.k, &s.m)
        .into_iter()
        .map(|l| l.max(0.0).sqrt())
        .collect()
}

fn check(ours: &[f64], want: &[f64], what: &str) {
    for (i, (a, b)) in ours.iter().zip(want).enumerate() {
        let e = (a - b) / b;
        println!("{what} {}: {a:.3} vs {b} rel {e:e}", i + 1);
        assert!(e.abs() < 1e-3, "{what} mode {}: {a} vs {b}", i + 1);
    }
}

#[test]
fn ex_5_9_1_isotropic() {
    let m = model(
        "[[bearings]]\nz = 0.0\nk = 1e6\n[[bearings]]\nz = 1.5\nk = 1e6\n",
        DISKS,
    );
    check(&rad_s(&m), &[86.66, 86.66, 274.31, 274.31, 716.78], "5.9.1");
}

#[test]
fn ex_5_9_2_anisotropic() {
    let b = "[[bearings]]\nz = 0.0\nkxx = 1e6\nkyy = 8e5\n[[bearings]]\nz = 1.5\nkxx = 1e6\nkyy = 8e5\n";
    check(
        &rad_s(&model(b, DISKS)),
        &[82.65, 86.66, 254.52, 274.31, 679.49],
        "5.9.2",
    );
}

#[test]
fn ex_5_9_9_overhung() {
    let b = "[[bearings]]\nz = 0.0\nk = 1e7\n[[bearings]]\nz = 1.0\nk = 1e7\n";
    let d = "[[disks]]\nz = 1.5\nwidth = 0.07\nbore = 0.05\nouter_diameter = 0.35\n";
    let f = rad_s(&model(b, d));
    let pairs: Vec<f64> = f.chunks(2).map(|p| p[0]).collect();
    check(&pairs, &[90.14, 630.73, 830.43], "5.9.9");
}
