//! Invariants over random geometry (proptest): M and K symmetric, G
//! skew-symmetric, M positive definite (Cholesky succeeds), K positive
//! semi-definite with bearings (qᵀKq ≥ 0 on random q). Symmetry is exact by
//! construction (each element block is written symmetrically), so the
//! tolerance is 1e-14 of the largest entry.

mod common;
use proptest::prelude::*;
use rotordyn_fe::assemble;
use rotordyn_model::Model;

fn model_text(sections: &[(f64, f64, f64, usize)], theory: &str, disk_od: f64, kxy: f64) -> String {
    let mut s = String::from(
        "[operating]\nspeed_rpm = 1000.0\n[[materials]]\nname = \"s\"\nE = 2.1e11\nrho = 7800.0\nnu = 0.29\n",
    );
    s += &format!("[shaft]\nmaterial = \"s\"\ntheory = \"{theory}\"\n");
    for (l, od, frac, n) in sections {
        s += &format!(
            "[[shaft.sections]]\nlength = {l}\nouter_diameter = {od}\ninner_diameter = {}\nelements = {n}\n",
            od * frac
        );
    }
    s += &format!("[[disks]]\nnode = 2\nwidth = 0.02\nbore = 0.0\nouter_diameter = {disk_od}\n");
    s += &format!(
        "[[bearings]]\nnode = 1\nkxx = 1e6\nkyy = 2e6\nkxy = {kxy}\nkyx = {kxy}\nc = 100.0\n"
    );
    s += "[[bearings]]\nnode = 3\nk = 1e6\n";
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn matrices_have_their_symmetries(
        secs in prop::collection::vec((0.05f64..0.5, 0.01f64..0.1, 0.0f64..0.9, 2usize..5), 1..4),
        theory in prop::sample::select(vec!["timoshenko", "rayleigh", "euler-bernoulli"]),
        disk_od in 0.1f64..0.4,
        kxy in -5e5f64..5e5,
        q in prop::collection::vec(-1.0f64..1.0, 64),
    ) {
        let text = model_text(&secs, theory, disk_od, kxy);
        let model = Model::from_toml_str(&text, "prop.toml").unwrap();
        let s = assemble(&model).unwrap();
        let n = s.n_dofs();
        for (name, a, sign) in [("M", &s.m, 1.0), ("K", &s.k, 1.0), ("C", &s.c, 1.0), ("G", &s.g, -1.0)] {
            let max = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).fold(0.0f64, |m, (i, j)| m.max(a[(i, j)].abs()));
            for i in 0..n {
                for j in 0..n {
                    prop_assert!((a[(i, j)] - sign * a[(j, i)]).abs() <= 1e-14 * max, "{} ({}, {})", name, i, j);
                }
            }
        }
        let _ = common::cholesky(&s.m); // panics if not positive definite
        let qk: f64 = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| q[i % 64] * s.k[(i, j)] * q[j % 64]).sum();
        let kmax = (0..n).fold(0.0f64, |m, i| m.max(s.k[(i, i)]));
        prop_assert!(qk >= -1e-9 * kmax, "qKq = {}", qk);
    }
}

/// No panic on user input: the `paper` text with one line deleted, or one
/// number replaced by an arbitrary value (negative, zero, huge, NaN, inf),
/// either parses, validates and assembles, or returns a one-line error.
fn mutated(line: usize, value: Option<f64>) -> String {
    let text = rotordyn_model::presets::toml("paper").unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let i = line % lines.len();
    let mut out = Vec::new();
    for (j, l) in lines.iter().enumerate() {
        if j != i {
            out.push(l.to_string());
        } else if let Some(v) = value {
            match l.split_once('=') {
                Some((k, _)) => {
                    let v = if v.is_nan() {
                        "nan".to_string()
                    } else if v.is_infinite() {
                        if v > 0.0 {
                            "inf".into()
                        } else {
                            "-inf".into()
                        }
                    } else {
                        format!("{v:e}")
                    };
                    out.push(format!("{k}= {v}"));
                }
                None => out.push(l.to_string()),
            }
        }
    }
    out.join("\n")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn never_panics_on_mutated_input(
        line in 0usize..400,
        value in prop_oneof![
            Just(None),
            Just(Some(f64::NAN)),
            Just(Some(f64::INFINITY)),
            Just(Some(-1.0)),
            Just(Some(0.0)),
            Just(Some(1e300)),
            (-1e6f64..1e6).prop_map(Some),
        ],
    ) {
        let text = mutated(line, value);
        match Model::from_toml_str(&text, "mut.toml") {
            Ok(m) => {
                if let Err(e) = assemble(&m) {
                    prop_assert!(!e.to_string().contains('\n'));
                }
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.starts_with("mut.toml"), "{}", msg);
                prop_assert!(!msg.contains('\n'), "{}", msg);
            }
        }
    }
}
