//! Mode shapes along the shaft: one curve per mode, normalised amplitude against the axial
//! position z, with the bearings and disks marked as vertical guide lines.
//!
//! The curves are whatever normalised, signed amplitude the caller computes (the CLI's `modal`
//! draws the signed major semi-axis of each node's whirl orbit, see `docs/figures.md`); the
//! y axis is fixed at [−1.1, 1.1] so that a shape normalised to a largest magnitude of 1 fills
//! the plot height and two figures compare at a glance. Nodes are drawn as dots on the curve.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::{drawable, segments, Ctx};
use crate::draw::{dots, legend, polylines, Corner, Dash, Geo, LegendEntry, LegendKind};
use crate::error::Result;
use crate::ink::Target;
use crate::palette::{series, GUIDE};
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{anchored, chart, mesh, titled, Frame, SMALL};

/// Half height of the fixed amplitude axis: shapes normalised to 1 leave a 10 % margin.
pub const AMPLITUDE_LIMIT: f64 = 1.1;

/// One mode's shape sampled at the shaft nodes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ModeShapeCurve {
    /// Legend text, e.g. `mode 1: 34.2 Hz forward`.
    pub label: String,
    /// Axial positions of the nodes (m).
    pub z_m: Vec<f64>,
    /// Normalised signed amplitude at each node (largest magnitude 1), same length as `z_m`.
    pub amplitude: Vec<f64>,
}

/// What a marked station is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum StationKind {
    /// A bearing (dashed guide line).
    #[default]
    Bearing,
    /// A disk (dotted guide line).
    Disk,
}

/// A bearing or disk position marked on the figure.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Station {
    /// Axial position (m).
    pub z_m: f64,
    /// Label drawn at the top of the guide line (empty: none).
    pub label: String,
    /// Bearing or disk.
    pub kind: StationKind,
}

/// Input of [`mode_shapes`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ModeShapesData {
    /// Figure title.
    pub title: String,
    /// y axis description, e.g. `normalised orbit major semi-axis`.
    pub y_label: String,
    /// One curve per mode (colours follow the palette order).
    pub modes: Vec<ModeShapeCurve>,
    /// Bearings and disks to mark.
    pub stations: Vec<Station>,
}

struct Prepared<'a> {
    d: &'a ModeShapesData,
    x: Axis,
    y: Axis,
}

/// Writes the mode-shape figure (1200×800 px).
///
/// Errors: no mode, or no finite point → `EmptyData`; `z_m`/`amplitude` length mismatch or a
/// non-finite station position → `InvalidData`.
pub fn mode_shapes(data: &ModeShapesData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "mode_shapes",
        path: path_stem,
    };
    if data.modes.is_empty() {
        return Err(ctx.empty("modes"));
    }
    for (i, m) in data.modes.iter().enumerate() {
        ctx.same_len(
            &format!("modes[{i}].amplitude"),
            m.z_m.len(),
            m.amplitude.len(),
        )?;
    }
    for (i, s) in data.stations.iter().enumerate() {
        if !s.z_m.is_finite() {
            return Err(ctx.invalid(format!("stations[{i}].z_m"), "not finite"));
        }
    }
    let y = Axis::new(-AMPLITUDE_LIMIT, AMPLITUDE_LIMIT, AxisScale::Linear);
    let probe = Axis::new(0.0, 1.0, AxisScale::Linear);
    let zs: Vec<f64> = data
        .modes
        .iter()
        .flat_map(|m| drawable(&m.z_m, &m.amplitude, &probe, &probe))
        .map(|p| p.0)
        .chain(data.stations.iter().map(|s| s.z_m))
        .collect();
    if data
        .modes
        .iter()
        .all(|m| drawable(&m.z_m, &m.amplitude, &probe, &probe).is_empty())
    {
        return Err(ctx.empty("modes[..]"));
    }
    let x = Axis::fit(zs, AxisScale::Linear).ok_or_else(|| ctx.empty("modes[..].z_m"))?;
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
            top: 40,
            ..Frame::default()
        };
        let mut ch = chart(&body, frame, self.x, self.y)?;
        mesh(&mut ch, "axial position z (m)", &d.y_label)?;
        let zero = vec![vec![(self.x.lo(), 0.0), (self.x.hi(), 0.0)]];
        polylines(&mut ch, target, &zero, GUIDE, 1.0, Dash::Solid)?;
        let geo = Geo::of(&ch);
        // Station guides, labels above the plot (alternating rows where neighbours crowd).
        let mut last_right = [f64::NEG_INFINITY; 2];
        for s in &d.stations {
            let dash = match s.kind {
                StationKind::Bearing => Dash::Dashed,
                StationKind::Disk => Dash::Dotted,
            };
            let line = vec![vec![(s.z_m, self.y.lo()), (s.z_m, self.y.hi())]];
            polylines(&mut ch, target, &line, GUIDE, 1.5, dash)?;
            if s.label.is_empty() {
                continue;
            }
            let (px, _) = geo.px((s.z_m, 0.0));
            let w = crate::draw::text_width(&s.label, SMALL);
            let row = if px - w / 2.0 > last_right[0] + 6.0 {
                0
            } else {
                1
            };
            last_right[row] = px + w / 2.0;
            let y = geo.rect.y0 - 4.0 - row as f64 * SMALL * 1.1;
            let base = body.get_base_pixel();
            body.draw(&Text::new(
                s.label.clone(),
                (
                    px.round().clamp(-1e6, 1e6) as i32 - base.0,
                    y.round().clamp(-1e6, 1e6) as i32 - base.1,
                ),
                anchored(SMALL, HPos::Center, VPos::Bottom).color(&GUIDE),
            ))
            .map_err(de)?;
        }
        let mut entries = Vec::new();
        let mut avoid = Vec::new();
        for (i, m) in d.modes.iter().enumerate() {
            let c = series(i);
            let segs = segments(&m.z_m, &m.amplitude, &self.x, &self.y);
            polylines(&mut ch, target, &segs, c, 2.5, Dash::Solid)?;
            let pts = drawable(&m.z_m, &m.amplitude, &self.x, &self.y);
            dots(&mut ch, target, &pts, c, 4.0)?;
            avoid.extend(segs);
            entries.push(LegendEntry {
                label: m.label.clone(),
                color: c,
                kind: LegendKind::Line(Dash::Solid),
            });
        }
        legend(&ch, target, &entries, Corner::Auto, 2.5, &avoid)?;
        root.present().map_err(de)?;
        Ok(())
    }
}
