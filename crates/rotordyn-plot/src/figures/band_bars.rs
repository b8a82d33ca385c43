//! Wavelet-packet band energy ratios as grouped bars (the paper's Fig. 11): one group of bars
//! per band (x: band number), one bar per speed (colour), linear or log y. A marker (▼ and a
//! label such as `2X`) sits above the bar of the band that holds a chosen frequency for each
//! speed.
//!
//! On a log axis a bar spans from the axis floor to its value; zero ratios have no bar. The
//! floor is the decade below the smallest positive ratio.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::Ctx;
use crate::draw::{label_at, legend, Corner, Geo, LegendEntry, LegendKind};
use crate::error::Result;
use crate::ink::Target;
use crate::palette::series;
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{chart, titled, Frame, SMALL};

/// Band energy ratios of one signal (one speed).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BandGroup {
    /// Legend text, e.g. `1000 rpm`.
    pub label: String,
    /// Energy ratio of each band (dimensionless, ≥ 0; usually summing to 1), band 1 first.
    pub ratios: Vec<f64>,
    /// Index (0-based) of the band to mark, e.g. the band holding 2X at this speed.
    pub marker_band: Option<usize>,
}

/// Input of [`band_bars`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BandBarsData {
    /// Figure title.
    pub title: String,
    /// One group per speed; all with the same number of bands.
    pub groups: Vec<BandGroup>,
    /// Width of each band (Hz), shown in the x axis description when given.
    pub band_width_hz: Option<f64>,
    /// Scale of the ratio axis.
    pub y_scale: AxisScale,
    /// Text above each marker, e.g. `2X`.
    pub marker_label: String,
}

struct Prepared<'a> {
    d: &'a BandBarsData,
    n_bands: usize,
    x: Axis,
    y: Axis,
}

/// Writes the grouped band-energy bar chart (1400×800 px).
///
/// Errors: no group or no band → `EmptyData`; groups of different lengths, negative or
/// non-finite ratios, a marker band out of range → `InvalidData`; all ratios zero on a log
/// axis → `EmptyData`.
pub fn band_bars(data: &BandBarsData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "band_bars",
        path: path_stem,
    };
    let first = data.groups.first().ok_or_else(|| ctx.empty("groups"))?;
    let n = first.ratios.len();
    if n == 0 {
        return Err(ctx.empty("groups[0].ratios"));
    }
    for (g, grp) in data.groups.iter().enumerate() {
        ctx.same_len(&format!("groups[{g}].ratios"), n, grp.ratios.len())?;
        if let Some((b, r)) = grp
            .ratios
            .iter()
            .enumerate()
            .find(|(_, r)| !(r.is_finite() && **r >= 0.0))
        {
            return Err(ctx.invalid(
                format!("groups[{g}].ratios[{b}]"),
                format!("{r} is not a finite ratio ≥ 0"),
            ));
        }
        if let Some(m) = grp.marker_band {
            if m >= n {
                return Err(ctx.invalid(
                    format!("groups[{g}].marker_band"),
                    format!("{m} but bands are 0..{n}"),
                ));
            }
        }
    }
    let x = Axis::new(0.5, n as f64 + 0.5, AxisScale::Linear)
        .with_step(1.0)
        .with_ticks(n.min(32));
    let max = data
        .groups
        .iter()
        .flat_map(|g| g.ratios.iter().copied())
        .fold(0.0, f64::max);
    let y = match data.y_scale {
        AxisScale::Linear => Axis::new(
            0.0,
            if max > 0.0 { max * 1.15 } else { 1.0 },
            AxisScale::Linear,
        ),
        AxisScale::Log => {
            let min_pos = data
                .groups
                .iter()
                .flat_map(|g| g.ratios.iter().copied())
                .filter(|r| *r > 0.0)
                .fold(f64::INFINITY, f64::min);
            if !min_pos.is_finite() {
                return Err(ctx.empty("groups[..].ratios (no positive ratio for a log axis)"));
            }
            let floor = 10f64.powf(min_pos.log10().floor() - 1.0);
            // Headroom for markers: a factor 10 (one decade) above the largest bar.
            Axis::new(floor, max * 10.0, AxisScale::Log)
        }
    };
    render(
        &Prepared {
            d: data,
            n_bands: n,
            x,
            y,
        },
        path_stem,
        format,
    )
}

