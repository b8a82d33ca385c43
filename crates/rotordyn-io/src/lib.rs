//! Output files for rotordyn: atomic writes, columnar tables (Parquet, CSV),
//! JSON documents and NumPy `.npy` matrices.
//!
//! Every writer goes through [`atomic`]: data is written to a temporary file in
//! the destination directory, flushed to disk, then renamed over the target, so
//! a crash or a signal never leaves a truncated result file behind. A folder
//! of results goes through [`staging`]: written into a staging folder beside
//! it and swapped in whole, so it never mixes the files of two runs.
//! [`stale`] removes what killed writers left.

pub mod atomic;
pub mod lock;
pub mod npy;
pub mod parquet_columns;
pub mod staging;
pub mod stale;
pub mod table;

pub use atomic::{write_atomic, write_json};
pub use lock::FolderLock;
pub use npy::{npy_bytes, read_npy, write_npy, NpyArray};
pub use parquet_columns::{read_parquet_floats, FloatColumn};
pub use staging::{Marker, StagedDir, MARKER};
pub use table::{Column, ColumnData, Table};

use std::path::PathBuf;

/// Errors of the output layer; each names the file concerned.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The operating system refused a read or write.
    #[error("{path}: {source}")]
    Os {
        /// File or directory concerned.
        path: PathBuf,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Encoding a file failed (Parquet, JSON, CSV).
    #[error("{path}: cannot encode {format}: {message}")]
    Encode {
        /// File concerned.
        path: PathBuf,
        /// Format being written.
        format: &'static str,
        /// What went wrong.
        message: String,
    },
    /// A table was malformed (columns of different lengths, etc.).
    #[error("table {table}: {message}")]
    Table {
        /// Table name.
        table: String,
        /// What is wrong.
        message: String,
    },
    /// An output folder that may not be replaced (a user's own folder, a
    /// file, the output of another command).
    #[error("{path}: {reason}")]
    Refused {
        /// Folder concerned.
        path: PathBuf,
        /// Why, and what to do instead.
        reason: String,
    },
    /// Reading a file failed.
    #[error("{path}: {message}")]
    Read {
        /// File concerned.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}
