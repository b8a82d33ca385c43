//! Small drawing helpers shared by the figures: polylines with gaps, dashed lines, dots,
//! legends, order labels (`1X`, `1/2X`) and a text-width estimate for label collision tests.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use plotters::coord::Shift;

use crate::axis::Axis;
use crate::ink::{clip_polyline, Mask, Rect, Target};
use crate::palette::INK;
use crate::save::{de, DrawError};
use crate::style::{anchored, Chart, SMALL};

/// Line style of a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Dash {
    Solid,
    Dashed,
    Dotted,
}

/// Pixel geometry of a chart's plotting rectangle: maps data points to float canvas pixels.
pub(crate) struct Geo {
    x: Axis,
    y: Axis,
    ox: f64,
    oy: f64,
    sx: f64,
    sy: f64,
    pub rect: Rect,
}

impl Geo {
    pub(crate) fn of<DB: DrawingBackend>(chart: &Chart<'_, DB>) -> Self {
        let spec = chart.as_coord_spec();
        let (x, y) = (*spec.x_spec(), *spec.y_spec());
        let p0 = chart.backend_coord(&(x.lo(), y.lo()));
        let p1 = chart.backend_coord(&(x.hi(), y.hi()));
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        Geo {
            x,
            y,
            ox: f64::from(p0.0),
            oy: f64::from(p0.1),
            sx: f64::from(p1.0 - p0.0),
            sy: f64::from(p1.1 - p0.1),
            rect: Rect {
                x0: f64::from(xr.start),
                y0: f64::from(yr.start),
                x1: f64::from(xr.end - 1),
                y1: f64::from(yr.end - 1),
            },
        }
    }

    /// Canvas pixel (float) of a data point.
    pub(crate) fn px(&self, p: (f64, f64)) -> (f64, f64) {
        (
            self.ox + self.x.fraction(p.0) * self.sx,
            self.oy + self.y.fraction(p.1) * self.sy,
        )
    }

    pub(crate) fn inside(&self, q: (f64, f64)) -> bool {
        q.0 >= self.rect.x0 - 0.5
            && q.0 <= self.rect.x1 + 0.5
            && q.1 >= self.rect.y0 - 0.5
            && q.1 <= self.rect.y1 + 0.5
    }
}

fn rel(q: (f64, f64), base: (i32, i32)) -> (i32, i32) {
    (
        q.0.round().clamp(-1e6, 1e6) as i32 - base.0,
        q.1.round().clamp(-1e6, 1e6) as i32 - base.1,
    )
}

/// Draws pixel-space runs (already clipped) as strokes of `width` px.
pub(crate) fn stroke_pixels<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    target: Target,
    rect: &Rect,
    runs: &[Vec<(f64, f64)>],
    color: RGBColor,
    width: f64,
) -> Result<(), DrawError> {
    match target {
        Target::Svg => {
            let base = area.get_base_pixel();
            let style = color.stroke_width(width.round().clamp(1.0, 100.0) as u32);
            for run in runs.iter().flat_map(|r| clip_polyline(r, rect)) {
                let mut pts: Vec<(i32, i32)> = run.iter().map(|q| rel(*q, base)).collect();
                // Consecutive points on the same pixel add nothing to an SVG polyline.
                pts.dedup();
                area.draw(&PathElement::new(pts, style)).map_err(de)?;
            }
        }
        Target::Raster => {
            let mut m = Mask::new(rect);
            // Clip here too: callers may pass unclipped pixel geometry, and the mask's
            // per-segment loops must stay inside the rectangle.
            let clipped: Vec<Vec<(f64, f64)>> =
                runs.iter().flat_map(|r| clip_polyline(r, rect)).collect();
            for run in &clipped {
                if let [p] = run.as_slice() {
                    m.disc(*p, width / 2.0);
                }
                for w in run.windows(2) {
                    m.segment(w[0], w[1], width / 2.0);
                }
            }
            m.flush(area, color)?;
        }
    }
    Ok(())
}

