//! Spectra against shaft speed (the paper's Fig. 10), two views of the same data:
//!
//! * [`waterfall`]: a pseudo-3-D stack — each spectrum drawn on a baseline at its speed
//!   (y axis, rpm), amplitude rising upward with one common scale (a scale bar gives µm),
//!   nearer (lower-speed) spectra hiding those behind them; the order lines `f = k·n/60` are
//!   straight lines in this view. The scale is set by the ordinary spectra, not by an outlier
//!   (see [`stack_scale`]): a spectrum whose peak exceeds it is clipped at it and marked with
//!   its true peak.
//! * [`waterfall_map`]: a colour map over (frequency, speed), colour = log₁₀ amplitude over a
//!   fixed number of decades below the peak, with a colour bar.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::Ctx;
use crate::draw::{boxed_label_at, label_at, order_label, polylines, stroke_pixels, Dash, Geo};
use crate::error::Result;
use crate::figures::motion_map::edges;
use crate::ink::{clip_polyline, Target};
use crate::palette::{series, viridis, GUIDE, INK};
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{anchored, chart, mesh, text, titled, Frame, LABEL, SMALL, TICK};

/// Amplitude spectrum measured or computed at one shaft speed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SpeedSpectrum {
    /// Shaft speed (rpm).
    pub speed_rpm: f64,
    /// Bin frequencies (Hz), increasing.
    pub freq_hz: Vec<f64>,
    /// Amplitude of each bin (µm), same length as `freq_hz`.
    pub amplitude_um: Vec<f64>,
    /// The run at this speed left its model's validity (no verdict): the
    /// stacked waterfall draws it greyed, clipped at the amplitude scale,
    /// and marks it; the amplitude scale is set by the valid spectra only
    /// (see [`stack_scale`]).
    #[serde(default)]
    pub outside_validity: bool,
}

/// Input of [`waterfall`] and [`waterfall_map`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WaterfallData {
    /// Figure title.
    pub title: String,
    /// Spectra, one per speed (any order; drawn sorted by speed; speeds must be distinct).
    pub spectra: Vec<SpeedSpectrum>,
    /// Orders drawn as lines `f = k·n/60`, e.g. `[0.5, 1, 2]`.
    pub orders: Vec<f64>,
    /// Upper frequency limit (Hz); `None`: the highest bin.
    pub max_freq_hz: Option<f64>,
    /// Name of the coordinate, e.g. `y6` (used in the amplitude labels).
    pub coordinate: String,
    /// Colour-map dynamic range in decades below the peak (default 4 when `None`).
    pub map_decades: Option<f64>,
}

/// Stroke of a spectrum outside model validity.
const GREYED: RGBColor = RGBColor(150, 150, 150);

struct Prepared<'a> {
    d: &'a WaterfallData,
    order: Vec<usize>,
    f: Axis,
    n: Axis,
    a_max: f64,
    /// Amplitude (µm) drawn [`PEAK_SPACINGS`] speed spacings tall in the stacked view
    /// ([`stack_scale`] of the valid spectra's peaks); taller peaks are clipped at it.
    a_scale: f64,
    /// Speed units (rpm) per µm of amplitude in the stacked view.
    rpm_per_um: f64,
    map: bool,
}

/// Tallest peak height in units of the mean speed spacing.
const PEAK_SPACINGS: f64 = 2.5;

/// A spectrum's peak counts as an outlier above this multiple of the (lower) median peak.
pub const OUTLIER_RATIO: f64 = 5.0;

/// Amplitude scale of the stacked view from the spectra's peak amplitudes (µm): the largest
/// peak not above [`OUTLIER_RATIO`] × the lower median of the peaks. Without outliers this is
/// the largest peak (the whole stack drawn to scale); one run with a thousandfold peak (a
/// resonance, a diverging point) no longer flattens the others into their baselines. `None`
/// when no peak is positive.
pub fn stack_scale(peaks: &[f64]) -> Option<f64> {
    let mut p: Vec<f64> = peaks
        .iter()
        .copied()
        .filter(|a| a.is_finite() && *a > 0.0)
        .collect();
    if p.is_empty() {
        return None;
    }
    p.sort_by(f64::total_cmp);
    let median = p[(p.len() - 1) / 2];
    p.into_iter()
        .filter(|a| *a <= OUTLIER_RATIO * median)
        .fold(None, |m: Option<f64>, a| Some(m.map_or(a, |m| m.max(a))))
}

