//! Output folders are one unit (issue 21, "Output integrity"): a re-run
//! replaces the folder whole, a run killed with SIGKILL leaves either the
//! earlier complete folder or the new complete one (never a mix, never a
//! partial file), the leftovers of a killed run are removed by the next
//! start, a folder rotordyn did not write is refused, a failed write to
//! stdout is exit code 1, and a Newton failure still writes its summary.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::rotordyn;

const MARKER: &str = "rotordyn-output.json";

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_rotordyn")
}

/// Names of the entries directly in `dir` (hidden ones included).
fn entries(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|s| s.to_string()).collect()
}

/// Every file of `dir` is complete for its type; Err names the first that
/// is not.
fn complete(dir: &Path) -> Result<(), String> {
    for name in entries(dir) {
        let p = dir.join(&name);
        let bytes = std::fs::read(&p).map_err(|e| format!("{name}: {e}"))?;
        let ok = match p.extension().and_then(|e| e.to_str()).unwrap_or("") {
            "parquet" => rotordyn_io::Table::read_parquet(&p).is_ok(),
            "json" => serde_json::from_slice::<serde_json::Value>(&bytes).is_ok(),
            "csv" => bytes.ends_with(b"\n"),
            "svg" => String::from_utf8_lossy(&bytes)
                .trim_end()
                .ends_with("</svg>"),
            "png" => bytes.ends_with(b"IEND\xae\x42\x60\x82"),
            _ => true,
        };
        if !ok {
            return Err(format!("{name} is incomplete ({} bytes)", bytes.len()));
        }
    }
    Ok(())
}

fn run_args<'a>(out: &'a str, speed: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "run",
        "paper",
        "--out",
        out,
        "--speed",
        speed,
        "--revs",
        "60",
        "--discard",
        "20",
    ];
    a.extend_from_slice(extra);
    a
}

fn summary_speed(dir: &Path) -> f64 {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    v["speed_rpm"].as_f64().expect("speed_rpm")
}

const WITH_CSV_AND_FIGURE: &[&str] = &[
    "end_state.json",
    "figure-node4.png",
    "figure-node4.svg",
    "poincare.parquet",
    "probes.csv",
    "probes.parquet",
    MARKER,
    "summary.json",
];
const PLAIN: &[&str] = &[
    "end_state.json",
    "poincare.parquet",
    "probes.parquet",
    MARKER,
    "summary.json",
];

#[test]
fn rerun_with_other_flags_leaves_no_file_of_the_earlier_run() {
    let root = common::scratch("folders", "rerun");
    let out = root.join("st");
    let o = out.to_string_lossy().into_owned();
    let first = rotordyn(&run_args(&o, "3000", &["--csv", "--figure", "node4"]));
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert_eq!(entries(&out), set(WITH_CSV_AND_FIGURE));
    let second = rotordyn(&run_args(&o, "6000", &["--no-figure"]));
    assert!(
        second.status.success(),
        "{}",
        String::from_utf8_lossy(&second.stderr)
    );
    assert_eq!(entries(&out), set(PLAIN), "files of the 3000 rpm run left");
    assert_eq!(summary_speed(&out), 6000.0);
    assert_eq!(entries(&root), set(&["st"]), "staging or old folder left");
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_folder_rotordyn_did_not_write_is_refused() {
    let root = common::scratch("folders", "foreign");
    let mine = root.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), b"my data").unwrap();
    let o = mine.to_string_lossy().into_owned();
    let out = rotordyn(&run_args(&o, "3000", &[]));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.starts_with("error: ") && stderr.contains(MARKER),
        "{stderr}"
    );
    assert_eq!(entries(&mine), set(&["notes.txt"]));
    // nor may `paper` replace a run folder
    let run = root.join("run");
    let r = run.to_string_lossy().into_owned();
    assert!(rotordyn(&run_args(&r, "3000", &["--no-figure"]))
        .status
        .success());
    let p = rotordyn(&[
        "paper", "--quick", "--only", "model", "--quiet", "--out", &r,
    ]);
    let stderr = String::from_utf8_lossy(&p.stderr);
    assert_eq!(p.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("rotordyn run"), "{stderr}");
    assert_eq!(entries(&run), set(PLAIN));
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn report_rerun_with_fewer_stages_keeps_no_old_figure() {
    let root = common::scratch("folders", "report");
    let out = root.join("rep");
    let o = out.to_string_lossy().into_owned();
    let base = [
        "paper", "--quick", "--quiet", "--out", &o, "--only", "model",
    ];
    let full = rotordyn(&[&base[..], &["--only", "linear"]].concat());
    assert!(
        full.status.success(),
        "{}",
        String::from_utf8_lossy(&full.stderr)
    );
    assert!(out.join("figures/campbell.svg").exists());
    let small = rotordyn(&base);
    assert!(
        small.status.success(),
        "{}",
        String::from_utf8_lossy(&small.stderr)
    );
    assert_eq!(
        entries(&out.join("figures")),
        set(&["rotor.png", "rotor.svg"]),
        "figures of the earlier report left"
    );
    assert_eq!(entries(&root), set(&["rep"]));
    let _ = std::fs::remove_dir_all(&root);
}

