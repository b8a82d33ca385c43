//! Motion map: a 2-D parameter grid (e.g. rub stiffness × speed) where each cell is coloured
//! by the motion class found there, with a legend of the classes present.
//!
//! Cells are centred on the grid values; cell edges are the midpoints between neighbours
//! (geometric midpoints on a log axis), the outer edges half a step beyond the end values.

use std::collections::BTreeSet;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::Ctx;
use crate::draw::{legend_column, Geo};
use crate::error::Result;
use crate::figures::motion::MotionClass;
use crate::ink::Target;
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{chart, mesh, titled, Frame};

/// Input of [`motion_map`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MotionMapData {
    /// Figure title.
    pub title: String,
    /// x axis description with unit, e.g. `rub stiffness k_r (N/m)`.
    pub x_label: String,
    /// y axis description with unit, e.g. `speed (rpm)`.
    pub y_label: String,
    /// Grid values along x, strictly increasing (`nx` values).
    pub x_values: Vec<f64>,
    /// Grid values along y, strictly increasing (`ny` values).
    pub y_values: Vec<f64>,
    /// Class of each cell, row-major with y outer: `cells[iy * nx + ix]`; `None` = not
    /// computed (left blank).
    pub cells: Vec<Option<MotionClass>>,
    /// Scale of the x axis.
    pub x_scale: AxisScale,
    /// Scale of the y axis.
    pub y_scale: AxisScale,
}

struct Prepared<'a> {
    d: &'a MotionMapData,
    x_edges: Vec<f64>,
    y_edges: Vec<f64>,
    x: Axis,
    y: Axis,
}

/// Cell edges of strictly increasing centres `v` (n + 1 values).
pub(crate) fn edges(v: &[f64], scale: AxisScale) -> Vec<f64> {
    let mid = |a: f64, b: f64| match scale {
        AxisScale::Linear => 0.5 * (a + b),
        AxisScale::Log => (a * b).sqrt(),
    };
    let n = v.len();
    let mut e = Vec::with_capacity(n + 1);
    if n == 1 {
        return match scale {
            AxisScale::Linear => {
                let h = (v[0].abs() * 0.1).max(0.5);
                vec![v[0] - h, v[0] + h]
            }
            AxisScale::Log => vec![v[0] / 10f64.sqrt(), v[0] * 10f64.sqrt()],
        };
    }
    // First edge: mirror of the first midpoint.
    let m0 = mid(v[0], v[1]);
    e.push(match scale {
        AxisScale::Linear => 2.0 * v[0] - m0,
        AxisScale::Log => v[0] * v[0] / m0,
    });
    for w in v.windows(2) {
        e.push(mid(w[0], w[1]));
    }
    let ml = mid(v[n - 2], v[n - 1]);
    e.push(match scale {
        AxisScale::Linear => 2.0 * v[n - 1] - ml,
        AxisScale::Log => v[n - 1] * v[n - 1] / ml,
    });
    e
}

fn check_grid(ctx: &Ctx<'_>, field: &str, v: &[f64], scale: AxisScale) -> Result<()> {
    if v.is_empty() {
        return Err(ctx.empty(field));
    }
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() || (scale == AxisScale::Log && *x <= 0.0) {
            return Err(ctx.invalid(
                format!("{field}[{i}]"),
                format!("{x} is not a finite value drawable on a {scale:?} axis"),
            ));
        }
    }
    if v.windows(2).any(|w| w[1] <= w[0]) {
        return Err(ctx.invalid(field, "values must be strictly increasing"));
    }
    Ok(())
}

