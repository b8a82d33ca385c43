//! Bifurcation diagram: a control parameter (x, linear or log) against the Poincaré-section
//! coordinate of the steady response (dots), optionally coloured by a category per point
//! (e.g. the motion class at that parameter, or sweep direction).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::Ctx;
use crate::draw::{dots, legend_column};
use crate::error::Result;
use crate::ink::Target;
use crate::palette::{series, INK};
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{chart, mesh, titled, Frame};

/// A point category: legend text and an optional fixed colour (sRGB bytes; `None` takes the
/// palette colour of the category's index). Use [`crate::MotionClass::rgb`] for motion classes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Category {
    /// Legend text.
    pub label: String,
    /// Colour override.
    pub rgb: Option<[u8; 3]>,
}

/// Input of [`bifurcation`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BifurcationData {
    /// Figure title.
    pub title: String,
    /// x axis description with unit, e.g. `shaft speed (rpm)`.
    pub parameter_label: String,
    /// y axis description with unit, e.g. `y6 at once-per-revolution samples (µm)`.
    pub coordinate_label: String,
    /// Parameter value of each point (one entry per Poincaré point).
    pub parameter: Vec<f64>,
    /// Poincaré coordinate of each point, same length as `parameter`.
    pub coordinate: Vec<f64>,
    /// Scale of the parameter axis.
    pub parameter_scale: AxisScale,
    /// Optional category index per point (same length as `parameter`), into `categories`.
    pub category: Option<Vec<usize>>,
    /// Category legend entries (required when `category` is given).
    pub categories: Vec<Category>,
}

struct Prepared<'a> {
    d: &'a BifurcationData,
    x: Axis,
    y: Axis,
}

/// Dot radius (px): small enough that 10⁵ points stay readable at 1200 px.
const DOT_R: f64 = 1.6;

/// Writes a bifurcation diagram (1200×800 px).
///
/// Errors: no drawable point → `EmptyData`; length mismatch, or a category index without a
/// matching entry in `categories` → `InvalidData`.
pub fn bifurcation(data: &BifurcationData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "bifurcation",
        path: path_stem,
    };
    ctx.same_len("coordinate", data.parameter.len(), data.coordinate.len())?;
    if let Some(cat) = &data.category {
        ctx.same_len("category", data.parameter.len(), cat.len())?;
        if let Some((i, c)) = cat
            .iter()
            .enumerate()
            .find(|(_, c)| **c >= data.categories.len())
        {
            return Err(ctx.invalid(
                format!("category[{i}]"),
                format!(
                    "index {c} but only {} categories are defined",
                    data.categories.len()
                ),
            ));
        }
    }
    let px = Axis::new(1.0, 10.0, data.parameter_scale);
    let py = Axis::new(0.0, 1.0, AxisScale::Linear);
    let pts = crate::data::drawable(&data.parameter, &data.coordinate, &px, &py);
    let x = Axis::fit(pts.iter().map(|p| p.0), data.parameter_scale)
        .ok_or_else(|| ctx.empty("parameter/coordinate"))?;
    let y = Axis::fit(pts.iter().map(|p| p.1), AxisScale::Linear)
        .ok_or_else(|| ctx.empty("parameter/coordinate"))?;
    render(&Prepared { d: data, x, y }, path_stem, format)
}

fn cat_color(c: &Category, i: usize) -> RGBColor {
    match c.rgb {
        Some([r, g, b]) => RGBColor(r, g, b),
        None => series(i),
    }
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
        let with_legend = d.category.is_some() && !d.categories.is_empty();
        let (left, right) = if with_legend {
            let (w, _) = body.dim_in_pixel();
            let (a, b) = body.split_horizontally(w - 230);
            (a, Some(b))
        } else {
            (body.clone(), None)
        };
        let frame = Frame {
            right: if with_legend { 20 } else { 40 },
            ..Frame::default()
        };
        let mut ch = chart(&left, frame, self.x, self.y)?;
        mesh(&mut ch, &d.parameter_label, &d.coordinate_label)?;
        match &d.category {
            Some(cat) => {
                for (k, c) in d.categories.iter().enumerate() {
                    let pts: Vec<(f64, f64)> = d
                        .parameter
                        .iter()
                        .zip(&d.coordinate)
                        .zip(cat)
                        .filter(|((p, q), ci)| **ci == k && self.x.accepts(**p) && q.is_finite())
                        .map(|((p, q), _)| (*p, *q))
                        .collect();
                    dots(&mut ch, target, &pts, cat_color(c, k), DOT_R)?;
                }
            }
            None => {
                let pts = crate::data::drawable(&d.parameter, &d.coordinate, &self.x, &self.y);
                dots(&mut ch, target, &pts, INK, DOT_R)?;
            }
        }
        if let Some(r) = right {
            let entries: Vec<(String, RGBColor)> = d
                .categories
                .iter()
                .enumerate()
                .map(|(k, c)| (c.label.clone(), cat_color(c, k)))
                .collect();
            legend_column(&r, &entries, 12 + frame.top as i32)?;
        }
        root.present().map_err(de)?;
        Ok(())
    }
}