/// When to kill the re-run.
#[derive(Clone, Copy, Debug)]
enum Moment {
    After(Duration),
    /// As soon as the run's staging folder holds `n` entries.
    Staged(usize),
}

/// Runs `args`, kills it at `moment` (or lets it finish); true if killed.
fn run_and_kill(args: &[&str], parent: &Path, name: &str, moment: Moment) -> bool {
    let mut child = Command::new(bin())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("starts");
    let staging: PathBuf = parent.join(format!(".{name}.staging-{}-0", child.id()));
    let start = Instant::now();
    loop {
        if let Ok(Some(_)) = child.try_wait() {
            return false;
        }
        let due = match moment {
            Moment::After(d) => start.elapsed() >= d,
            Moment::Staged(n) => entries(&staging).len() >= n,
        };
        if due || start.elapsed() > Duration::from_secs(30) {
            break;
        }
        std::thread::sleep(Duration::from_micros(500));
    }
    let killed = child.kill().is_ok();
    let _ = child.wait();
    killed
}

/// A run into a folder holding a complete earlier run, killed with SIGKILL
/// at many moments: the folder is then the earlier run (3000 rpm, with CSV
/// and figure) or the new one (6000 rpm, without), complete, never a mix;
/// the next run removes the killed runs' staging folders.
#[test]
fn killed_rerun_leaves_the_old_or_the_new_folder_whole() {
    let root = common::scratch("folders", "kill");
    let out = root.join("k");
    let o = out.to_string_lossy().into_owned();
    let old_args = run_args(&o, "3000", &["--csv", "--figure", "node4"]);
    let new_args = run_args(&o, "6000", &["--no-figure"]);
    let mut moments: Vec<Moment> = [5, 30, 80, 150, 250, 350, 450, 550, 650, 800]
        .iter()
        .map(|&ms| Moment::After(Duration::from_millis(ms)))
        .collect();
    moments.extend((1..=4).map(Moment::Staged));
    let mut seen = BTreeSet::new();
    let mut killed = 0;
    for m in moments {
        let first = rotordyn(&old_args);
        assert!(first.status.success());
        let was_killed = run_and_kill(&new_args, &root, "k", m);
        killed += usize::from(was_killed);
        let names = entries(&out);
        let speed = summary_speed(&out);
        let expected = if speed == 3000.0 {
            set(WITH_CSV_AND_FIGURE)
        } else {
            set(PLAIN)
        };
        assert_eq!(names, expected, "{m:?}: a mix of two runs at {speed} rpm");
        complete(&out).unwrap_or_else(|e| panic!("{m:?}: {e}"));
        seen.insert(speed.to_bits());
    }
    println!("{killed} runs killed; folder states seen: {}", seen.len());
    assert!(killed > 0, "no run was killed: the test proves nothing");
    // the next start removes what the killed runs left beside the folder
    let last = rotordyn(&new_args);
    assert!(last.status.success());
    assert_eq!(entries(&root), set(&["k"]), "leftovers of killed runs");
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_failed_write_to_stdout_is_exit_code_1() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else {
        println!("SKIP: no /dev/full");
        return;
    };
    let out = Command::new(bin())
        .args(["modal", "paper", "--json"])
        .stdout(full)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.starts_with("error: cannot write to standard output"),
        "{stderr}"
    );
    // the plain table goes through println!: the same
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = Command::new(bin())
        .args(["modal", "paper"])
        .stdout(full)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}