/// Draws data-space segments as clipped polylines (solid, dashed or dotted), `width` px wide.
pub(crate) fn polylines<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    target: Target,
    segments: &[Vec<(f64, f64)>],
    color: RGBColor,
    width: f64,
    dash: Dash,
) -> Result<(), DrawError> {
    let geo = Geo::of(chart);
    let mut runs = Vec::new();
    for seg in segments {
        let pix: Vec<(f64, f64)> = seg.iter().map(|p| geo.px(*p)).collect();
        for run in clip_polyline(&pix, &geo.rect) {
            match dash {
                Dash::Solid => runs.push(run),
                Dash::Dashed => runs.extend(dash_pieces(&run, 12.0, 7.0)),
                Dash::Dotted => runs.extend(dash_pieces(&run, 2.5, 5.0)),
            }
        }
    }
    let area = chart.plotting_area().strip_coord_spec();
    stroke_pixels(&area, target, &geo.rect, &runs, color, width)
}

/// Splits a pixel polyline into dash pieces of `on` px separated by `off` px gaps.
pub(crate) fn dash_pieces(pix: &[(f64, f64)], on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut drawing = true;
    let mut left = on;
    for w in pix.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        if !(len.is_finite() && len < 1e5) {
            // Degenerate geometry (never produced by clipped plot coordinates): keep solid.
            if cur.is_empty() {
                cur.push(a);
            }
            cur.push(b);
            continue;
        }
        let mut pos = 0.0;
        if drawing && cur.is_empty() {
            cur.push(a);
        }
        while len - pos > left {
            pos += left;
            let p = (a.0 + dx * pos / len, a.1 + dy * pos / len);
            cur.push(p);
            if drawing {
                out.push(std::mem::take(&mut cur));
                left = off;
            } else {
                cur.clear();
                cur.push(p);
                left = on;
            }
            drawing = !drawing;
        }
        left -= len - pos;
        if drawing {
            cur.push(b);
        }
    }
    if cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Filled dots of radius `r` px at data points (those inside the plotting rectangle).
pub(crate) fn dots<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    target: Target,
    points: &[(f64, f64)],
    color: RGBColor,
    r: f64,
) -> Result<(), DrawError> {
    let geo = Geo::of(chart);
    let area = chart.plotting_area().strip_coord_spec();
    let pix = points.iter().map(|p| geo.px(*p)).filter(|q| geo.inside(*q));
    match target {
        Target::Svg => {
            let base = area.get_base_pixel();
            let rr = r.round().max(1.0) as u32;
            // Circles at the same rounded pixel are identical in SVG: emit each once
            // (lossless, and keeps 10⁵-point bifurcation diagrams small).
            let mut at: Vec<(i32, i32)> = pix.map(|q| rel(q, base)).collect();
            at.sort_unstable();
            at.dedup();
            for p in at {
                area.draw(&Circle::new(p, rr, color.filled())).map_err(de)?;
            }
        }
        Target::Raster => {
            let mut m = Mask::new(&geo.rect);
            for q in pix {
                m.disc(q, r);
            }
            m.flush(&area, color)?;
        }
    }
    Ok(())
}

/// A legend entry: text, colour, and whether it is a line (with dash) or a dot.
#[derive(Clone, Debug)]
pub(crate) struct LegendEntry {
    pub label: String,
    pub color: RGBColor,
    pub kind: LegendKind,
}

#[derive(Clone, Copy, Debug)]
pub(crate) enum LegendKind {
    Line(Dash),
    Dot,
    Box,
    /// An open diamond (white inside, outlined in the entry's colour): the
    /// Campbell diagram's critical-speed marker.
    Diamond,
}

/// Where a legend goes inside the plotting rectangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
    /// The corner whose box covers the fewest points of the `avoid` geometry.
    Auto,
}

