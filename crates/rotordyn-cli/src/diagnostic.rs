//! The source snippet shown under an `error:` line: the offending line of a
//! model file (or signal file) with a line-number gutter, a caret under the
//! offending key or value with a short label, and a `help:` line when the
//! error has a hint. Rendered by `annotate-snippets` (the renderer of the
//! Rust compiler's messages), without colour unless asked for.
//!
//! ```text
//! error: rotor.toml:45:5: bearings[1].k = -200000: must be finite and >= 0 (N/m)
//!    |
//! 45 | k = -2e5
//!    |     ^^^^ must be finite and >= 0 (N/m)
//! ```

use annotate_snippets::{AnnotationKind, Group, Level, Renderer, Snippet};
use std::ops::Range;

/// What the renderer needs: the whole source text, the byte span of the
/// offending key or value, a label for it and an optional hint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceSnippet {
    /// The source text (the whole file).
    pub text: String,
    /// Byte range of the offending key or value in `text`.
    pub span: Range<usize>,
    /// Short text shown after the caret.
    pub label: String,
    /// Shown as `= help: …` below the snippet.
    pub help: Option<String>,
}

impl SourceSnippet {
    /// The snippet of a model error, when it carries a span into `text`.
    pub fn of_model_error(e: &rotordyn_model::ModelError, text: &str) -> Option<SourceSnippet> {
        let span = e.span()?;
        if span.start > text.len() {
            return None;
        }
        Some(SourceSnippet {
            text: text.to_string(),
            span,
            label: e.label(),
            help: e.help(),
        })
    }
}

/// Whether to colour the snippet: only on a terminal, and not when the
/// `NO_COLOR` environment variable is set to a non-empty value or `TERM` is
/// `dumb`.
pub fn color_wanted(
    stderr_is_terminal: bool,
    no_color: Option<&std::ffi::OsStr>,
    term: Option<&std::ffi::OsStr>,
) -> bool {
    stderr_is_terminal && no_color.is_none_or(|v| v.is_empty()) && term.is_none_or(|t| t != "dumb")
}

/// [`color_wanted`] for this process's stderr and environment.
pub fn color_for_stderr() -> bool {
    use std::io::IsTerminal;
    color_wanted(
        std::io::stderr().is_terminal(),
        std::env::var_os("NO_COLOR").as_deref(),
        std::env::var_os("TERM").as_deref(),
    )
}

/// The span limited to its first line (a whole table is shown by its
/// header line), inside the text and on character boundaries.
fn first_line_span(text: &str, span: &Range<usize>) -> Range<usize> {
    let mut start = span.start.min(text.len());
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    let mut end = span.end.clamp(start, text.len());
    while !text.is_char_boundary(end) {
        end += 1;
    }
    if let Some(nl) = text[start..end].find(['\n', '\r']) {
        end = start + nl;
    }
    // no trailing blanks under the caret
    end = start + text[start..end].trim_end().len();
    start..end
}

