//! Campbell diagram: natural frequencies (Hz) of tracked modes against shaft speed (rpm),
//! with the synchronous excitation lines `f = k·n/60` (n in rpm) and critical-speed markers
//! (intersections supplied by the caller).
//!
//! Forward-whirl modes are solid, backward-whirl dashed, unclassified dotted; the legend says
//! which is which.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::{segments, Ctx};
use crate::draw::{
    boxed_label_at, legend, order_label, polylines, Corner, Dash, LegendEntry, LegendKind,
};
use crate::error::Result;
use crate::ink::Target;
use crate::palette::{series, GUIDE, INK};
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{chart, mesh, titled, Frame, SMALL};

/// Whirl direction of a mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Whirl {
    /// Forward whirl (orbit in the sense of rotation): solid line.
    Forward,
    /// Backward whirl: dashed line.
    Backward,
    /// Not classified (e.g. a mixed or axial mode): dotted line.
    #[default]
    Unknown,
}

/// One tracked mode of a Campbell diagram.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CampbellMode {
    /// Legend text, e.g. `1st bending`.
    pub label: String,
    /// Whirl direction (line style).
    pub whirl: Whirl,
    /// Damped natural frequency at each speed of [`CampbellData::speed_rpm`] (Hz); NaN where
    /// the mode was not tracked (the line is broken there).
    pub freq_hz: Vec<f64>,
}

/// A critical speed: where an excitation line crosses a mode.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CriticalSpeed {
    /// Shaft speed (rpm).
    pub speed_rpm: f64,
    /// Frequency at the crossing (Hz).
    pub freq_hz: f64,
    /// Label, e.g. `1st critical 3120 rpm` (empty: the speed is printed).
    pub label: String,
}

/// Input of [`campbell`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CampbellData {
    /// Figure title.
    pub title: String,
    /// Shaft speeds (rpm), increasing.
    pub speed_rpm: Vec<f64>,
    /// Tracked modes; each `freq_hz` has the length of `speed_rpm`.
    pub modes: Vec<CampbellMode>,
    /// Excitation orders drawn as lines `f = k·n/60`, e.g. `[1, 2]`.
    pub excitation_orders: Vec<f64>,
    /// Critical speeds to mark.
    pub criticals: Vec<CriticalSpeed>,
    /// Upper frequency limit (Hz); `None`: 8 % above the highest mode frequency.
    pub max_freq_hz: Option<f64>,
}

struct Prepared<'a> {
    d: &'a CampbellData,
    x: Axis,
    y: Axis,
}

/// Writes a Campbell diagram (1200×850 px).
///
/// Errors: no mode, no speed, or no finite (speed, frequency) pair → `EmptyData`; mode length
/// ≠ speed length → `InvalidData`.
pub fn campbell(data: &CampbellData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "campbell",
        path: path_stem,
    };
    if data.modes.is_empty() {
        return Err(ctx.empty("modes"));
    }
    for (i, m) in data.modes.iter().enumerate() {
        ctx.same_len(
            &format!("modes[{i}].freq_hz"),
            data.speed_rpm.len(),
            m.freq_hz.len(),
        )?;
    }
    let xr = crate::axis::finite_range(data.speed_rpm.iter().copied(), AxisScale::Linear)
        .ok_or_else(|| ctx.empty("speed_rpm"))?;
    let mut fmax = f64::NEG_INFINITY;
    for m in &data.modes {
        for (s, f) in data.speed_rpm.iter().zip(&m.freq_hz) {
            if s.is_finite() && f.is_finite() {
                fmax = fmax.max(*f);
            }
        }
    }
    if !fmax.is_finite() {
        return Err(ctx.empty("modes[..].freq_hz"));
    }
    let top = match data.max_freq_hz {
        Some(f) if f.is_finite() && f > 0.0 => f,
        Some(f) => {
            return Err(ctx.invalid(
                "max_freq_hz",
                format!("{f} is not a positive finite frequency"),
            ))
        }
        None => (fmax * 1.08).max(1e-9),
    };
    let x = Axis::new(xr.0.min(0.0), xr.1, AxisScale::Linear);
    let y = Axis::new(0.0, top, AxisScale::Linear);
    render(&Prepared { d: data, x, y }, path_stem, format)
}

