//! The sweep grid: parameters, points, continuation chains and shards.
//!
//! Points are numbered with the first parameter varying fastest:
//! `index = i0 + n0·(i1 + n1·i2 …)`. Under the `continue` initial-condition
//! policy each point starts from the final state of its predecessor along the
//! first parameter (a *chain*: all points sharing the other indices), walked
//! up or down. Shards are interleaved chains (for `cold`, every point is its
//! own chain), so shard K of N takes chains K, K+N, K+2N, … (K from 0).
//!
//! The grammar of values on a command line (`a:b:step`, `a:b:N:log`, lists)
//! is the program's; here a parameter is a path and its values.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// One swept parameter: a model-file path and its values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Param {
    /// Dotted path in the model file (or an alias such as `speed`).
    pub path: String,
    /// Values in file units.
    pub values: Vec<f64>,
}

/// Initial-condition policy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IcPolicy {
    /// Every point from the same start.
    Cold,
    /// Each point from the previous point's final state along the first parameter.
    Continue,
}

/// Direction of travel along the first parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Increasing values.
    Up,
    /// Decreasing values.
    Down,
}

/// Shard K (0 ≤ K < N) of N: the chains K, K + N, K + 2N, … of the sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Shard index, from 0.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Shard `k` of `n`; refused unless 0 ≤ k < n.
    pub fn new(k: usize, n: usize) -> Result<Shard> {
        if n == 0 || k >= n {
            return Err(Error::input(format!(
                "shard {k}/{n}: must have 0 ≤ K < N (K from 0), e.g. 0/8"
            )));
        }
        Ok(Shard { k, n })
    }

    /// The whole sweep.
    pub fn all() -> Shard {
        Shard { k: 0, n: 1 }
    }
}

/// The full grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Swept parameters, first varies fastest.
    pub params: Vec<Param>,
}

impl Grid {
    /// Builds a grid from 1 or 2 (or more) parameters, each with at least
    /// one value, all finite, no path twice.
    pub fn new(params: Vec<Param>) -> Result<Grid> {
        if params.is_empty() {
            return Err(Error::input(
                "sweep: give at least one parameter (a dotted model path and its values)",
            ));
        }
        for (i, p) in params.iter().enumerate() {
            if p.path.trim().is_empty() {
                return Err(Error::input("sweep parameter: empty parameter path"));
            }
            if params[..i].iter().any(|q| q.path == p.path) {
                return Err(Error::input(format!(
                    "sweep parameter {}: given twice",
                    p.path
                )));
            }
            if p.values.is_empty() {
                return Err(Error::input(format!(
                    "sweep parameter {}: give at least one value",
                    p.path
                )));
            }
            if let Some(v) = p.values.iter().find(|v| !v.is_finite()) {
                return Err(Error::input(format!(
                    "sweep parameter {}: value {v} is not finite",
                    p.path
                )));
            }
        }
        Ok(Grid { params })
    }

    /// Total number of points.
    pub fn len(&self) -> usize {
        self.params.iter().map(|p| p.values.len()).product()
    }

    /// True for an empty grid.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Parameter values of a point.
    pub fn values(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        self.params
            .iter()
            .map(|p| {
                let i = rest % p.values.len();
                rest /= p.values.len();
                p.values[i]
            })
            .collect()
    }

    /// Chains in canonical order; each chain lists point indices in run order.
    pub fn chains(&self, ic: IcPolicy, dir: Direction) -> Vec<Vec<usize>> {
        let n0 = self.params[0].values.len();
        let outer = self.len() / n0.max(1);
        let mut chains = Vec::new();
        for o in 0..outer {
            let mut chain: Vec<usize> = (0..n0).map(|i| i + n0 * o).collect();
            if dir == Direction::Down {
                chain.reverse();
            }
            match ic {
                IcPolicy::Continue => chains.push(chain),
                IcPolicy::Cold => chains.extend(chain.into_iter().map(|i| vec![i])),
            }
        }
        chains
    }

    /// The chains belonging to one shard.
    pub fn shard_chains(&self, ic: IcPolicy, dir: Direction, shard: Shard) -> Vec<Vec<usize>> {
        self.chains(ic, dir)
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % shard.n == shard.k)
            .map(|(_, c)| c)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid::new(vec![
            Param {
                path: "speed".into(),
                values: vec![1000.0, 2000.0, 3000.0],
            },
            Param {
                path: "rub.k_r".into(),
                values: vec![1e5, 1e6],
            },
        ])
        .unwrap()
    }

    #[test]
    fn indexing_and_chains() {
        // first parameter fastest: index 4 = i0 + 3·i1 with i0 = 1, i1 = 1
        let g = grid();
        assert_eq!(g.len(), 6);
        assert_eq!(g.values(4), vec![2000.0, 1e6]);
        assert_eq!(
            g.chains(IcPolicy::Continue, Direction::Down),
            vec![vec![2, 1, 0], vec![5, 4, 3]]
        );
        assert_eq!(g.chains(IcPolicy::Cold, Direction::Up).len(), 6);
        // the shards partition the points
        let mut all: Vec<usize> = (0..3)
            .flat_map(|k| g.shard_chains(IcPolicy::Cold, Direction::Up, Shard { k, n: 3 }))
            .flatten()
            .collect();
        all.sort();
        assert_eq!(all, (0..6).collect::<Vec<_>>());
    }

    #[test]
    fn bad_input() {
        assert!(Shard::new(3, 3).is_err());
        assert!(Shard::new(0, 0).is_err());
        assert_eq!(Shard::new(2, 3).unwrap(), Shard { k: 2, n: 3 });
        assert!(Grid::new(vec![]).is_err());
        let p = |path: &str, values: Vec<f64>| Param {
            path: path.into(),
            values,
        };
        assert!(Grid::new(vec![p("speed", vec![])]).is_err());
        assert!(Grid::new(vec![p("speed", vec![1.0, f64::NAN])]).is_err());
        assert!(Grid::new(vec![p("speed", vec![1.0]), p("speed", vec![2.0])]).is_err());
    }
}
