//! Schematic side view of the rotor: stepped shaft sections, disks, bearings to ground
//! (housing triangle + spring), an optional pedestal mass block with its own support spring
//! (marked "loose" when the support has a looseness fault), casing clearance lines at rub
//! disks, and node numbers on the centre-line.
//!
//! The axial coordinate `z` is drawn to scale (x axis in m). Radial sizes are exaggerated by a
//! stated factor so that thin shafts stay visible: the largest disk radius fills 26 % of the
//! plot height, shafts are at least 3 px thick. Clearances are drawn at least 8 px wide and
//! labelled with their true value.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::Ctx;
use crate::draw::{dash_pieces, stroke_pixels, text_width, Geo};
use crate::error::Result;
use crate::ink::{Rect, Target};
use crate::palette::{series, GUIDE, INK, LIGHT};
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{anchored, chart, text, titled, Frame, LABEL, SMALL, TICK};

/// A shaft section of constant cross-section.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ShaftSection {
    /// Axial start (m).
    pub z_start_m: f64,
    /// Axial end (m), > `z_start_m`.
    pub z_end_m: f64,
    /// Outer diameter (m), > 0.
    pub outer_diameter_m: f64,
    /// Inner (bore) diameter (m), 0 for a solid shaft.
    pub inner_diameter_m: f64,
}

/// A rigid disk.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DiskMark {
    /// Axial position of the disk's mid-plane (m).
    pub z_m: f64,
    /// Outer diameter (m).
    pub outer_diameter_m: f64,
    /// Axial width (m).
    pub width_m: f64,
    /// Label, e.g. `disk 1`.
    pub label: String,
}

/// A pedestal mass between a bearing and the ground.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PedestalMark {
    /// Whether the pedestal support has a looseness fault (drawn with a gap and a "loose" tag).
    pub loose: bool,
    /// Label of the pedestal block, e.g. `m6`.
    pub label: String,
}

/// A bearing (spring to ground, optionally through a pedestal).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BearingMark {
    /// Axial position (m).
    pub z_m: f64,
    /// Label, e.g. `k_b2`.
    pub label: String,
    /// Pedestal mass under this bearing, if any.
    pub pedestal: Option<PedestalMark>,
}

/// A casing (stator) clearance around a disk or shaft station where rub can occur.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RubMark {
    /// Axial position (m); drawn around the disk at this position if there is one.
    pub z_m: f64,
    /// Radial clearance (m), ≥ 0.
    pub clearance_m: f64,
    /// Name, e.g. `casing` (default when empty); the drawing adds the clearance
    /// (`casing, c = 210 µm`), so the name should not state it.
    pub label: String,
}

/// A finite-element node.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NodeMark {
    /// Node number as used in the model.
    pub number: usize,
    /// Axial position (m).
    pub z_m: f64,
}

/// Input of [`rotor_drawing`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RotorDrawingData {
    /// Figure title.
    pub title: String,
    /// Shaft sections (at least one).
    pub shaft: Vec<ShaftSection>,
    /// Disks.
    pub disks: Vec<DiskMark>,
    /// Bearings.
    pub bearings: Vec<BearingMark>,
    /// Rub locations.
    pub rubs: Vec<RubMark>,
    /// Nodes.
    pub nodes: Vec<NodeMark>,
}

struct Prepared<'a> {
    d: &'a RotorDrawingData,
    x: Axis,
    r_max: f64,
}

fn finite(ctx: &Ctx<'_>, field: String, v: f64, positive: bool) -> Result<()> {
    if !v.is_finite() || (positive && v <= 0.0) {
        let want = if positive {
            "a positive finite length"
        } else {
            "a finite value"
        };
        return Err(ctx.invalid(field, format!("{v} is not {want}")));
    }
    Ok(())
}

