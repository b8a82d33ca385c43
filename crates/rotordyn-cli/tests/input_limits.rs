//! Limits on every input (issue 21): a run's record memory is estimated
//! before it starts and refused above the limit, a model file is read up
//! to a size cap, out-of-range flag values are bad input (exit code 2)
//! while negative speeds are accepted as values, and `preset:NAME` names a
//! preset even when a folder of that name exists.

use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::rotordyn;

/// Runs `args` with a 20 s guard (an input that is wrongly accepted would
/// start an endless run, or read forever): killed runs have no exit code.
fn guarded(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let start = Instant::now();
    while child.try_wait().ok().flatten().is_none() {
        if start.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.wait_with_output().expect("waits")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_run_too_large_for_memory_is_refused_with_the_estimate() {
    let dir = common::scratch("limits", "memory");
    let d = dir.to_string_lossy().into_owned();
    for cmd in [
        vec![
            "run",
            "paper",
            "--revs",
            "1000000",
            "--discard",
            "100",
            "--out",
            &d,
        ],
        vec![
            "sweep",
            "paper",
            "--param",
            "speed=3000,4000",
            "--revs",
            "1000000",
            "--discard",
            "100",
            "--quiet",
            "--out",
            &d,
        ],
    ] {
        let o = guarded(&cmd);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}: {e}");
        assert!(e.starts_with("error: this run would keep about"), "{e}");
        assert!(
            e.contains("GiB") && e.contains("--revs") && e.contains("probes"),
            "{e}"
        );
        assert!(!dir.exists(), "{cmd:?}: an output folder was made");
    }
    // the preset's own run is far below the limit
    let o = rotordyn(&[
        "run",
        "paper",
        "--revs",
        "30",
        "--discard",
        "20",
        "--out",
        &d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_endless_model_file_is_refused_at_the_size_cap() {
    if !std::path::Path::new("/dev/zero").exists() {
        println!("SKIP: no /dev/zero");
        return;
    }
    let o = guarded(&["modal", "/dev/zero"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("/dev/zero") && e.contains("larger than 16 MiB"),
        "{e}"
    );
}

#[test]
fn out_of_range_flags_are_bad_input_and_negative_speeds_are_values() {
    let dir = common::scratch("limits", "flags");
    let d = dir.to_string_lossy().into_owned();
    let cases: &[(&[&str], &str)] = &[
        (&["modal", "paper", "--speed", "nan"], "--speed"),
        (&["modal", "paper", "--speed", "inf"], "--speed"),
        (&["modal", "paper", "--speed", "1e300"], "1e6"),
        (&["critical", "paper", "--max-rpm", "0"], "--max-rpm"),
        (&["critical", "paper", "--max-rpm", "nan"], "--max-rpm"),
        (
            &["critical", "paper", "--max-rpm", "-5"],
            "0 < speed <= 1e6",
        ),
        (
            &["campbell", "paper", "--modes", "0", "--out", &d],
            "--modes",
        ),
        (&["run", "paper", "--speed", "inf", "--out", &d], "--speed"),
        (
            &["run", "paper", "--speed", "-100", "--out", &d],
            "must be > 0",
        ),
        (
            &["matrices", "paper", "--speed", "nan", "--out", &d],
            "--speed",
        ),
    ];
    for (args, fragment) in cases {
        let o = guarded(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        let first = e.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("error: ") && first.contains(fragment),
            "{args:?}: {e}"
        );
        assert!(
            first.len() < 200,
            "{args:?}: a {}-character line",
            first.len()
        );
    }
    // a negative spin speed is a value, not a flag
    let o = rotordyn(&["modal", "paper", "--speed", "-100"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("at -100 rpm"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn preset_prefix_and_a_folder_named_like_a_preset() {
    let dir = common::scratch("limits", "preset");
    std::fs::create_dir_all(dir.join("paper")).unwrap();
    for arg in ["preset:paper", "paper"] {
        let o = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
            .args(["static", arg])
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "{arg}: {}", stderr(&o));
        assert!(String::from_utf8_lossy(&o.stdout).contains("preset:paper"));
    }
    let o = rotordyn(&["static", "preset:nosuch"]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A model file cut before its `[[bearings]]` (as a half-written file is)
/// is a free-free rotor: the analysis runs but warns, naming the file.
#[test]
fn a_model_without_bearings_is_warned_about() {
    let dir = common::scratch("limits", "free-free");
    std::fs::create_dir_all(&dir).unwrap();
    let preset = rotordyn(&["preset", "paper"]);
    let text = String::from_utf8(preset.stdout).unwrap();
    let cut = text
        .find("\n[[bearings]]")
        .expect("the preset has bearings");
    let half = dir.join("half.toml");
    std::fs::write(&half, &text[..cut]).unwrap();
    let h = half.to_string_lossy().into_owned();
    let o = rotordyn(&["modal", &h]);
    let e = stderr(&o);
    assert!(
        e.contains("warning [free-free]") && e.contains("half.toml"),
        "{e}"
    );
    let full = rotordyn(&["modal", "paper"]);
    assert!(!stderr(&full).contains("free-free"), "{}", stderr(&full));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The memory estimate counts the series and samples a run really keeps:
/// those of `run paper` (30 revolutions, 20 discarded) are the columns and
/// rows of its probes.parquet, within one sample per series.
#[test]
fn the_memory_estimate_counts_what_a_run_keeps() {
    use rotordyn_cli::case::{add_probes, settings_from_model, Observe};
    use rotordyn_cli::commands::common::{assemble, load_model};
    let lm = load_model("paper").unwrap();
    let sys = assemble(&lm.model, &lm.name).unwrap();
    let mut settings = settings_from_model(&lm.model);
    settings.periods = 30;
    settings.discard_periods = 20;
    let probes: Vec<&str> = lm.model.output.probes.iter().map(String::as_str).collect();
    add_probes(&mut settings, &sys, &probes).unwrap();
    let observe = Observe::parse(&sys, "node4.y").unwrap();
    add_probes(&mut settings, &sys, &[&observe.dof, &observe.orbit_x]).unwrap();
    let e = rotordyn_cli::limits::record_estimate(&sys, &settings, false);
    assert_eq!(e.copies, 2);
    assert_eq!(e.bytes, e.series * e.samples * 8 * 2);

    let dir = common::scratch("limits", "estimate");
    let d = dir.to_string_lossy().into_owned();
    let o = rotordyn(&[
        "run",
        "paper",
        "--revs",
        "30",
        "--discard",
        "20",
        "--out",
        &d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = rotordyn_io::Table::read_parquet(&dir.join("probes.parquet")).unwrap();
    assert_eq!(e.series, t.columns.len() as u64, "series (time included)");
    let rows = t.rows() as u64;
    assert!(
        rows.abs_diff(e.samples) <= 1,
        "{rows} rows, {} estimated",
        e.samples
    );
    let _ = std::fs::remove_dir_all(&dir);
}
