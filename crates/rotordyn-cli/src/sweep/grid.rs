//! The sweep grid ([`rotordyn_study::sweep::grid`]) as the command line
//! gives it: `--param PATH=RANGE` (the range grammar of [`crate::range`]),
//! `--shard K/N`, and the values of `--ic` and `--direction`.

use crate::error::{CliError, CliResult};
use crate::range::parse_range;
pub use rotordyn_study::sweep::grid::{Direction, Grid, IcPolicy, Param, Shard};

/// Parses `--param path=range` (see [`crate::range`]).
pub fn parse_param(text: &str) -> CliResult<Param> {
    let (path, range) = text.split_once('=').ok_or_else(|| {
        CliError::input(format!(
            "--param `{text}`: expected PATH=RANGE, e.g. speed=500:8000:10"
        ))
    })?;
    let path = path.trim();
    if path.is_empty() {
        return Err(CliError::input(format!(
            "--param `{text}`: empty parameter path"
        )));
    }
    Ok(Param {
        path: path.to_string(),
        values: parse_range(range, &format!("--param {path}"))?,
    })
}

/// The grid of the `--param` flags: at least one, no path twice.
pub fn grid_of(params: Vec<Param>) -> CliResult<Grid> {
    if params.is_empty() {
        return Err(CliError::input(
            "sweep: give at least one --param PATH=RANGE",
        ));
    }
    for (i, p) in params.iter().enumerate() {
        if params[..i].iter().any(|q| q.path == p.path) {
            return Err(CliError::input(format!("--param {}: given twice", p.path)));
        }
    }
    Ok(Grid::new(params)?)
}

/// Parses `--shard K/N`.
pub fn parse_shard(text: &str) -> CliResult<Shard> {
    let bad = || {
        CliError::input(format!(
            "--shard `{text}`: expected K/N with 0 ≤ K < N, e.g. 0/8"
        ))
    };
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    Shard::new(k, n).map_err(|_| bad())
}

/// The values of `--ic`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IcArg {
    /// Every point from the same start.
    Cold,
    /// Each point from the previous point's final state along the first parameter.
    Continue,
}

impl From<IcArg> for IcPolicy {
    fn from(a: IcArg) -> IcPolicy {
        match a {
            IcArg::Cold => IcPolicy::Cold,
            IcArg::Continue => IcPolicy::Continue,
        }
    }
}

/// The values of `--direction`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum DirectionArg {
    /// Increasing values.
    Up,
    /// Decreasing values.
    Down,
}

impl From<DirectionArg> for Direction {
    fn from(a: DirectionArg) -> Direction {
        match a {
            DirectionArg::Up => Direction::Up,
            DirectionArg::Down => Direction::Down,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_and_shards_parse() {
        let p = parse_param("speed=1000:3000:1000").unwrap();
        assert_eq!(p.path, "speed");
        assert_eq!(p.values, vec![1000.0, 2000.0, 3000.0]);
        assert_eq!(parse_param(" rub.k_r =1e5,1e6").unwrap().path, "rub.k_r");
        assert!(parse_param("speed").is_err());
        assert!(parse_param("=1,2").is_err());
        assert!(parse_param("speed=1:0:-1").is_err());
        assert!(parse_shard("3/3").is_err());
        assert!(parse_shard("a/3").is_err());
        assert!(parse_shard("0/0").is_err());
        assert_eq!(parse_shard("2/3").unwrap(), Shard { k: 2, n: 3 });
        assert!(grid_of(vec![]).is_err());
        let twice = grid_of(vec![p.clone(), p]).unwrap_err();
        assert_eq!(twice.message, "--param speed: given twice");
    }
}