/// Writes the rotor schematic (1400×700 px).
///
/// Errors: no shaft section → `EmptyData`; non-finite positions, non-positive diameters or
/// widths, `z_end ≤ z_start`, negative bore or clearance → `InvalidData`.
pub fn rotor_drawing(data: &RotorDrawingData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "rotor_drawing",
        path: path_stem,
    };
    if data.shaft.is_empty() {
        return Err(ctx.empty("shaft"));
    }
    let mut r_max = 0.0f64;
    let (mut z0, mut z1) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, s) in data.shaft.iter().enumerate() {
        finite(&ctx, format!("shaft[{i}].z_start_m"), s.z_start_m, false)?;
        finite(&ctx, format!("shaft[{i}].z_end_m"), s.z_end_m, false)?;
        finite(
            &ctx,
            format!("shaft[{i}].outer_diameter_m"),
            s.outer_diameter_m,
            true,
        )?;
        if !(s.inner_diameter_m.is_finite()
            && s.inner_diameter_m >= 0.0
            && s.inner_diameter_m < s.outer_diameter_m)
        {
            return Err(ctx.invalid(
                format!("shaft[{i}].inner_diameter_m"),
                format!("{} must be in [0, outer diameter)", s.inner_diameter_m),
            ));
        }
        if s.z_end_m <= s.z_start_m {
            return Err(ctx.invalid(
                format!("shaft[{i}].z_end_m"),
                format!("{} ≤ z_start_m = {}", s.z_end_m, s.z_start_m),
            ));
        }
        r_max = r_max.max(s.outer_diameter_m / 2.0);
        z0 = z0.min(s.z_start_m);
        z1 = z1.max(s.z_end_m);
    }
    for (i, d) in data.disks.iter().enumerate() {
        finite(&ctx, format!("disks[{i}].z_m"), d.z_m, false)?;
        finite(
            &ctx,
            format!("disks[{i}].outer_diameter_m"),
            d.outer_diameter_m,
            true,
        )?;
        finite(&ctx, format!("disks[{i}].width_m"), d.width_m, true)?;
        r_max = r_max.max(d.outer_diameter_m / 2.0);
        z0 = z0.min(d.z_m - d.width_m / 2.0);
        z1 = z1.max(d.z_m + d.width_m / 2.0);
    }
    for (i, b) in data.bearings.iter().enumerate() {
        finite(&ctx, format!("bearings[{i}].z_m"), b.z_m, false)?;
        z0 = z0.min(b.z_m);
        z1 = z1.max(b.z_m);
    }
    for (i, r) in data.rubs.iter().enumerate() {
        finite(&ctx, format!("rubs[{i}].z_m"), r.z_m, false)?;
        if !(r.clearance_m.is_finite() && r.clearance_m >= 0.0) {
            return Err(ctx.invalid(
                format!("rubs[{i}].clearance_m"),
                format!("{} is not a clearance ≥ 0", r.clearance_m),
            ));
        }
    }
    for (i, n) in data.nodes.iter().enumerate() {
        finite(&ctx, format!("nodes[{i}].z_m"), n.z_m, false)?;
    }
    let x = Axis::padded(z0, z1, AxisScale::Linear, 0.06);
    render(&Prepared { d: data, x, r_max }, path_stem, format)
}

/// Zig-zag spring from `a` (top) to `b` (bottom), vertical, `w` px wide, with straight leads.
fn spring(a: (f64, f64), b: (f64, f64), w: f64) -> Vec<(f64, f64)> {
    let len = b.1 - a.1;
    let lead = len * 0.18;
    let n = 6;
    let mut v = vec![a, (a.0, a.1 + lead)];
    let zig = (len - 2.0 * lead) / n as f64;
    for k in 0..n {
        let s = if k % 2 == 0 { 1.0 } else { -1.0 };
        v.push((a.0 + s * w / 2.0, a.1 + lead + zig * (k as f64 + 0.5)));
    }
    v.push((a.0, b.1 - lead));
    v.push(b);
    v
}

/// The casing label: the rub's name (default `casing`) and its clearance, `casing, c = 210 µm`.
/// The name should not state the clearance itself.
pub(crate) fn rub_label(rub: &RubMark) -> String {
    let lab = if rub.label.is_empty() {
        "casing"
    } else {
        rub.label.as_str()
    };
    format!("{lab}, c = {}", fmt_len(rub.clearance_m))
}

/// A label to place: its text, candidate anchors `(x, y, horizontal anchor)` in canvas pixels
/// (vertically centred), best first, and its colour.
struct Label {
    text: String,
    at: Vec<(f64, f64, HPos)>,
    color: RGBColor,
}

