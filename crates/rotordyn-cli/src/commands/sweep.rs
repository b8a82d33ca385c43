//! `rotordyn sweep` and `rotordyn merge`: parameter sweeps over any numeric
//! model field, on all cores, resumable, shardable across a cluster.

use crate::error::{CliError, CliResult};
use std::path::PathBuf;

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
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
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
}

/// Runs `sweep`.
pub fn run(_args: &SweepArgs) -> CliResult<()> {
    Err(CliError::runtime("sweep: not wired yet"))
}

/// Runs `merge`.
pub fn merge(args: &MergeArgs) -> CliResult<()> {
    let dirs: Vec<&std::path::Path> = args.dirs.iter().map(|d| d.as_path()).collect();
    let n = crate::sweep::output::merge(&dirs, &args.out)?;
    println!(
        "merged {n} points from {} shard(s) into {}",
        dirs.len(),
        args.out.display()
    );
    Ok(())
}
