//! The sweep runner ([`rotordyn_study::sweep::runner`]) with a progress
//! callback in place of an observer.

use super::grid::Grid;
use super::journal::Journal;
use super::record::PointRecord;
use crate::error::CliResult;
pub use rotordyn_study::sweep::runner::{PointEvaluator, RunPlan, Silent, SweepObserver};

/// Calls its closure after each new point.
struct Tick<'a>(&'a (dyn Fn() + Sync));

impl SweepObserver for Tick<'_> {
    fn point_done(&self, _done: usize, _total: usize, _record: &PointRecord) {
        (self.0)()
    }
}

/// Runs the shard's chains, skipping journaled points; returns the shard's
/// records sorted by index. `progress` is called after each new point.
pub fn run<E: PointEvaluator>(
    grid: &Grid,
    plan: &RunPlan,
    journal: &Journal,
    sweep_id: &str,
    evaluator: &E,
    progress: &(dyn Fn() + Sync),
) -> CliResult<Vec<PointRecord>> {
    Ok(rotordyn_study::sweep::runner::run(
        grid,
        plan,
        Some(journal),
        sweep_id,
        evaluator,
        &Tick(progress),
    )?)
}
