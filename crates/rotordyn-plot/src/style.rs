//! Shared text sizes, chart scaffolding and mesh styling.
//!
//! Text sizes are plotters font sizes in pixels of the canvas; the rasterised em of DejaVu Sans
//! is `size/1.16` and the SVG `font-size` is `size/1.24`, so `TICK = 20` gives ≥ 16 px text in
//! both outputs.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::axis::Axis;
use crate::font::FONT_FAMILY;
use crate::palette::INK;
use crate::save::{de, DrawError};

/// Tick labels.
pub(crate) const TICK: f64 = 20.0;
/// Axis descriptions and panel captions.
pub(crate) const LABEL: f64 = 22.0;
/// Figure title.
pub(crate) const TITLE: f64 = 27.0;
/// Legend entries and in-plot annotations.
pub(crate) const SMALL: f64 = 19.0;

/// Text style of the given size in the embedded font, near-black.
pub(crate) fn text<'a>(size: f64) -> TextStyle<'a> {
    TextStyle::from((FONT_FAMILY, size).into_font()).color(&INK)
}

/// Text style with an anchor (horizontal, vertical).
pub(crate) fn anchored<'a>(size: f64, h: HPos, v: VPos) -> TextStyle<'a> {
    text(size).pos(Pos::new(h, v))
}

/// A 2-D chart with our axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Draws `title` centred in a band at the top of `root` and returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, DrawError> {
    banner(root, title, TITLE, 1.9)
}

/// Draws a panel caption centred in a band at the top of `area`; returns the area below.
pub(crate) fn captioned<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
) -> Result<DrawingArea<DB, Shift>, DrawError> {
    banner(area, caption, LABEL, 1.6)
}

fn banner<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    size: f64,
    band_factor: f64,
) -> Result<DrawingArea<DB, Shift>, DrawError> {
    if title.is_empty() {
        return Ok(root.clone());
    }
    let band = (size * band_factor) as u32;
    let (top, rest) = root.split_vertically(band);
    let (w, h) = top.dim_in_pixel();
    top.draw(&Text::new(
        title.to_string(),
        ((w / 2) as i32, (h / 2) as i32),
        anchored(size, HPos::Center, VPos::Center),
    ))
    .map_err(de)?;
    Ok(rest)
}

/// Space reserved around a chart: (left label area, bottom label area, margin).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    pub left: u32,
    pub bottom: u32,
    pub margin: u32,
    pub right: u32,
    pub top: u32,
}

impl Default for Frame {
    fn default() -> Self {
        Frame {
            left: 100,
            bottom: 70,
            margin: 10,
            right: 25,
            top: 12,
        }
    }
}

impl Frame {
    /// Pixel size of the plotting rectangle that a chart built with this frame on `area`
    /// will have.
    pub(crate) fn plot_size<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> (f64, f64) {
        let (w, h) = area.dim_in_pixel();
        let pw = w as f64 - (self.left + self.margin + self.right) as f64;
        let ph = h as f64 - (self.bottom + self.margin + self.top) as f64;
        (pw.max(1.0), ph.max(1.0))
    }
}

/// Builds a chart on `area` with our axes and the frame's spacing.
pub(crate) fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    frame: Frame,
    x: Axis,
    y: Axis,
) -> Result<Chart<'a, DB>, DrawError> {
    ChartBuilder::on(area)
        .margin_left(frame.margin)
        .margin_bottom(frame.margin)
        .margin_right(frame.right)
        .margin_top(frame.top)
        .x_label_area_size(frame.bottom)
        .y_label_area_size(frame.left)
        .build_cartesian_2d(x, y)
        .map_err(de)
}

/// Draws grid, axes, tick labels and axis descriptions.
pub(crate) fn mesh<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    x_desc: &str,
    y_desc: &str,
) -> Result<(), DrawError> {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(text(TICK))
        .axis_desc_style(text(LABEL))
        .axis_style(INK)
        .bold_line_style(INK.mix(0.14))
        .light_line_style(INK.mix(0.05))
        .x_labels(30)
        .y_labels(30)
        .draw()
        .map_err(de)
}
