//! The model layer's error type: every message is one line naming the source,
//! `line:column` when known, the field path, the rule and the value.
//!
//! Errors found in a text also carry the byte span of the offending key or
//! value ([`Location::span`]), a short [`ModelError::label`] for it and, where
//! there is one, a [`ModelError::help`] hint, so that a front end can show the
//! source line under the message (the `rotordyn` program does).

use std::ops::Range;
use thiserror::Error;

/// `file:line:col` (or `file` alone when the position is unknown).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// Source name (file name or preset name).
    pub source_name: String,
    /// 1-based line and column, when known.
    pub line_col: Option<(usize, usize)>,
    /// Byte range, in the source text, of the key or value the error is
    /// about (it starts at `line_col`); `None` when unknown. It may span
    /// several lines (a whole table).
    pub span: Option<Range<usize>>,
}

impl Location {
    /// A location without position (a model built in code, an override).
    pub fn unknown(source_name: impl Into<String>) -> Self {
        Location {
            source_name: source_name.into(),
            line_col: None,
            span: None,
        }
    }
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line_col {
            Some((l, c)) => write!(f, "{}:{}:{}", self.source_name, l, c),
            None => write!(f, "{}", self.source_name),
        }
    }
}

/// Errors from reading, validating or overriding a model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{path}: cannot read model file: {message}")]
    Io {
        /// File path.
        path: String,
        /// OS error text.
        message: String,
    },
    /// TOML syntax error, unknown key, missing key or wrong type.
    #[error("{location}: {path}{sep}{message}", sep = if path.is_empty() { "" } else { ": " })]
    Parse {
        /// Where (boxed: keeps the error small).
        location: Box<Location>,
        /// Nearest field path (may be empty).
        path: String,
        /// Parser message (one line).
        message: String,
    },
    /// A value breaks a rule.
    #[error("{location}: {path} = {value}: {rule}")]
    Invalid {
        /// Where (boxed: keeps the error small).
        location: Box<Location>,
        /// Field path, e.g. `bearings[1].k`.
        path: String,
        /// The offending value as text.
        value: String,
        /// The rule with its allowed range and unit, e.g. `must be finite and > 0 (N/m)`.
        rule: String,
    },
    /// A required key (or combination) is missing or two keys conflict.
    #[error("{location}: {path}: {message}")]
    Structure {
        /// Where (boxed: keeps the error small).
        location: Box<Location>,
        /// Field path of the table concerned.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// An override path does not exist or is not numeric.
    #[error("{source_name}: override `{path}`: {message}{}", if suggestions.is_empty() { String::new() } else { format!(" (did you mean: {})", suggestions.join(", ")) })]
    Override {
        /// Source name.
        source_name: String,
        /// The requested path.
        path: String,
        /// What is wrong.
        message: String,
        /// Nearby valid numeric paths.
        suggestions: Vec<String>,
    },
    /// Serialising the model failed (should not happen for a valid model).
    #[error("cannot write model as TOML: {0}")]
    Serialize(String),
}

/// Marks, in a rule or message, the start of a trailing hint that is shown as
/// `help:` rather than under the caret.
const HINT_MARKERS: [&str; 3] = [" (defined: ", " (nearest: ", " (did you mean"];

impl ModelError {
    /// Where the error is, for the variants found in a text.
    pub fn location(&self) -> Option<&Location> {
        match self {
            ModelError::Parse { location, .. }
            | ModelError::Invalid { location, .. }
            | ModelError::Structure { location, .. } => Some(location.as_ref()),
            _ => None,
        }
    }

    /// Byte span of the offending key or value in the source text, if known.
    pub fn span(&self) -> Option<Range<usize>> {
        self.location().and_then(|l| l.span.clone())
    }

    /// Short text to show under the span: the rule, or the parser's message
    /// without its list of allowed values (which goes to [`Self::help`]).
    pub fn label(&self) -> String {
        let text = match self {
            ModelError::Parse { message, .. } => {
                let m = message
                    .strip_prefix("TOML syntax error: ")
                    .unwrap_or(message);
                m.split_once(", expected ").map_or(m, |(head, _)| head)
            }
            ModelError::Invalid { rule, .. } => rule.as_str(),
            ModelError::Structure { message, .. } => message.as_str(),
            ModelError::Override { message, .. } => message.as_str(),
            ModelError::Io { message, .. } | ModelError::Serialize(message) => message.as_str(),
        };
        match HINT_MARKERS.iter().filter_map(|m| text.find(m)).min() {
            Some(cut) => text[..cut].to_string(),
            None => text.to_string(),
        }
    }

    /// A hint, when the error has one: what is allowed (the names that are
    /// defined, the keys or variants that are expected, the nearest node)
    /// and, for a near miss, `did you mean …?`.
    pub fn help(&self) -> Option<String> {
        match self {
            ModelError::Parse { message, .. } => {
                let (head, expected) = message.split_once(", expected ")?;
                let expected = expected.trim_end_matches(';').trim();
                if expected == "nothing" {
                    return None;
                }
                let given = head.split('`').nth(1);
                let names: Vec<&str> = expected
                    .split('`')
                    .skip(1)
                    .step_by(2)
                    .filter(|n| !n.is_empty())
                    .collect();
                let near = given.and_then(|g| nearest(g, &names));
                Some(match near {
                    Some(n) => format!("did you mean `{n}`? (expected {expected})"),
                    None => format!("expected {expected}"),
                })
            }
            ModelError::Invalid { rule, value, .. } => {
                let cut = HINT_MARKERS.iter().filter_map(|m| rule.find(m)).min()?;
                let hint = rule[cut..].trim().trim_start_matches('(');
                let hint = hint.strip_suffix(')').unwrap_or(hint);
                if let Some(list) = hint.strip_prefix("defined: ") {
                    let names: Vec<&str> = list.split(", ").collect();
                    let given = value.trim_matches('"');
                    return Some(match nearest(given, &names) {
                        Some(n) => format!("did you mean \"{n}\"? (defined: {list})"),
                        None => format!("defined: {list}"),
                    });
                }
                Some(hint.to_string())
            }
            ModelError::Override { suggestions, .. } if !suggestions.is_empty() => {
                Some(format!("did you mean: {}", suggestions.join(", ")))
            }
            _ => None,
        }
    }
}

/// The name closest to `given` when it is a plausible misspelling (edit
/// distance at most a third of the name, and at least one edit allowed).
fn nearest<'n>(given: &str, names: &[&'n str]) -> Option<&'n str> {
    let limit = (given.chars().count() / 3).max(1);
    names
        .iter()
        .map(|n| (crate::overrides::levenshtein(given, n), *n))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, n)| n)
}
