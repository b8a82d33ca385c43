//! `rotordyn continue` end to end on the paper rotor with its faults off
//! (`--no-faults`): the continued branch of a linear system is its
//! unbalance response, so every point's amplitude max|q| of the observed
//! DOF must equal |q̂| from `rotordyn-linear`'s frequency-domain solve
//! within the trapezoidal rule's O((ΩΔt)²) error (measured 5.6e-5 at 256
//! steps/rev, see rotordyn-transient's `shooting_linear`; allowed 10 ×
//! (ΩΔt)²/12) plus the grid sampling of the peak, 1 − cos(π/N). Every
//! point is stable (a damped linear system) and no bifurcation is found.
//! A bad `--param` is an input error (exit code 2) naming the flag.

mod common;
use common::*;

#[test]
fn linear_branch_equals_the_unbalance_response() {
    let out = scratch("continue", "linear");
    let o = rotordyn(&[
        "continue",
        "paper",
        "--no-faults",
        "--param",
        "speed=4000:5000",
        "--steps-per-rev",
        "256",
        "--observe",
        "node4.x",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let on_disk: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("branch.json")).unwrap()).unwrap();
    assert_eq!(summary, on_disk);
    let branches = summary["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 1, "{summary}");
    assert!(branches[0]["bifurcations"].as_array().unwrap().is_empty());
    for f in ["branch.parquet", "branch.svg", "branch.png"] {
        assert!(out.join(f).exists(), "{f}");
    }

    let table = rotordyn_io::Table::read_parquet(&out.join("branch.parquet")).unwrap();
    let col = |name: &str| match table.column(name) {
        Some(rotordyn_io::ColumnData::F64(v)) => v.clone(),
        other => panic!("{name}: {other:?}"),
    };
    let speeds = col("speed");
    let amps = col("amplitude [m]");
    let stable = match table.column("stable") {
        Some(rotordyn_io::ColumnData::Bool(v)) => v.clone(),
        other => panic!("stable: {other:?}"),
    };
    assert!(speeds.len() >= 3, "{speeds:?}");
    assert!(stable.iter().all(|&s| s));

    let model = rotordyn_model::presets::get("paper")
        .unwrap()
        .without_faults();
    let sys = rotordyn_fe::assemble(&model).unwrap();
    let obs = sys.dofs.index_by_name("node4.x").unwrap();
    let n = 256.0;
    let wh = 2.0 * std::f64::consts::PI / n;
    let tol = 10.0 * wh * wh / 12.0 + (1.0 - (std::f64::consts::PI / n).cos());
    for (&rpm, &amp) in speeds.iter().zip(&amps) {
        if !(4000.0..=5000.0).contains(&rpm) {
            continue; // the last point may lie just past the range
        }
        let omega = rpm * std::f64::consts::PI / 30.0;
        let q =
            rotordyn_linear::harmonic_response(&sys, omega, rotordyn_linear::Linearization::Closed)
                .unwrap();
        let reference = q[obs].norm();
        let rel = (amp - reference).abs() / reference;
        assert!(
            rel < tol,
            "{rpm} rpm: {amp} vs {reference} ({rel:e} > {tol:e})"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_bad_param_is_an_input_error() {
    let out = scratch("continue", "bad");
    for bad in ["speed=4000", "speed=4000:4000", "=1:2", "speed=a:b"] {
        let o = rotordyn(&[
            "continue",
            "paper",
            "--param",
            bad,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("--param"), "{bad}: {err}");
    }
    let o = rotordyn(&[
        "continue",
        "paper",
        "--param",
        "rub.nonexistent=1:2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
}