/// Rendered width of `s` at font size `size`: the advance width in the embedded font (exact
/// for PNG; SVG viewers using another sans-serif differ by a few per cent).
pub(crate) fn text_width(s: &str, size: f64) -> f64 {
    match crate::font::font_ref() {
        Ok(f) => f64::from(crate::glyph::layout(f, size, s).1),
        Err(_) => s.chars().count() as f64 * size * 0.55,
    }
}

/// Draws a boxed legend in a corner of the chart's plotting rectangle.
pub(crate) fn legend<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    target: Target,
    entries: &[LegendEntry],
    corner: Corner,
    width: f64,
    avoid: &[Vec<(f64, f64)>],
) -> Result<(), DrawError> {
    let entries: Vec<&LegendEntry> = entries.iter().filter(|e| !e.label.is_empty()).collect();
    if entries.is_empty() {
        return Ok(());
    }
    let area = chart.plotting_area().strip_coord_spec();
    let (w, h) = area.dim_in_pixel();
    let row = (SMALL * 1.35) as i32;
    let key = 34;
    let pad = 8;
    let text_w = entries
        .iter()
        .map(|e| text_width(&e.label, SMALL))
        .fold(0.0, f64::max) as i32;
    let bw = pad * 3 + key + text_w;
    let bh = pad * 2 + row * entries.len() as i32;
    let place = |c: Corner| match c {
        Corner::UpperLeft => (10, 10),
        Corner::LowerRight => (w as i32 - bw - 10, h as i32 - bh - 10),
        Corner::LowerLeft => (10, h as i32 - bh - 10),
        Corner::UpperRight | Corner::Auto => (w as i32 - bw - 10, 10),
    };
    let corner = if corner == Corner::Auto {
        let geo = Geo::of(chart);
        let base = area.get_base_pixel();
        let samples = sample_pixels(&geo, avoid, base);
        let hits = |c: Corner| {
            let (x0, y0) = place(c);
            samples
                .iter()
                .filter(|(x, y)| {
                    *x >= f64::from(x0 - 4)
                        && *x <= f64::from(x0 + bw + 4)
                        && *y >= f64::from(y0 - 4)
                        && *y <= f64::from(y0 + bh + 4)
                })
                .count()
        };
        [
            Corner::UpperRight,
            Corner::UpperLeft,
            Corner::LowerRight,
            Corner::LowerLeft,
        ]
        .into_iter()
        .min_by_key(|c| hits(*c))
        .unwrap_or(Corner::UpperRight)
    } else {
        corner
    };
    let (x0, y0) = place(corner);
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + bw, y0 + bh)],
        WHITE.mix(0.88).filled(),
    ))
    .map_err(de)?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + bw, y0 + bh)],
        INK.mix(0.5).stroke_width(1),
    ))
    .map_err(de)?;
    for (i, e) in entries.iter().enumerate() {
        let cy = y0 + pad + row * i as i32 + row / 2;
        let kx = x0 + pad;
        match e.kind {
            LegendKind::Line(dash) => {
                let base = area.get_base_pixel();
                let (a, b) = (
                    (f64::from(base.0 + kx), f64::from(base.1 + cy)),
                    (f64::from(base.0 + kx + key), f64::from(base.1 + cy)),
                );
                let pieces = match dash {
                    Dash::Solid => vec![vec![a, b]],
                    Dash::Dashed => dash_pieces(&[a, b], 12.0, 7.0),
                    Dash::Dotted => dash_pieces(&[a, b], 2.5, 5.0),
                };
                let rect = Rect {
                    x0: a.0 - 4.0,
                    y0: a.1 - 4.0,
                    x1: b.0 + 4.0,
                    y1: b.1 + 4.0,
                };
                stroke_pixels(&area, target, &rect, &pieces, e.color, width)?;
            }
            LegendKind::Dot => {
                area.draw(&Circle::new((kx + key / 2, cy), 5, e.color.filled()))
                    .map_err(de)?;
            }
            LegendKind::Diamond => {
                let (x, y) = (kx + key / 2, cy);
                let r = 7;
                area.draw(&Polygon::new(
                    vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y)],
                    WHITE.filled(),
                ))
                .map_err(de)?;
                area.draw(&PathElement::new(
                    vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y), (x, y - r)],
                    e.color.stroke_width(2),
                ))
                .map_err(de)?;
            }
            LegendKind::Box => {
                area.draw(&Rectangle::new(
                    [(kx + 4, cy - 8), (kx + key - 4, cy + 8)],
                    e.color.filled(),
                ))
                .map_err(de)?;
            }
        }
        area.draw(&Text::new(
            e.label.clone(),
            (kx + key + pad, cy),
            anchored(SMALL, HPos::Left, VPos::Center),
        ))
        .map_err(de)?;
    }
    Ok(())
}

