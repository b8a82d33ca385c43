//! Bode plot of unbalance (or any forced) response against shaft speed: amplitude (µm, linear
//! or log) on top, phase (degrees) below, sharing the speed axis (rpm).
//!
//! Phase is unwrapped along each curve before it is drawn (a step of more than 180° between
//! neighbouring finite samples is taken as a wrap, ±360° added to what follows, so a lag
//! rising through 360° keeps rising instead of jumping to 0°); the phase axis ticks are
//! multiples of 90°. Curves differ in colour and in line style (solid, dashed, dotted in
//! turn), so a curve drawn on top of another leaves the other visible.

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
    /// Each curve's phase, unwrapped.
    unwrapped: Vec<Vec<f64>>,
}

/// `phase` with every step of more than 180° between neighbouring finite samples taken as a
/// wrap (see the module doc); non-finite samples stay as they are and do not break the
/// continuity of the others.
pub(crate) fn unwrap_deg(phase: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(phase.len());
    let mut offset = 0.0;
    let mut last: Option<f64> = None;
    for &p in phase {
        if !p.is_finite() {
            out.push(p);
            continue;
        }
        if let Some(prev) = last {
            let d = p + offset - prev;
            if d.abs() > 180.0 {
                offset -= 360.0 * (d / 360.0).round();
            }
        }
        let v = p + offset;
        last = Some(v);
        out.push(v);
    }
    out
}

/// Line style of curve `i`: solid, dashed, dotted in turn.
fn style(i: usize) -> Dash {
    [Dash::Solid, Dash::Dashed, Dash::Dotted][i % 3]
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
    let unwrapped: Vec<Vec<f64>> = data
        .curves
        .iter()
        .map(|c| unwrap_deg(&c.phase_deg))
        .collect();
    let ph: Vec<f64> = data
        .curves
        .iter()
        .zip(&unwrapped)
        .flat_map(|(c, p)| {
            c.speed_rpm
                .iter()
                .zip(p)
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
            unwrapped,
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
            polylines(&mut ch, target, &segs, series(i), 2.5, style(i))?;
            entries.push(LegendEntry {
                label: c.label.clone(),
                color: series(i),
                kind: LegendKind::Line(style(i)),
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
            for (i, (c, p)) in d.curves.iter().zip(&self.unwrapped).enumerate() {
                if p.is_empty() {
                    continue;
                }
                let segs = segments(&c.speed_rpm, p, &self.x, &self.phase);
                polylines(&mut ch, target, &segs, series(i), 2.5, style(i))?;
            }
        }
        root.present().map_err(de)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::unwrap_deg;

    /// A lag rising through 360° (given in [0, 360)) comes out rising; a falling one
    /// falling; steps below 180° are kept; NaN stays and does not reset the offset.
    #[test]
    fn phase_unwraps_across_360() {
        assert_eq!(
            unwrap_deg(&[350.0, 355.0, 2.0, 10.0]),
            vec![350.0, 355.0, 362.0, 370.0]
        );
        assert_eq!(
            unwrap_deg(&[5.0, 1.0, 358.0, 350.0]),
            vec![5.0, 1.0, -2.0, -10.0]
        );
        assert_eq!(
            unwrap_deg(&[0.0, 90.0, 179.0, 0.0]),
            vec![0.0, 90.0, 179.0, 0.0]
        );
        let u = unwrap_deg(&[350.0, f64::NAN, 5.0, 10.0]);
        assert!(u[1].is_nan());
        assert_eq!((u[0], u[2], u[3]), (350.0, 365.0, 370.0));
        assert!(unwrap_deg(&[]).is_empty());
    }
}