/// Estimated extent of `text` at font size [`SMALL`] anchored at `(x, y)` (vertically centred):
/// the advance width in the embedded font (see `draw::text_width`) by one font size.
fn extent(text: &str, (x, y, h): (f64, f64, HPos)) -> Rect {
    let w = text_width(text, SMALL);
    let x0 = match h {
        HPos::Left => x,
        HPos::Center => x - w / 2.0,
        HPos::Right => x - w,
    };
    Rect {
        x0,
        y0: y - SMALL / 2.0,
        x1: x0 + w,
        y1: y + SMALL / 2.0,
    }
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1
}

/// Picks for each label the first candidate anchor whose extent lies inside `canvas` (2 px in)
/// and clear of the obstacles and of the labels placed before; when none fits, the first
/// candidate shifted horizontally into the canvas.
fn place_labels<'a>(
    labels: &'a [Label],
    obstacles: &[Rect],
    canvas: &Rect,
) -> Vec<(&'a Label, (f64, f64, HPos))> {
    let inner = Rect {
        x0: canvas.x0 + 2.0,
        y0: canvas.y0 + 2.0,
        x1: canvas.x1 - 2.0,
        y1: canvas.y1 - 2.0,
    };
    let mut taken: Vec<Rect> = obstacles.to_vec();
    let mut out = Vec::new();
    for l in labels {
        let Some(&first) = l.at.first() else { continue };
        let fits = |c: &(f64, f64, HPos), taken: &[Rect]| {
            let e = extent(&l.text, *c);
            e.x0 >= inner.x0
                && e.x1 <= inner.x1
                && e.y0 >= inner.y0
                && e.y1 <= inner.y1
                && !taken.iter().any(|t| overlaps(&e, t))
        };
        let chosen = l.at.iter().copied().find(|c| fits(c, &taken)).unwrap_or({
            let e = extent(&l.text, first);
            let dx = if e.x0 < inner.x0 {
                inner.x0 - e.x0
            } else if e.x1 > inner.x1 {
                inner.x1 - e.x1
            } else {
                0.0
            };
            (first.0 + dx, first.1, first.2)
        });
        taken.push(extent(&l.text, chosen));
        out.push((l, chosen));
    }
    out
}

fn fmt_len(m: f64) -> String {
    if m < 1e-3 {
        format!("{:.0} µm", m * 1e6)
    } else {
        format!("{:.2} mm", m * 1e3)
    }
}

impl Figure for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        (1400, 700)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> std::result::Result<(), DrawError> {
        let d = self.d;
        let body = titled(root, &d.title)?;
        let frame = Frame {
            left: 30,
            right: 30,
            ..Frame::default()
        };
        let mut ch = chart(&body, frame, self.x, Axis::new(0.0, 1.0, AxisScale::Linear))?;
        ch.configure_mesh()
            .disable_mesh()
            .disable_y_axis()
            .x_desc("axial position z (m)")
            .label_style(text(TICK))
            .axis_desc_style(text(LABEL))
            .axis_style(INK)
            .x_labels(12)
            .draw()
            .map_err(de)?;
        let geo = Geo::of(&ch);
        let area = ch.plotting_area().strip_coord_spec();
        let base = area.get_base_pixel();
        let rect = geo.rect;
        let h = rect.y1 - rect.y0;
        let yc = rect.y0 + 0.36 * h;
        let y_ground = rect.y0 + 0.93 * h;
        let k = 0.26 * h / self.r_max; // px per m, radial
                                       // Pixel sizes are clamped so extreme inputs cannot produce unbounded geometry.
        let rad = |r_m: f64| (r_m * k).clamp(1.5, 0.45 * h);
        let visible = |x: f64| x.is_finite() && x >= rect.x0 - 40.0 && x <= rect.x1 + 40.0;
        let zpx = |z: f64| geo.px((z, 0.0)).0;
        let axial_k = (zpx(self.x.hi()) - zpx(self.x.lo())) / (self.x.hi() - self.x.lo());
        let rel = |p: (f64, f64)| {
            (
                p.0.round().clamp(-1e6, 1e6) as i32 - base.0,
                p.1.round().clamp(-1e6, 1e6) as i32 - base.1,
            )
        };
        let box_ = |a: (f64, f64), b: (f64, f64)| [rel(a), rel(b)];
        let steel = RGBColor(176, 190, 205);
        let disk_c = RGBColor(120, 140, 165);

