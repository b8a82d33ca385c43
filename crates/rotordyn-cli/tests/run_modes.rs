//! `rotordyn run --modes N` / `rotordyn sweep --modes N`: the Craig–Bampton
//! reduction through the binary, on the paper preset made cheap (6
//! revolutions, 2 discarded, 128 steps/rev). The 21-DOF preset keeps 9 DOFs
//! physically (rub x, y, pedestal y, x and y at the three bearings), so
//! N ≤ 12.

use std::path::PathBuf;
use std::process::Output;

mod common;
use common::rotordyn;

fn scratch(name: &str) -> PathBuf {
    common::scratch("modes", name)
}

const CHEAP: [&str; 6] = ["--revs", "6", "--discard", "2", "--steps-per-rev", "128"];

/// `rotordyn` with `args` followed by the cheap run settings.
fn rotordyn_cheap(args: &[&str]) -> Output {
    rotordyn(&[args, &CHEAP[..]].concat())
}

#[test]
fn run_reports_the_reduction_in_its_summary() {
    let out = scratch("run");
    let o = rotordyn_cheap(&[
        "run",
        "paper",
        "--out",
        &out.to_string_lossy(),
        "--modes",
        "5",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("reduction: craig-bampton with 9 physical DOFs + 5 fixed-interface modes"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(v["settings"]["reduction"], 5);
    let red = &v["solver"]["reduction"];
    assert_eq!(red["method"], "craig-bampton");
    assert_eq!(red["full_dofs"], 21);
    assert_eq!(red["boundary_dofs"], 9);
    assert_eq!(red["modes"], 5);
    assert_eq!(red["reduced_dofs"], 14);
    assert!(red["highest_mode_hz"].as_f64().unwrap() > red["lowest_mode_hz"].as_f64().unwrap());
    // full runs carry no reduction entry
    let full = scratch("run-full");
    let o = rotordyn_cheap(&["run", "paper", "--out", &full.to_string_lossy()]);
    assert!(o.status.success());
    let text = std::fs::read_to_string(full.join("summary.json")).expect("summary.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    assert!(
        v["settings"].get("reduction").is_none(),
        "{}",
        v["settings"]
    );
    assert!(v["solver"].get("reduction").is_none());
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&full);
}

#[test]
fn mode_counts_out_of_range_are_bad_input() {
    let out = scratch("bad");
    for (modes, fragment) in [("0", "--modes 0"), ("13", "--modes 13: must be in [1, 12]")] {
        let o = rotordyn_cheap(&[
            "run",
            "paper",
            "--out",
            &out.to_string_lossy(),
            "--modes",
            modes,
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--modes {modes}: {stderr}");
        assert!(stderr.contains(fragment), "--modes {modes}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn sweep_passes_modes_to_every_point() {
    // the cheap two-point sweep with `extra` into the folder `name`
    let sweep = |extra: &[&str], name: &str| -> (Output, PathBuf) {
        let out = scratch(name);
        let dir = out.to_string_lossy().to_string();
        let base = [
            "sweep",
            "paper",
            "--param",
            "speed=4000,4500",
            "--observe",
            "node4.y",
            "--figures",
            "none",
            "--quiet",
            "--out",
            &dir,
        ];
        (rotordyn_cheap(&[&base[..], extra].concat()), out)
    };
    // its manifest (sweep.json)
    let manifest_of = |extra: &[&str], name: &str| -> serde_json::Value {
        let (o, out) = sweep(extra, name);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let manifest = std::fs::read_to_string(out.join("sweep.json")).expect("sweep.json");
        let _ = std::fs::remove_dir_all(&out);
        serde_json::from_str(&manifest).expect("JSON")
    };
    let v = manifest_of(&["--modes", "12"], "sweep");
    assert_eq!(v["settings"]["modes"], 12, "{}", v["settings"]);
    assert_eq!(v["settings"]["transient"]["reduction"], 12);
    // the propagator reaches the points' settings (and so the sweep's identity)
    let v = manifest_of(&["--propagator", "physical"], "sweep-phys");
    assert_eq!(v["settings"]["transient"]["propagator"], "physical");
    // out of range for the sweep too, before any point runs
    let (o, bad) = sweep(&["--modes", "40"], "sweep-bad");
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&bad);
}

/// `--propagator`: the summary names the propagator that ran (modal by
/// default on the paper preset, physical when asked, and physical with the
/// reason under `--modes`); `--propagator modal --modes 5` is refused with
/// the reason; an unknown value is a usage error naming the allowed ones.
#[test]
fn run_reports_and_honours_the_propagator() {
    let propagator_of = |extra: &[&str], name: &str| -> String {
        let out = scratch(name);
        let dir = out.to_string_lossy();
        let args = [&["run", "paper", "--out", &dir][..], extra].concat();
        let o = rotordyn_cheap(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stdout = String::from_utf8_lossy(&o.stdout);
        let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
        let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        let p = v["solver"]["propagator"]
            .as_str()
            .expect("propagator")
            .to_string();
        assert!(stdout.contains(&format!("propagator: {p}")), "{stdout}");
        p
    };
    assert!(propagator_of(&[], "prop-auto").starts_with("modal ("));
    assert_eq!(
        propagator_of(&["--propagator", "physical"], "prop-phys"),
        "physical (requested)"
    );
    let reduced = propagator_of(&["--modes", "5"], "prop-red");
    assert!(
        reduced.starts_with("physical") && reduced.contains("reduced"),
        "{reduced}"
    );
    let out = scratch("prop-bad");
    let o = rotordyn_cheap(&[
        "run",
        "paper",
        "--out",
        &out.to_string_lossy(),
        "--propagator",
        "modal",
        "--modes",
        "5",
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("propagator"));
    let o = rotordyn_cheap(&[
        "run",
        "paper",
        "--out",
        &out.to_string_lossy(),
        "--propagator",
        "fast",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("allowed values are auto, modal, physical"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
