//! The one error type of the ROSS conversion layer.
//!
//! Every variant names the file, and where there is one the ROSS element
//! (its table name in the saved file, `Class_tag`) and the field, so that a
//! message reads `rotor.toml: "ShaftElement_Shaft 3".alpha = 8.05: …`.

use thiserror::Error;

/// Why a ROSS rotor could not be converted (or a rotordyn model exported).
#[derive(Debug, Error)]
pub enum RossError {
    /// The file could not be read.
    #[error("{path}: cannot read: {message}")]
    Io {
        /// File path.
        path: String,
        /// The system's reason.
        message: String,
    },
    /// The file is not valid TOML.
    #[error("{path}: TOML syntax error: {message}")]
    Syntax {
        /// File path.
        path: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A field is missing, of the wrong type or outside its range.
    #[error("{path}: {element}.{field}: {message}")]
    Field {
        /// File path.
        path: String,
        /// ROSS element table, quoted as in the file (`"ShaftElement_Shaft 0"`).
        element: String,
        /// Field name.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The element uses a ROSS feature rotordyn's model cannot express; a
    /// converted model would give different results.
    #[error("{path}: {element}.{field} = {value}: cannot convert: {reason}")]
    Unsupported {
        /// File path.
        path: String,
        /// ROSS element table (`"BearingElement_Bearing 0"`).
        element: String,
        /// Field name.
        field: String,
        /// The value found.
        value: String,
        /// Why it cannot be converted (what rotordyn lacks).
        reason: String,
    },
    /// A table whose class rotordyn does not know.
    #[error("{path}: {element}: cannot convert element class `{class}`: {reason}")]
    UnknownElement {
        /// File path.
        path: String,
        /// ROSS element table.
        element: String,
        /// Class name (the part of the table name before the first `_`).
        class: String,
        /// Which classes are converted.
        reason: String,
    },
    /// The rotor as a whole cannot be converted (no shaft, stations missing…).
    #[error("{path}: {message}")]
    Rotor {
        /// File path.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// The converted model failed rotordyn's own validation.
    #[error("{path}: the converted model is invalid: {source}")]
    Model {
        /// File path.
        path: String,
        /// The validation error.
        #[source]
        source: Box<rotordyn_model::ModelError>,
    },
    /// A rotordyn model feature that has no ROSS equivalent (export).
    #[error("{field}: cannot export to ROSS: {reason}")]
    NotExportable {
        /// Model field path (`pedestals[0]`, `bearings[1].speeds_rpm`).
        field: String,
        /// What ROSS lacks, or why the mapping would not be exact.
        reason: String,
    },
}
