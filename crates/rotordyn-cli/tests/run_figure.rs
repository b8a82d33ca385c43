//! `rotordyn run` draws its 4-panel figure by default, at the observed DOF
//! (README: "4-panel figure"); `--no-figure` leaves it out and changes no
//! other byte; `--figure nodeN` moves the observation and the figure.

use std::path::Path;

mod common;

fn run(out: &Path, extra: &[&str]) -> String {
    let o = out.to_string_lossy().into_owned();
    // the preset's 200 revolutions (100 kept): period-1 at 4500 rpm
    let mut args = vec!["run", "paper", "--speed", "4500", "--out", &o];
    args.extend_from_slice(extra);
    let r = common::rotordyn(&args);
    assert!(
        r.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    String::from_utf8_lossy(&r.stdout).into_owned()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn run_draws_the_figure_of_the_observed_dof_unless_told_not_to() {
    let root = common::scratch("run-figure", "default");
    let (with, without, moved) = (root.join("with"), root.join("without"), root.join("node6"));
    run(&with, &[]);
    run(&without, &["--no-figure"]);
    run(&moved, &["--figure", "node6"]);

    // the default figure sits at the DOF the summary says was observed
    let s = summary(&with);
    let dof = s["observe"]["dof"].as_str().unwrap().to_string();
    let node = dof.split('.').next().unwrap();
    let figure = |dir: &Path, node: &str| {
        [
            dir.join(format!("figure-{node}.svg")),
            dir.join(format!("figure-{node}.png")),
        ]
    };
    for f in figure(&with, node) {
        let len = std::fs::metadata(&f).map(|m| m.len()).unwrap_or(0);
        assert!(len > 1000, "{}: {len} bytes", f.display());
    }
    // the SVG names the observed DOF and the run's verdict (from the summary)
    let svg = std::fs::read_to_string(&figure(&with, node)[0]).unwrap();
    let verdict = s["classification"]["verdict"]["period"]
        .as_u64()
        .map(|p| format!("period-{p}"))
        .expect("a period verdict at 4500 rpm");
    assert!(
        svg.contains(&format!("4500 rpm, {dof}")),
        "no `{dof}` in the figure"
    );
    assert!(svg.contains(&verdict), "no `{verdict}` in the figure");

    // --no-figure: the same folder without the two figure files, byte for byte
    let (a, b) = (names(&with), names(&without));
    let figures: Vec<String> = vec![format!("figure-{node}.png"), format!("figure-{node}.svg")];
    let mut expected = a.clone();
    expected.retain(|n| !figures.contains(n));
    assert_eq!(b, expected);
    for n in &b {
        assert_eq!(
            std::fs::read(with.join(n)).unwrap(),
            std::fs::read(without.join(n)).unwrap(),
            "{n} differs with --no-figure"
        );
    }

    // --figure node6: observed and drawn there
    assert_eq!(summary(&moved)["observe"]["dof"], "node6.y");
    for f in figure(&moved, "node6") {
        assert!(f.exists(), "{} missing", f.display());
    }
    assert!(!figure(&moved, node)[0].exists() || node == "node6");
    let _ = std::fs::remove_dir_all(&root);
}