/// Paper preset with an exact friction sign (`v_reg = 0`) at 6000 rpm:
/// Newton fails; the run still writes its summary, with the failure and
/// the way out, replacing the earlier folder whole, and exits with code 1.
#[test]
fn newton_failure_writes_the_summary_with_the_way_out() {
    let root = common::scratch("folders", "newton");
    std::fs::create_dir_all(&root).unwrap();
    let preset = rotordyn(&["preset", "paper"]);
    let text = String::from_utf8(preset.stdout).unwrap();
    assert!(
        text.contains("\nv_reg = 0.01\n"),
        "the preset sets v_reg = 0.01"
    );
    let model = root.join("vreg0.toml");
    std::fs::write(&model, text.replace("\nv_reg = 0.01\n", "\nv_reg = 0\n")).unwrap();
    let out = root.join("nf");
    let o = out.to_string_lossy().into_owned();
    let m = model.to_string_lossy().into_owned();
    // an earlier good run in the folder
    assert!(rotordyn(&run_args(&o, "3000", &[])).status.success());
    let r = rotordyn(&["run", &m, "--speed", "6000", "--out", &o]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("Newton failed") && stderr.contains("v_reg > 0"),
        "{stderr}"
    );
    assert_eq!(entries(&out), set(&[MARKER, "summary.json"]));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v["speed_rpm"], 6000.0);
    assert_eq!(v["failure"]["run"], "Δt");
    assert_eq!(v["failure"]["element"], "rub@node4");
    assert!(v["failure"]["t_s"].as_f64().is_some_and(|t| t > 0.0), "{v}");
    let hint = v["failure"]["hint"].as_str().unwrap_or_default();
    assert!(hint.contains("v_reg > 0"), "{hint}");
    let _ = std::fs::remove_dir_all(&root);
}

/// A sweep folder is resumable, so it is not swapped: its journal stays,
/// and the half-written temporaries of a killed sweep (ended process) are
/// removed on the next start; a folder that is not a sweep's is refused.
#[test]
fn sweep_start_removes_dead_temporaries_and_refuses_foreign_folders() {
    let root = common::scratch("folders", "sweep");
    let out = root.join("sw");
    let o = out.to_string_lossy().into_owned();
    let args = [
        "sweep",
        "paper",
        "--param",
        "speed=3000,3500",
        "--revs",
        "20",
        "--discard",
        "10",
        "--steps-per-rev",
        "64",
        "--figures",
        "none",
        "--quiet",
        "--out",
        &o,
    ];
    let first = rotordyn(&args);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let journal = std::fs::read(out.join("journal.jsonl")).unwrap();
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let stale = format!(".sweep.parquet.tmp-{dead}-0");
    let stale_figure = format!(".bifurcation.{dead}.0.tmp.svg");
    std::fs::write(out.join(&stale), b"half").unwrap();
    std::fs::write(out.join(&stale_figure), b"<svg").unwrap();
    let again = rotordyn(&args);
    assert!(again.status.success());
    let names = entries(&out);
    assert!(
        !names.contains(&stale) && !names.contains(&stale_figure),
        "{names:?}"
    );
    assert_eq!(std::fs::read(out.join("journal.jsonl")).unwrap(), journal);
    let mine = root.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), b"my data").unwrap();
    let m = mine.to_string_lossy().into_owned();
    let mut foreign = args.to_vec();
    *foreign.last_mut().unwrap() = &m;
    let r = rotordyn(&foreign);
    assert_eq!(
        r.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert_eq!(entries(&mine), set(&["notes.txt"]));
    let _ = std::fs::remove_dir_all(&root);
}

/// Two sweeps into one folder: the second is refused while the first runs
/// (exit code 2, naming the first's process); after the first is killed
/// with SIGKILL, its lock is taken over and the sweep resumes to the end.
#[test]
fn a_second_sweep_into_a_locked_folder_is_refused() {
    let root = common::scratch("folders", "lock");
    let out = root.join("sw");
    let o = out.to_string_lossy().into_owned();
    let args = [
        "sweep",
        "paper",
        "--param",
        "speed=3000:4500:100",
        "--revs",
        "200",
        "--discard",
        "10",
        "--steps-per-rev",
        "256",
        "--threads",
        "1",
        "--figures",
        "none",
        "--quiet",
        "--out",
        &o,
    ];
    let mut first = Command::new(bin())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("starts");
    let lock = out.join(".rotordyn.lock");
    let start = Instant::now();
    while !lock.exists() && start.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(2));
    }
    let still_running = first.try_wait().ok().flatten().is_none();
    let second = rotordyn(&args);
    let stderr = String::from_utf8_lossy(&second.stderr);
    if still_running {
        assert_eq!(second.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains(&format!("process {}", first.id())),
            "{stderr}"
        );
    } else {
        println!("the first sweep ended before the second started: lock not tested");
    }
    let _ = first.kill();
    let _ = first.wait();
    let third = rotordyn(&args);
    assert!(
        third.status.success(),
        "{}",
        String::from_utf8_lossy(&third.stderr)
    );
    assert!(!lock.exists(), "lock left after the sweep ended");
    assert!(out.join("sweep.parquet").exists());
    let _ = std::fs::remove_dir_all(&root);
}
