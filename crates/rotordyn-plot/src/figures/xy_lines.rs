//! Generic x–y figure: several named series, each a line (solid/dashed/dotted), points, or
//! line with points, on linear or logarithmic axes.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::{drawable, segments, Ctx};
use crate::draw::{dots, legend, polylines, Corner, Dash, LegendEntry, LegendKind};
use crate::error::Result;
use crate::ink::Target;
use crate::palette::series;
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{chart, mesh, titled, Frame};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LineKind {
    /// Solid line.
    #[default]
    Solid,
    /// Dashed line.
    Dashed,
    /// Dotted line.
    Dotted,
    /// Points only.
    Points,
    /// Solid line with a point at each sample.
    LinePoints,
}

/// One named curve `y(x)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// Abscissae (units of the x label).
    pub x: Vec<f64>,
    /// Ordinates, same length as `x`; non-finite entries are gaps.
    pub y: Vec<f64>,
    /// Drawing style.
    pub kind: LineKind,
}

impl Series {
    /// Solid-line series from a label and two equally long vectors.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            kind: LineKind::Solid,
        }
    }
}

/// Where the legend of an [`XyLinesData`] figure goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LegendPosition {
    /// The inside corner that hides the fewest data points.
    #[default]
    Auto,
    /// Upper right corner inside the plot.
    UpperRight,
    /// Upper left corner inside the plot.
    UpperLeft,
    /// Lower right corner inside the plot.
    LowerRight,
}

/// Input of [`xy_lines`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct XyLinesData {
    /// Figure title.
    pub title: String,
    /// x axis description with unit, e.g. `time step Δt (s)`.
    pub x_label: String,
    /// y axis description with unit.
    pub y_label: String,
    /// Curves (colours follow the palette order).
    pub series: Vec<Series>,
    /// Scale of the x axis.
    pub x_scale: AxisScale,
    /// Scale of the y axis.
    pub y_scale: AxisScale,
    /// Legend corner.
    pub legend: LegendPosition,
}

struct Prepared<'a> {
    d: &'a XyLinesData,
    x: Axis,
    y: Axis,
}

/// Writes a generic x–y figure (1200×800 px).
///
/// Errors: no series, or no drawable point in any series (on log axes: no positive value) →
/// `EmptyData`; `x`/`y` length mismatch → `InvalidData`.
pub fn xy_lines(data: &XyLinesData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "xy_lines",
        path: path_stem,
    };
    if data.series.is_empty() {
        return Err(ctx.empty("series"));
    }
    for (i, s) in data.series.iter().enumerate() {
        ctx.same_len(&format!("series[{i}].y"), s.x.len(), s.y.len())?;
    }
    let probe_x = Axis::new(1.0, 10.0, data.x_scale);
    let probe_y = Axis::new(1.0, 10.0, data.y_scale);
    let pts: Vec<(f64, f64)> = data
        .series
        .iter()
        .flat_map(|s| drawable(&s.x, &s.y, &probe_x, &probe_y))
        .collect();
    let x =
        Axis::fit(pts.iter().map(|p| p.0), data.x_scale).ok_or_else(|| ctx.empty("series[..]"))?;
    let y =
        Axis::fit(pts.iter().map(|p| p.1), data.y_scale).ok_or_else(|| ctx.empty("series[..]"))?;
    render(&Prepared { d: data, x, y }, path_stem, format)
}

impl Figure for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 800)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> std::result::Result<(), DrawError> {
        let d = self.d;
        let body = titled(root, &d.title)?;
        let frame = Frame {
            right: 40,
            ..Frame::default()
        };
        let mut ch = chart(&body, frame, self.x, self.y)?;
        mesh(&mut ch, &d.x_label, &d.y_label)?;
        let mut entries = Vec::new();
        let mut avoid = Vec::new();
        for (i, s) in d.series.iter().enumerate() {
            let c = series(i);
            avoid.extend(segments(&s.x, &s.y, &self.x, &self.y));
            let line = match s.kind {
                LineKind::Solid | LineKind::LinePoints => Some(Dash::Solid),
                LineKind::Dashed => Some(Dash::Dashed),
                LineKind::Dotted => Some(Dash::Dotted),
                LineKind::Points => None,
            };
            if let Some(dash) = line {
                let segs = segments(&s.x, &s.y, &self.x, &self.y);
                polylines(&mut ch, target, &segs, c, 2.5, dash)?;
            }
            if matches!(s.kind, LineKind::Points | LineKind::LinePoints) {
                let pts = drawable(&s.x, &s.y, &self.x, &self.y);
                dots(&mut ch, target, &pts, c, 4.0)?;
            }
            entries.push(LegendEntry {
                label: s.label.clone(),
                color: c,
                kind: match line {
                    Some(dash) => LegendKind::Line(dash),
                    None => LegendKind::Dot,
                },
            });
        }
        let corner = match d.legend {
            LegendPosition::UpperRight => Corner::UpperRight,
            LegendPosition::UpperLeft => Corner::UpperLeft,
            LegendPosition::LowerRight => Corner::LowerRight,
            LegendPosition::Auto => Corner::Auto,
        };
        legend(&ch, target, &entries, corner, 2.5, &avoid)?;
        root.present().map_err(de)?;
        Ok(())
    }
}
