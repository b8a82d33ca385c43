//! Bad-input corpus: every malformed model file under `tests/bad_models/` and
//! every malformed signal file under `tests/bad_signals/` is fed to the
//! `rotordyn` program, which must answer with exit code 2 and a first line
//! `error: <file>…<expected fragment>` on stderr, and never panic. When that
//! line names a position `<file>:<line>:<col>:` (model-file errors), the
//! offending source line follows as a snippet (gutter with that line number,
//! caret at that column); otherwise the message is that one line.
//!
//! Model files carry their expected fragment in a first-line comment
//! `# expect: <fragment>`; signal files are listed in
//! `tests/bad_signals/expect.tsv` (`file<TAB>exit code<TAB>fragment`, exit
//! code 0 for variants that must be accepted, e.g. BOM or CRLF).
//!
//! Cases whose message is known to be wrong (in a crate this test does not
//! own) are listed in [`KNOWN_FAILURES`]: they are run and reported but not
//! asserted, so every other case is still checked.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::rotordyn;

/// Corpus cases that currently fail, with the reason. These are reported on
/// each run; fixing the parser should make them pass (and they should then be
/// removed from this list).
const KNOWN_FAILURES: &[(&str, &str)] = &[];

fn tests_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests")
}

/// Checks one run: exit code, a first `error:` line naming `file_name` and
/// containing `fragment`, no panic; below it the snippet when the first line
/// names a position, else nothing (see [`check_snippet`]). Returns a
/// description of what is wrong.
fn verdict(out: &Output, expect_code: i32, file_name: &str, fragment: &str) -> Result<(), String> {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let code = out.status.code();
    if stderr.contains("panicked") {
        return Err(format!("panicked: {stderr}"));
    }
    if code != Some(expect_code) {
        return Err(format!(
            "exit code {code:?}, expected {expect_code}; stderr: {stderr}"
        ));
    }
    if expect_code == 0 {
        return Ok(());
    }
    let lines: Vec<&str> = stderr.lines().collect();
    let Some(&line) = lines.first() else {
        return Err("stderr is empty".to_string());
    };
    if !line.starts_with("error: ") {
        return Err(format!("stderr does not start with `error: `: {line}"));
    }
    if !line.contains(file_name) {
        return Err(format!(
            "message does not name the file {file_name}: {line}"
        ));
    }
    if !line.contains(fragment) {
        return Err(format!("message lacks `{fragment}`: {line}"));
    }
    check_snippet(&lines, file_name).map_err(|e| format!("{e}:\n{stderr}"))
}

/// `line:col` of the first `<file_name>:<line>:<col>:` in `text`.
fn position_after(text: &str, file_name: &str) -> Option<(usize, usize)> {
    let key = format!("{file_name}:");
    text.match_indices(&key).find_map(|(i, _)| {
        let mut parts = text[i + key.len()..].splitn(3, ':');
        let l = parts.next()?.parse().ok()?;
        let c = parts.next()?.parse().ok()?;
        parts.next()?;
        Some((l, c))
    })
}

/// The lines after the `error:` line. Without a position in the first line:
/// none. With `file:L:C`: a snippet whose gutter shows line `L` and whose
/// caret line (the next one) has its first `^` at column `C` of the shown
/// source (checked when the source line is short, plain ASCII without tabs,
/// so that columns are characters on screen); no ANSI escapes (stderr is a
/// pipe here).
fn check_snippet(lines: &[&str], file_name: &str) -> Result<(), String> {
    let rest = &lines[1..];
    if lines.iter().any(|l| l.contains('\x1b')) {
        return Err("ANSI escape in stderr that is not a terminal".to_string());
    }
    let Some((l, c)) = position_after(lines[0], file_name) else {
        return if rest.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "stderr has {} lines, expected 1 (no position, so no snippet)",
                lines.len()
            ))
        };
    };
    let gutter = format!("{l} | ");
    let Some(i) = rest
        .iter()
        .position(|r| r.trim_start().starts_with(&gutter))
    else {
        return Err(format!(
            "no snippet line `{gutter}…` under a message at {l}:{c}"
        ));
    };
    let shown = rest[i];
    let caret = rest.get(i + 1).copied().unwrap_or("");
    let Some(hat) = caret.find('^') else {
        return Err(format!("no caret line under the snippet line `{shown}`"));
    };
    let start = shown.find(&gutter).unwrap_or(0) + gutter.len();
    let source = &shown[start..];
    if source.is_ascii() && !source.contains('\t') && source.len() < 100 && hat != start + c - 1 {
        return Err(format!(
            "caret at column {} of the shown line, message says column {c}",
            hat as isize - start as isize + 1
        ));
    }
    Ok(())
}