/// Pixel samples (relative to `base`) along data-space polylines, every ≈ 4 px, at most
/// 4000 per segment.
fn sample_pixels(geo: &Geo, lines: &[Vec<(f64, f64)>], base: (i32, i32)) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for line in lines {
        let pix: Vec<(f64, f64)> = line
            .iter()
            .map(|p| geo.px(*p))
            .map(|q| (q.0 - f64::from(base.0), q.1 - f64::from(base.1)))
            .collect();
        if let [p] = pix.as_slice() {
            out.push(*p);
        }
        for w in pix.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = (b.0 - a.0).hypot(b.1 - a.1);
            let n = (len / 4.0).clamp(1.0, 4000.0) as usize;
            for k in 0..=n {
                let t = k as f64 / n as f64;
                out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            }
        }
    }
    out
}

/// A legend drawn as a column of colour swatches and labels in its own area (outside the
/// plot), starting `top` px below the area's top edge.
pub(crate) fn legend_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor)],
    top: i32,
) -> Result<(), DrawError> {
    let row = (SMALL * 1.5) as i32;
    for (i, (label, color)) in entries.iter().enumerate() {
        let y = top + row * i as i32;
        area.draw(&Rectangle::new(
            [(4, y), (4 + 26, y + row - 8)],
            color.filled(),
        ))
        .map_err(de)?;
        area.draw(&Rectangle::new(
            [(4, y), (4 + 26, y + row - 8)],
            INK.mix(0.6).stroke_width(1),
        ))
        .map_err(de)?;
        area.draw(&Text::new(
            label.clone(),
            (40, y + (row - 8) / 2),
            anchored(SMALL, HPos::Left, VPos::Center),
        ))
        .map_err(de)?;
    }
    Ok(())
}

/// `k` as an order label: `1X`, `2X`, `1/2X`, `3/2X`, else two decimals (`0.37X`).
pub(crate) fn order_label(k: f64) -> String {
    if (k - k.round()).abs() < 1e-9 {
        return format!("{}X", k.round() as i64);
    }
    for d in 2..=8i64 {
        let n = k * d as f64;
        if (n - n.round()).abs() < 1e-9 {
            return format!("{}/{}X", n.round() as i64, d);
        }
    }
    format!("{k:.2}X")
}

/// Vertical guide lines at `k·f_rot` (dashed grey) with order labels along the top edge of
/// the plot; labels that would overlap the previous one are skipped.
pub(crate) fn order_guides<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    target: Target,
    x: &Axis,
    y: &Axis,
    rotor_freq_hz: f64,
    orders: &[f64],
) -> Result<(), DrawError> {
    let mut ks: Vec<f64> = orders
        .iter()
        .copied()
        .filter(|k| k.is_finite() && *k > 0.0)
        .collect();
    ks.sort_by(f64::total_cmp);
    ks.dedup();
    let mut last_right = f64::NEG_INFINITY;
    for k in ks {
        let f = k * rotor_freq_hz;
        if !x.contains(f) {
            continue;
        }
        // The guide stops below the label band so the label is not crossed out.
        let geo = Geo::of(chart);
        let px_f = geo.px((f, y.lo()));
        let run = dash_pieces(&[px_f, (px_f.0, geo.rect.y0 + SMALL * 1.5)], 12.0, 7.0);
        let area = chart.plotting_area().strip_coord_spec();
        stroke_pixels(&area, target, &geo.rect, &run, crate::palette::GUIDE, 1.2)?;
        let label = order_label(k);
        let px = f64::from(chart.backend_coord(&(f, y.hi())).0);
        let half = text_width(&label, SMALL) / 2.0 + 4.0;
        if px - half > last_right {
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((f, y.hi()))
                        + Text::new(label, (0, 5), anchored(SMALL, HPos::Center, VPos::Top)),
                ))
                .map_err(de)?;
            last_right = px + half;
        }
    }
    Ok(())
}

