//! `rotordyn sweep` and `rotordyn merge`: parameter sweeps over any numeric
//! model field, on all cores, resumable, shardable across a cluster.
//!
//! `sweep` writes, in this order: `sweep.json` (the manifest: model text and
//! hash, grid, policy, settings, program version), `journal.jsonl` (one line
//! per finished point, the resume record), `sweep.parquet` and
//! `poincare.parquet` (see [`crate::sweep::output`]) and, for a whole
//! (unsharded) sweep, the figures. Restarting the same command in the same
//! folder skips the journaled points. While it runs, the folder holds the
//! lock file `.rotordyn.lock` (its process id): a second sweep into the
//! same folder is refused. `merge` combines shard folders into the
//! files an unsharded run writes, byte for byte.

use super::common::load_model;
use crate::error::CliResult;
use crate::sweep::figures;
use crate::sweep::grid::{grid_of, parse_param, parse_shard, DirectionArg, IcArg, Shard};
use crate::sweep::output::SweepManifest;
use crate::sweep::record::{PointRecord, PointStatus};
use rotordyn_study::sweep::{Sweep, SweepObserver, SweepSpec};
use rotordyn_study::RunOverrides;
use std::path::{Path, PathBuf};

/// Which figure files to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FigureFormat {
    /// SVG and PNG.
    Both,
    /// SVG only.
    Svg,
    /// PNG only.
    Png,
    /// No figures.
    None,
}

impl FigureFormat {
    fn plot(self) -> Option<rotordyn_plot::Format> {
        match self {
            FigureFormat::Both => Some(rotordyn_plot::Format::Both),
            FigureFormat::Svg => Some(rotordyn_plot::Format::Svg),
            FigureFormat::Png => Some(rotordyn_plot::Format::Png),
            FigureFormat::None => None,
        }
    }
}

/// Arguments of `rotordyn sweep`.
#[derive(Clone, Debug, clap::Args)]
pub struct SweepArgs {
    /// Model file or preset name.
    pub model: String,
    /// Swept parameter PATH=RANGE (once or twice), e.g. speed=500:8000:10 or rub.k_r=1e5:1e8:40:log.
    #[arg(long = "param", required = true)]
    pub params: Vec<String>,
    /// Observed DOF or node (e.g. node4.y, node6).
    #[arg(long, default_value = "node4.y")]
    pub observe: String,
    /// Output folder (re-run the same command in it to resume).
    #[arg(long)]
    pub out: PathBuf,
    /// Initial conditions: cold (every point from the model's start) or continue (from the previous point's final state).
    #[arg(long, value_enum, default_value = "cold")]
    pub ic: IcArg,
    /// Direction along the first parameter (matters with --ic continue).
    #[arg(long, value_enum, default_value = "up")]
    pub direction: DirectionArg,
    /// Run shard K of N (K from 0), e.g. --shard $SLURM_ARRAY_TASK_ID/8.
    #[arg(long)]
    pub shard: Option<String>,
    /// Worker threads (0 = all cores). Results do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Re-run every point at Δt/2 and certify its verdict on the two steps
    /// (the same as --certify dt); marks points whose verdict changes.
    #[arg(long)]
    pub verify_dt: bool,
    /// Every point's verdict certificate: `none`, `dt` (Δt and Δt/2, the
    /// cheap part) or `full` (Δt…Δt/4, persistence, reference integrator;
    /// see `run --certify`). The `certificate` column holds the outcome.
    #[arg(long, value_enum, value_name = "none|dt|full")]
    pub certify: Option<crate::certify::CertifyArg>,
    /// Estimate every point's largest Lyapunov exponent (the `lyapunov`
    /// column; see `run --lyapunov`) and give it to the motion classifier.
    /// Triples the cost of a point.
    #[arg(long)]
    pub lyapunov: bool,
    /// Revolutions simulated in total (default: the model's `integrator.revs`).
    #[arg(long)]
    pub revs: Option<usize>,
    /// Revolutions discarded as transient (default: the model's `integrator.discard_revs`).
    #[arg(long)]
    pub discard: Option<usize>,
    /// Time steps per revolution (default: the model's `integrator.steps_per_rev`).
    #[arg(long)]
    pub steps_per_rev: Option<usize>,
    /// Craig–Bampton modal reduction with N fixed-interface modes (as `run --modes`); default: the full model.
    #[arg(long, value_name = "N")]
    pub modes: Option<usize>,
    /// Linear propagator of every point, as `run --propagator` (default: auto).
    #[arg(
        long,
        value_parser = crate::commands::run::parse_propagator,
        value_name = "auto|modal|physical"
    )]
    pub propagator: Option<rotordyn_transient::Propagator>,
    /// Switch every fault off at every point (as `run --no-faults`: each rub
    /// and looseness support `enabled = false`); recorded in the manifest.
    #[arg(long)]
    pub no_faults: bool,
    /// Figures to write (bifurcation / motion map / waterfall).
    #[arg(long, value_enum, default_value = "both")]
    pub figures: FigureFormat,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Arguments of `rotordyn merge`.
