//! `rotordyn bands RUN_FOLDER` without `--column` analyses the DOF the run
//! observed (`summary.json`'s `observe.dof`): the band energies equal those
//! of the same probe named with `--column`, and those of the run's own
//! `probes.csv` column (a second reader of the same samples: text instead
//! of Parquet). A folder without `summary.json` asks for `--column`.

mod common;

fn energies(args: &[&str]) -> (String, Vec<f64>) {
    let o = common::rotordyn(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let e = v["analysis"]["energies"]["bands"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["ratio"].as_f64().unwrap())
        .collect();
    (v["column"].as_str().unwrap().to_string(), e)
}

#[test]
fn a_run_folder_defaults_to_its_observed_probe() {
    let dir = common::scratch("bands", "run-folder");
    let run = dir.join("run");
    let r = run.to_str().unwrap();
    let o = common::rotordyn(&["run", "paper", "--csv", "--no-figure", "--out", r]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    let dof = summary["observe"]["dof"].as_str().unwrap().to_string();
    assert_eq!(dof, "node4.y", "the paper preset observes the disk's y");

    let (col, default) = energies(&["bands", r, "--json"]);
    let (named_col, named) = energies(&["bands", r, "--column", &dof, "--json"]);
    assert!(col.starts_with(&dof), "{col}");
    assert_eq!(col, named_col);
    assert_eq!(default, named);
    let csv = run.join("probes.csv");
    let header = format!("{dof} [m]");
    let (_, from_csv) = energies(&[
        "bands",
        csv.to_str().unwrap(),
        "--column",
        &header,
        "--json",
    ]);
    assert_eq!(default.len(), 16);
    for (a, b) in default.iter().zip(&from_csv) {
        assert!((a - b).abs() <= 1e-12, "{a} vs {b}");
    }
    // another probe gives other energies: the default is not any column
    let (_, other) = energies(&["bands", r, "--column", "node6.y", "--json"]);
    assert_ne!(default, other);

    std::fs::remove_file(run.join("summary.json")).unwrap();
    let o = common::rotordyn(&["bands", r]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("summary.json") && err.contains("--column"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
