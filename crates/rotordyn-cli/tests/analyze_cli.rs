//! `rotordyn analyze` on synthetic measured signals with known motion:
//! a period-2 and a period-3 rotor signal sampled at a rate that is not an
//! integer multiple of the running speed (so the once-per-revolution section
//! is interpolated, as for rig data), and a bad sampling rate.

use std::path::PathBuf;
use std::process::Command;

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
