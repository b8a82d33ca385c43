//! Parameter sweeps: grid → chains → parallel runs → journal → tables.
//!
//! The sweep folder holds `sweep.json` (model, grid and settings: the sweep's
//! identity), `journal.jsonl` (finished points, the resume record),
//! `sweep.parquet` (one row per point, Poincaré points as list columns) and
//! `poincare.parquet` (one row per Poincaré point), plus figures.

pub mod figures;
pub mod grid;
pub mod journal;
pub mod output;
pub mod point;
pub mod record;
pub mod runner;