/// Runs a list of (corpus-relative name, run output, expected code, fragment)
/// and asserts all but the known failures.
fn judge(results: Vec<(String, Output, i32, String)>) {
    let mut failures = Vec::new();
    for (rel, out, code, fragment) in &results {
        let file_name = Path::new(rel)
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let v = verdict(out, *code, &file_name, fragment);
        match KNOWN_FAILURES.iter().find(|(k, _)| k == rel) {
            Some((_, why)) => match v {
                Ok(()) => println!("KNOWN FAILURE NOW PASSES (remove it from the list): {rel}"),
                Err(e) => println!("known failure {rel}: {why}\n    now: {e}"),
            },
            None => {
                if let Err(e) = v {
                    failures.push(format!("{rel}: {e}"));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases fail:\n{}",
        failures.len(),
        results.len(),
        failures.join("\n")
    );
}

fn sorted_files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("corpus folder exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    v
}

/// Every malformed model file: `rotordyn modal FILE` exits 2 with its
/// expected first-line message (and the snippet when it has a position).
/// The corpus must hold at least 40 files (issue 8).
#[test]
fn bad_model_files_give_one_line_errors() {
    let dir = tests_dir().join("bad_models");
    let files = sorted_files(&dir, "toml");
    assert!(files.len() >= 40, "only {} bad model files", files.len());
    let mut results = Vec::new();
    for f in &files {
        let bytes = std::fs::read(f).expect("corpus file readable");
        let first = bytes.split(|&b| b == b'\n').next().unwrap_or_default();
        let first = String::from_utf8_lossy(first);
        let fragment = first
            .strip_prefix("# expect: ")
            .unwrap_or_else(|| panic!("{}: first line must be `# expect: …`", f.display()))
            .trim()
            .to_string();
        let name = f.file_name().unwrap_or_default().to_string_lossy();
        let out = rotordyn(&["modal", &f.to_string_lossy()]);
        results.push((format!("bad_models/{name}"), out, 2, fragment));
    }
    judge(results);
}

/// A name that is neither a file nor a preset is bad input naming both
/// possibilities.
#[test]
fn unknown_preset_name_is_bad_input() {
    let out = rotordyn(&["modal", "no-such-preset-or-file"]);
    verdict(
        &out,
        2,
        "no-such-preset-or-file",
        "no such model file, and not a preset (presets: ",
    )
    .unwrap();
}

/// The valid preset passes through the same path (control: the harness is
/// able to see success).
#[test]
fn paper_preset_is_accepted() {
    let out = rotordyn(&["modal", "paper"]);
    verdict(&out, 0, "", "").unwrap();
}

/// One line of `bad_signals/expect.tsv`.
struct SignalCase {
    file: String,
    code: i32,
    args: Vec<String>,
    fragment: String,
}

fn signal_cases() -> Vec<SignalCase> {
    let dir = tests_dir().join("bad_signals");
    let text = std::fs::read_to_string(dir.join("expect.tsv")).expect("expect.tsv readable");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(
                f.len(),
                4,
                "expect.tsv line needs 4 tab-separated fields: {l}"
            );
            SignalCase {
                file: f[0].to_string(),
                code: f[1].parse().expect("exit code is an integer"),
                args: f[2].split_whitespace().map(str::to_string).collect(),
                fragment: f[3].to_string(),
            }
        })
        .collect()
}

/// Every malformed signal file: `rotordyn bands FILE --fs 1024` (or the
/// arguments listed) exits 2 with the expected one-line message naming line
/// and column where the file has them; the BOM/CRLF/comment variants are
/// accepted (exit 0). The corpus must hold at least 15 bad files (issue 8).
#[test]
fn bad_signal_files_give_one_line_errors() {
    let dir = tests_dir().join("bad_signals");
    let cases = signal_cases();
    let n_bad = cases.iter().filter(|c| c.code == 2).count();
    assert!(n_bad >= 15, "only {n_bad} bad signal files");
    assert!(cases.iter().any(|c| c.code == 0), "no accepted variants");
    let mut results = Vec::new();
    for c in &cases {
        let path = dir.join(&c.file);
        assert!(path.is_file(), "{} listed but missing", c.file);
        let p = path.to_string_lossy().into_owned();
        let mut args = vec!["bands", p.as_str()];
        args.extend(c.args.iter().map(String::as_str));
        let out = rotordyn(&args);
        results.push((
            format!("bad_signals/{}", c.file),
            out,
            c.code,
            c.fragment.clone(),
        ));
    }
    judge(results);
}

/// A signal path that does not exist is bad input naming the path.
#[test]
fn missing_signal_file_is_bad_input() {
    let out = rotordyn(&["bands", "no/such/signal.csv", "--fs", "1024"]);
    verdict(&out, 2, "signal.csv", "no/such/signal.csv").unwrap();
}

/// Arguments after FILE in expect.tsv that `analyze` shares with `bands`.
const ANALYZE_SHARED_ARGS: &str = "--fs 1024";

/// When the program has an `analyze` command: every bad signal file whose
/// `bands` arguments are just `--fs 1024` also fails
/// `analyze FILE --fs 1024 --rpm 3000` with exit code 2 and one `error:` line
/// naming the file, without a panic (the fragment is not asserted: analyze
/// may check the record in another order).
#[test]
fn bad_signal_files_fail_analyze_too() {
    let probe = rotordyn(&["analyze", "--help"]);
    if probe.status.code() != Some(0) {
        println!("SKIP: this rotordyn has no `analyze` command");
        return;
    }
    let dir = tests_dir().join("bad_signals");
    let mut results = Vec::new();
    for c in signal_cases()
        .iter()
        .filter(|c| c.code == 2 && c.args.join(" ") == ANALYZE_SHARED_ARGS)
    {
        let p = dir.join(&c.file).to_string_lossy().into_owned();
        let out = rotordyn(&["analyze", &p, "--fs", "1024", "--rpm", "3000"]);
        results.push((format!("analyze/{}", c.file), out, 2, String::new()));
    }
    judge(results);
}

/// Output piped into a reader that has gone (`rotordyn preset paper | head
/// -1`): the program must not panic. The read end is closed right after the
/// start, before the program has written (the preset text is printed after
/// start-up), so the first write meets a closed pipe.
#[test]
fn closed_stdout_is_not_a_panic() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(["preset", "paper"])
        .env("RUST_BACKTRACE", "0")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("waits");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let rel = "closed_stdout/preset paper";
    let verdict = if stderr.contains("panicked") {
        Err(format!(
            "panicked: {}",
            stderr.lines().take(3).collect::<Vec<_>>().join(" | ")
        ))
    } else {
        Ok(())
    };
    match (KNOWN_FAILURES.iter().find(|(k, _)| *k == rel), verdict) {
        (Some(_), Ok(())) => println!("KNOWN FAILURE NOW PASSES (remove it from the list): {rel}"),
        (Some((_, why)), Err(e)) => println!("known failure {rel}: {why}\n    now: {e}"),
        (None, v) => v.unwrap(),
    }
}

