//! Runs the chains of a sweep on a rayon pool, journaling every finished
//! point. Results depend only on each point's inputs (and, under `continue`,
//! on its predecessor in the chain), never on scheduling, so any thread count
//! gives bit-identical records.
//!
//! Progress goes to a [`SweepObserver`] (the program's progress bar, the
//! Python package's): called from the worker threads after each newly
//! computed point, and asked before each point whether to stop.

use super::grid::{Direction, Grid, IcPolicy, Shard};
use super::journal::Journal;
use super::record::PointRecord;
use crate::error::{Error, Result};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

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

/// Watches a running sweep. Its methods are called from the worker
/// threads, concurrently: an implementation keeps its own state behind
/// atomics or locks.
pub trait SweepObserver: Sync {
    /// A point was computed (and journaled): `done` of `total` points of
    /// the shard are finished now, the resumed ones included. Not called
    /// for points read back from the journal.
    fn point_done(&self, done: usize, total: usize, record: &PointRecord);

    /// Asked before each point is computed: true stops the sweep (the
    /// points finished so far stay in the journal; [`run`] then returns an
    /// error saying how many are done). Default: never.
    fn should_stop(&self) -> bool {
        false
    }

    /// A warning about the model (e.g. a rotor without bearings), raised
    /// while a point is built. Default: dropped.
    fn warning(&self, _message: &str) {}
}

/// An observer that ignores everything.
pub struct Silent;

impl SweepObserver for Silent {
    fn point_done(&self, _done: usize, _total: usize, _record: &PointRecord) {}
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

/// Runs the shard's chains, skipping the points `journal` already holds
/// and appending each new one to it (no journal: every point is computed,
/// nothing is written); returns the shard's records sorted by index.
pub fn run<E: PointEvaluator, O: SweepObserver + ?Sized>(
    grid: &Grid,
    plan: &RunPlan,
    journal: Option<&Journal>,
    sweep_id: &str,
    evaluator: &E,
    observer: &O,
) -> Result<Vec<PointRecord>> {
    let chains = grid.shard_chains(plan.ic, plan.direction, plan.shard);
    let total: usize = chains.iter().map(Vec::len).sum();
    let resumed = journal.map_or(0, |j| {
        chains
            .iter()
            .flatten()
            .filter(|i| j.done().contains_key(i))
            .count()
    });
    let done = AtomicUsize::new(resumed);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.threads)
        .build()
        .map_err(|e| Error::runtime(format!("cannot start worker threads: {e}")))?;
    let stopped = || {
        Error::runtime(format!(
            "sweep stopped after {} of {total} points{}",
            done.load(Ordering::SeqCst),
            if journal.is_some() {
                " (the journal holds them: run the same sweep again to resume)"
            } else {
                ""
            }
        ))
    };
    let results: Vec<Result<Vec<PointRecord>>> = pool.install(|| {
        chains
            .par_iter()
            .map(|chain| {
                let mut out = Vec::with_capacity(chain.len());
                let mut state: Option<Vec<f64>> = None;
                for &index in chain {
                    let rec = match journal.and_then(|j| j.done().get(&index)) {
                        Some(r) => r.clone(),
                        None => {
                            if observer.should_stop() {
                                return Err(stopped());
                            }
                            let values = grid.values(index);
                            let initial = match plan.ic {
                                IcPolicy::Continue => state.as_deref().filter(|s| !s.is_empty()),
                                IcPolicy::Cold => None,
                            };
                            let r = evaluator.evaluate(index, &values, initial);
                            if let Some(j) = journal {
                                j.append(sweep_id, &r)?;
                            }
                            let n = done.fetch_add(1, Ordering::SeqCst) + 1;
                            observer.point_done(n, total, &r);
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
