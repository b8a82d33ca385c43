//! `rotordyn paper [--out DIR] [--quick] [--only STAGE]`: the seed paper's
//! study reproduced into a report (see [`crate::report`]).

use crate::error::CliResult;
use crate::report::{PaperOptions, Stage};
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `rotordyn paper`.
#[derive(Clone, Debug, clap::Args)]
pub struct PaperArgs {
    /// Output folder.
    #[arg(long, default_value = "rotordyn-report")]
    pub out: PathBuf,
    /// Coarse version in seconds, for a first look.
    #[arg(long)]
    pub quick: bool,
    /// Run only these stages (repeatable).
    #[arg(long, value_enum)]
    pub only: Vec<Stage>,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(a: &PaperArgs) -> CliResult<()> {
    let started = std::time::Instant::now();
    let o = PaperOptions {
        out: a.out.clone(),
        quick: a.quick,
        only: a.only.clone(),
        threads: a.threads,
        progress: !a.quiet && std::io::stderr().is_terminal(),
    };
    let index = crate::report::run(&o)?;
    println!(
        "report written to {} ({:.1} s)",
        index.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