        // Centre-line (dash-dot approximated by long dashes).
        let cl = dash_pieces(&[(rect.x0, yc), (rect.x1, yc)], 22.0, 6.0);
        stroke_pixels(&area, target, &rect, &cl, GUIDE, 1.0)?;

        // Shaft sections.
        let shaft_r = |z: f64| -> f64 {
            d.shaft
                .iter()
                .filter(|s| z >= s.z_start_m && z <= s.z_end_m)
                .map(|s| rad(s.outer_diameter_m / 2.0))
                .fold(1.5, f64::max)
        };
        for s in &d.shaft {
            let r = rad(s.outer_diameter_m / 2.0);
            let (xa, xb) = (zpx(s.z_start_m), zpx(s.z_end_m));
            area.draw(&Rectangle::new(
                box_((xa, yc - r), (xb, yc + r)),
                steel.filled(),
            ))
            .map_err(de)?;
            if s.inner_diameter_m > 0.0 {
                let ri = rad(s.inner_diameter_m / 2.0).min(r);
                area.draw(&Rectangle::new(
                    box_((xa, yc - ri), (xb, yc + ri)),
                    RGBColor(225, 230, 236).filled(),
                ))
                .map_err(de)?;
            }
            area.draw(&Rectangle::new(
                box_((xa, yc - r), (xb, yc + r)),
                INK.stroke_width(1),
            ))
            .map_err(de)?;
        }

        // Labels placed at the end, clear of the canvas edge and of each other
        // (see `place_labels`); disks and pedestal blocks are obstacles.
        let mut labels: Vec<Label> = Vec::new();
        let mut obstacles: Vec<Rect> = Vec::new();

        // Disks.
        for disk in &d.disks {
            let r = rad(disk.outer_diameter_m / 2.0);
            let half = (disk.width_m / 2.0 * axial_k).clamp(4.0, rect.x1 - rect.x0);
            let x = zpx(disk.z_m);
            if !visible(x) {
                continue;
            }
            area.draw(&Rectangle::new(
                box_((x - half, yc - r), (x + half, yc + r)),
                disk_c.filled(),
            ))
            .map_err(de)?;
            area.draw(&Rectangle::new(
                box_((x - half, yc - r), (x + half, yc + r)),
                INK.stroke_width(1),
            ))
            .map_err(de)?;
            if !disk.label.is_empty() {
                // Below the disk, and below the casing line when the disk is a rub location.
                let below = d
                    .rubs
                    .iter()
                    .filter(|rb| (rb.z_m - disk.z_m).abs() <= disk.width_m / 2.0 + 1e-12)
                    .map(|rb| (rb.clearance_m * k).clamp(8.0, 0.2 * h) + 12.0)
                    .fold(0.0, f64::max);
                labels.push(Label {
                    text: disk.label.clone(),
                    at: vec![(x, yc + r + below + 8.0 + SMALL / 2.0, HPos::Center)],
                    color: INK,
                });
            }
            obstacles.push(Rect {
                x0: x - half,
                y0: yc - r,
                x1: x + half,
                y1: yc + r,
            });
        }

        // Casing clearance at rub locations.
        let mut label_top: Vec<(f64, f64)> = Vec::new(); // (z px, y px of the highest obstacle)
        for rub in &d.rubs {
            let x = zpx(rub.z_m);
            if !visible(x) {
                continue;
            }
            let disk = d
                .disks
                .iter()
                .find(|dk| (dk.z_m - rub.z_m).abs() <= dk.width_m / 2.0 + 1e-12);
            let (r, half) = match disk {
                Some(dk) => (
                    rad(dk.outer_diameter_m / 2.0),
                    (dk.width_m / 2.0 * axial_k).clamp(4.0, rect.x1 - rect.x0),
                ),
                None => (shaft_r(rub.z_m), 10.0),
            };
            let gap = (rub.clearance_m * k).clamp(8.0, 0.2 * h);
            for sgn in [-1.0, 1.0] {
                let y = yc + sgn * (r + gap);
                let hatch_dir = sgn; // hatching on the stator side (away from the rotor)
                let xa = x - half - 16.0;
                let xb = x + half + 16.0;
                stroke_pixels(&area, target, &rect, &[vec![(xa, y), (xb, y)]], INK, 2.5)?;
                let n_hatch = ((xb - xa) / 8.0).clamp(0.0, 400.0) as usize;
                let hatch: Vec<Vec<(f64, f64)>> = (0..n_hatch)
                    .map(|j| {
                        let hx = xa + 8.0 * j as f64;
                        vec![(hx, y), (hx + 6.0, y + hatch_dir * 8.0)]
                    })
                    .collect();
                stroke_pixels(&area, target, &rect, &hatch, INK, 1.0)?;
            }
            let ly = yc - r - gap - 4.0 - SMALL / 2.0;
            labels.push(Label {
                text: rub_label(rub),
                at: vec![
                    (x + half + 22.0, ly, HPos::Left),
                    (x - half - 22.0, ly, HPos::Right),
                ],
                color: INK,
            });
            label_top.push((x, yc - r - gap - 10.0));
        }

