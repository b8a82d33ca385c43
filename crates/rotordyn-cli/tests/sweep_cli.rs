//! `rotordyn sweep` / `rotordyn merge` end to end through the binary, on the
//! paper preset made cheap (80 revolutions, 10 discarded, 64 steps/rev: about
//! 0.2 s per point in the dev profile).
//!
//! The reference for every byte comparison is an independent, uninterrupted,
//! unsharded run of the same command: equality must be exact (the tables are a
//! pure function of the points, see `sweep::output`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_rotordyn");

fn scratch(name: &str) -> PathBuf {
    common::scratch("sweep", name)
}

/// The cheap sweep: 7 speeds from 3000 to 4500 rpm (below and into rub contact).
fn cheap(out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args([
        "sweep",
        "paper",
        "--param",
        "speed=3000:4500:250",
        "--observe",
        "node4.y",
        "--revs",
        "80",
        "--discard",
        "10",
        "--steps-per-rev",
        "64",
        "--figures",
        "none",
        "--quiet",
        "--out",
    ])
    .arg(out)
    .args(extra);
    c
}

fn ok(mut c: Command) -> Output {
    let o = c.output().expect("run rotordyn");
    assert!(
        o.status.success(),
        "rotordyn failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn journal_indices(dir: &Path) -> Vec<u64> {
    let text = std::fs::read_to_string(dir.join("journal.jsonl")).unwrap_or_default();
    text.lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter_map(|v| v["record"]["index"].as_u64())
        .collect()
}

/// Every record of a sweep folder's journal, in file order (each line must parse).
fn journal_records(dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("journal.jsonl")).unwrap();
    text.lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["record"].clone())
        .collect()
}

/// The record of the point whose first parameter is `rpm`.
fn record_at(recs: &[serde_json::Value], rpm: f64) -> &serde_json::Value {
    recs.iter()
        .find(|r| r["values"][0].as_f64() == Some(rpm))
        .unwrap_or_else(|| panic!("no point at {rpm} rpm"))
}

