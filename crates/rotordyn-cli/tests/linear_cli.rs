//! The linear commands and `run --no-faults` end to end (issue 17).
//!
//! - `modal --speed 0` on the model that hung (paper rotor, 32 Rayleigh
//!   elements, undamped bearings) returns; its frequencies equal those of the
//!   general eigen-route at 1e-9 rpm to 1e-8 + 2δ relative (δ: the splitting
//!   the general route shows inside each repeated pair; see
//!   `rotordyn-linear/tests/conservative.rs`); the JSON carries rad/s and
//!   cycles per minute besides Hz (2π f and 60 f, to rounding).
//! - the linearisation line appears only on models with a looseness support.
//! - `run --no-faults` and `sweep --no-faults` on the paper preset: the steady
//!   orbit (1X amplitude) of the linear system equals the frequency-domain
//!   unbalance response (`unbalance`), to 1e-4 (VALIDATION.md L1: Newmark
//!   steady state at ≥ 200 steps/rev).
//! - `critical`'s default range against ROSS's 8th frequency at rest;
//!   `matrices`' load vectors against ROSS's total mass and the model's
//!   unbalance; `campbell` on ROSS's example rotor against `modal`.

mod common;
use common::*;
use serde_json::Value;

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn preset(name: &str) -> String {
    let o = rotordyn(&["preset", name]);
    assert!(o.status.success());
    String::from_utf8(o.stdout).unwrap()
}