fn prepare<'a>(data: &'a WaterfallData, ctx: &Ctx<'_>, map: bool) -> Result<Prepared<'a>> {
    if data.spectra.is_empty() {
        return Err(ctx.empty("spectra"));
    }
    let mut a_max = 0.0f64;
    let mut a_valid = 0.0f64;
    let mut f_top = 0.0f64;
    let mut valid_peaks = Vec::new();
    let mut all_peaks = Vec::new();
    for (i, s) in data.spectra.iter().enumerate() {
        if !s.speed_rpm.is_finite() {
            return Err(ctx.invalid(
                format!("spectra[{i}].speed_rpm"),
                format!("{} is not finite", s.speed_rpm),
            ));
        }
        ctx.same_len(
            &format!("spectra[{i}].amplitude_um"),
            s.freq_hz.len(),
            s.amplitude_um.len(),
        )?;
        let mut peak = 0.0f64;
        for (f, a) in s.freq_hz.iter().zip(&s.amplitude_um) {
            if f.is_finite() && a.is_finite() && *f >= 0.0 {
                a_max = a_max.max(*a);
                peak = peak.max(*a);
                if !s.outside_validity {
                    a_valid = a_valid.max(*a);
                }
                f_top = f_top.max(*f);
            }
        }
        all_peaks.push(peak);
        if !s.outside_validity {
            valid_peaks.push(peak);
        }
    }
    if a_valid > 0.0 {
        a_max = a_valid;
    }
    if a_max <= 0.0 {
        return Err(ctx.empty("spectra[..].amplitude_um (no positive finite amplitude)"));
    }
    let a_scale = stack_scale(&valid_peaks)
        .or_else(|| stack_scale(&all_peaks))
        .unwrap_or(a_max);
    let f_hi = match data.max_freq_hz {
        Some(f) if f.is_finite() && f > 0.0 => f,
        Some(f) => {
            return Err(ctx.invalid(
                "max_freq_hz",
                format!("{f} is not a positive finite frequency"),
            ))
        }
        None => f_top,
    };
    let mut order: Vec<usize> = (0..data.spectra.len()).collect();
    order.sort_by(|a, b| {
        data.spectra[*a]
            .speed_rpm
            .total_cmp(&data.spectra[*b].speed_rpm)
    });
    let speeds: Vec<f64> = order.iter().map(|i| data.spectra[*i].speed_rpm).collect();
    if speeds.windows(2).any(|w| w[1] <= w[0]) {
        return Err(ctx.invalid("spectra[..].speed_rpm", "speeds must be distinct"));
    }
    let (n_lo, n_hi) = (speeds[0], speeds[speeds.len() - 1]);
    let spacing = if speeds.len() > 1 {
        (n_hi - n_lo) / (speeds.len() - 1) as f64
    } else {
        n_lo.abs().max(1000.0) * 0.2
    };
    let f = Axis::new(0.0, f_hi, AxisScale::Linear);
    let (n, rpm_per_um) = if map {
        let e = edges(&speeds, AxisScale::Linear);
        (Axis::new(e[0], e[e.len() - 1], AxisScale::Linear), 0.0)
    } else {
        let rpm_per_um = PEAK_SPACINGS * spacing / a_scale;
        (
            Axis::new(
                n_lo - 0.4 * spacing,
                n_hi + (PEAK_SPACINGS + 0.3) * spacing,
                AxisScale::Linear,
            ),
            rpm_per_um,
        )
    };
    Ok(Prepared {
        d: data,
        order,
        f,
        n,
        a_max,
        a_scale,
        rpm_per_um,
        map,
    })
}