#[test]
fn thread_count_does_not_change_a_byte() {
    let base = scratch("threads");
    let (a, b) = (base.join("t1"), base.join("t2"));
    ok(cheap(&a, &["--threads", "1"]));
    ok(cheap(&b, &["--threads", "2"]));
    for f in ["sweep.parquet", "poincare.parquet", "sweep.json"] {
        assert_eq!(bytes(&a.join(f)), bytes(&b.join(f)), "{f} differs");
    }
    // Sanity: the sweep really holds 7 points, each journaled once.
    let mut idx = journal_indices(&a);
    idx.sort();
    assert_eq!(idx, (0..7).collect::<Vec<u64>>());
    // Merging the single folder reproduces its tables and draws the 1-D
    // speed-sweep figures (bifurcation diagram, waterfall).
    let merged = base.join("merged");
    let mut m = Command::new(BIN);
    m.arg("merge")
        .arg(&a)
        .args(["--figures", "svg", "--out"])
        .arg(&merged);
    ok(m);
    assert_eq!(
        bytes(&a.join("sweep.parquet")),
        bytes(&merged.join("sweep.parquet"))
    );
    for f in ["bifurcation.svg", "waterfall.svg"] {
        assert!(merged.join(f).exists(), "{f} missing");
    }
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn shards_merge_to_the_unsharded_file() {
    let base = scratch("shards");
    // A 2-D grid under continuation: 2 chains of 3 points, 3 shards (one empty).
    let two_d = |out: &Path, extra: &[&str]| {
        let mut c = Command::new(BIN);
        c.args([
            "sweep",
            "paper",
            "--param",
            "speed=3500:4500:500",
            "--param",
            "rub.k_r=1e6,5e6",
            "--ic",
            "continue",
            "--direction",
            "down",
            "--revs",
            "80",
            "--discard",
            "10",
            "--steps-per-rev",
            "64",
            "--figures",
            "none",
            "--quiet",
            "--out",
        ])
        .arg(out)
        .args(extra);
        c
    };
    let whole = base.join("whole");
    ok(two_d(&whole, &[]));
    let shards: Vec<PathBuf> = (0..3).map(|k| base.join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        ok(two_d(d, &["--shard", &format!("{k}/3"), "--threads", "1"]));
    }
    let merged = base.join("merged");
    let mut m = Command::new(BIN);
    m.arg("merge")
        .args(&shards)
        .args(["--figures", "svg", "--out"])
        .arg(&merged);
    ok(m);
    // A 2-D sweep gets the motion-type map.
    assert!(merged.join("motion-map.svg").exists());
    for f in ["sweep.parquet", "poincare.parquet", "sweep.json"] {
        assert_eq!(bytes(&whole.join(f)), bytes(&merged.join(f)), "{f} differs");
    }
    // Merging an incomplete set is refused (exit 2) and names the gap.
    let mut bad = Command::new(BIN);
    bad.args(["merge"])
        .arg(&shards[0])
        .args(["--figures", "none", "--out"])
        .arg(base.join("bad"));
    let o = bad.output().expect("run rotordyn");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing"));
    // Overlapping folders are refused (the docs: no point duplicated), even
    // with identical results: a shard given twice, and the whole sweep with
    // a shard. The error names both journals and the point; nothing is written.
    let j = |d: &Path| d.join("journal.jsonl").display().to_string();
    let s0 = journal_indices(&shards[0]);
    assert!(!s0.is_empty(), "shard 0 holds points");
    for (set, a, b) in [
        (
            vec![&shards[0], &shards[1], &shards[2], &shards[0]],
            &shards[0],
            &shards[0],
        ),
        (vec![&whole, &shards[0]], &whole, &shards[0]),
    ] {
        let out = base.join("overlap");
        let mut m = Command::new(BIN);
        m.arg("merge")
            .args(&set)
            .args(["--figures", "none", "--out"])
            .arg(&out);
        let o = m.output().expect("run rotordyn");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains(&format!("is in both {} and {}", j(a), j(b)))
                && err.contains("identical results")
                && err.contains("speed = "),
            "{err}"
        );
        let point = err
            .split("point ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|n| n.parse::<u64>().ok())
            .unwrap_or_else(|| panic!("no point index in: {err}"));
        assert!(s0.contains(&point), "point {point} is not in shard 0");
        assert!(
            !out.join("sweep.parquet").exists(),
            "a refused merge wrote tables"
        );
    }
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn killed_and_resumed_equals_uninterrupted() {
    let base = scratch("resume");
    let (full, cut) = (base.join("full"), base.join("cut"));
    // 13 points, one thread: ≈ 3 s, so the kill lands mid-way.
    let sweep = |out: &Path| {
        let mut c = Command::new(BIN);
        c.args([
            "sweep",
            "paper",
            "--param",
            "speed=3000:4500:125",
            "--revs",
            "80",
            "--discard",
            "10",
            "--steps-per-rev",
            "64",
            "--figures",
            "none",
            "--quiet",
            "--threads",
            "1",
            "--out",
        ])
        .arg(out);
        c
    };
    ok(sweep(&full));
    let mut child = sweep(&cut).spawn().expect("spawn rotordyn");
    let t0 = std::time::Instant::now();
    loop {
        let n = journal_indices(&cut).len();
        if n >= 3 {
            break;
        }
        if let Ok(Some(_)) = child.try_wait() {
            panic!("sweep finished before it could be killed");
        }
        assert!(t0.elapsed().as_secs() < 120, "no journal progress");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().expect("SIGKILL"); // Child::kill sends SIGKILL on Unix.
    child.wait().ok();
    let before = journal_indices(&cut).len();
    assert!(before < 13, "killed too late: {before} points done");
    assert!(!cut.join("sweep.parquet").exists());
    ok(sweep(&cut));
    for f in ["sweep.parquet", "poincare.parquet"] {
        assert_eq!(bytes(&full.join(f)), bytes(&cut.join(f)), "{f} differs");
    }
    let mut idx = journal_indices(&cut);
    idx.sort();
    assert_eq!(
        idx,
        (0..13).collect::<Vec<u64>>(),
        "lost or duplicated points"
    );
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn bad_path_and_negative_step_are_input_errors() {
    let base = scratch("bad");
    let run = |param: &str| {
        let mut c = Command::new(BIN);
        c.args(["sweep", "paper", "--param", param, "--quiet", "--out"])
            .arg(base.join("x"));
        c.output().expect("run rotordyn")
    };
    let o = run("rub.no_such_field=1:2:1");
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("no_such_field"), "message: {msg}");
    let o = run("speed=8000:500:-10");
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("step must be > 0"), "message: {msg}");
    // Nothing was run: no journal written.
    assert!(!base.join("x").join("journal.jsonl").exists());
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn a_diverging_point_is_recorded_and_the_sweep_goes_on() {
    // Paper preset with the paper-literal Eq. 8 friction sign: at 8000 rpm the
    // rub drives dry whip (backward whirl, orbit growing without bound), which
    // the transient's runaway check stops; at 4500 rpm the run completes.
    let base = scratch("diverge");
    std::fs::create_dir_all(&base).unwrap();
    let preset = Command::new(BIN)
        .args(["preset", "paper"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&preset.stdout)
        .replace("\nfriction = \"slip\"", "\nfriction = \"eq8\"");
    assert!(text.contains("friction = \"eq8\""));
    let model = base.join("eq8.toml");
    std::fs::write(&model, text).unwrap();
    let out = base.join("out");
    let mut c = Command::new(BIN);
    c.arg("sweep")
        .arg(&model)
        .args([
            "--param",
            "speed=4500,8000",
            "--revs",
            "80",
            "--discard",
            "10",
            "--steps-per-rev",
            "128",
            "--verify-dt",
            "--figures",
            "none",
            "--quiet",
            "--out",
        ])
        .arg(&out);
    let o = ok(c);
    assert!(String::from_utf8_lossy(&o.stdout).contains("1 diverged"));
    let recs = journal_records(&out);
    assert_eq!(recs.len(), 2);
    let at = |rpm: f64| record_at(&recs, rpm);
    assert_eq!(at(4500.0)["status"], "ok");
    // --verify-dt ran the Δt/2 twin of the completed point.
    assert!(!at(4500.0)["verdict_half_dt"].as_str().unwrap().is_empty());
    assert_eq!(at(8000.0)["status"], "diverged");
    assert!(at(8000.0)["diagnosis"]
        .as_str()
        .unwrap()
        .contains("dry whip"));
    assert!(out.join("sweep.parquet").exists());
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn verify_dt_agrees_on_a_linear_rotor_and_its_1x_is_the_harmonic_response() {
    // Without faults the paper rotor is linear: its steady motion is the
    // synchronous unbalance response, period-1 at every step, so the Δt and
    // Δt/2 verdicts must agree (and be certified), and the sweep's 1X
    // amplitude must equal `rotordyn unbalance`'s frequency-domain solve to
    // the trapezoidal rule's forced-response error, (ΩΔt)²/12 = 5.0e-5
    // relative at 256 steps/rev (twice that allowed).
    let base = scratch("verify-linear");
    let out = base.join("sweep");
    let mut c = Command::new(BIN);
    c.args([
        "sweep",
        "paper",
        "--no-faults",
        "--param",
        "speed=3000,4500",
        "--observe",
        "node4.y",
        "--revs",
        "110",
        "--discard",
        "40",
        "--steps-per-rev",
        "256",
        "--verify-dt",
        "--figures",
        "none",
        "--quiet",
        "--out",
    ])
    .arg(&out);
    ok(c);
    let mut u = Command::new(BIN);
    u.args([
        "unbalance",
        "paper",
        "--speeds",
        "3000,4500",
        "--nodes",
        "4",
        "--out",
    ])
    .arg(base.join("unbalance"));
    ok(u);
    let text = std::fs::read_to_string(base.join("unbalance").join("unbalance.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "node4.y amp [m]")
        .expect("node4.y amplitude column");
    let harmonic: Vec<(f64, f64)> = lines
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (f[0], f[col])
        })
        .collect();
    assert_eq!(harmonic.len(), 2);
    let recs = journal_records(&out);
    assert_eq!(recs.len(), 2);
    for (rpm, amp) in harmonic {
        let r = record_at(&recs, rpm);
        assert_eq!(r["verdict"], "period-1", "{rpm} rpm: {r}");
        assert_eq!(r["verdict_half_dt"], r["verdict"], "{rpm} rpm: {r}");
        assert_eq!(r["dt_sensitive"], false);
        assert!(
            r["certificate"].as_str().unwrap().starts_with("certified"),
            "{rpm} rpm: {}",
            r["certificate"]
        );
        let one_x = r["orders"][0].as_f64().unwrap();
        let err = (one_x / amp - 1.0).abs();
        assert!(
            err < 1e-4,
            "{rpm} rpm: 1X {one_x:e} m against {amp:e} m ({err:.1e})"
        );
    }
    std::fs::remove_dir_all(&base).ok();
}
