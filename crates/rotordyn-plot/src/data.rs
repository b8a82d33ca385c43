//! Validation of plain input data: lengths, finiteness, axis compatibility.
//!
//! Non-finite points are filtered, not drawn; lines are broken at them (a NaN is a gap). A series
//! with no drawable point is an [`PlotError::EmptyData`].

use std::path::Path;

use crate::axis::Axis;
use crate::error::PlotError;

/// Error context: the figure function and the output stem.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ctx<'a> {
    pub figure: &'static str,
    pub path: &'a Path,
}

impl Ctx<'_> {
    pub(crate) fn empty(&self, field: impl Into<String>) -> PlotError {
        PlotError::EmptyData {
            figure: self.figure,
            field: field.into(),
            path: self.path.to_path_buf(),
        }
    }

    pub(crate) fn invalid(&self, field: impl Into<String>, detail: impl Into<String>) -> PlotError {
        PlotError::InvalidData {
            figure: self.figure,
            field: field.into(),
            detail: detail.into(),
            path: self.path.to_path_buf(),
        }
    }

    /// Fails unless `a` and `b` have the same length.
    pub(crate) fn same_len(&self, field: &str, a: usize, b: usize) -> Result<(), PlotError> {
        if a == b {
            Ok(())
        } else {
            Err(self.invalid(
                field,
                format!("length {b} differs from the matching axis length {a}"),
            ))
        }
    }
}

/// Points of `(x, y)` drawable on the two axes (finite; positive on log axes).
pub(crate) fn drawable(x: &[f64], y: &[f64], ax: &Axis, ay: &Axis) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .filter(|(a, b)| ax.accepts(**a) && ay.accepts(**b))
        .map(|(a, b)| (*a, *b))
        .collect()
}

/// Runs of consecutive drawable points (a line is broken at every undrawable point).
pub(crate) fn segments(x: &[f64], y: &[f64], ax: &Axis, ay: &Axis) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for (a, b) in x.iter().zip(y) {
        if ax.accepts(*a) && ay.accepts(*b) {
            cur.push((*a, *b));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Whether any pair is finite in both coordinates.
pub(crate) fn any_finite_pair(x: &[f64], y: &[f64]) -> bool {
    x.iter().zip(y).any(|(a, b)| a.is_finite() && b.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::axis::AxisScale;

    // A NaN in the middle splits the line in two; a negative value is a gap on a log axis.
    #[test]
    fn segments_break_at_gaps() {
        let ax = Axis::new(0.0, 10.0, AxisScale::Linear);
        let ay = Axis::new(0.1, 10.0, AxisScale::Log);
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let y = [1.0, 2.0, f64::NAN, 4.0, -1.0, 6.0];
        let s = segments(&x, &y, &ax, &ay);
        assert_eq!(
            s,
            vec![
                vec![(1.0, 1.0), (2.0, 2.0)],
                vec![(4.0, 4.0)],
                vec![(6.0, 6.0)]
            ]
        );
        assert_eq!(drawable(&x, &y, &ax, &ay).len(), 4);
    }
}