        // Bearings: housing triangle under the shaft, spring to ground or to a pedestal.
        for b in &d.bearings {
            let x = zpx(b.z_m);
            if !visible(x) {
                continue;
            }
            let r = shaft_r(b.z_m);
            let top = yc + r;
            let tri = vec![
                rel((x, top)),
                rel((x - 11.0, top + 16.0)),
                rel((x + 11.0, top + 16.0)),
            ];
            area.draw(&Polygon::new(tri.clone(), WHITE.filled()))
                .map_err(de)?;
            let mut outline = tri;
            if let Some(first) = outline.first().copied() {
                outline.push(first);
            }
            area.draw(&PathElement::new(outline, INK.stroke_width(2)))
                .map_err(de)?;
            let s_top = top + 16.0;
            let ground = |y: f64| -> Vec<Vec<(f64, f64)>> {
                let mut v = vec![vec![(x - 22.0, y), (x + 22.0, y)]];
                for j in 0..7 {
                    let hx = x - 22.0 + 7.0 * f64::from(j);
                    v.push(vec![(hx + 6.0, y), (hx, y + 8.0)]);
                }
                v
            };
            match &b.pedestal {
                None => {
                    let sp = spring((x, s_top), (x, y_ground), 16.0);
                    stroke_pixels(&area, target, &rect, &[sp], INK, 1.8)?;
                    stroke_pixels(&area, target, &rect, &ground(y_ground), INK, 1.6)?;
                }
                Some(p) => {
                    let yb0 = s_top + (y_ground - s_top) * 0.42;
                    let yb1 = yb0 + 26.0;
                    let sp = spring((x, s_top), (x, yb0), 16.0);
                    stroke_pixels(&area, target, &rect, &[sp], INK, 1.8)?;
                    area.draw(&Rectangle::new(
                        box_((x - 26.0, yb0), (x + 26.0, yb1)),
                        LIGHT.filled(),
                    ))
                    .map_err(de)?;
                    area.draw(&Rectangle::new(
                        box_((x - 26.0, yb0), (x + 26.0, yb1)),
                        INK.stroke_width(2),
                    ))
                    .map_err(de)?;
                    obstacles.push(Rect {
                        x0: x - 26.0,
                        y0: yb0,
                        x1: x + 26.0,
                        y1: yb1,
                    });
                    if !p.label.is_empty() {
                        let ym = (yb0 + yb1) / 2.0;
                        labels.push(Label {
                            text: p.label.clone(),
                            // beside the block, else a row lower (beside the support)
                            at: vec![
                                (x - 34.0, ym, HPos::Right),
                                (x - 34.0, ym + 1.6 * SMALL, HPos::Right),
                                (x + 34.0, ym, HPos::Left),
                                (x + 34.0, ym + 1.6 * SMALL, HPos::Left),
                            ],
                            color: INK,
                        });
                    }
                    let color = if p.loose { series(1) } else { INK };
                    let sp2 = spring((x, yb1), (x, y_ground), 16.0);
                    stroke_pixels(&area, target, &rect, &[sp2], color, 1.8)?;
                    stroke_pixels(&area, target, &rect, &ground(y_ground), INK, 1.6)?;
                    if p.loose {
                        // Gap symbol: two short bars with a space, beside the support spring.
                        let ym = (yb1 + y_ground) / 2.0;
                        let gap = vec![
                            vec![(x + 16.0, ym - 4.0), (x + 30.0, ym - 4.0)],
                            vec![(x + 16.0, ym + 4.0), (x + 30.0, ym + 4.0)],
                        ];
                        stroke_pixels(&area, target, &rect, &gap, color, 2.0)?;
                        labels.push(Label {
                            text: "loose".to_string(),
                            at: vec![(x + 36.0, ym, HPos::Left), (x - 20.0, ym, HPos::Right)],
                            color,
                        });
                    }
                }
            }
            if !b.label.is_empty() {
                // Beside the spring above the pedestal block, else beside the spring.
                let ly = match &b.pedestal {
                    Some(_) => s_top + (y_ground - s_top) * 0.21,
                    None => (s_top + y_ground) / 2.0 - 40.0,
                };
                labels.push(Label {
                    text: b.label.clone(),
                    at: vec![(x - 22.0, ly, HPos::Right), (x + 22.0, ly, HPos::Left)],
                    color: INK,
                });
            }
        }

