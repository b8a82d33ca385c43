//! `rotordyn run --integrator reference`: the adaptive reference integrator
//! from the command line: Newmark's recorded displacements converge to its
//! at second order, the summary names it, and misuse is bad input (exit 2).

mod common;

use common::{rotordyn, scratch};

/// (propagator, every probe column) of a 3-revolution run of the paper
/// preset with `extra` flags.
fn probes(name: &str, extra: &[&str]) -> (String, Vec<Vec<f64>>) {
    let dir = scratch("reference-cli", name);
    let out = dir.to_string_lossy().to_string();
    let args = [
        &[
            "run",
            "paper",
            "--revs",
            "3",
            "--discard",
            "1",
            "--out",
            &out,
        ][..],
        extra,
    ]
    .concat();
    let o = rotordyn(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let name = v["solver"]["propagator"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    let table = rotordyn_io::Table::read_parquet(&dir.join("probes.parquet")).expect("probes");
    let cols = table
        .columns
        .iter()
        .filter(|c| c.name.ends_with(" [m]"))
        .map(|c| match &c.data {
            rotordyn_io::ColumnData::F64(v) => v.clone(),
            _ => panic!("{}: not f64", c.name),
        })
        .collect();
    let _ = std::fs::remove_dir_all(&dir);
    (name, cols)
}

/// Largest difference of the displacement probes at the grid points of
/// `coarse` (every `stride`-th point of `fine`), relative to the largest
/// displacement.
fn gap(coarse: &[Vec<f64>], fine: &[Vec<f64>], stride: usize) -> f64 {
    let scale = fine.iter().flatten().fold(0.0_f64, |a, &b| a.max(b.abs()));
    coarse
        .iter()
        .zip(fine)
        .flat_map(|(c, f)| {
            c.iter()
                .enumerate()
                .map(move |(i, &x)| (x - f[i * stride]).abs())
        })
        .fold(0.0_f64, f64::max)
        / scale
}

/// The reference (rtol 1e-10, 2048 steps/rev grid) against Newmark at
/// 512 and 1024 steps/rev on the displacement probes at the 512 grid:
/// Newmark's gap to it falls ×4 ± 1 per halving (second order; measured
/// ×3.3: at 512 steps/rev the pedestal's 4.8 kHz contact ringing has 8
/// steps per period, not yet the asymptotic range).
#[test]
fn newmark_converges_to_the_reference_integrator() {
    let (name, r) = probes(
        "ref",
        &[
            "--integrator",
            "reference",
            "--rtol",
            "1e-10",
            "--steps-per-rev",
            "2048",
        ],
    );
    assert!(name.starts_with("reference: Dormand–Prince"), "{name}");
    let (_, n512) = probes("nm512", &["--steps-per-rev", "512"]);
    let (_, n1024) = probes("nm1024", &["--steps-per-rev", "1024"]);
    let (e512, e1024) = (gap(&n512, &r, 4), gap(&n1024, &r, 2));
    println!("gap to the reference: 512 {e512:.3e}, 1024 {e1024:.3e}");
    assert!(e1024 < 1e-3, "{e1024:.3e}");
    assert!((e512 / e1024 - 4.0).abs() < 1.0, "{e512:.3e} / {e1024:.3e}");
}

#[test]
fn integrator_misuse_is_bad_input() {
    let dir = scratch("reference-cli", "bad");
    let out = dir.to_string_lossy().to_string();
    for (args, fragment) in [
        (&["--integrator", "rk45"][..], "--integrator rk45: must be"),
        (
            &["--rtol", "1e-9"][..],
            "--rtol applies to --integrator reference only",
        ),
        (
            &["--integrator", "reference", "--rtol", "1e-2"][..],
            "must be in [1e-13, 1e-3]",
        ),
        (
            &["--integrator", "reference", "--lyapunov"][..],
            "--lyapunov runs on the Newmark integrator",
        ),
    ] {
        let o = rotordyn(&[&["run", "paper", "--out", &out][..], args].concat());
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(fragment), "{args:?}: {stderr}");
    }
    assert!(!dir.exists(), "nothing written on bad input");
}