/// Writes a motion map (1200×850 px; legend in a column right of the plot).
///
/// Errors: empty grid → `EmptyData`; non-finite, non-increasing (or non-positive on a log
/// axis) grid values, or `cells.len() ≠ nx·ny` → `InvalidData`.
pub fn motion_map(data: &MotionMapData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "motion_map",
        path: path_stem,
    };
    check_grid(&ctx, "x_values", &data.x_values, data.x_scale)?;
    check_grid(&ctx, "y_values", &data.y_values, data.y_scale)?;
    let n = data.x_values.len() * data.y_values.len();
    if data.cells.len() != n {
        return Err(ctx.invalid(
            "cells",
            format!("length {} ≠ nx·ny = {n}", data.cells.len()),
        ));
    }
    if data.cells.iter().all(|c| c.is_none()) {
        return Err(ctx.empty("cells"));
    }
    let x_edges = edges(&data.x_values, data.x_scale);
    let y_edges = edges(&data.y_values, data.y_scale);
    let (x0, x1) = (x_edges[0], x_edges[x_edges.len() - 1]);
    let (y0, y1) = (y_edges[0], y_edges[y_edges.len() - 1]);
    let x = Axis::new(x0, x1, data.x_scale);
    let y = Axis::new(y0, y1, data.y_scale);
    render(
        &Prepared {
            d: data,
            x_edges,
            y_edges,
            x,
            y,
        },
        path_stem,
        format,
    )
}

impl Figure for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 850)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _target: Target,
    ) -> std::result::Result<(), DrawError> {
        let d = self.d;
        let body = titled(root, &d.title)?;
        let (w, _) = body.dim_in_pixel();
        let (left, right) = body.split_horizontally(w - 230);
        let frame = Frame {
            right: 20,
            ..Frame::default()
        };
        let mut ch = chart(&left, frame, self.x, self.y)?;
        // Cells first, grid and axes on top.
        let geo = Geo::of(&ch);
        let area = ch.plotting_area().strip_coord_spec();
        let base = area.get_base_pixel();
        let nx = d.x_values.len();
        for (k, cell) in d.cells.iter().enumerate() {
            let Some(c) = cell else { continue };
            let (ix, iy) = (k % nx, k / nx);
            let (Some(xa), Some(xb), Some(ya), Some(yb)) = (
                self.x_edges.get(ix),
                self.x_edges.get(ix + 1),
                self.y_edges.get(iy),
                self.y_edges.get(iy + 1),
            ) else {
                continue;
            };
            let p = geo.px((*xa, *ya));
            let q = geo.px((*xb, *yb));
            // Round both corners so neighbouring cells share edges exactly (no seams).
            let r0 = (
                p.0.round().clamp(-1e6, 1e6) as i32 - base.0,
                q.1.round().clamp(-1e6, 1e6) as i32 - base.1,
            );
            let r1 = (
                q.0.round().clamp(-1e6, 1e6) as i32 - base.0,
                p.1.round().clamp(-1e6, 1e6) as i32 - base.1,
            );
            area.draw(&Rectangle::new([r0, r1], c.color().filled()))
                .map_err(de)?;
        }
        mesh(&mut ch, &d.x_label, &d.y_label)?;
        let classes: BTreeSet<MotionClass> =
            d.cells.iter().flatten().map(|c| c.legend_key()).collect();
        let entries: Vec<(String, RGBColor)> = classes
            .iter()
            .map(|c| (c.legend_label(), c.color()))
            .collect();
        legend_column(&right, &entries, 12 + frame.top as i32)?;
        root.present().map_err(de)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Linear edges of 0, 1, 3: midpoints 0.5 and 2, mirrored ends −0.5 and 4.
    // Log edges of 1, 100: geometric midpoint 10, mirrored ends 0.1 and 1000.
    #[test]
    fn cell_edges() {
        assert_eq!(
            edges(&[0.0, 1.0, 3.0], AxisScale::Linear),
            vec![-0.5, 0.5, 2.0, 4.0]
        );
        let e = edges(&[1.0, 100.0], AxisScale::Log);
        let want = [0.1, 10.0, 1000.0];
        for (a, b) in e.iter().zip(want) {
            assert!((a / b - 1.0).abs() < 1e-12, "{a} vs {b}");
        }
    }
}