/// Text at data coordinates (anchor + pixel offset) on a translucent white box, so that it
/// stays legible over curves.
pub(crate) fn boxed_label_at<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    at: (f64, f64),
    offset: (i32, i32),
    s: &str,
    size: f64,
    h: HPos,
    v: VPos,
) -> Result<(), DrawError> {
    let geo = Geo::of(chart);
    let p = geo.px(at);
    let (x, y) = (p.0 + f64::from(offset.0), p.1 + f64::from(offset.1));
    let w = text_width(s, size);
    let hh = size * 0.95;
    let x0 = match h {
        HPos::Left => x,
        HPos::Center => x - w / 2.0,
        HPos::Right => x - w,
    };
    let y0 = match v {
        VPos::Top => y,
        VPos::Center => y - hh / 2.0,
        VPos::Bottom => y - hh,
    };
    let area = chart.plotting_area().strip_coord_spec();
    let base = area.get_base_pixel();
    let r = |a: f64, b: f64| {
        (
            a.round().clamp(-1e6, 1e6) as i32 - base.0,
            b.round().clamp(-1e6, 1e6) as i32 - base.1,
        )
    };
    area.draw(&Rectangle::new(
        [r(x0 - 3.0, y0 - 1.0), r(x0 + w + 3.0, y0 + hh + 1.0)],
        WHITE.mix(0.85).filled(),
    ))
    .map_err(de)?;
    label_at(chart, at, offset, s, size, h, v)
}

/// Text placed at data coordinates with an anchor and a pixel offset.
pub(crate) fn label_at<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    at: (f64, f64),
    offset: (i32, i32),
    s: &str,
    size: f64,
    h: HPos,
    v: VPos,
) -> Result<(), DrawError> {
    chart
        .draw_series(std::iter::once(
            EmptyElement::at(at) + Text::new(s.to_string(), offset, anchored(size, h, v)),
        ))
        .map_err(de)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_labels() {
        assert_eq!(order_label(1.0), "1X");
        assert_eq!(order_label(0.5), "1/2X");
        assert_eq!(order_label(1.0 / 3.0), "1/3X");
        assert_eq!(order_label(1.5), "3/2X");
    }

    // A 100 px straight line with 12 on / 7 off: pieces start at 0, 19, 38, 57, 76, 95
    // (period 19 px), the last one clipped to 5 px; a corner does not reset the pattern.
    #[test]
    fn dash_pieces_have_the_requested_period() {
        let p = dash_pieces(&[(0.0, 0.0), (100.0, 0.0)], 12.0, 7.0);
        let starts: Vec<f64> = p.iter().map(|s| s[0].0).collect();
        assert_eq!(starts, vec![0.0, 19.0, 38.0, 57.0, 76.0, 95.0]);
        assert_eq!(p[0].last(), Some(&(12.0, 0.0)));
        assert_eq!(p[5].last(), Some(&(100.0, 0.0)));
        let q = dash_pieces(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], 12.0, 7.0);
        assert_eq!(q[0], vec![(0.0, 0.0), (10.0, 0.0), (10.0, 2.0)]);
        assert_eq!(q[1][0], (10.0, 9.0));
    }
}
