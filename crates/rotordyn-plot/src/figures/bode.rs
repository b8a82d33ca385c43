//! Bode plot of unbalance (or any forced) response against shaft speed: amplitude (µm, linear
//! or log) on top, phase (degrees) below, sharing the speed axis (rpm).
//!
//! Phase is drawn as given (no unwrapping); the phase axis ticks are multiples of 90°.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::axis::{finite_range, Axis, AxisScale};
use crate::data::{segments, Ctx};
use crate::draw::{legend, polylines, Corner, Dash, LegendEntry, LegendKind};
use crate::error::Result;
use crate::ink::Target;
use crate::palette::{series, GUIDE};
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{chart, mesh, titled, Frame};

/// One response curve of a Bode plot.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BodeCurve {
    /// Legend text, e.g. `node 4, y`.
    pub label: String,
    /// Shaft speeds (rpm).
    pub speed_rpm: Vec<f64>,
    /// Response amplitude at each speed (µm, zero-to-peak).
    pub amplitude_um: Vec<f64>,
    /// Phase at each speed (degrees); empty: the curve has no phase trace.
    pub phase_deg: Vec<f64>,
}

/// Input of [`bode`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BodeData {
    /// Figure title.
    pub title: String,
    /// Curves (colours follow the palette order).
    pub curves: Vec<BodeCurve>,
    /// Scale of the amplitude axis.
    pub amplitude_scale: AxisScale,
    /// Speeds to mark with vertical guides (rpm), e.g. critical speeds.
    pub markers_rpm: Vec<f64>,
}

struct Prepared<'a> {
    d: &'a BodeData,
    x: Axis,
    amp: Axis,
    phase: Axis,
    has_phase: bool,
}

/// Writes a Bode plot (1200×900 px).
///
/// Errors: no curve or no drawable amplitude point → `EmptyData`; length mismatches →
/// `InvalidData`.
pub fn bode(data: &BodeData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "bode",
        path: path_stem,
    };
    if data.curves.is_empty() {
        return Err(ctx.empty("curves"));
    }
    for (i, c) in data.curves.iter().enumerate() {
        ctx.same_len(
            &format!("curves[{i}].amplitude_um"),
            c.speed_rpm.len(),
            c.amplitude_um.len(),
        )?;
        if !c.phase_deg.is_empty() {
            ctx.same_len(
                &format!("curves[{i}].phase_deg"),
                c.speed_rpm.len(),
                c.phase_deg.len(),
            )?;
        }
    }
    let lin = Axis::new(0.0, 1.0, AxisScale::Linear);
    let ampp = Axis::new(1.0, 10.0, data.amplitude_scale);
    let pts: Vec<(f64, f64)> = data
        .curves
        .iter()
        .flat_map(|c| crate::data::drawable(&c.speed_rpm, &c.amplitude_um, &lin, &ampp))
        .collect();
    let (x0, x1) = finite_range(pts.iter().map(|p| p.0), AxisScale::Linear)
        .ok_or_else(|| ctx.empty("curves[..].amplitude_um"))?;
    let x = Axis::new(x0, x1, AxisScale::Linear);
    let amp = match data.amplitude_scale {
        AxisScale::Linear => {
            let hi = pts.iter().map(|p| p.1).fold(0.0, f64::max);
            Axis::new(0.0, hi * 1.06, AxisScale::Linear)
        }
        AxisScale::Log => Axis::fit(pts.iter().map(|p| p.1), AxisScale::Log)
            .ok_or_else(|| ctx.empty("curves[..].amplitude_um"))?,
    };
    let ph: Vec<f64> = data
        .curves
        .iter()
        .flat_map(|c| {
            c.speed_rpm
                .iter()
                .zip(&c.phase_deg)
                .filter(|(s, _)| s.is_finite())
                .map(|(_, p)| *p)
        })
        .collect();
    let (phase, has_phase) = match finite_range(ph, AxisScale::Linear) {
        Some((lo, hi)) => (
            Axis::new(
                (lo / 90.0).floor() * 90.0,
                (hi / 90.0).ceil() * 90.0,
                AxisScale::Linear,
            )
            .with_step(45.0),
            true,
        ),
        None => (Axis::new(-180.0, 180.0, AxisScale::Linear), false),
    };
    render(
        &Prepared {
            d: data,
            x,
            amp,
            phase,
            has_phase,
        },
        path_stem,
        format,
    )
}

impl Figure for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 900)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> std::result::Result<(), DrawError> {
        let d = self.d;
        let body = titled(root, &d.title)?;
        let (h_top, panels) = if self.has_phase {
            let h = body.dim_in_pixel().1;
            let (a, b) = body.split_vertically(h * 58 / 100);
            (a, Some(b))
        } else {
            (body.clone(), None)
        };
        let frame = Frame {
            right: 40,
            ..Frame::default()
        };
        let mut ch = chart(&h_top, frame, self.x, self.amp)?;
        mesh(&mut ch, "shaft speed (rpm)", "amplitude (µm)")?;
        let mut entries = Vec::new();
        for &m in d.markers_rpm.iter().filter(|m| self.x.contains(**m)) {
            polylines(
                &mut ch,
                target,
                &[vec![(m, self.amp.lo()), (m, self.amp.hi())]],
                GUIDE,
                1.2,
                Dash::Dashed,
            )?;
        }
        for (i, c) in d.curves.iter().enumerate() {
            let segs = segments(&c.speed_rpm, &c.amplitude_um, &self.x, &self.amp);
            polylines(&mut ch, target, &segs, series(i), 2.5, Dash::Solid)?;
            entries.push(LegendEntry {
                label: c.label.clone(),
                color: series(i),
                kind: LegendKind::Line(Dash::Solid),
            });
        }
        let avoid: Vec<Vec<(f64, f64)>> = d
            .curves
            .iter()
            .flat_map(|c| segments(&c.speed_rpm, &c.amplitude_um, &self.x, &self.amp))
            .collect();
        legend(&ch, target, &entries, Corner::Auto, 2.5, &avoid)?;
        if let Some(bottom) = panels {
            let mut ch = chart(&bottom, frame, self.x, self.phase)?;
            mesh(&mut ch, "shaft speed (rpm)", "phase (deg)")?;
            for &m in d.markers_rpm.iter().filter(|m| self.x.contains(**m)) {
                polylines(
                    &mut ch,
                    target,
                    &[vec![(m, self.phase.lo()), (m, self.phase.hi())]],
                    GUIDE,
                    1.2,
                    Dash::Dashed,
                )?;
            }
            for (i, c) in d.curves.iter().enumerate() {
                if c.phase_deg.is_empty() {
                    continue;
                }
                let segs = segments(&c.speed_rpm, &c.phase_deg, &self.x, &self.phase);
                polylines(&mut ch, target, &segs, series(i), 2.5, Dash::Solid)?;
            }
        }
        root.present().map_err(de)?;
        Ok(())
    }
}