impl Figure for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 850)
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
        mesh(&mut ch, "shaft speed (rpm)", "natural frequency (Hz)")?;
        let mut entries = Vec::new();

        // Excitation lines f = k n / 60, clipped to the frequency range.
        for &k in d
            .excitation_orders
            .iter()
            .filter(|k| k.is_finite() && **k > 0.0)
        {
            let n_end = (self.y.hi() * 60.0 / k).min(self.x.hi());
            let n0 = self.x.lo().max(0.0);
            if n_end <= n0 {
                continue;
            }
            let seg = vec![vec![(n0, k * n0 / 60.0), (n_end, k * n_end / 60.0)]];
            polylines(&mut ch, target, &seg, GUIDE, 2.0, Dash::Solid)?;
            let (hpos, vpos, off) = if n_end < self.x.hi() {
                (HPos::Right, VPos::Top, (-6, 4))
            } else {
                (HPos::Right, VPos::Bottom, (-4, -6))
            };
            boxed_label_at(
                &mut ch,
                (n_end, k * n_end / 60.0),
                off,
                &order_label(k),
                SMALL,
                hpos,
                vpos,
            )?;
        }

        for (i, m) in d.modes.iter().enumerate() {
            let dash = match m.whirl {
                Whirl::Forward => Dash::Solid,
                Whirl::Backward => Dash::Dashed,
                Whirl::Unknown => Dash::Dotted,
            };
            let segs = segments(&d.speed_rpm, &m.freq_hz, &self.x, &self.y);
            polylines(&mut ch, target, &segs, series(i), 2.5, dash)?;
            let suffix = match m.whirl {
                Whirl::Forward => " (forward)",
                Whirl::Backward => " (backward)",
                Whirl::Unknown => "",
            };
            entries.push(LegendEntry {
                label: format!("{}{}", m.label, suffix),
                color: series(i),
                kind: LegendKind::Line(dash),
            });
        }

        // Critical-speed markers: open diamond and a label, alternating above/below to limit
        // collisions between neighbouring criticals.
        let mut crits: Vec<&CriticalSpeed> = d
            .criticals
            .iter()
            .filter(|c| self.x.contains(c.speed_rpm) && self.y.contains(c.freq_hz))
            .collect();
        crits.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
        for (j, c) in crits.iter().enumerate() {
            let p = (c.speed_rpm, c.freq_hz);
            ch.draw_series(std::iter::once(
                EmptyElement::at(p)
                    + Polygon::new(vec![(0, -9), (9, 0), (0, 9), (-9, 0)], WHITE.filled())
                    + PathElement::new(
                        vec![(0, -9), (9, 0), (0, 9), (-9, 0), (0, -9)],
                        INK.stroke_width(2),
                    ),
            ))
            .map_err(de)?;
            let text = if c.label.is_empty() {
                format!("{:.0} rpm", c.speed_rpm)
            } else {
                c.label.clone()
            };
            let (v, off) = if j % 2 == 0 {
                (VPos::Bottom, (8, -10))
            } else {
                (VPos::Top, (8, 10))
            };
            boxed_label_at(&mut ch, p, off, &text, SMALL, HPos::Left, v)?;
        }
        if !crits.is_empty() {
            entries.push(LegendEntry {
                label: "critical speed".to_string(),
                color: INK,
                kind: LegendKind::Diamond,
            });
        }
        let mut avoid: Vec<Vec<(f64, f64)>> = d
            .modes
            .iter()
            .flat_map(|m| segments(&d.speed_rpm, &m.freq_hz, &self.x, &self.y))
            .collect();
        for &k in d
            .excitation_orders
            .iter()
            .filter(|k| k.is_finite() && **k > 0.0)
        {
            let n_end = (self.y.hi() * 60.0 / k).min(self.x.hi());
            avoid.push(vec![(0.0, 0.0), (n_end, k * n_end / 60.0)]);
        }
        avoid.extend(crits.iter().map(|c| vec![(c.speed_rpm, c.freq_hz)]));
        legend(&ch, target, &entries, Corner::Auto, 2.5, &avoid)?;
        root.present().map_err(de)?;
        Ok(())
    }
}
