//! Rotor-bearing model files for rotordyn: schema, validation, presets,
//! numeric overrides and a stable model hash.
//!
//! A model is a TOML file in SI units (speeds in rpm) describing materials, a
//! stepped/hollow shaft subdivided into beam elements, rigid disks, point
//! masses, linear bearings (constant or tabulated against speed), pedestals
//! with linear or looseness supports, unbalances, rub faults, gravity, the
//! looseness linearisation choice of linear analyses, transient-solver
//! settings and output probes. See `docs/model-file.md` for every key.
//!
//! # Usage
//!
//! ```
//! use rotordyn_model::{presets, Model};
//! let text = presets::toml("paper").unwrap();
//! let model = Model::from_toml_str(text, "paper.toml").unwrap();
//! assert_eq!(model.n_shaft_nodes(), 5);
//! assert_eq!(model.pedestal_node(0), 6);
//! // numeric overrides by dotted path (aliases: `speed`, `rub.k_r`, `looseness.kf2`)
//! let m2 = rotordyn_model::apply_overrides(text, "paper.toml", &[("speed", 6000.0)]).unwrap();
//! assert_eq!(m2.operating.speed_rpm, 6000.0);
//! ```
//!
//! # Errors
//!
//! Every error is one line: `file:line:col: path = value: rule (unit)`, e.g.
//! `paper.toml:14:5: bearings[1].k = -5: must be finite and >= 0 (N/m)`.
//! Errors found in a text also carry the byte span of the offending key or
//! value, a label and a hint ([`ModelError::span`], [`ModelError::label`],
//! [`ModelError::help`]) for showing the source line under the message.

#![warn(missing_docs)]
pub mod derived;
pub mod error;
pub mod harmonic;
pub mod lumped;
pub mod number;
pub mod overrides;
pub mod presets;
pub mod probe_names;
pub mod ranges;
pub mod schema;
pub mod spans;
pub mod start;
pub mod units;
pub mod validate;

pub use derived::{
    annulus_disk, hertz_a_eq4, hertz_a_eq5, shear_coefficient, ElementGeometry, Mesh,
};
pub use error::{Location, ModelError};
pub use number::{fmt_fixed, fmt_num};
pub use overrides::{apply_overrides, numeric_paths};
pub use probe_names::{Item, ItemKind, ProbeDof};
pub use schema::*;
pub use units::unit_of_path;
pub use validate::parse_probe;

use spans::SpanIndex;
use validate::Checker;

impl Model {
    /// Parses and validates a model from TOML text; `source_name` (a file
    /// name) prefixes every error message.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Model, ModelError> {
        let spans = SpanIndex::new(text);
        if let Err(e) = toml::de::DeTable::parse(text) {
            let mut err = parse_error(&e, source_name, &spans);
            if let ModelError::Parse { message, path, .. } = &mut err {
                *message = format!("TOML syntax error: {message}");
                path.clear();
            }
            return Err(err);
        }
        let model: Model =
            toml::from_str(text).map_err(|e| parse_error(&e, source_name, &spans))?;
        validate::validate(&model, &Checker::new(source_name, &spans))?;
        Ok(model)
    }

    /// Reads, parses and validates a model file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let mut model = Model::from_toml_str(&text, &path.display().to_string())?;
        if let Some(dir) = path.parent() {
            model.set_base_dir(dir);
        }
        Ok(model)
    }

    /// Validates a model built in code (errors carry no line numbers).
    pub fn validate(&self) -> Result<(), ModelError> {
        let spans = SpanIndex::default();
        validate::validate(self, &Checker::new("model", &spans))
    }

    /// The model as canonical TOML (all defaults written out); parsing it
    /// back gives an equal model.
    pub fn to_toml_string(&self) -> Result<String, ModelError> {
        toml::to_string_pretty(self).map_err(|e| ModelError::Serialize(e.to_string()))
    }

    /// Stable hash of the canonical TOML: SHA-256 hex (64 characters).
    pub fn model_hash(&self) -> Result<String, ModelError> {
        use sha2::{Digest, Sha256};
        let text = self.to_toml_string()?;
        let digest = Sha256::digest(text.as_bytes());
        Ok(digest.iter().map(|b| format!("{b:02x}")).collect())
    }
}

/// Converts a TOML/serde error into a one-line [`ModelError::Parse`].
pub(crate) fn parse_error(e: &toml::de::Error, source_name: &str, spans: &SpanIndex) -> ModelError {
    let mut span = e.span();
    let mut path = span
        .as_ref()
        .and_then(|s| spans.path_at(s.start))
        .unwrap_or_default();
    let mut message = e
        .message()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ");
    // an unknown key reported at its table (tagged enums lose the key's
    // span): point at the key itself
    if let Some(name) = quoted_after(&message, "unknown field `") {
        if !path.ends_with(&format!(".{name}")) && path != name {
            if let Some((p, s)) = spans.find_key_under(&path, name) {
                path = p;
                span = Some(s);
            }
        }
    }
    // an unknown variant inside a tagged table (`[pedestals.support]`) is
    // reported at the table too: point at the key whose value it is (the
    // tag `law` first, then the other keys); an error already at the value
    // has its key as path, with nothing under it
    if let Some(name) = quoted_after(&message, "unknown variant `") {
        if let Some((p, s)) = spans.find_string_under(&path, name, &["law"]) {
            path = p;
            span = Some(s);
        }
    }
    // a value of the wrong type inside a tagged table (`kf2 = "x"` under
    // `[pedestals.support]`) is reported at the table too: point at the key
    // holding that string (serde writes it as `string "x", expected …`)
    if let Some(value) = message
        .strip_prefix("invalid type: string \"")
        .and_then(|r| r.rsplit_once("\", expected"))
        .map(|(v, _)| v)
    {
        if let Some((p, s)) = spans.find_string_under(&path, value, &[]) {
            path = p;
            span = Some(s);
        }
    }
    // serde's untagged-enum message names a Rust type: say what is allowed
    if message.contains("untagged enum Coefficient") {
        message = "expected a number (N/m or N*s/m), or with `speeds_rpm` a list of numbers".into();
    } else if message.contains("untagged enum ShearCoefficient") {
        message = "expected \"cowper\", \"hutchinson\" or a number 0 < kappa <= 1".into();
    }
    ModelError::Parse {
        location: Box::new(Location {
            source_name: source_name.to_string(),
            line_col: span.as_ref().map(|s| spans.line_col(s.start)),
            span,
        }),
        path,
        message,
    }
}

/// The text between `prefix` (ending in a backquote) and the next backquote,
/// when `message` starts with `prefix`.
fn quoted_after<'m>(message: &'m str, prefix: &str) -> Option<&'m str> {
    message
        .strip_prefix(prefix)
        .and_then(|r| r.split('`').next())
}
