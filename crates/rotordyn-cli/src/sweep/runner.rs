//! Runs the chains of a sweep on a rayon pool, journaling every finished
//! point. Results depend only on each point's inputs (and, under `continue`,
//! on its predecessor in the chain), never on scheduling, so any thread count
//! gives bit-identical records.

use super::grid::{Direction, Grid, IcPolicy, Shard};
use super::journal::Journal;
use super::record::PointRecord;
use crate::error::{CliError, CliResult};
use rayon::prelude::*;

/// Evaluates one point: (index, parameter values, initial state from the
/// predecessor under `continue`) → record.
pub trait PointEvaluator: Sync {
    /// Runs the point.
    fn evaluate(&self, index: usize, values: &[f64], initial: Option<&[f64]>) -> PointRecord;
}

impl<F> PointEvaluator for F
where
    F: Fn(usize, &[f64], Option<&[f64]>) -> PointRecord + Sync,
{
    fn evaluate(&self, index: usize, values: &[f64], initial: Option<&[f64]>) -> PointRecord {
        self(index, values, initial)
    }
}

/// How to run.
#[derive(Clone, Debug)]
pub struct RunPlan {
    /// Initial-condition policy.
    pub ic: IcPolicy,
    /// Direction along the first parameter.
    pub direction: Direction,
    /// Shard of the sweep this process runs.
    pub shard: Shard,
    /// Worker threads (0 = all cores).
    pub threads: usize,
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
    let chains = grid.shard_chains(plan.ic, plan.direction, plan.shard);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.threads)
        .build()
        .map_err(|e| CliError::runtime(format!("cannot start worker threads: {e}")))?;
    let results: Vec<CliResult<Vec<PointRecord>>> = pool.install(|| {
        chains
            .par_iter()
            .map(|chain| {
                let mut out = Vec::with_capacity(chain.len());
                let mut state: Option<Vec<f64>> = None;
                for &index in chain {
                    let rec = match journal.done().get(&index) {
                        Some(r) => r.clone(),
                        None => {
                            let values = grid.values(index);
                            let initial = match plan.ic {
                                IcPolicy::Continue => state.as_deref().filter(|s| !s.is_empty()),
                                IcPolicy::Cold => None,
                            };
                            let r = evaluator.evaluate(index, &values, initial);
                            journal.append(sweep_id, &r)?;
                            progress();
                            r
                        }
                    };
                    state = Some(rec.final_state.clone());
                    out.push(rec);
                }
                Ok(out)
            })
            .collect()
    });
    let mut all = Vec::new();
    for r in results {
        all.extend(r?);
    }
    all.sort_by_key(|r| r.index);
    Ok(all)
}