/// Renders the snippet (several lines, each ending in a newline) to go
/// under the `error:` line; `color` adds ANSI styles.
pub fn render(s: &SourceSnippet, color: bool) -> String {
    let span = first_line_span(&s.text, &s.span);
    let mut group = Group::with_level(Level::ERROR).element(
        Snippet::source(s.text.as_str())
            .line_start(1)
            .fold(true)
            .annotation(AnnotationKind::Primary.span(span).label(s.label.as_str())),
    );
    if let Some(help) = &s.help {
        group = group.element(Level::HELP.message(help.as_str()));
    }
    let renderer = if color {
        Renderer::styled()
    } else {
        Renderer::plain()
    };
    let mut out = renderer.render(&[group]);
    if !out.ends_with('\n') {
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::OsStr;

    fn snippet(text: &str, needle: &str, label: &str, help: Option<&str>) -> SourceSnippet {
        let start = text.find(needle).expect("needle in text");
        SourceSnippet {
            text: text.to_string(),
            span: start..start + needle.len(),
            label: label.to_string(),
            help: help.map(str::to_string),
        }
    }

    /// Line `n` (1-based) of the output whose gutter shows `n`.
    fn gutter_line(out: &str, n: usize) -> Option<&str> {
        out.lines()
            .find(|l| l.trim_start().starts_with(&format!("{n} |")))
    }

    #[test]
    fn caret_under_the_value_with_gutter_and_help() {
        let text = "a = 1\n[b]\nk = -5\nz = 2\n";
        let out = render(
            &snippet(text, "-5", "must be >= 0 (N/m)", Some("try 5")),
            false,
        );
        let src = gutter_line(&out, 3).expect("line 3 shown");
        assert!(src.ends_with("| k = -5"), "{out}");
        let lines: Vec<&str> = out.lines().collect();
        let i = lines.iter().position(|l| *l == src).unwrap();
        let caret = lines[i + 1];
        // the caret sits under `-5`: same column as in the source line
        let col_src = src.find("-5").unwrap();
        assert_eq!(caret.find('^'), Some(col_src), "{out}");
        assert!(caret.ends_with("^^ must be >= 0 (N/m)"), "{out}");
        assert!(out.contains("= help: try 5"), "{out}");
        assert!(!out.contains('\x1b'));
        // the other lines of the file are not shown
        assert!(gutter_line(&out, 1).is_none(), "{out}");
    }

    #[test]
    fn multi_line_span_is_cut_to_its_first_line() {
        let text = "x = 1\n[[pedestals]]\nname = \"p\"\nmass = 1.0\n";
        let start = text.find("[[pedestals]]").unwrap();
        let s = SourceSnippet {
            text: text.to_string(),
            span: start..text.len(),
            label: "carries no bearing".into(),
            help: None,
        };
        let out = render(&s, false);
        assert!(gutter_line(&out, 2).is_some_and(|l| l.ends_with("[[pedestals]]")));
        assert!(
            out.contains(&format!("{} carries no bearing", "^".repeat(13))),
            "{out}"
        );
        assert!(gutter_line(&out, 4).is_none(), "{out}");
        assert!(!out.contains("help"));
    }

    #[test]
    fn tabs_and_wide_characters_keep_the_caret_aligned() {
        let text = "name = \"Läufer 转子\"\n\tk\t= -5\n";
        let out = render(&snippet(text, "-5", "bad", None), false);
        let lines: Vec<&str> = out.lines().collect();
        let i = lines
            .iter()
            .position(|l| l.trim_start().starts_with("2 |"))
            .expect("line 2 shown");
        // tabs are expanded in the shown line; the caret follows them
        let shown = lines[i];
        let caret = lines[i + 1];
        assert!(!shown.contains('\t'), "{out}");
        assert_eq!(caret.find('^'), shown.find("-5"), "{out}");
        let text = "name = \"Läufer 转子\" x\n";
        let out = render(&snippet(text, "x", "bad", None), false);
        let lines: Vec<&str> = out.lines().collect();
        let i = lines.iter().position(|l| l.contains("转子")).unwrap();
        // 转子 are two columns wide each: the caret is under `x` on screen
        let before = &lines[i][..lines[i].find('x').unwrap()];
        let width: usize = before
            .chars()
            .map(|c| {
                if ('\u{4e00}'..='\u{9fff}').contains(&c) {
                    2
                } else {
                    1
                }
            })
            .sum();
        assert_eq!(lines[i + 1].find('^'), Some(width), "{out}");
    }

    #[test]
    fn odd_spans_do_not_panic() {
        let text = "é = 1\n";
        for span in [0..1, 1..2, 3..100, 6..6, 0..0, 100..200] {
            let s = SourceSnippet {
                text: text.into(),
                span,
                label: "x".into(),
                help: None,
            };
            let out = render(&s, false);
            assert!(out.contains('|'), "{out}");
        }
        let empty = SourceSnippet {
            text: String::new(),
            span: 0..0,
            label: "empty".into(),
            help: None,
        };
        assert!(render(&empty, false).contains("empty"));
    }

    #[test]
    fn colour_only_on_a_terminal_without_no_color() {
        assert!(color_wanted(true, None, Some(OsStr::new("xterm"))));
        assert!(!color_wanted(false, None, None));
        assert!(!color_wanted(true, Some(OsStr::new("1")), None));
        assert!(color_wanted(true, Some(OsStr::new("")), None));
        assert!(!color_wanted(true, None, Some(OsStr::new("dumb"))));
        let text = "k = -5\n";
        let s = snippet(text, "-5", "bad", Some("hint"));
        assert!(render(&s, true).contains('\x1b'));
        assert!(!render(&s, false).contains('\x1b'));
        // deterministic
        assert_eq!(render(&s, false), render(&s, false));
    }
}