impl Figure for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        (1400, 800)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> std::result::Result<(), DrawError> {
        let d = self.d;
        let body = titled(root, &d.title)?;
        let frame = Frame {
            right: 30,
            ..Frame::default()
        };
        let mut ch = chart(&body, frame, self.x, self.y)?;
        let xdesc = match d.band_width_hz {
            Some(bw) if bw.is_finite() && bw > 0.0 => {
                format!("wavelet-packet band ({} Hz each)", trim(bw))
            }
            _ => "wavelet-packet band".to_string(),
        };
        let ydesc = "energy ratio";
        ch.configure_mesh()
            .disable_x_mesh()
            .x_desc(xdesc)
            .y_desc(ydesc)
            .label_style(crate::style::text(crate::style::TICK))
            .axis_desc_style(crate::style::text(crate::style::LABEL))
            .axis_style(crate::palette::INK)
            .bold_line_style(crate::palette::INK.mix(0.14))
            .light_line_style(crate::palette::INK.mix(0.05))
            .x_labels(self.n_bands.min(32))
            .y_labels(30)
            .draw()
            .map_err(de)?;
        let geo = Geo::of(&ch);
        let area = ch.plotting_area().strip_coord_spec();
        let base = area.get_base_pixel();
        let g_n = d.groups.len().max(1);
        let group_w = 0.8;
        let bar_w = group_w / g_n as f64;
        let floor = self.y.lo();
        let mut entries = Vec::new();
        let mut markers_per_band = vec![0usize; self.n_bands];
        for (g, grp) in d.groups.iter().enumerate() {
            let c = series(g);
            for (b, r) in grp.ratios.iter().enumerate() {
                if !self.y.accepts(*r) || *r <= floor && self.y.scale() == AxisScale::Log {
                    continue;
                }
                let xa = (b + 1) as f64 - group_w / 2.0 + g as f64 * bar_w;
                let p = geo.px((xa, floor));
                let q = geo.px((xa + bar_w, r.min(self.y.hi())));
                let r0 = (
                    p.0.round().clamp(-1e6, 1e6) as i32 - base.0,
                    q.1.round().clamp(-1e6, 1e6) as i32 - base.1,
                );
                let r1 = (
                    q.0.round().clamp(-1e6, 1e6) as i32 - base.0 - 1,
                    p.1.round().clamp(-1e6, 1e6) as i32 - base.1,
                );
                area.draw(&Rectangle::new([r0, r1], c.filled()))
                    .map_err(de)?;
            }
            if let Some(m) = grp.marker_band {
                // Marker above the tallest bar of the band's group (never inside a
                // neighbouring bar), at this speed's bar position; stacked when several
                // speeds mark the same band.
                let top = d
                    .groups
                    .iter()
                    .filter_map(|g2| g2.ratios.get(m).copied())
                    .fold(floor, f64::max)
                    .min(self.y.hi());
                let xc = (m + 1) as f64 - group_w / 2.0 + (g as f64 + 0.5) * bar_w;
                let stack = markers_per_band.get(m).copied().unwrap_or(0) as i32;
                if let Some(s) = markers_per_band.get_mut(m) {
                    *s += 1;
                }
                let lift = -6 - stack * (SMALL as i32 + 18);
                ch.draw_series(std::iter::once(
                    EmptyElement::at((xc, top))
                        + Polygon::new(
                            vec![(-7, lift - 12), (7, lift - 12), (0, lift)],
                            c.filled(),
                        ),
                ))
                .map_err(de)?;
                if !d.marker_label.is_empty() {
                    label_at(
                        &mut ch,
                        (xc, top),
                        (0, lift - 14),
                        &d.marker_label,
                        SMALL,
                        HPos::Center,
                        VPos::Bottom,
                    )?;
                }
            }
            entries.push(LegendEntry {
                label: grp.label.clone(),
                color: c,
                kind: LegendKind::Box,
            });
        }
        // Avoid the bars (as vertical lines at their centres) and the marker band above them.
        let mut avoid = Vec::new();
        for (g, grp) in d.groups.iter().enumerate() {
            for (b, r) in grp.ratios.iter().enumerate() {
                if self.y.accepts(*r) {
                    let xc = (b + 1) as f64 - group_w / 2.0 + (g as f64 + 0.5) * bar_w;
                    let top = if grp.marker_band == Some(b) {
                        self.y.hi()
                    } else {
                        *r
                    };
                    avoid.push(vec![(xc, floor), (xc, top)]);
                }
            }
        }
        legend(&ch, target, &entries, Corner::Auto, 2.5, &avoid)?;
        root.present().map_err(de)?;
        Ok(())
    }
}

/// `32` for 32.0, `12.5` for 12.5.
fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