/// Writes the stacked (pseudo-3-D) waterfall (1200×900 px).
///
/// Errors: no spectrum, or no positive finite amplitude → `EmptyData`; non-finite or repeated
/// speeds, length mismatches → `InvalidData`.
pub fn waterfall(data: &WaterfallData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "waterfall",
        path: path_stem,
    };
    let p = prepare(data, &ctx, false)?;
    render(&p, path_stem, format)
}

/// Writes the colour-map waterfall (1200×900 px), same data and errors as [`waterfall`].
pub fn waterfall_map(data: &WaterfallData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "waterfall_map",
        path: path_stem,
    };
    if let Some(dec) = data.map_decades {
        if !(dec.is_finite() && dec > 0.0) {
            return Err(ctx.invalid(
                "map_decades",
                format!("{dec} is not a positive number of decades"),
            ));
        }
    }
    let p = prepare(data, &ctx, true)?;
    render(&p, path_stem, format)
}

/// A "nice" amplitude for the scale bar: the largest {1, 2, 5}·10ᵏ not above `0.6·a_max`.
fn scale_bar_value(a_max: f64) -> f64 {
    let t = 0.6 * a_max;
    let e = t.log10().floor();
    let base = 10f64.powf(e);
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * base)
        .find(|v| *v <= t)
        .unwrap_or(base)
}

