//! `rotordyn analyze` on synthetic measured signals with known motion:
//! a period-2 and a period-3 rotor signal sampled at a rate that is not an
//! integer multiple of the running speed (so the once-per-revolution section
//! is interpolated, as for rig data), and a bad sampling rate.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

fn write_signal(name: &str, sub: f64) -> PathBuf {
    let p = std::env::temp_dir().join(format!(
        "rotordyn-analyze-{}-{name}.csv",
        std::process::id()
    ));
    let mut s = String::from("time,x,y\n");
    let (fs, f1) = (1024.0, 50.0);
    for i in 0..8192 {
        let t = i as f64 / fs;
        let w = 2.0 * std::f64::consts::PI * f1 * t;
        let x = w.cos() + 0.3 * (w / sub + 0.4).cos();
        let y = w.sin() + 0.3 * (w / sub + 0.4).sin() + 0.1 * (2.0 * w).cos();
        s.push_str(&format!("{t},{x},{y}\n"));
    }
    std::fs::write(&p, s).unwrap();
    p
}

fn analyze(path: &PathBuf, extra: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .arg("analyze")
        .arg(path)
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn subharmonic_signals_are_classified_by_their_period() {
    for (sub, want) in [(2.0, "motion: period-2"), (3.0, "motion: period-3")] {
        let p = write_signal(&format!("p{sub}"), sub);
        let (code, out, err) = analyze(&p, &["--rpm", "3000"]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(want), "sub = {sub}: {out}");
        // The ½X (or ⅓X) line reads its true amplitude 0.3 (Hann window, 1 %).
        let label = if sub == 2.0 { "1/2X" } else { "1/3X" };
        let line = out
            .lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap();
        let amp: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!((amp - 0.3).abs() < 0.003, "{label} amplitude {amp}");
        let _ = std::fs::remove_file(&p);
    }
}

#[test]
fn bad_rate_and_missing_speed_are_bad_input() {
    let p = write_signal("bad", 2.0);
    let (code, _, err) = analyze(&p, &["--rpm=-5"]);
    assert_eq!(code, 2);
    assert!(err.contains("--rpm"), "{err}");
    let (code, _, err) = analyze(&p, &[]);
    assert_eq!(code, 2);
    assert!(err.contains("--rpm") && err.contains("--tach"), "{err}");
    let _ = std::fs::remove_file(&p);
}

/// The verdict text of a `motion…: VERDICT — reason` line.
fn verdict_of(stdout: &str, prefix: &str) -> String {
    let line = stdout
        .lines()
        .find(|l| l.trim_start().starts_with(prefix))
        .unwrap_or_else(|| panic!("no `{prefix}` line in: {stdout}"));
    let rest = line.trim_start()[prefix.len()..].trim_start_matches(|c| c != ':');
    rest.trim_start_matches(':')
        .split(" — ")
        .next()
        .unwrap_or_default()
        .trim()
        .to_string()
}

/// `probes.csv` with its first header cell (`t [s]`) replaced and, for a time
/// unit other than seconds, the time values scaled (`{:e}`, shortest round trip).
fn with_time_header(src: &Path, dst: &Path, head: &str, per_second: f64) {
    let text = std::fs::read_to_string(src).unwrap();
    let mut out = String::with_capacity(text.len() + 1024);
    for (i, line) in text.lines().enumerate() {
        let (t, rest) = line.split_once(',').unwrap();
        if i == 0 {
            assert_eq!(t, "t [s]", "the run's time header");
            out.push_str(head);
        } else if per_second == 1.0 {
            out.push_str(t);
        } else {
            let v: f64 = t.parse().unwrap();
            out.push_str(&format!("{:e}", v * per_second));
        }
        out.push(',');
        out.push_str(rest);
        out.push('\n');
    }
    std::fs::write(dst, out).unwrap();
}

/// `rotordyn run --csv` writes `probes.csv` with the time in `t [s]`;
/// `analyze` reads it without `--fs` (the rate from the time column:
/// steps_per_rev × rpm / 60, 76,800 Hz at 4500 rpm), takes the disk probe's
/// x and y (`node4.x [m]`, `node4.y [m]`: the orbit the run classifies), and
/// reaches the verdict the run printed — at two speeds whose verdicts differ
/// (period-1 at 4500 rpm, undetermined at 5000 rpm), at the analysis's
/// measured-data tolerance and at the run's own (1e-6). Source of the
/// verdicts: the run's own classification (its Poincaré section is the
/// solver's state; analyze interpolates and differentiates the probes).
#[test]
fn a_runs_own_probes_csv_analyses_to_the_verdict_the_run_printed() {
    let dir = common::scratch("analyze", "probes");
    let mut verdicts = Vec::new();
    for speed in ["4500", "5000"] {
        let out = dir.join(speed);
        let o = out.to_string_lossy().into_owned();
        let r = common::rotordyn(&[
            "run",
            "paper",
            "--speed",
            speed,
            "--csv",
            "--no-figure",
            "--out",
            &o,
        ]);
        let run_out = String::from_utf8_lossy(&r.stdout).into_owned();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let want = verdict_of(&run_out, "motion at");
        let csv = out.join("probes.csv");
        for tol in [None, Some("1e-6")] {
            let mut args = vec!["--rpm", speed];
            if let Some(t) = tol {
                args.extend(["--tol", t]);
            }
            let (code, a_out, err) = analyze(&csv, &args);
            assert_eq!(code, 0, "{err}");
            let first = a_out.lines().next().unwrap_or_default();
            assert!(
                first.contains("x = `node4.x [m]`, y = `node4.y [m]`"),
                "{first}"
            );
            let fs: f64 = first
                .split(" samples at ")
                .nth(1)
                .and_then(|r| r.split(" Hz").next())
                .and_then(|f| f.parse().ok())
                .unwrap_or_else(|| panic!("no rate in: {first}"));
            let want_fs = 1024.0 * speed.parse::<f64>().unwrap() / 60.0;
            assert!((fs - want_fs).abs() < 1e-9 * want_fs, "{first}");
            assert_eq!(
                verdict_of(&a_out, "motion"),
                want,
                "{speed} rpm, tol {tol:?}"
            );
        }
        verdicts.push(want);
    }
    assert_ne!(
        verdicts[0], verdicts[1],
        "the two speeds must test two verdicts"
    );
    assert_eq!(verdicts[0], "period-1");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The same probes with the time header written as `Time (s)`, `time`,
/// `time_s`, or named with `--time`, give byte-identical JSON analyses; in
/// milliseconds (`time [ms]`, values × 1000) the same verdict and rate
/// within the rounding of the rewritten decimals. With `--fs` and a time
/// column, the time column is still no signal; naming it as one is refused.
#[test]
fn time_header_variants_give_the_same_analysis() {
    let dir = common::scratch("analyze", "headers");
    let out = dir.join("run");
    let o = out.to_string_lossy().into_owned();
    let r = common::rotordyn(&[
        "run",
        "paper",
        "--speed",
        "4500",
        "--revs",
        "160",
        "--discard",
        "100",
        "--csv",
        "--no-figure",
        "--out",
        &o,
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let csv = out.join("probes.csv");
    let json = |p: &Path, extra: &[&str]| {
        let mut args = vec!["--rpm", "4500", "--json"];
        args.extend_from_slice(extra);
        let (code, o, err) = analyze(&p.to_path_buf(), &args);
        assert_eq!(code, 0, "{}: {err}", p.display());
        o
    };
    let reference = json(&csv, &[]);
    let v: serde_json::Value = serde_json::from_str(&reference).unwrap();
    assert_eq!(v["fs_hz"].as_f64(), Some(76800.0));
    for (k, head) in ["Time (s)", "time", "time_s", "t (s)"].iter().enumerate() {
        let p = dir.join(format!("h{k}.csv"));
        with_time_header(&csv, &p, head, 1.0);
        assert_eq!(json(&p, &[]), reference, "header `{head}`");
        assert_eq!(json(&p, &["--time", head]), reference, "--time `{head}`");
    }
    assert_eq!(json(&csv, &["--time", "t [s]"]), reference);
    // the rate given: the same analysis, the time column not taken as x
    assert_eq!(json(&csv, &["--fs", "76800"]), reference);
    let p = dir.join("ms.csv");
    with_time_header(&csv, &p, "time [ms]", 1e3);
    let ms: serde_json::Value = serde_json::from_str(&json(&p, &[])).unwrap();
    let fs = ms["fs_hz"].as_f64().unwrap();
    assert!((fs - 76800.0).abs() < 1e-9 * 76800.0, "fs from ms: {fs}");
    assert_eq!(
        ms["classification"]["verdict"],
        v["classification"]["verdict"]
    );
    // the time axis named as a signal: bad input naming it
    let (code, _, err) = analyze(&csv, &["--rpm", "4500", "--fs", "76800", "--x", "t [s]"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("'t [s]'") && err.contains("time axis"),
        "{err}"
    );
    // no time column and no rate: the error says what to give
    let p = dir.join("notime.csv");
    with_time_header(&csv, &p, "sample", 1.0);
    let (code, _, err) = analyze(&p, &["--rpm", "4500"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--fs") && err.contains("--time") && !err.contains("NaN"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
