//! Parameter sweeps: the library's ([`rotordyn_study::sweep`]: grid →
//! chains → parallel runs → journal → tables) with the program's parts:
//! the `--param`/`--shard` grammar and flag values ([`grid`]), the runner
//! with a progress callback ([`runner`]) and the figures ([`figures`]).
//!
//! The sweep folder holds `sweep.json` (model, grid and settings: the sweep's
//! identity), `journal.jsonl` (finished points, the resume record),
//! `sweep.parquet` (one row per point, Poincaré points as list columns) and
//! `poincare.parquet` (one row per Poincaré point), plus figures.

pub mod figures;
pub mod grid;
pub mod runner;

pub use rotordyn_study::sweep::{journal, output, point, record};