impl Prepared<'_> {
    fn draw_stack<DB: DrawingBackend>(
        &self,
        body: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> std::result::Result<(), DrawError> {
        let d = self.d;
        let frame = Frame {
            right: 40,
            ..Frame::default()
        };
        let mut ch = chart(body, frame, self.f, self.n)?;
        mesh(&mut ch, "frequency (Hz)", "shaft speed (rpm)")?;
        let geo = Geo::of(&ch);
        let area = ch.plotting_area().strip_coord_spec();
        let base = area.get_base_pixel();
        // Back (highest speed) to front, each spectrum hiding what is behind it.
        for (rank, &i) in self.order.iter().enumerate().rev() {
            let s = &d.spectra[i];
            let pts: Vec<(f64, f64)> = s
                .freq_hz
                .iter()
                .zip(&s.amplitude_um)
                .filter(|(f, a)| f.is_finite() && a.is_finite() && **f >= 0.0 && **f <= self.f.hi())
                .map(|(f, a)| {
                    (
                        *f,
                        s.speed_rpm + a.clamp(0.0, self.a_scale) * self.rpm_per_um,
                    )
                })
                .collect();
            // A valid spectrum taller than the scale: clipped, marked with its true peak.
            let clipped_peak = s
                .freq_hz
                .iter()
                .zip(&s.amplitude_um)
                .filter(|(f, a)| f.is_finite() && a.is_finite() && **f >= 0.0 && **f <= self.f.hi())
                .map(|(_, a)| *a)
                .fold(0.0f64, f64::max);
            if pts.is_empty() {
                continue;
            }
            let pix: Vec<(f64, f64)> = pts.iter().map(|p| geo.px(*p)).collect();
            let y_base = geo.px((0.0, s.speed_rpm)).1;
            let mut poly: Vec<(i32, i32)> = Vec::with_capacity(pix.len() + 2);
            if let (Some(first), Some(last)) = (pix.first(), pix.last()) {
                poly.push((
                    first.0.round().clamp(-1e6, 1e6) as i32 - base.0,
                    y_base.round().clamp(-1e6, 1e6) as i32 - base.1,
                ));
                poly.extend(pix.iter().map(|q| {
                    (
                        q.0.round().clamp(-1e6, 1e6) as i32 - base.0,
                        q.1.round().clamp(-1e6, 1e6) as i32 - base.1,
                    )
                }));
                poly.push((
                    last.0.round().clamp(-1e6, 1e6) as i32 - base.0,
                    y_base.round().clamp(-1e6, 1e6) as i32 - base.1,
                ));
            }
            area.draw(&Polygon::new(poly, WHITE.filled())).map_err(de)?;
            let runs = clip_polyline(&pix, &geo.rect);
            let _ = rank;
            if s.outside_validity {
                stroke_pixels(&area, target, &geo.rect, &runs, GREYED, 1.2)?;
                let (xr, yr) = geo.px((self.f.hi(), s.speed_rpm));
                area.draw(&Text::new(
                    "outside model validity",
                    (
                        (xr - 4.0).clamp(-1e6, 1e6) as i32 - base.0,
                        (yr - 3.0).clamp(-1e6, 1e6) as i32 - base.1,
                    ),
                    anchored(SMALL, HPos::Right, VPos::Bottom),
                ))
                .map_err(de)?;
            } else {
                stroke_pixels(&area, target, &geo.rect, &runs, series(0), 1.6)?;
                if clipped_peak > self.a_scale {
                    let (xr, yr) = geo.px((self.f.hi(), s.speed_rpm));
                    area.draw(&Text::new(
                        format!("clipped: peak {} µm", trim_sig(clipped_peak)),
                        (
                            (xr - 4.0).clamp(-1e6, 1e6) as i32 - base.0,
                            (yr - 3.0).clamp(-1e6, 1e6) as i32 - base.1,
                        ),
                        anchored(SMALL, HPos::Right, VPos::Bottom),
                    ))
                    .map_err(de)?;
                }
            }
            let baseline = vec![vec![(self.f.lo(), s.speed_rpm), (self.f.hi(), s.speed_rpm)]];
            polylines(
                &mut ch,
                target,
                &baseline,
                crate::palette::LIGHT,
                1.0,
                Dash::Solid,
            )?;
        }
        self.order_lines(&mut ch, target)?;
        // Scale bar at the upper left.
        let v = scale_bar_value(self.a_scale);
        let h_px = v
            * self.rpm_per_um
            * (geo.px((0.0, self.n.lo())).1 - geo.px((0.0, self.n.lo() + 1.0)).1);
        let x0 = geo.rect.x0 + 24.0;
        let y0 = geo.rect.y0 + 16.0;
        let bar = vec![
            vec![(x0, y0), (x0, y0 + h_px)],
            vec![(x0 - 6.0, y0), (x0 + 6.0, y0)],
            vec![(x0 - 6.0, y0 + h_px), (x0 + 6.0, y0 + h_px)],
        ];
        stroke_pixels(&area, target, &geo.rect, &bar, INK, 2.0)?;
        let coord = if d.coordinate.is_empty() {
            String::new()
        } else {
            format!(" of {}", d.coordinate)
        };
        area.draw(&Text::new(
            format!("{} µm amplitude{coord}", trim(v)),
            (
                (x0 + 12.0).clamp(-1e6, 1e6) as i32 - base.0,
                (y0 + h_px / 2.0).clamp(-1e6, 1e6) as i32 - base.1,
            ),
            anchored(SMALL, HPos::Left, VPos::Center),
        ))
        .map_err(de)?;
        Ok(())
    }

    fn order_lines<DB: DrawingBackend>(
        &self,
        ch: &mut crate::style::Chart<'_, DB>,
        target: Target,
    ) -> std::result::Result<(), DrawError> {
        let (n0, n1) = (self.n.lo(), self.n.hi());
        for &k in self.d.orders.iter().filter(|k| k.is_finite() && **k > 0.0) {
            let seg = vec![vec![(k * n0 / 60.0, n0), (k * n1 / 60.0, n1)]];
            polylines(ch, target, &seg, GUIDE, 1.5, Dash::Dashed)?;
            // Label where the line leaves the plot (top edge, or right edge).
            let f_top = k * n1 / 60.0;
            let (at, off, h, v) = if f_top <= self.f.hi() {
                ((f_top, n1), (0, -4), HPos::Center, VPos::Bottom)
            } else {
                (
                    (self.f.hi(), self.f.hi() * 60.0 / k),
                    (4, 0),
                    HPos::Left,
                    VPos::Center,
                )
            };
            if self.f.contains(at.0) && self.n.contains(at.1) {
                label_at(ch, at, off, &order_label(k), SMALL, h, v)?;
            }
        }
        Ok(())
    }

    fn draw_map<DB: DrawingBackend>(
        &self,
        body: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> std::result::Result<(), DrawError> {
        let d = self.d;
        let decades = d.map_decades.unwrap_or(4.0);
        let a_lo = self.a_max * 10f64.powf(-decades);
        let level = |a: f64| -> f64 {
            if a > 0.0 && a.is_finite() {
                ((a / a_lo).log10() / decades).clamp(0.0, 1.0)
            } else {
                0.0
            }
        };
        let (w, _) = body.dim_in_pixel();
        let (left, right) = body.split_horizontally(w - 170);
        let frame = Frame {
            right: 20,
            top: 40,
            ..Frame::default()
        };
        let mut ch = chart(&left, frame, self.f, self.n)?;
        let geo = Geo::of(&ch);
        let area = ch.plotting_area().strip_coord_spec();
        let base = area.get_base_pixel();
        let speeds: Vec<f64> = self.order.iter().map(|i| d.spectra[*i].speed_rpm).collect();
        let n_edges = edges(&speeds, AxisScale::Linear);
        // Columns: at most one per 2 px, each showing the peak amplitude of the bins in it
        // (peak-preserving decimation, so narrow lines survive).
        let cols = ((geo.rect.x1 - geo.rect.x0) / 2.0).max(1.0) as usize;
        let df = (self.f.hi() - self.f.lo()) / cols as f64;
        for (row, &i) in self.order.iter().enumerate() {
            let s = &d.spectra[i];
            let mut peak = vec![f64::NAN; cols];
            for (f, a) in s.freq_hz.iter().zip(&s.amplitude_um) {
                if !(f.is_finite() && a.is_finite()) || *f < self.f.lo() || *f > self.f.hi() {
                    continue;
                }
                let c = (((f - self.f.lo()) / df) as usize).min(cols - 1);
                if let Some(p) = peak.get_mut(c) {
                    if !(p.is_finite() && *p >= *a) {
                        *p = *a;
                    }
                }
            }
            // Fill empty columns (bins coarser than 2 px) from the nearest column to the left.
            let mut last = f64::NAN;
            for p in peak.iter_mut() {
                if p.is_finite() {
                    last = *p;
                } else {
                    *p = last;
                }
            }
            let (Some(ya), Some(yb)) = (n_edges.get(row), n_edges.get(row + 1)) else {
                continue;
            };
            let y_top = geo.px((0.0, *yb)).1.round().clamp(-1e6, 1e6) as i32 - base.1;
            let y_bot = geo.px((0.0, *ya)).1.round().clamp(-1e6, 1e6) as i32 - base.1;
            // Merge runs of equal quantised colour (64 levels) into one rectangle.
            let quant = |a: f64| {
                if a.is_finite() {
                    (level(a) * 63.0).round().clamp(-1e6, 1e6) as i32
                } else {
                    -1
                }
            };
            let mut c0 = 0usize;
            while c0 < cols {
                let q = quant(peak[c0]);
                let mut c1 = c0 + 1;
                while c1 < cols && quant(peak[c1]) == q {
                    c1 += 1;
                }
                if q >= 0 {
                    let xa = geo
                        .px((self.f.lo() + c0 as f64 * df, 0.0))
                        .0
                        .round()
                        .clamp(-1e6, 1e6) as i32
                        - base.0;
                    let xb = geo
                        .px((self.f.lo() + c1 as f64 * df, 0.0))
                        .0
                        .round()
                        .clamp(-1e6, 1e6) as i32
                        - base.0;
                    let color = viridis(f64::from(q) / 63.0);
                    area.draw(&Rectangle::new([(xa, y_top), (xb, y_bot)], color.filled()))
                        .map_err(de)?;
                }
                c0 = c1;
            }
        }
        mesh(&mut ch, "frequency (Hz)", "shaft speed (rpm)")?;
        // Order lines in white-ish over the map.
        let (n0, n1) = (self.n.lo(), self.n.hi());
        for &k in self.d.orders.iter().filter(|k| k.is_finite() && **k > 0.0) {
            let seg = vec![vec![(k * n0 / 60.0, n0), (k * n1 / 60.0, n1)]];
            polylines(
                &mut ch,
                target,
                &seg,
                RGBColor(235, 235, 235),
                1.5,
                Dash::Dashed,
            )?;
            let f_top = k * n1 / 60.0;
            if f_top <= self.f.hi() && f_top >= self.f.lo() {
                boxed_label_at(
                    &mut ch,
                    (f_top, n1),
                    (0, -4),
                    &order_label(k),
                    SMALL,
                    HPos::Center,
                    VPos::Bottom,
                )?;
            }
        }
        // Colour bar.
        let bar_axis = Axis::new(a_lo, self.a_max, AxisScale::Log);
        let bar_frame = Frame {
            left: 14,
            right: 90,
            bottom: frame.bottom,
            top: frame.top,
            margin: frame.margin,
        };
        let dummy = Axis::new(0.0, 1.0, AxisScale::Linear);
        let mut cb = ChartBuilder::on(&right)
            .margin_left(bar_frame.left)
            .margin_bottom(bar_frame.margin)
            .margin_top(bar_frame.top)
            .margin_right(10)
            .x_label_area_size(bar_frame.bottom)
            .right_y_label_area_size(bar_frame.right)
            .build_cartesian_2d(dummy, bar_axis)
            .map_err(de)?;
        let gb = Geo::of(&cb);
        let carea = cb.plotting_area().strip_coord_spec();
        let cbase = carea.get_base_pixel();
        let steps = 96;
        for k in 0..steps {
            let t0 = k as f64 / steps as f64;
            let t1 = (k + 1) as f64 / steps as f64;
            let y0 = gb.rect.y1 - t0 * (gb.rect.y1 - gb.rect.y0);
            let y1 = gb.rect.y1 - t1 * (gb.rect.y1 - gb.rect.y0);
            carea
                .draw(&Rectangle::new(
                    [
                        (
                            gb.rect.x0 as i32 - cbase.0,
                            y1.round().clamp(-1e6, 1e6) as i32 - cbase.1,
                        ),
                        (
                            gb.rect.x1 as i32 - cbase.0 + 1,
                            y0.round().clamp(-1e6, 1e6) as i32 - cbase.1,
                        ),
                    ],
                    viridis((t0 + t1) / 2.0).filled(),
                ))
                .map_err(de)?;
        }
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(if d.coordinate.is_empty() {
                "amplitude (µm)".to_string()
            } else {
                format!("amplitude of {} (µm)", d.coordinate)
            })
            .label_style(text(TICK))
            .axis_desc_style(text(LABEL))
            .axis_style(INK)
            .y_labels(8)
            .draw()
            .map_err(de)?;
        Ok(())
    }
}

/// `v` to three significant digits, without trailing zeros (`5000`, `0.0123`).
fn trim_sig(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return trim(v);
    }
    let d = (2 - v.log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn trim(v: f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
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
        let body = titled(root, &self.d.title)?;
        if self.map {
            self.draw_map(&body, target)?;
        } else {
            self.draw_stack(&body, target)?;
        }
        root.present().map_err(de)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::save::svg_string;

    /// Points of every `<polyline>` stroked in `color`.
    fn polylines(svg: &str, color: RGBColor) -> Vec<Vec<(f64, f64)>> {
        let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", color.0, color.1, color.2);
        svg.lines()
            .map(str::trim_start)
            .filter(|l| l.starts_with("<polyline") && l.contains(&stroke))
            .filter_map(|l| {
                let start = l.find(" points=\"")? + 9;
                let end = start + l[start..].find('"')?;
                Some(
                    l[start..end]
                        .split_whitespace()
                        .filter_map(|p| {
                            let (x, y) = p.split_once(',')?;
                            Some((x.parse().ok()?, y.parse().ok()?))
                        })
                        .collect(),
                )
            })
            .collect()
    }

    // Eleven spectra 500 rpm apart, each a 1X line of 10 µm (a triangle over three bins on a
    // 0.1 µm floor), except one of 5000 µm at 3500 rpm. Read back from the SVG: the spacing of
    // the baselines (the light horizontal lines, one per speed) gives the pixels of a speed
    // step; every ordinary spectrum's line stands at least 2 steps tall (the scale draws the
    // largest ordinary peak PEAK_SPACINGS = 2.5 steps tall; 2 leaves half a step for the
    // pixel rounding and the 0.1 µm floor). Scaled by the outlier it would be 2.5·10/5000 =
    // 0.005 steps, under a pixel. The outlier is clipped at the same height and marked with
    // its true peak.
    #[test]
    fn an_outlier_does_not_flatten_the_other_spectra() {
        let spectra: Vec<SpeedSpectrum> = (0..11)
            .map(|i| {
                let rpm = 1000.0 + 500.0 * i as f64;
                let peak = if i == 5 { 5000.0 } else { 10.0 };
                let freq_hz: Vec<f64> = (0..=200).map(|k| k as f64).collect();
                let f1 = (rpm / 60.0).round();
                let amplitude_um = freq_hz
                    .iter()
                    .map(|f| 0.1 + (peak * (1.0 - (f - f1).abs())).max(0.0))
                    .collect();
                SpeedSpectrum {
                    speed_rpm: rpm,
                    freq_hz,
                    amplitude_um,
                    outside_validity: false,
                }
            })
            .collect();
        let data = WaterfallData {
            title: "outlier".into(),
            spectra,
            orders: vec![1.0],
            max_freq_hz: None,
            coordinate: "y4".into(),
            map_decades: None,
        };
        let ctx = Ctx {
            figure: "waterfall",
            path: Path::new("<test>"),
        };
        let p = prepare(&data, &ctx, false).unwrap();
        let svg = svg_string(&p, Path::new("<test>")).unwrap();
        let mut bases: Vec<f64> = polylines(&svg, crate::palette::LIGHT)
            .iter()
            .filter(|l| l.len() == 2 && l[0].1 == l[1].1)
            .map(|l| l[0].1)
            .collect();
        bases.sort_by(f64::total_cmp);
        bases.dedup();
        assert_eq!(bases.len(), 11, "one baseline per speed");
        let step = (bases[10] - bases[0]) / 10.0;
        let lines = polylines(&svg, series(0));
        assert_eq!(lines.len(), 11, "one line per spectrum");
        for l in &lines {
            let top = l.iter().map(|q| q.1).fold(f64::INFINITY, f64::min);
            let bottom = l.iter().map(|q| q.1).fold(f64::NEG_INFINITY, f64::max);
            let h = bottom - top;
            assert!(
                h >= 2.0 * step,
                "a spectrum only {h:.1} px tall (step {step:.1} px)"
            );
            assert!(
                h <= PEAK_SPACINGS * step + 1.0,
                "a spectrum {h:.1} px tall, above the scale"
            );
        }
        assert!(svg.contains("clipped: peak 5000 µm"), "outlier not marked");
    }

    #[test]
    fn stack_scale_ignores_outliers_only() {
        // lower median of [1, 2, 3, 100] is 2: 100 > 5·2 is an outlier, 3 is not
        assert_eq!(stack_scale(&[3.0, 100.0, 1.0, 2.0]), Some(3.0));
        // no outlier: the largest peak
        assert_eq!(stack_scale(&[4.0, 9.0, 5.0]), Some(9.0));
        assert_eq!(stack_scale(&[0.0, f64::NAN]), None);
    }

    #[test]
    fn scale_bar_is_a_nice_number_below_six_tenths_of_the_peak() {
        assert_eq!(scale_bar_value(30.0), 10.0);
        assert_eq!(scale_bar_value(100.0), 50.0);
        assert_eq!(scale_bar_value(4.0), 2.0);
    }
}
