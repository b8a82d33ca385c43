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
use crate::error::{CliError, CliResult};
use crate::sweep::figures;
use crate::sweep::grid::{Direction, Grid, IcPolicy, Param, Shard};
use crate::sweep::journal::Journal;
use crate::sweep::output::{read_manifest, write_tables, SweepManifest};
use crate::sweep::point::{PointSetup, RunOverrides};
use crate::sweep::record::{PointRecord, PointStatus};
use crate::sweep::runner::{self, RunPlan};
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
    pub ic: IcPolicy,
    /// Direction along the first parameter (matters with --ic continue).
    #[arg(long, value_enum, default_value = "up")]
    pub direction: Direction,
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

/// The manifest of a sweep: everything its results depend on.
pub fn manifest_of(
    args: &SweepArgs,
    name: &str,
    text: &str,
    hash: String,
    grid: &Grid,
    base_settings: &rotordyn_transient::TransientSettings,
) -> SweepManifest {
    let mut settings = serde_json::json!({
        "revs": args.revs,
        "discard": args.discard,
        "steps_per_rev": args.steps_per_rev,
        "verify_dt": args.verify_dt,
        "transient": base_settings,
    });
    // only when given, so the manifests of earlier sweeps are unchanged
    if let (Some(c), Some(obj)) = (args.certify, settings.as_object_mut()) {
        obj.insert(
            "certify".into(),
            serde_json::json!(crate::certify::Certify::from(c)),
        );
    }
    // only when on, so the manifests of earlier sweeps are unchanged
    if let (true, Some(obj)) = (args.lyapunov, settings.as_object_mut()) {
        obj.insert("lyapunov".into(), true.into());
    }
    // only when given, so the manifests of full-model sweeps are unchanged
    if let (Some(m), Some(obj)) = (args.modes, settings.as_object_mut()) {
        obj.insert("modes".into(), m.into());
    }
    // only when on, so the manifests of sweeps with faults are unchanged
    if let (true, Some(obj)) = (args.no_faults, settings.as_object_mut()) {
        obj.insert("no_faults".into(), true.into());
    }
    SweepManifest {
        program: concat!("rotordyn ", env!("CARGO_PKG_VERSION")).to_string(),
        model_name: name.to_string(),
        model_hash: hash,
        model_toml: text.to_string(),
        grid: grid.clone(),
        ic: args.ic,
        direction: args.direction,
        observe: args.observe.clone(),
        settings,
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
        .map(|p| Param::parse(p))
        .collect::<CliResult<Vec<_>>>()?;
    let grid = Grid::new(params)?;
    let shard = match &args.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::all(),
    };
    let run_overrides = RunOverrides {
        revs: args.revs,
        discard: args.discard,
        steps_per_rev: args.steps_per_rev,
        modes: args.modes,
        propagator: args.propagator,
    };
    let setup = PointSetup {
        text: lm.text.clone(),
        source: lm.name.clone(),
        paths: grid.params.iter().map(|p| p.path.clone()).collect(),
        run: run_overrides.clone(),
        observe: args.observe.clone(),
        no_faults: args.no_faults,
        checks: rotordyn_study::VerdictChecks {
            certify,
            lyapunov: args.lyapunov,
            ..Default::default()
        },
    };
    // Check paths, values and observation on the first point before any run.
    let first: Vec<f64> = grid
        .params
        .iter()
        .map(|p| p.values.first().copied().unwrap_or(f64::NAN))
        .collect();
    let first_point = setup.prepare(&first)?;
    // the record memory of one point (each worker thread holds one)
    let mut point_settings = first_point.settings.clone();
    rotordyn_study::add_probes(
        &mut point_settings,
        &first_point.sys,
        &[&first_point.observe.dof, &first_point.observe.orbit_x],
    )?;
    crate::limits::check_record_memory(
        &first_point.sys,
        &point_settings,
        certify != crate::certify::Certify::None,
    )?;
    let mut base_settings = rotordyn_study::settings_from_model(&lm.model);
    run_overrides.apply(&mut base_settings, &lm.name)?;
    let hash = lm
        .model
        .model_hash()
        .map_err(|e| CliError::runtime(e.to_string()))?;
    let manifest = manifest_of(args, &lm.name, &lm.text, hash, &grid, &base_settings);
    let id = manifest.id();
    let out = &args.out;
    crate::sweep::output::prepare_dir(out)?;
    // one writer per folder: a second sweep into it is refused, naming the first
    let _lock = rotordyn_io::FolderLock::acquire(out)?;
    if out.join("sweep.json").exists() && read_manifest(out)?.id() != id {
        return Err(CliError::input(format!(
            "{}: holds a different sweep (other model, parameters or settings); use a new --out folder or delete it",
            out.display()
        )));
    }
    rotordyn_io::write_json(&out.join("sweep.json"), &manifest)?;
    let journal = Journal::open(&out.join("journal.jsonl"), &id)?;
    let chains = grid.shard_chains(args.ic, args.direction, shard);
    let total: usize = chains.iter().map(Vec::len).sum();
    let done = chains
        .iter()
        .flatten()
        .filter(|i| journal.done().contains_key(i))
        .count();
    let bar = progress_bar(total as u64, done as u64, args.quiet);
    let plan = RunPlan {
        ic: args.ic,
        direction: args.direction,
        shard,
        threads: args.threads,
    };
    let tick = || bar.inc(1);
    let records = runner::run(
        &grid,
        &plan,
        &journal,
        &id,
        &|i: usize, v: &[f64], s: Option<&[f64]>| setup.evaluate(i, v, s),
        &tick,
    )?;
    bar.finish_and_clear();
    write_tables(out, &manifest, &records)?;
    if shard.n == 1 {
        draw_figures(out, &manifest, &records, args.figures);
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
        lm.name,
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
    let (manifest, records) = crate::sweep::output::merge(&dirs, &args.out)?;
    draw_figures(&args.out, &manifest, &records, args.figures);
    println!(
        "merged {} points from {} shard(s) into {}",
        records.len(),
        dirs.len(),
        args.out.display()
    );
    Ok(())
}