#[derive(Clone, Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard output folders.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Folder for the merged result.
    #[arg(long)]
    pub out: PathBuf,
    /// Figures to write.
    #[arg(long, value_enum, default_value = "both")]
    pub figures: FigureFormat,
}

/// The sweep's warnings on stderr and, once the folder is open, its
/// progress bar.
struct Terminal {
    bar: Option<indicatif::ProgressBar>,
}

impl SweepObserver for Terminal {
    fn point_done(&self, _done: usize, _total: usize, _record: &PointRecord) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
    }

    fn warning(&self, message: &str) {
        eprintln!("{message}");
    }
}

fn progress_bar(total: u64, done: u64, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{elapsed_precise} [{wide_bar}] {pos}/{len} points  {per_sec}  ETA {eta}",
    ) {
        bar.set_style(style);
    }
    bar.set_position(done);
    bar.reset_eta();
    bar
}

fn draw_figures(dir: &Path, m: &SweepManifest, records: &[PointRecord], f: FigureFormat) {
    if let Some(format) = f.plot() {
        if let Err(e) = figures::draw(dir, m, records, format) {
            eprintln!("warning: {e} (the tables are written)");
        }
    }
}

/// Runs `sweep`.
pub fn run(args: &SweepArgs) -> CliResult<()> {
    let certify = crate::flags::certify_level(args.verify_dt, args.certify)?;
    let lm = load_model(&args.model)?;
    let params = args
        .params
        .iter()
        .map(|p| parse_param(p))
        .collect::<CliResult<Vec<_>>>()?;
    let grid = grid_of(params)?;
    let shard = match &args.shard {
        Some(s) => parse_shard(s)?,
        None => Shard::all(),
    };
    let name = lm.name.clone();
    let spec = SweepSpec {
        ic: args.ic.into(),
        direction: args.direction.into(),
        observe: args.observe.clone(),
        overrides: RunOverrides {
            revs: args.revs,
            discard: args.discard,
            steps_per_rev: args.steps_per_rev,
            modes: args.modes,
            propagator: args.propagator,
        },
        verify_dt: args.verify_dt,
        certify: args.certify.map(crate::certify::Certify::from),
        lyapunov: args.lyapunov,
        no_faults: args.no_faults,
        ..SweepSpec::new(lm, grid)
    };
    // checks paths, values and observation on the first point before any run
    let sweep = Sweep::new(spec, &Terminal { bar: None })?;
    let out = &args.out;
    let folder = sweep.open(out, shard)?;
    if let Some(w) = folder.journal_warning() {
        eprintln!("{w}");
    }
    let done = folder.resumed();
    let bar = progress_bar(folder.total() as u64, done as u64, args.quiet);
    let terminal = Terminal { bar: Some(bar) };
    let records = folder.run(args.threads, &terminal)?;
    if let Some(bar) = &terminal.bar {
        bar.finish_and_clear();
    }
    let manifest = sweep.manifest();
    if shard.n == 1 {
        draw_figures(out, manifest, &records, args.figures);
    }
    let count = |s: PointStatus| records.iter().filter(|r| r.status == s).count();
    let sensitive = records.iter().filter(|r| r.dt_sensitive).count();
    let part = if shard.n > 1 {
        format!(" (shard {}/{})", shard.k, shard.n)
    } else {
        String::new()
    };
    println!(
        "sweep of {}{part}: {} points ({} resumed from the journal), {} diverged, {} failed{} → {}",
        name,
        records.len(),
        done,
        count(PointStatus::Diverged),
        count(PointStatus::Failed),
        if certify != crate::certify::Certify::None {
            let certified = records
                .iter()
                .filter(|r| r.certificate.starts_with("certified"))
                .count();
            format!(", {sensitive} Δt-sensitive, {certified} certified")
        } else {
            String::new()
        },
        out.display()
    );
    Ok(())
}

/// Runs `merge`.
pub fn merge(args: &MergeArgs) -> CliResult<()> {
    let dirs: Vec<&Path> = args.dirs.iter().map(|d| d.as_path()).collect();
    let (manifest, records) = crate::sweep::output::merge(&dirs, &args.out, &|w| eprintln!("{w}"))?;
    draw_figures(&args.out, &manifest, &records, args.figures);
    println!(
        "merged {} points from {} shard(s) into {}",
        records.len(),
        dirs.len(),
        args.out.display()
    );
    Ok(())
}