/// Runs `args` with a 20 s guard (a step count that is accepted would start
/// an endless run): killed runs report as exit code None.
fn rotordyn_guarded(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts");
    let start = std::time::Instant::now();
    while child.try_wait().ok().flatten().is_none() {
        if start.elapsed() > std::time::Duration::from_secs(20) {
            let _ = child.kill();
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.wait_with_output().expect("waits")
}

/// Step counts whose product overflows (model file `integrator` values and
/// the `run` flags) must be bad input, not a panic or an endless run. Model
/// files under `bad_models/run/` are valid for `modal` and fail only `run`.
#[test]
fn huge_step_counts_are_bad_input() {
    let out_dir = std::env::temp_dir().join(format!("rotordyn-bad-run-{}", std::process::id()));
    let out = out_dir.to_string_lossy().into_owned();
    let mut results = Vec::new();
    for f in sorted_files(&tests_dir().join("bad_models").join("run"), "toml") {
        let text = std::fs::read_to_string(&f).expect("readable");
        let fragment = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{}: first line must be `# expect: …`", f.display()))
            .trim()
            .to_string();
        let name = f
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let o = rotordyn_guarded(&["run", &f.to_string_lossy(), "--out", &out]);
        results.push((format!("run/{name}"), o, 2, fragment));
    }
    for (flag, value) in [
        ("--steps-per-rev", "18446744073709551615"),
        ("--steps-per-rev", "4611686018427387904"),
        ("--revs", "18446744073709551615"),
    ] {
        let o = rotordyn_guarded(&["run", "paper", "--out", &out, flag, value, "--discard", "1"]);
        // the message names the flag and its value, then the allowed range
        results.push((format!("run/{flag} {value}"), o, 2, "must be".to_string()));
    }
    let _ = std::fs::remove_dir_all(&out_dir);
    judge(results);
}

/// Out-of-range `bands` flags on a valid signal: exit 2, one `error:` line
/// naming the file (or the flag) and the rule, no panic.
#[test]
fn bands_flag_values_are_bad_input() {
    let f = tests_dir().join("bad_signals").join("ok_plain.csv");
    let p = f.to_string_lossy().into_owned();
    let cases: &[(&[&str], &str, &str)] = &[
        (&["--fs", "1e-300"], "ok_plain.csv", "rate ratio"),
        (&["--fs", "1e300"], "ok_plain.csv", "rate ratio"),
        (
            &["--fs", "1024", "--resample", "1e-300"],
            "ok_plain.csv",
            "rate ratio",
        ),
        (
            &["--fs", "1024", "--level", "0"],
            "ok_plain.csv",
            "level must be >= 1",
        ),
        (
            &["--fs", "1024", "--level", "100"],
            "ok_plain.csv",
            "maximum level is 11",
        ),
        (
            &["--fs", "1024", "--wavelet", "db0"],
            "ok_plain.csv",
            "unknown wavelet `db0`",
        ),
        (
            &["--fs", "1024", "--mode", "foo"],
            "--mode",
            "unknown extension mode `foo`",
        ),
        (&["--fs", "1024", "--order", "foo"], "--order", "foo"),
        (&["--fs", "1024", "--rpm", "1e300"], "--rpm", "speed_rpm"),
    ];
    let mut results = Vec::new();
    for (args, name, fragment) in cases {
        let mut a = vec!["bands", p.as_str()];
        a.extend_from_slice(args);
        let out = rotordyn(&a);
        // `judge` names the case by its last path component: use the flag
        let rel = format!("bands-flags/{}", args.join(" "));
        let file_named = verdict(&out, 2, name, fragment);
        results.push((rel, out, file_named));
    }
    let failures: Vec<String> = results
        .into_iter()
        .filter_map(|(rel, _, v)| v.err().map(|e| format!("{rel}: {e}")))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The band energies `bands FILE --json` reports for one column.
fn band_energies(file: &str, args: &[&str]) -> (f64, Vec<f64>) {
    let path = tests_dir().join("bad_signals").join(file);
    let p = path.to_string_lossy().into_owned();
    let mut all = vec!["bands", p.as_str(), "--json"];
    all.extend_from_slice(args);
    let out = rotordyn(&all);
    assert_eq!(out.status.code(), Some(0), "{file}: {out:?}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let a = &v["analysis"];
    let bands = a["energies"]["bands"]
        .as_array()
        .expect("bands")
        .iter()
        .map(|b| b["energy"].as_f64().expect("energy"))
        .collect();
    (a["fs_in_hz"].as_f64().expect("fs"), bands)
}

/// The accepted variants read the same numbers as the plain file: with a
/// byte-order mark, CRLF line ends (alone and together), comment and blank
/// lines, or spaces around the delimiters, `bands` gives bit-identical band
/// energies for the same column (the values are the same text); with a
/// time column instead of `--fs`, the rate read from its 9-digit times
/// (1/0.000976562 Hz = 1024.0004 Hz, 4e-7 off) shifts the band edges by
/// that much, so the energies agree to 1e-5 of the largest band.
#[test]
fn accepted_signal_variants_parse_to_the_plain_file_s_numbers() {
    for column in ["x", "y"] {
        let (fs, plain) = band_energies("ok_plain.csv", &["--fs", "1024", "--column", column]);
        assert_eq!(fs, 1024.0);
        for file in [
            "ok_crlf.csv",
            "ok_bom.csv",
            "ok_bom_crlf.csv",
            "ok_comments_blank_lines.csv",
            "ok_spaces.csv",
        ] {
            let (_, e) = band_energies(file, &["--fs", "1024", "--column", column]);
            assert_eq!(e, plain, "{file}, column {column}");
        }
        let (fs_t, e) = band_energies("ok_time_column.csv", &["--column", column]);
        assert!(
            (fs_t - 1024.0).abs() < 1e-3,
            "fs from the time column {fs_t}"
        );
        let top = plain.iter().fold(0.0_f64, |m, &x| m.max(x));
        for (a, b) in e.iter().zip(&plain) {
            assert!((a - b).abs() <= 1e-5 * top, "time column: {a} vs {b}");
        }
    }
}
