//! Error type of the plotting layer.
//!
//! Every failure names the figure and, where a file is involved, the path
//! (the stem the caller passed, or the exact file that could not be written).

use std::path::PathBuf;

/// Everything that can go wrong while validating figure data, drawing or writing files.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A required series is empty, or holds no finite point once NaN/±inf are filtered out.
    #[error("{figure}: `{field}` has no finite data to plot (output stem {path})")]
    EmptyData {
        /// Figure function that rejected the data (e.g. `four_panel`).
        figure: &'static str,
        /// Field of the data struct (e.g. `spectrum.amplitude_um`).
        field: String,
        /// Output stem requested by the caller.
        path: PathBuf,
    },
    /// Data that is present but inconsistent: mismatched lengths, a non-positive value on a
    /// log axis, an index out of range, …
    #[error("{figure}: invalid `{field}`: {detail} (output stem {path})")]
    InvalidData {
        /// Figure function that rejected the data.
        figure: &'static str,
        /// Field of the data struct.
        field: String,
        /// What is wrong and what is allowed.
        detail: String,
        /// Output stem requested by the caller.
        path: PathBuf,
    },
    /// The embedded font could not be parsed or registered with plotters.
    #[error("embedded font could not be registered: {detail}")]
    Font {
        /// Message from the font layer.
        detail: String,
    },
    /// The drawing backend failed while rendering (before or while writing `path`).
    #[error("rendering {path} failed: {detail}")]
    Render {
        /// File being produced.
        path: PathBuf,
        /// Message from plotters.
        detail: String,
    },
    /// Creating, writing or renaming a file failed.
    #[error("writing {path} failed: {source}")]
    Io {
        /// File (or temporary file) involved.
        path: PathBuf,
        /// Underlying I/O error.
        #[source]
        source: std::io::Error,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, PlotError>;
