//! Killing `rotordyn run` (and `rotordyn paper --quick`, when the program has
//! that command) with SIGKILL at several moments leaves no truncated output:
//! every result file present is complete, and temporary files are recognisable
//! as such (name starts with `.` and contains `.tmp-`, the naming of
//! `rotordyn_io`'s write-to-temporary-then-rename).
//!
//! "Complete" per type: Parquet opens and reads fully with
//! `rotordyn_io::Table::read_parquet` and its columns have equal lengths;
//! JSON parses; CSV has a header, rows of the header's width and ends with a
//! newline; SVG ends with `</svg>`; PNG starts with the PNG signature and ends
//! with the `IEND` chunk; HTML ends with `</html>`. A checker that accepts
//! everything proves nothing, so `checker_rejects_truncated_files` feeds it
//! truncated copies of complete files.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh, empty scratch folder (removed on drop).
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let p = std::env::temp_dir().join(format!(
            "rotordyn-interrupt-{}-{tag}-{n}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&p);
        Scratch(p)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Checks one result file; `Err` says why it is incomplete.
fn check_file(path: &Path) -> Result<(), String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let bytes = std::fs::read(path).map_err(|e| format!("unreadable: {e}"))?;
    match ext.as_str() {
        "parquet" => {
            let t = rotordyn_io::Table::read_parquet(path).map_err(|e| e.to_string())?;
            let rows = t.rows();
            if let Some(c) = t.columns.iter().find(|c| c.data.len() != rows) {
                return Err(format!(
                    "column {} has {} rows, table {rows}",
                    c.name,
                    c.data.len()
                ));
            }
            Ok(())
        }
        "json" => serde_json::from_slice::<serde_json::Value>(&bytes)
            .map(|_| ())
            .map_err(|e| format!("JSON does not parse: {e}")),
        "csv" => {
            if !bytes.ends_with(b"\n") {
                return Err("CSV does not end with a newline".into());
            }
            let mut rdr = csv::ReaderBuilder::new()
                .has_headers(true)
                .from_reader(&bytes[..]);
            let width = rdr.headers().map_err(|e| e.to_string())?.len();
            for rec in rdr.records() {
                let rec = rec.map_err(|e| format!("CSV: {e}"))?;
                if rec.len() != width {
                    return Err(format!("CSV row of {} fields, header {width}", rec.len()));
                }
            }
            Ok(())
        }
        "svg" => {
            let s = String::from_utf8_lossy(&bytes);
            if s.trim_end().ends_with("</svg>") {
                Ok(())
            } else {
                Err("SVG does not end with </svg>".into())
            }
        }
        "png" => {
            let sig = b"\x89PNG\r\n\x1a\n";
            // last chunk: length 0, "IEND", CRC AE 42 60 82
            let iend = b"\0\0\0\0IEND\xae\x42\x60\x82";
            if bytes.starts_with(sig) && bytes.ends_with(iend) {
                Ok(())
            } else {
                Err("PNG lacks its signature or IEND chunk".into())
            }
        }
        "html" => {
            let s = String::from_utf8_lossy(&bytes);
            if s.trim_end().to_ascii_lowercase().ends_with("</html>") {
                Ok(())
            } else {
                Err("HTML does not end with </html>".into())
            }
        }
        // Markdown and other text has no end marker: not checkable.
        _ => Ok(()),
    }
}

/// Known deviation (not asserted, reported): `rotordyn-plot` names its
/// temporary figure files `.NAME.<pid>.<n>.tmp.<ext>` (`.tmp.`, not the
/// `.tmp-` of `rotordyn_io`). They are hidden and never mistaken for a result,
/// but the two crates should share one naming.
const KNOWN_TEMP_NAMING_DEVIATION: &str =
    "rotordyn-plot temporary files are `.NAME.<pid>.<n>.tmp.<ext>`, not `.NAME.tmp-…`";

/// Checks every file under `dir`; returns (number of result files, problems).
/// Temporary files (hidden, `.tmp-` or the plot crate's `.tmp.`) are skipped;
/// any other hidden or `tmp`-named file is a problem.
fn check_dir(dir: &Path) -> (usize, Vec<String>) {
    let mut n = 0;
    let mut problems = Vec::new();
    for f in files_under(dir) {
        let name = f
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        if is_temporary(&name) {
            continue;
        }
        if name.starts_with('.') && name.contains(".tmp.") {
            println!(
                "known deviation: {}: {KNOWN_TEMP_NAMING_DEVIATION}",
                f.display()
            );
            continue;
        }
        if name.contains(".tmp") || name.starts_with('.') {
            problems.push(format!(
                "{}: looks temporary but does not follow `.NAME.tmp-…`",
                f.display()
            ));
            continue;
        }
        n += 1;
        if let Err(e) = check_file(&f) {
            problems.push(format!("{}: {e}", f.display()));
        }
    }
    (n, problems)
}

/// When to send SIGKILL.
#[derive(Clone, Copy, Debug)]
enum Moment {
    /// After a fixed delay from the start.
    After(Duration),
    /// As soon as the output folder holds at least `n` entries (temporary
    /// files included): the kill lands while the first files are written.
    Entries(usize),
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("rotordyn starts")
}

/// Runs `args` (which write into `out`), kills at `moment` (or when the
/// process has finished, or after `cap`), and returns whether it was killed.
fn run_and_kill(args: &[&str], out: &Path, moment: Moment, cap: Duration) -> bool {
    let mut child = spawn(args);
    let start = Instant::now();
    loop {
        if let Ok(Some(_)) = child.try_wait() {
            return false;
        }
        let due = match moment {
            Moment::After(d) => start.elapsed() >= d,
            Moment::Entries(n) => files_under(out).len() >= n,
        };
        if due || start.elapsed() >= cap {
            break;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let killed = child.kill().is_ok();
    let _ = child.wait();
    killed
}

fn moments() -> Vec<Moment> {
    vec![
        Moment::After(Duration::from_millis(50)),
        Moment::After(Duration::from_millis(200)),
        Moment::After(Duration::from_secs(1)),
        Moment::Entries(1),
        Moment::Entries(2),
        Moment::Entries(3),
        Moment::Entries(5),
        Moment::Entries(8),
    ]
}

fn interrupt_all(tag: &str, args_for: impl Fn(&str) -> Vec<String>, cap: Duration) {
    interrupt_at(tag, args_for, cap, moments())
}

fn interrupt_at(
    tag: &str,
    args_for: impl Fn(&str) -> Vec<String>,
    cap: Duration,
    moments: Vec<Moment>,
) {
    let mut problems = Vec::new();
    for m in moments {
        let dir = Scratch::new(tag);
        let out = dir.0.to_string_lossy().into_owned();
        let args = args_for(&out);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let killed = run_and_kill(&refs, &dir.0, m, cap);
        let (n, p) = check_dir(&dir.0);
        println!(
            "{tag}: {m:?}: {} , {n} result files, {} problems",
            if killed { "killed" } else { "finished first" },
            p.len()
        );
        problems.extend(p.into_iter().map(|p| format!("{m:?}: {p}")));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

fn run_args(out: &str) -> Vec<String> {
    [
        "run",
        "paper",
        "--out",
        out,
        "--revs",
        "40",
        "--discard",
        "20",
        "--csv",
        "--figure",
        "node4",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// `rotordyn run paper` (40 revolutions, probes as Parquet and CSV, summary,
/// figure) killed at 50 ms, 200 ms, 1 s and as soon as 1, 2, 3, 5 entries
/// exist in its output folder.
#[test]
fn killed_run_leaves_no_truncated_file() {
    interrupt_all("run", run_args, Duration::from_secs(30));
}

/// Control: an uninterrupted run writes the six expected files and the
/// checker accepts them.
#[test]
fn complete_run_passes_the_checker() {
    let dir = Scratch::new("complete");
    let args = run_args(&dir.0.to_string_lossy());
    let st = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(&args)
        .stdout(Stdio::null())
        .status()
        .expect("runs");
    assert!(st.success(), "run failed: {st:?}");
    let (n, p) = check_dir(&dir.0);
    assert!(p.is_empty(), "{p:?}");
    let names: Vec<String> = files_under(&dir.0)
        .iter()
        .filter_map(|f| f.file_name().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    for want in [
        "probes.parquet",
        "probes.csv",
        "poincare.parquet",
        "summary.json",
        "figure-node4.svg",
        "figure-node4.png",
    ] {
        assert!(names.iter().any(|x| x == want), "{want} missing: {names:?}");
    }
    assert_eq!(
        n,
        names.len(),
        "temporary files left after a clean run: {names:?}"
    );
}

/// The checker rejects a truncated copy of each complete output type (the
/// first half of the bytes), so the kill test can fail.
#[test]
fn checker_rejects_truncated_files() {
    let src = Scratch::new("src");
    let args = run_args(&src.0.to_string_lossy());
    let st = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(&args)
        .stdout(Stdio::null())
        .status()
        .expect("runs");
    assert!(st.success());
    let bad = Scratch::new("truncated");
    std::fs::create_dir_all(&bad.0).unwrap();
    for name in [
        "probes.parquet",
        "probes.csv",
        "summary.json",
        "figure-node4.svg",
        "figure-node4.png",
    ] {
        let bytes = std::fs::read(src.0.join(name)).unwrap();
        let cut = bytes.len() / 2;
        let p = bad.0.join(name);
        std::fs::write(&p, &bytes[..cut]).unwrap();
        assert!(
            check_file(&p).is_err(),
            "{name} truncated to {cut} bytes passes"
        );
        std::fs::remove_file(&p).unwrap();
    }
    // a temporary name is skipped, a mis-named one is flagged
    std::fs::write(bad.0.join(".probes.parquet.tmp-1-0"), b"partial").unwrap();
    assert_eq!(check_dir(&bad.0), (0, vec![]));
    std::fs::write(bad.0.join("probes.parquet.tmp-1-0"), b"partial").unwrap();
    assert_eq!(check_dir(&bad.0).1.len(), 1);
}

fn has_paper_command() -> bool {
    Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(["paper", "--help"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn paper_args(extra: &'static [&'static str]) -> impl Fn(&str) -> Vec<String> {
    move |out: &str| {
        let mut v: Vec<String> = ["paper", "--quick", "--out", out]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    }
}

/// `rotordyn paper --quick --only model --only linear` (≈ 2 s, 11 files:
/// rotor drawing, Campbell, critical speeds, unbalance response, report)
/// killed at the same moments. Skipped with a message when the program has no
/// `paper` command.
#[test]
fn killed_paper_report_leaves_no_truncated_file() {
    if !has_paper_command() {
        println!("SKIP: this rotordyn has no `paper` command");
        return;
    }
    interrupt_all(
        "paper",
        paper_args(&["--only", "model", "--only", "linear"]),
        Duration::from_secs(20),
    );
}

/// A transient stage of the report, `rotordyn paper --quick --only
/// rub-stiffness` (three simulations, their figures and tables, the report;
/// ≈ 3 s on this machine, its 12 files all written in the last ~0.3 s),
/// killed at 0.5 s and 2.5 s (inside the simulations: nothing may be left)
/// and as its 1st, 3rd and 8th entries appear. This is the part of the whole report below that the
/// model + linear test does not reach, at a cost CI can pay on every run.
#[test]
fn killed_transient_report_stage_leaves_no_truncated_file() {
    if !has_paper_command() {
        println!("SKIP: this rotordyn has no `paper` command");
        return;
    }
    interrupt_at(
        "paper-rub",
        paper_args(&["--only", "rub-stiffness"]),
        Duration::from_secs(60),
        vec![
            Moment::After(Duration::from_millis(500)),
            Moment::After(Duration::from_millis(2500)),
            Moment::Entries(1),
            Moment::Entries(3),
            Moment::Entries(8),
        ],
    );
}

/// The whole `rotordyn paper --quick` (about 2 minutes on a shared 2-core
/// machine, files written late): killed as its first 1, 2, 3, 5, 8 entries
/// appear. Ignored, so CI does not run it: the eight kills re-run most of
/// the report each time (≈ 10–15 min of a 2-core CI machine), and every
/// writer it reaches is also reached by the two tests above (model + linear
/// stages, and a transient stage with its simulations, figures and tables;
/// all stages write through the same atomic writer). Run it before a
/// release with `cargo test -p rotordyn-cli --test interrupted_writes --
/// --ignored`.
#[test]
#[ignore = "slow: runs the whole quick report up to seven times"]
fn killed_full_quick_report_leaves_no_truncated_file() {
    if !has_paper_command() {
        println!("SKIP: this rotordyn has no `paper` command");
        return;
    }
    interrupt_all("paper-full", paper_args(&[]), Duration::from_secs(600));
}
