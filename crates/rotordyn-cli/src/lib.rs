//! The `rotordyn` command-line program, as a library so tests can drive it.

pub mod case;
pub mod certify;
pub mod commands;
pub mod diagnostic;
pub mod error;
pub mod flags;
pub mod limits;
pub mod range;
pub mod report;
pub mod stdout;
pub mod sweep;
