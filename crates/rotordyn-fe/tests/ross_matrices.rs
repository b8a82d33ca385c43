//! VALIDATION.md L4: the seed rotor's global matrices against ROSS 2.3.0
//! (`shared/reference/ross/paper_rotor_matrices_n4.json`), preset
//! `paper-ross`, entry by entry.
//!
//! Tolerance: both sides evaluate the same closed-form element (Friswell
//! Ch. 5 / ROSS `ShaftElement`) in double precision, so entries agree to a
//! few ulps of the largest entry of their matrix; we allow 1e-12·max|A| +
//! 1e-9·|a_ij| (the reference is printed with 17 significant digits).

use rotordyn_fe::assemble;
use rotordyn_model::presets;
use serde_json::Value;
use std::path::PathBuf;

fn reference() -> Option<Value> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/reference/ross/paper_rotor_matrices_n4.json");
    match std::fs::read_to_string(&p) {
        Ok(t) => Some(serde_json::from_str(&t).expect("reference JSON parses")),
        Err(_) => {
            assert!(
                std::env::var_os("ROTORDYN_REQUIRE_REFERENCE").is_none(),
                "reference data {} missing, and ROTORDYN_REQUIRE_REFERENCE is set (CI needs ../shared beside the clone)",
                p.display()
            );
            println!("SKIP: reference folder absent ({})", p.display());
            None
        }
    }
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn compare(name: &str, ours: &faer::Mat<f64>, theirs: &[Vec<f64>]) {
    assert_eq!(ours.nrows(), theirs.len(), "{name} size");
    let max = theirs.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut worst = 0.0f64;
    for (i, row) in theirs.iter().enumerate() {
        for (j, &t) in row.iter().enumerate() {
            let o = ours[(i, j)];
            let tol = 1e-12 * max + 1e-9 * t.abs();
            assert!(
                (o - t).abs() <= tol,
                "{name}[{i},{j}]: ours {o:e} vs ROSS {t:e} (tol {tol:e})"
            );
            worst = worst.max((o - t).abs() / max);
        }
    }
    println!("{name}: max |diff| / max|entry| = {worst:e}");
}

#[test]
fn paper_ross_matrices_match_ross_entry_by_entry() {
    let Some(r) = reference() else { return };
    let model = presets::get("paper-ross").expect("preset parses");
    let sys = assemble(&model).expect("assembles");
    assert_eq!(sys.n_dofs(), 20);
    compare("M", &sys.m, &matrix(&r["M"]));
    compare("K", &sys.k, &matrix(&r["K"]));
    compare("C", &sys.c, &matrix(&r["C"]));
    compare("G", &sys.g, &matrix(&r["G"]));
}

/// The reference's disk m, Id, Ip (ROSS `DiskElement.from_geometry`), to
/// 1e-12 relative (same closed form).
#[test]
fn ross_disk_inertia() {
    let Some(r) = reference() else { return };
    let model = presets::get("paper-ross").unwrap();
    let (m, id, ip) = model.disk_inertia(0).unwrap();
    for (ours, key) in [(m, "m"), (id, "Id"), (ip, "Ip")] {
        let t = r["disk"][key].as_f64().unwrap();
        assert!((ours / t - 1.0).abs() < 1e-12, "{key}: {ours} vs {t}");
    }
}

/// The reference's shaft element constants φ, κ, A, Ie, m (1e-12 relative).
#[test]
fn ross_shaft_element_constants() {
    let Some(r) = reference() else { return };
    let se = &r["shaft_element"];
    let model = presets::get("paper-ross").unwrap();
    let mesh = model.mesh();
    let el = &mesh.elements[0];
    let mat = &model.materials[0];
    let kappa = rotordyn_model::shear_coefficient(
        model.shaft.shear_coefficient,
        mat.poisson(),
        el.outer_diameter,
        el.inner_diameter,
    );
    let phi = 12.0 * mat.e * el.second_moment()
        / (kappa * mat.shear_modulus() * el.area() * el.length.powi(2));
    let checks = [
        (el.length, "L"),
        (kappa, "kappa"),
        (phi, "phi"),
        (el.area(), "A"),
        (el.second_moment(), "Ie"),
        (mat.rho * el.area() * el.length, "m"),
        (mat.shear_modulus(), "G_s"),
    ];
    for (ours, key) in checks {
        let t = se[key].as_f64().unwrap();
        assert!((ours / t - 1.0).abs() < 1e-12, "{key}: {ours} vs {t}");
    }
}