fn json(args: &[&str]) -> Value {
    let o = rotordyn(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn modal_at_rest_undamped_returns_with_units() {
    let dir = scratch("linear", "hang");
    let text = preset("paper-ross")
        .replace("theory = \"timoshenko\"", "theory = \"rayleigh\"")
        .replace("elements = 4", "elements = 32")
        .replace("\nc = 2e3", "\nc = 0.0");
    assert_eq!(text.matches("\nc = 0.0").count(), 3);
    let file = write(&dir, "hang32.toml", &text);
    let at_rest = json(&["modal", &file, "--speed", "0", "--json"]);
    let slow = json(&["modal", &file, "--speed", "1e-9", "--json"]);
    let (a, b) = (
        at_rest["modes"].as_array().unwrap(),
        slow["modes"].as_array().unwrap(),
    );
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap();
    for k in (0..8).step_by(2) {
        let (g0, g1) = (f(&b[k], "wd_hz"), f(&b[k + 1], "wd_hz"));
        let split = rel(g0, g1);
        for m in [&a[k], &a[k + 1]] {
            let e = rel(f(m, "wd_hz"), 0.5 * (g0 + g1));
            assert!(
                e < 1e-8 + 2.0 * split,
                "mode {k}: {} vs {g0}/{g1}",
                f(m, "wd_hz")
            );
            assert_eq!(f(m, "damping_ratio"), 0.0);
        }
    }
    for m in a {
        let hz = f(m, "wd_hz");
        assert!(rel(f(m, "wd_rad_s"), 2.0 * std::f64::consts::PI * hz) < 1e-15);
        assert!(rel(f(m, "wd_rpm"), 60.0 * hz) < 1e-15);
        assert!(rel(f(m, "wn_rad_s"), 2.0 * std::f64::consts::PI * f(m, "wn_hz")) < 1e-15);
    }
    // Text output: no looseness on this model, so no linearisation line.
    let o = rotordyn(&["modal", &file, "--speed", "0"]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(!out.contains("linearisation"), "{out}");
    assert!(!out.contains("-0.00000"), "{out}");
    let o = rotordyn(&["modal", "paper"]);
    assert!(String::from_utf8(o.stdout)
        .unwrap()
        .contains("linearisation: closed"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_without_faults_is_the_linear_response() {
    let dir = scratch("linear", "nofaults");
    let out = dir.join("run");
    let o = rotordyn(&[
        "run",
        "paper",
        "--no-faults",
        "--revs",
        "60",
        "--discard",
        "40",
        "--csv",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("faults: off"), "{text}");
    let mut rd = csv::Reader::from_path(out.join("probes.csv")).unwrap();
    let hdr = rd.headers().unwrap().clone();
    let col = hdr.iter().position(|h| h.starts_with("node4.x")).unwrap();
    let x: Vec<f64> = rd
        .records()
        .map(|r| r.unwrap()[col].parse::<f64>().unwrap())
        .collect();
    let amp = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let ub = json(&[
        "unbalance",
        "paper",
        "--speeds",
        "4500",
        "--nodes",
        "4",
        "--json",
        "--out",
        dir.join("ub").to_str().unwrap(),
    ]);
    let want = ub["nodes"][0]["amplitude_x_m"][0].as_f64().unwrap();
    println!("node4.x amplitude: transient {amp:.6e} m, harmonic {want:.6e} m");
    assert!(rel(amp, want) < 1e-4, "{amp} vs {want}");
    // No fault element was left: no force-law state times in the summary.
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        s["solver"]["state_time"]
            .as_array()
            .is_none_or(|a| a.is_empty()),
        "{}",
        s["solver"]["state_time"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// ROSS 2.3.0 reference (`paper_rotor_modal_n4.json`), or `None` (skip).
fn ross() -> Option<Value> {
    let p = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/reference/ross/paper_rotor_modal_n4.json");
    match std::fs::read_to_string(&p) {
        Ok(t) => Some(
            serde_json::from_str(
                &t.replace("-Infinity", "-1e308")
                    .replace("Infinity", "1e308"),
            )
            .unwrap(),
        ),
        Err(_) => {
            assert!(
                std::env::var_os("ROTORDYN_REQUIRE_REFERENCE").is_none(),
                "reference data {} missing, and ROTORDYN_REQUIRE_REFERENCE is set (CI needs ../shared beside the clone)",
                p.display()
            );
            println!("SKIP: {} absent", p.display());
            None
        }
    }
}

/// `critical` searches to 1.25 × 60·f of the 8th (highest tracked) mode at
/// rest — ROSS: 598.2256468 Hz for `paper-ross` (n4_damped) → 44866.9 rpm —
/// and says when `--max-rpm` cuts that range.
#[test]
fn critical_range_follows_the_highest_tracked_mode() {
    let Some(r) = ross() else { return };
    let f8 = r["cases"]["n4_damped"]["0rpm"]["modes"][7]["wd_hz"]
        .as_f64()
        .unwrap();
    let want = 1.25 * 60.0 * f8;
    let o = rotordyn(&["critical", "paper-ross"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains(&format!("up to {want:.0} rpm")),
        "want {want:.0}: {out}"
    );
    assert!(out.contains("range: up to 1.25"), "{out}");
    assert!(!out.contains("linearisation"), "{out}");
    let o = rotordyn(&["critical", "paper-ross", "--max-rpm", "9000"]);
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.contains("range cut"), "{out}");
    let o = rotordyn(&["critical", "paper-ross", "--max-rpm=0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--max-rpm"));
}

/// `matrices` exports the load vectors: gravity sums to −g × the total mass
/// (ROSS: 1.55189179300192 kg for the paper rotor), the unbalance phasor is
/// U e^{iφ} on x and −i U e^{iφ} on y at the disks (model input, φ = 0).
#[test]
fn matrices_export_load_vectors() {
    let Some(r) = ross() else { return };
    let dir = scratch("linear", "matrices");
    let text = preset("paper-ross").replace("enabled = false", "enabled = true");
    let file = write(&dir, "g.toml", &text);
    let out = dir.join("m");
    let o = rotordyn(&[
        "matrices",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--speed",
        "4500",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("matrices.json")).unwrap()).unwrap();
    let v = |k: &str| -> Vec<f64> {
        j[k].as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let names: Vec<String> = j["dofs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["name"].as_str().unwrap().to_string())
        .collect();
    let gsum: f64 = v("gravity_n").iter().sum();
    let mass = r["cases"]["n4_damped"]["total_mass"].as_f64().unwrap();
    assert!(
        rel(-gsum, 9.80665 * mass) < 1e-12,
        "{gsum} vs {}",
        -9.80665 * mass
    );
    let (ure, uim) = (v("unbalance_re_kg_m"), v("unbalance_im_kg_m"));
    let (fre, fim) = (v("unbalance_force_re_n"), v("unbalance_force_im_n"));
    let w = 4500.0 * std::f64::consts::PI / 30.0;
    for (i, name) in names.iter().enumerate() {
        let (er, ei) = match name.as_str() {
            "node2.x" | "node4.x" => (156e-6, 0.0),
            "node2.y" | "node4.y" => (0.0, -156e-6),
            _ => (0.0, 0.0),
        };
        assert_eq!((ure[i], uim[i]), (er, ei), "{name}");
        assert!(
            (fre[i] - w * w * er).abs() <= 1e-15 * w * w * 156e-6,
            "{name}"
        );
        assert!(
            (fim[i] - w * w * ei).abs() <= 1e-15 * w * w * 156e-6,
            "{name}"
        );
    }
    for f in ["F_gravity.npy", "U_re.npy", "U_im.npy"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `campbell` on ROSS's example rotor (anisotropic bearings) at 0, 20 and
/// 40 rad/s: tracks 8–11 continue to the modes `modal` gives at 20 rad/s
/// (2036.1, 2060.3, 2592.4, 2622.2 rad/s; they used to jump to ~19,036
/// rad/s), and no track warning is printed.
#[test]
fn campbell_tracks_the_ross_example_rotor() {
    let dir = scratch("linear", "campbell");
    let text = include_str!("../../rotordyn-linear/tests/data/ross_example.toml");
    let file = write(&dir, "ross_example.toml", text);
    let rpm20 = 20.0 * 30.0 / std::f64::consts::PI;
    let speeds = format!("0,{rpm20},{}", 2.0 * rpm20);
    let out = dir.join("c");
    let o = rotordyn(&[
        "campbell",
        &file,
        "--speeds",
        &speeds,
        "--modes",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("campbell-track"), "{err}");
    let mut rd = csv::Reader::from_path(out.join("campbell.csv")).unwrap();
    let hdr = rd.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
    for (t, want) in (8..12).zip([2036.1, 2060.3, 2592.4, 2622.2]) {
        let c = hdr
            .iter()
            .position(|h| h == format!("mode{t} f [Hz]"))
            .unwrap();
        let f: f64 = rows[1][c].parse().unwrap();
        let w = f * 2.0 * std::f64::consts::PI;
        assert!((w - want).abs() < 0.05, "track {t}: {w} vs {want} rad/s");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `sweep --no-faults`: each point is the linear system; its 1X amplitude at
/// the observed DOF equals the frequency-domain unbalance response (1e-4, as
/// for `run --no-faults`), and the manifest records the switch.
#[test]
fn sweep_without_faults_is_the_linear_response() {
    let dir = scratch("linear", "sweep");
    let out = dir.join("s");
    let o = rotordyn(&[
        "sweep",
        "paper",
        "--param",
        "speed=4000,4500",
        "--observe",
        "node4.x",
        "--no-faults",
        "--revs",
        "60",
        "--discard",
        "40",
        "--figures",
        "none",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(manifest["settings"]["no_faults"], Value::Bool(true));
    let journal = std::fs::read_to_string(out.join("journal.jsonl")).unwrap();
    let mut seen = 0;
    for line in journal.lines() {
        let Ok(rec) = serde_json::from_str::<Value>(line) else {
            continue;
        };
        let r = &rec["record"];
        let (Some(v), Some(a1)) = (r["values"][0].as_f64(), r["orders"][0].as_f64()) else {
            continue;
        };
        let ub = json(&[
            "unbalance",
            "paper",
            "--speeds",
            &v.to_string(),
            "--nodes",
            "4",
            "--json",
            "--out",
            dir.join("ub").to_str().unwrap(),
        ]);
        let want = ub["nodes"][0]["amplitude_x_m"][0].as_f64().unwrap();
        println!("{v} rpm: sweep 1X {a1:.6e} m, harmonic {want:.6e} m");
        assert!(rel(a1, want) < 1e-4, "{v} rpm: {a1} vs {want}");
        seen += 1;
    }
    assert_eq!(seen, 2, "two journaled points expected");
    let _ = std::fs::remove_dir_all(&dir);
}
