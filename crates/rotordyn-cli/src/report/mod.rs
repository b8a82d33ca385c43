//! `rotordyn paper`: the seed paper's whole study on the built-in model,
//! written as `index.html` + `report.md` with figures (SVG + PNG) under
//! `figures/` and the data behind them under `data/`.
//!
//! Stages (each can run alone with `--only`): `model`, `linear`,
//! `rub-stiffness`, `looseness-stiffness`, `speed`, `waterfall`, `bands`,
//! `bifurcation`, `comparison`. Nonlinear runs are independent jobs run in
//! parallel (rayon); results are collected in a fixed order, so the report is
//! the same whatever the thread count.

pub mod cases;
pub mod doc;
pub mod names;
mod stages;
pub mod verdicts;

use crate::error::{CliError, CliResult};
use std::path::{Path, PathBuf};

/// A report stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Stage {
    /// Rotor drawing, parameters and every unstated choice.
    Model,
    /// Campbell diagram, critical speeds, unbalance response.
    Linear,
    /// §3.1: rub stiffness k_r = 2e5, 5e6, 8e7 N/m (node 4).
    RubStiffness,
    /// §3.2: looseness stiffness kf2 = 1e5, 5e5, 5e6 N/m (node 6).
    LoosenessStiffness,
    /// §3.3: speed 3500, 4000, 6000 rpm (node 6).
    Speed,
    /// Fig. 10: waterfall of the spectrum against speed.
    Waterfall,
    /// §3.4: wavelet packet band energies at 1000–4000 rpm.
    Bands,
    /// Bifurcation diagrams over speed and over k_r.
    Bifurcation,
    /// The comparison table with the paper (MODEL.md §7) and the variants.
    Comparison,
}

impl Stage {
    /// All stages in report order.
    pub const ALL: [Stage; 9] = [
        Stage::Model,
        Stage::Linear,
        Stage::RubStiffness,
        Stage::LoosenessStiffness,
        Stage::Speed,
        Stage::Waterfall,
        Stage::Bands,
        Stage::Bifurcation,
        Stage::Comparison,
    ];
}

/// Options of `rotordyn paper`.
#[derive(Clone, Debug)]
pub struct PaperOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Coarse version for a first look.
    pub quick: bool,
    /// Run only these stages (empty: all).
    pub only: Vec<Stage>,
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// Show a progress bar.
    pub progress: bool,
}

/// Resolution of the nonlinear runs.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Resolution {
    /// The `--quick` resolution.
    pub quick: bool,
    /// Steps per revolution at Δt.
    pub steps_per_rev: usize,
    /// Revolutions in total.
    pub revs: usize,
    /// Revolutions discarded.
    pub discard: usize,
    /// Revolutions (total, discarded) of the sweep runs (bifurcation, waterfall).
    pub sweep_revs: (usize, usize),
    /// Speed step of the speed sweeps (rpm).
    pub speed_step_rpm: f64,
    /// Points of the k_r bifurcation.
    pub kr_points: usize,
    /// Run the variants of the comparison table (full mode only).
    pub variants: bool,
    /// Estimate the main cases' largest Lyapunov exponents for the
    /// classifier (full mode only: two more runs per verdict).
    pub lyapunov: bool,
    /// The certificate of the nine cases' verdicts (both looseness laws):
    /// `full` in the full report, `dt` (Δt and Δt/2 only) with `--quick`.
    pub certify: crate::certify::Certify,
    /// Speed step of the Campbell diagram (rpm).
    pub campbell_step_rpm: f64,
}

impl Resolution {
    /// Full or quick resolution.
    pub fn new(quick: bool) -> Resolution {
        if quick {
            Resolution {
                quick: true,
                steps_per_rev: 512,
                revs: 200,
                discard: 120,
                sweep_revs: (200, 120),
                speed_step_rpm: 1500.0,
                kr_points: 4,
                variants: false,
                lyapunov: false,
                certify: crate::certify::Certify::Dt,
                campbell_step_rpm: 500.0,
            }
        } else {
            Resolution {
                quick: false,
                steps_per_rev: 512,
                revs: 350,
                discard: 150,
                sweep_revs: (250, 150),
                speed_step_rpm: 250.0,
                kr_points: 31,
                variants: true,
                lyapunov: true,
                certify: crate::certify::Certify::Full,
                campbell_step_rpm: 100.0,
            }
        }
    }
}

/// Runs the report. The folder is written as one unit (see
/// `rotordyn_io::staging`): every file goes to a staging folder beside
/// `o.out` that replaces it whole once `index.html` is written, so a report
/// never shows figures of another run, and a killed run leaves the earlier
/// report as it was.
pub fn run(o: &PaperOptions) -> CliResult<PathBuf> {
    let stages: Vec<Stage> = if o.only.is_empty() {
        Stage::ALL.to_vec()
    } else {
        o.only.clone()
    };
    let staged = crate::commands::common::staged_output(&o.out, "paper")?;
    let staging = PaperOptions {
        out: staged.path().to_path_buf(),
        ..o.clone()
    };
    for sub in ["figures", "data"] {
        std::fs::create_dir_all(staging.out.join(sub))
            .map_err(|e| CliError::runtime(format!("{}: {e}", staging.out.display())))?;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(o.threads)
        .build()
        .map_err(|e| CliError::runtime(format!("cannot start worker threads: {e}")))?;
    let doc = pool.install(|| stages::build(&staging, &stages))?;
    write_report(&staging.out, &doc)?;
    staged.commit()?;
    Ok(o.out.join("index.html"))
}

fn write_report(out: &Path, doc: &doc::Doc) -> CliResult<()> {
    rotordyn_io::write_atomic(&out.join("report.md"), doc.to_markdown().as_bytes())?;
    rotordyn_io::write_atomic(&out.join("index.html"), doc.to_html().as_bytes())?;
    Ok(())
}
