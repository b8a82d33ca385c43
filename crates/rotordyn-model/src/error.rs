//! The model layer's error type: every message is one line naming the source,
//! `line:column` when known, the field path, the rule and the value.

use thiserror::Error;

/// `file:line:col` (or `file` alone when the position is unknown).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// Source name (file name or preset name).
    pub source_name: String,
    /// 1-based line and column, when known.
    pub line_col: Option<(usize, usize)>,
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
        /// Where.
        location: Location,
        /// Nearest field path (may be empty).
        path: String,
        /// Parser message (one line).
        message: String,
    },
    /// A value breaks a rule.
    #[error("{location}: {path} = {value}: {rule}")]
    Invalid {
        /// Where.
        location: Location,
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
        /// Where.
        location: Location,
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
