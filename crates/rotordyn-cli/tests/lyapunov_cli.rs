//! `rotordyn run --lyapunov` / `rotordyn sweep --lyapunov`: the largest
//! Lyapunov exponent (two trajectories, Benettin) reaches the motion
//! classifier. On the paper preset: at 2000 rpm the orbit is period-1 and
//! must contract (λ < 0: a stable periodic orbit); at 5000 rpm the pedestal
//! (node 6) is chaotic by the 0-1 test and λ must be positive beyond the
//! classifier's 0.01 per revolution, as the verdict's reason then states.
//! (Until issue 15 this used 6000 rpm; there the preset is in full annular
//! rub with a 9 mm orbit, outside the contact law's validity, and gets no
//! verdict. 5000 rpm is within it.)
//! The chaos case runs with `--certify dt`: the verdict must be chaos at
//! Δt and Δt/2 (K ≥ 0.8 at both; measured 0.875 and 0.804, the second
//! close to the threshold) and the certificate certified.
//! Without the flag no exponent is computed.

use std::path::PathBuf;

mod common;
use common::rotordyn;

fn scratch(name: &str) -> PathBuf {
    common::scratch("lyap", name)
}

/// The classification in `run`'s summary for `args` (after `run paper`).
fn classification(name: &str, args: &[&str]) -> serde_json::Value {
    summary(name, args)["classification"].clone()
}

/// `run`'s summary for `args` (after `run paper`).
fn summary(name: &str, args: &[&str]) -> serde_json::Value {
    let out = scratch(name);
    let dir = out.to_string_lossy().to_string();
    let o = rotordyn(&[&["run", "paper", "--out", &dir][..], args].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let _ = std::fs::remove_dir_all(&out);
    v
}

#[test]
fn run_lyapunov_tells_a_stable_orbit_from_chaos() {
    // stable period-1 orbit: the separation contracts
    let c = classification("p1", &["--speed", "2000", "--lyapunov"]);
    assert_eq!(c["verdict"]["period"], 1, "{c}");
    let per_rev = c["numbers"]["lyapunov_per_rev"].as_f64().expect("λ given");
    assert!(per_rev < -0.01, "λ = {per_rev} per revolution");
    let l = &c["numbers"]["lyapunov"];
    assert_eq!(l["method"], "two-trajectory");
    // averaged over the kept revolutions: 100 of the preset's 200 at 2000 rpm
    let avg = l["averaging_time_s"].as_f64().unwrap();
    assert!((avg - 100.0 * 60.0 / 2000.0).abs() < 1e-9, "{avg}");
    // chaos at the pedestal: the 0-1 test and λ agree, and the verdict is
    // the same at Δt/2 (the certificate's convergence levels, issue 22)
    let s = summary(
        "chaos",
        &[
            "--speed",
            "5000",
            "--figure",
            "node6",
            "--revs",
            "300",
            "--discard",
            "100",
            "--lyapunov",
            "--certify",
            "dt",
        ],
    );
    let c = &s["classification"];
    assert_eq!(c["verdict"], "chaos", "{c}");
    let cert = &s["certificate"];
    assert_eq!(cert["verdict"], "chaos", "{cert}");
    assert_eq!(cert["outcome"], "certified", "{cert}");
    let levels = cert["convergence"]["levels"].as_array().expect("levels");
    assert_eq!(levels.len(), 2);
    assert_eq!(
        levels[1]["steps_per_rev"],
        2 * levels[0]["steps_per_rev"].as_u64().unwrap()
    );
    for l in levels {
        assert_eq!(l["verdict"], "chaos", "{l}");
        assert!(l["zero_one_k"].as_f64().unwrap() >= 0.8, "{l}");
    }
    let per_rev = c["numbers"]["lyapunov_per_rev"].as_f64().expect("λ given");
    assert!(per_rev > 0.01, "λ = {per_rev} per revolution");
    assert!(c["reason"].as_str().unwrap().contains("λ = "), "{c}");
    // no flag: no exponent
    let c = classification("none", &["--speed", "2000"]);
    assert!(c["numbers"]["lyapunov"].is_null(), "{c}");
}

#[test]
fn sweep_lyapunov_fills_the_column_and_the_identity() {
    let out = scratch("sweep");
    let dir = out.to_string_lossy().to_string();
    let o = rotordyn(&[
        "sweep",
        "paper",
        "--param",
        "speed=2000,5000",
        "--observe",
        "node6.y",
        "--revs",
        "300",
        "--discard",
        "100",
        "--lyapunov",
        "--figures",
        "none",
        "--quiet",
        "--out",
        &dir,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = rotordyn_io::Table::read_parquet(&out.join("sweep.parquet")).expect("sweep.parquet");
    let Some(rotordyn_io::ColumnData::F64(lam)) = t.column("lyapunov [1/s]") else {
        panic!("no lyapunov column");
    };
    assert_eq!(lam.len(), 2);
    assert!(lam[0] < 0.0 && lam[1] > 0.0, "{lam:?}");
    let manifest = std::fs::read_to_string(out.join("sweep.json")).expect("sweep.json");
    let v: serde_json::Value = serde_json::from_str(&manifest).expect("JSON");
    assert_eq!(v["settings"]["lyapunov"], true, "{}", v["settings"]);
    let _ = std::fs::remove_dir_all(&out);
}
