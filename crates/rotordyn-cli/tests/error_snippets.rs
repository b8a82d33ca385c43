//! The source snippet under a model-file error (issue 8): the first line is
//! the one-line message `error: file:line:col: …`; below it the offending
//! line with its line number in a gutter, a caret under the key or value and
//! a `help:` line when the error has a hint. No colour unless stderr is a
//! terminal and `NO_COLOR` is unset; errors without a position stay one line.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bad_model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_models")
        .join(name)
}

fn rotordyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .env_remove("NO_COLOR")
        .output()
        .expect("the rotordyn binary built by cargo runs")
}

/// 1-based number of the first line of `text` equal to `line`.
fn line_number(text: &str, line: &str) -> usize {
    text.lines()
        .position(|l| l == line)
        .unwrap_or_else(|| panic!("`{line}` not in the model file"))
        + 1
}

/// Stderr of `rotordyn modal FILE`, checked for exit code 2.
fn modal_stderr(path: &Path) -> String {
    let out = rotordyn(&["modal", &path.to_string_lossy()]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    String::from_utf8(out.stderr).expect("stderr is UTF-8")
}

/// The shown source line with gutter `n |` and the caret line below it.
fn shown_and_caret(stderr: &str, n: usize) -> (&str, &str) {
    let lines: Vec<&str> = stderr.lines().collect();
    let i = lines
        .iter()
        .position(|l| l.trim_start().starts_with(&format!("{n} | ")))
        .unwrap_or_else(|| panic!("no snippet line {n}:\n{stderr}"));
    (lines[i], lines.get(i + 1).copied().unwrap_or(""))
}

/// Column (0-based, in the rendered lines) where `needle` starts in the shown
/// line, and the caret run below it.
fn caret_under(shown: &str, caret: &str, needle: &str) -> (usize, usize, usize) {
    let col = shown.find(needle).expect("needle in the shown line");
    let hat = caret.find('^').expect("caret line has a ^");
    let len = caret[hat..].chars().take_while(|&c| c == '^').count();
    (col, hat, len)
}

#[test]
fn unknown_variant_points_at_its_key_with_the_allowed_values() {
    let path = bad_model("unknown_form.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let n = line_number(&text, "form = \"smooth\"");
    let stderr = modal_stderr(&path);
    let first = stderr.lines().next().unwrap();
    // the first line is the one-line message, naming the key's line:col
    assert!(
        first.starts_with("error: ")
            && first.contains(&format!(
                "unknown_form.toml:{n}:8: pedestals[0].support.form: unknown variant `smooth`"
            )),
        "{stderr}"
    );
    let (shown, caret) = shown_and_caret(&stderr, n);
    assert!(shown.ends_with(" | form = \"smooth\""), "{stderr}");
    let (col, hat, len) = caret_under(shown, caret, "\"smooth\"");
    assert_eq!((hat, len), (col, "\"smooth\"".len()), "{stderr}");
    assert!(
        stderr.contains("= help: expected `continuous` or `secant`"),
        "{stderr}"
    );
    assert!(
        !stderr.contains('\x1b'),
        "ANSI escapes on a pipe: {stderr:?}"
    );
}

#[test]
fn misspelled_pedestal_reference_suggests_the_defined_name() {
    let path = bad_model("pedestal_missing.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let n = line_number(&text, "pedestal = \"middle pedestl\"");
    let stderr = modal_stderr(&path);
    let first = stderr.lines().next().unwrap();
    assert!(
        first.contains(&format!(
            "pedestal_missing.toml:{n}:12: bearings[1].pedestal = \"middle pedestl\": unknown pedestal (defined: middle pedestal)"
        )),
        "{stderr}"
    );
    let (shown, caret) = shown_and_caret(&stderr, n);
    let (col, hat, len) = caret_under(shown, caret, "\"middle pedestl\"");
    assert_eq!((hat, len), (col, "\"middle pedestl\"".len()), "{stderr}");
    assert!(caret.ends_with("^ unknown pedestal"), "{stderr}");
    assert!(
        stderr.contains("= help: did you mean \"middle pedestal\"? (defined: middle pedestal)"),
        "{stderr}"
    );
    // the snippet shows the one offending line, not its neighbours
    assert!(
        !stderr.contains(&format!("{} | ", n - 1)) && !stderr.contains(&format!("{} | ", n + 1)),
        "{stderr}"
    );
}

/// A model with a UTF-8 title and tabs around the bad value: the shown line
/// has its tabs expanded and the caret stays under the value.
#[test]
fn tabs_and_utf8_in_the_line() {
    let dir = std::env::temp_dir().join(format!("rotordyn-snippet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let preset = rotordyn(&["preset", "paper"]);
    assert_eq!(preset.status.code(), Some(0));
    let text = String::from_utf8(preset.stdout).unwrap();
    let first_k = text.find("\nk = ").expect("a bearing k in the preset") + 1;
    let end = first_k + text[first_k..].find('\n').unwrap();
    let edited = format!(
        "# Läufer 转子 ü\n{}\tk\t=\t-2e5 # 转子\n{}",
        &text[..first_k],
        &text[end + 1..]
    );
    let n = line_number(&edited, "\tk\t=\t-2e5 # 转子");
    let path = dir.join("tabs-ü.toml");
    std::fs::write(&path, &edited).unwrap();
    let stderr = modal_stderr(&path);
    let first = stderr.lines().next().unwrap();
    // line:col as today: the column counts bytes (1 + tab, k, tab, =, tab)
    assert!(
        first.contains(&format!(
            "tabs-ü.toml:{n}:6: bearings[0].k = -200000: must be finite and >= 0 (N/m)"
        )),
        "{stderr}"
    );
    let (shown, caret) = shown_and_caret(&stderr, n);
    assert!(!shown.contains('\t'), "tabs expanded: {stderr}");
    assert!(shown.contains("# 转子"), "{stderr}");
    let (col, hat, len) = caret_under(shown, caret, "-2e5");
    assert_eq!((hat, len), (col, 4), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Errors without a position (a file that cannot be read as text, a path
/// that is a folder) are the one line alone.
#[test]
fn errors_without_a_position_are_one_line() {
    let stderr = modal_stderr(&bad_model("invalid_utf8.toml"));
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("error: ") && stderr.contains("invalid_utf8.toml: cannot read"));
    let dir = std::env::temp_dir();
    let stderr = modal_stderr(&dir);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("cannot read model file"), "{stderr}");
}

/// The same input gives the same bytes.
#[test]
fn output_is_deterministic() {
    let path = bad_model("unknown_pieces.toml");
    let a = modal_stderr(&path);
    let b = modal_stderr(&path);
    assert_eq!(a, b);
    assert!(a.lines().count() > 2, "{a}");
}

/// Runs `rotordyn modal FILE` on a pseudo-terminal (util-linux `script`),
/// with `NO_COLOR` set or not; None when `script` is not there or gives no
/// pseudo-terminal. CI (`.ci/run`) installs `script` (package bsdutils) and
/// sets `ROTORDYN_REQUIRE_REFERENCE`: then a missing `script` is a failure,
/// not a skip.
fn modal_on_a_terminal(path: &Path, no_color: bool) -> Option<String> {
    let cmd = format!(
        "'{}' modal '{}'",
        env!("CARGO_BIN_EXE_rotordyn"),
        path.display()
    );
    let mut c = Command::new("script");
    c.args(["-q", "-e", "-c", &cmd, "/dev/null"])
        .env("TERM", "xterm")
        .env("RUST_BACKTRACE", "0")
        .stdin(std::process::Stdio::null());
    if no_color {
        c.env("NO_COLOR", "1");
    } else {
        c.env_remove("NO_COLOR");
    }
    let skip = |why: String| -> Option<String> {
        assert!(
            std::env::var_os("ROTORDYN_REQUIRE_REFERENCE").is_none(),
            "terminal check cannot run ({why}), and ROTORDYN_REQUIRE_REFERENCE is set (CI installs `script` from bsdutils)"
        );
        println!("SKIP terminal check: {why}");
        None
    };
    let out = match c.output() {
        Ok(out) => out,
        Err(e) => return skip(format!("cannot run `script`: {e}")),
    };
    if out.status.code() != Some(2) {
        // no pseudo-terminal here, or another `script`
        return skip(format!("script gave {:?}", out.status.code()));
    }
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// On a terminal the snippet is coloured, and `NO_COLOR` switches that off;
/// the text is the same either way.
#[test]
fn colour_on_a_terminal_unless_no_color() {
    let path = bad_model("neg_bearing_k.toml");
    let Some(coloured) = modal_on_a_terminal(&path, false) else {
        println!("SKIP: cannot run on a pseudo-terminal");
        return;
    };
    let plain = modal_on_a_terminal(&path, true).expect("ran once already");
    assert!(coloured.contains('\x1b'), "{coloured:?}");
    assert!(!plain.contains('\x1b'), "{plain:?}");
    let strip = |s: &str| {
        let mut out = String::new();
        let mut it = s.chars();
        while let Some(c) = it.next() {
            if c == '\x1b' {
                // CSI … final byte
                for d in it.by_ref() {
                    if d.is_ascii_alphabetic() {
                        break;
                    }
                }
            } else if c != '\r' {
                out.push(c);
            }
        }
        out
    };
    assert_eq!(strip(&coloured), strip(&plain));
    assert!(plain.contains("| k = -5"), "{plain}");
}