        // Nodes: dots on the centre-line, numbers above the highest obstacle at that station.
        for n in &d.nodes {
            let x = zpx(n.z_m);
            if !visible(x) {
                continue;
            }
            let mut top = yc - shaft_r(n.z_m);
            for dk in &d.disks {
                if (dk.z_m - n.z_m).abs() <= dk.width_m / 2.0 + 1e-12 {
                    top = top.min(yc - rad(dk.outer_diameter_m / 2.0));
                }
            }
            for (lx, ly) in &label_top {
                if (lx - x).abs() < 30.0 {
                    top = top.min(*ly - SMALL * 1.3);
                }
            }
            let dot = vec![vec![(x, yc)]];
            stroke_pixels(&area, target, &rect, &dot, INK, 7.0)?;
            area.draw(&Text::new(
                n.number.to_string(),
                rel((x, top - 6.0)),
                anchored(SMALL, HPos::Center, VPos::Bottom),
            ))
            .map_err(de)?;
        }

        let (cw, chh) = self.size();
        let canvas = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: f64::from(cw),
            y1: f64::from(chh),
        };
        for (l, (x, y, hpos)) in place_labels(&labels, &obstacles, &canvas) {
            area.draw(&Text::new(
                l.text.clone(),
                rel((x, y)),
                anchored(SMALL, hpos, VPos::Center).color(&l.color),
            ))
            .map_err(de)?;
        }

        // Scale note.
        let note = format!("radial dimensions ×{:.0} relative to axial", k / axial_k);
        area.draw(&Text::new(
            note,
            rel((rect.x0 + 6.0, rect.y0 + 6.0)),
            anchored(SMALL, HPos::Left, VPos::Top).color(&GUIDE),
        ))
        .map_err(de)?;
        root.present().map_err(de)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::save::svg_string;

    /// The report's rotor: three bearings (the middle one on a loose pedestal with a long
    /// label), two disks, a casing at disk 2, five nodes.
    fn paper() -> RotorDrawingData {
        let disk = |z: f64, label: &str| DiskMark {
            z_m: z,
            outer_diameter_m: 0.08,
            width_m: 0.015,
            label: label.into(),
        };
        let bearing = |z: f64, label: &str, pedestal: Option<PedestalMark>| BearingMark {
            z_m: z,
            label: label.into(),
            pedestal,
        };
        RotorDrawingData {
            title: "Dual-disk, triple-bearing rotor".into(),
            shaft: vec![ShaftSection {
                z_start_m: 0.0,
                z_end_m: 0.64,
                outer_diameter_m: 0.01,
                inner_diameter_m: 0.0,
            }],
            disks: vec![disk(0.16, "disk 1"), disk(0.48, "disk 2")],
            bearings: vec![
                bearing(0.0, "left bearing", None),
                bearing(
                    0.32,
                    "middle bearing",
                    Some(PedestalMark {
                        loose: true,
                        label: "middle pedestal (pedestal.y, looseness δ = 10 µm)".into(),
                    }),
                ),
                bearing(0.64, "right bearing", None),
            ],
            rubs: vec![RubMark {
                z_m: 0.48,
                clearance_m: 210e-6,
                label: "casing".into(),
            }],
            nodes: (0..5)
                .map(|i| NodeMark {
                    number: i + 1,
                    z_m: 0.16 * i as f64,
                })
                .collect(),
        }
    }

    fn attr(line: &str, name: &str) -> Option<String> {
        let key = format!(" {name}=\"");
        let start = line.find(&key)? + key.len();
        let end = start + line[start..].find('"')?;
        Some(line[start..end].to_string())
    }

    /// `(x, y, anchor, font-size, dy, text)` of every horizontal `<text>` element.
    type Text = (f64, f64, String, f64, String, String);

    fn texts(svg: &str) -> Vec<Text> {
        let mut out = Vec::new();
        let mut lines = svg.lines();
        while let Some(l) = lines.next() {
            let l = l.trim_start();
            if !l.starts_with("<text") || l.contains("rotate(") {
                continue;
            }
            let content = if let Some(i) = l.find('>').filter(|i| !l[i + 1..].is_empty()) {
                l[i + 1..].trim_end_matches("</text>").to_string()
            } else {
                lines.next().unwrap_or("").to_string()
            };
            out.push((
                attr(l, "x").and_then(|v| v.parse().ok()).unwrap(),
                attr(l, "y").and_then(|v| v.parse().ok()).unwrap(),
                attr(l, "text-anchor").unwrap_or_else(|| "start".into()),
                attr(l, "font-size").and_then(|v| v.parse().ok()).unwrap(),
                attr(l, "dy").unwrap_or_default(),
                content.replace("&amp;", "&"),
            ));
        }
        out
    }

    // Every text's estimated extent — its advance width in the embedded font at the plotters
    // size (SVG font-size × 1.24), one plotters size tall (≥ the font's ascent + descent) below,
    // around or above its anchor as the SVG `dy` puts it (0.76em top, 0.5ex centre, −0.5ex
    // bottom) — lies inside the
    // 1400×700 canvas; no text states a clause twice; no two texts overlap and no text crosses a pedestal block (the
    // `<rect>`s in the pedestal fill).
    #[test]
    fn labels_stay_inside_the_canvas_clear_of_the_pedestal_and_unrepeated() {
        let data = paper();
        let x = Axis::padded(0.0, 0.64, AxisScale::Linear, 0.06);
        let svg = svg_string(
            &Prepared {
                d: &data,
                x,
                r_max: 0.04,
            },
            Path::new("<test>"),
        )
        .unwrap();
        let light = format!("#{:02X}{:02X}{:02X}", LIGHT.0, LIGHT.1, LIGHT.2);
        let blocks: Vec<Rect> = svg
            .lines()
            .map(str::trim_start)
            .filter(|l| l.starts_with("<rect") && l.contains(&format!("fill=\"{light}\"")))
            .map(|l| {
                let v = |n| attr(l, n).and_then(|s| s.parse::<f64>().ok()).unwrap();
                Rect {
                    x0: v("x"),
                    y0: v("y"),
                    x1: v("x") + v("width"),
                    y1: v("y") + v("height"),
                }
            })
            .collect();
        assert_eq!(blocks.len(), 1, "one pedestal block");
        let all = texts(&svg);
        for want in ["left bearing", "casing, c = 210 µm", "loose"] {
            assert!(all.iter().any(|t| t.5 == want), "no text {want:?}");
        }
        let mut drawn: Vec<(String, Rect)> = Vec::new();
        for (x, y, anchor, fs, dy, t) in &all {
            let size = fs * 1.24;
            let w = text_width(t, size);
            let x0 = match anchor.as_str() {
                "middle" => x - w / 2.0,
                "end" => x - w,
                _ => *x,
            };
            let y0 = match dy.as_str() {
                "0.76em" => *y,
                "-0.5ex" => y - size,
                _ => y - size / 2.0,
            };
            let e = Rect {
                x0,
                y0,
                x1: x0 + w,
                y1: y0 + size,
            };
            assert!(
                e.x0 >= 0.0 && e.x1 <= 1400.0 && e.y0 >= 0.0 && e.y1 <= 700.0,
                "{t:?} extends past the canvas: {e:?}"
            );
            let clauses: Vec<&str> = t.split(", ").map(str::trim).collect();
            for (i, c) in clauses.iter().enumerate() {
                assert!(!clauses[i + 1..].contains(c), "{t:?} repeats {c:?}");
            }
            for (u, f) in &drawn {
                assert!(!overlaps(&e, f), "{t:?} overlaps {u:?}");
            }
            drawn.push((t.clone(), e));
            for b in &blocks {
                assert!(!overlaps(&e, b), "{t:?} overlaps the pedestal block {b:?}");
            }
        }
    }
}
