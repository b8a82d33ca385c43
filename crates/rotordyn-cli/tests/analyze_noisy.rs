//! `rotordyn analyze` on a run's own probes as a rig would record them: the
//! paper rotor at 4500 rpm (period-1, the run's own certified verdict),
//! resampled to 25.6 kHz (341.33 samples per revolution, so the section is
//! interpolated) and given 3 µm of white noise (about 0.7 % of the orbit's
//! span; the seeded Gaussian generator of `rotordyn-signals`).
//!
//! What must hold: the verdict is the run's; the estimated noise is the 3 µm
//! put in (5 %: the median of ≈ 7,700 exponential bins has a standard error
//! of about 1 %); without the noise floor (`--noise off`) the same record is
//! not period-1 (the floor, not luck, decides); a band of 0–10X leaves the
//! verdict; two 2-sample dropouts are refused by default and filled with
//! `--fill-gaps 2` (verdict unchanged); amplitudes are printed in µm from the
//! `[m]` header; bad `--band` and `--noise` values are input errors naming
//! the flag.

use rotordyn_signals::rng::SplitMix64;
use std::path::Path;

mod common;

/// Columns `name` of a CSV with a header line.
fn columns(path: &Path, names: &[&str]) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n).unwrap())
        .collect();
    let mut out = vec![Vec::new(); names.len()];
    for l in lines {
        let cells: Vec<&str> = l.split(',').collect();
        for (k, &i) in idx.iter().enumerate() {
            out[k].push(cells[i].parse().unwrap());
        }
    }
    out
}

/// Linear interpolation of (t, v) at `at` (t increasing and uniform).
fn resample(t: &[f64], v: &[f64], at: f64) -> f64 {
    let dt = t[1] - t[0];
    let u = (at - t[0]) / dt;
    let i = (u.floor() as usize).min(t.len() - 2);
    let s = u - i as f64;
    v[i] * (1.0 - s) + v[i + 1] * s
}

fn analyze(csv: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec!["analyze", csv.to_str().unwrap(), "--rpm", "4500"];
    args.extend_from_slice(extra);
    let o = common::rotordyn(&args);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn motion(out: &str) -> String {
    let line = out.lines().find(|l| l.starts_with("motion:")).unwrap();
    line["motion:".len()..]
        .split(" — ")
        .next()
        .unwrap()
        .trim()
        .to_string()
}

#[test]
fn a_noisy_rig_record_of_a_period_1_run_is_period_1() {
    let dir = common::scratch("analyze", "noisy");
    let run = dir.join("run");
    let r = common::rotordyn(&[
        "run",
        "paper",
        "--speed",
        "4500",
        "--csv",
        "--no-figure",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let run_out = String::from_utf8_lossy(&r.stdout);
    assert!(
        run_out.contains("motion at node4.y: period-1"),
        "the run's own verdict: {run_out}"
    );
    let c = columns(
        &run.join("probes.csv"),
        &["t [s]", "node4.x [m]", "node4.y [m]"],
    );
    let (t, x, y) = (&c[0], &c[1], &c[2]);
    let fs = 25_600.0;
    let sigma = 3e-6;
    let mut rng = SplitMix64::new(2026);
    let mut csv = String::from("t [s],x [m],y [m]\n");
    let n = ((t[t.len() - 1] - t[0]) * fs) as usize;
    for i in 0..n {
        let at = t[0] + i as f64 / fs;
        let xi = resample(t, x, at) + sigma * rng.next_normal();
        let yi = resample(t, y, at) + sigma * rng.next_normal();
        csv.push_str(&format!("{},{xi},{yi}\n", i as f64 / fs));
    }
    let noisy = dir.join("noisy.csv");
    std::fs::write(&noisy, csv).unwrap();

    let (code, out, err) = analyze(&noisy, &[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(motion(&out), "period-1", "{out}");
    // the 1X line in µm from the `[m]` header
    let one = out
        .lines()
        .find(|l| l.trim_start().starts_with("1X"))
        .unwrap();
    assert!(one.contains(" m (") && one.contains(" µm)"), "{one}");
    let (code, json, err) = analyze(&noisy, &["--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let s = v["measured"]["noise_std"].as_f64().unwrap();
    assert!((s / sigma - 1.0).abs() < 0.05, "σ̂ = {s:e}");

    let (code, out_off, err) = analyze(&noisy, &["--noise", "off"]);
    assert_eq!(code, 0, "{err}");
    assert_ne!(motion(&out_off), "period-1", "{out_off}");
    let (code, out_band, err) = analyze(&noisy, &["--band", "0:10"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(motion(&out_band), "period-1", "{out_band}");

    // two short dropouts (empty x cells, NaN y cells): refused by default,
    // filled with --fill-gaps, the verdict unchanged
    let text = std::fs::read_to_string(&noisy).unwrap();
    let mut holed = String::new();
    for (i, line) in text.lines().enumerate() {
        let row = i as i64 - 1; // data row index (line 1 is the header)
        if matches!(row, 1000 | 1001 | 20_000 | 20_001) {
            let t = line.split(',').next().unwrap();
            holed.push_str(&format!("{t},,NaN\n"));
        } else {
            holed.push_str(line);
            holed.push('\n');
        }
    }
    let gaps = dir.join("gaps.csv");
    std::fs::write(&gaps, holed).unwrap();
    let (code, _, err) = analyze(&gaps, &[]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("line 1002"), "{err}");
    let (code, out_gaps, err) = analyze(&gaps, &["--fill-gaps", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out_gaps.contains("gaps: 8 missing sample(s) in 4 gap(s)"),
        "{out_gaps}"
    );
    assert_eq!(motion(&out_gaps), "period-1", "{out_gaps}");

    for (flag, value) in [
        ("--band", "10:2"),
        ("--band", "x"),
        ("--noise", "-1"),
        ("--noise", "loud"),
    ] {
        let (code, _, err) = analyze(&noisy, &[flag, value]);
        assert_eq!(code, 2, "{flag} {value}: {err}");
        assert!(err.contains(flag), "{flag} {value}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
