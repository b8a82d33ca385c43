//! Anti-aliased strokes and dots for the raster backend, and clipped pixel-space geometry.
//!
//! plotters' bitmap backend fills wide lines as one polygon (holes where a dense or
//! self-crossing path overlaps itself, gaps at repeated pixels). For PNG output we instead
//! accumulate a coverage mask over the plotting rectangle: a pixel centred at `(i, j)` gets
//! coverage `clamp(r + ½ − d, 0, 1)` where `d` is its distance to the stroke's centre-line (a
//! segment: a capsule of radius `r`) or to a dot's centre, the union of shapes taking the
//! maximum coverage, and each covered pixel is blended once with alpha = coverage.
//! SVG output keeps real `<polyline>`/`<circle>` elements.
//!
//! Segments are clipped to the plotting rectangle with the Liang–Barsky algorithm.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::save::{de, DrawError};

/// Which backend a figure is being drawn on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Target {
    Svg,
    Raster,
}

/// Pixel rectangle `[x0, x1] × [y0, y1]` (inclusive, absolute canvas pixels).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

/// Clips segment `a–b` to `r`; `None` when it lies outside (Liang–Barsky).
pub(crate) fn clip(a: (f64, f64), b: (f64, f64), r: &Rect) -> Option<((f64, f64), (f64, f64))> {
    if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Clips a polyline to `r`, returning the visible runs.
pub(crate) fn clip_polyline(pts: &[(f64, f64)], r: &Rect) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    if let [p] = pts {
        let p = *p;
        if p.0 >= r.x0 && p.0 <= r.x1 && p.1 >= r.y0 && p.1 <= r.y1 {
            out.push(vec![p]);
        }
        return out;
    }
    for w in pts.windows(2) {
        match clip(w[0], w[1], r) {
            Some((p, q)) => {
                let joined = cur
                    .last()
                    .is_some_and(|l| (l.0 - p.0).abs() < 1e-9 && (l.1 - p.1).abs() < 1e-9);
                if !joined {
                    if cur.len() >= 2 {
                        out.push(std::mem::take(&mut cur));
                    } else {
                        cur.clear();
                    }
                    cur.push(p);
                }
                cur.push(q);
            }
            None => {
                if cur.len() >= 2 {
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur.clear();
                }
            }
        }
    }
    if cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Coverage mask over a pixel rectangle.
pub(crate) struct Mask {
    x0: i32,
    y0: i32,
    w: usize,
    h: usize,
    cov: Vec<f32>,
}

impl Mask {
    /// Mask over `r` (rounded outwards).
    pub(crate) fn new(r: &Rect) -> Self {
        let x0 = r.x0.floor() as i32;
        let y0 = r.y0.floor() as i32;
        let w = ((r.x1.ceil() as i32 - x0).max(0) + 1) as usize;
        let h = ((r.y1.ceil() as i32 - y0).max(0) + 1) as usize;
        Mask {
            x0,
            y0,
            w,
            h,
            cov: vec![0.0; w * h],
        }
    }

    fn put(&mut self, i: i32, j: i32, c: f64) {
        let (di, dj) = (i - self.x0, j - self.y0);
        if di < 0 || dj < 0 || di as usize >= self.w || dj as usize >= self.h {
            return;
        }
        let k = dj as usize * self.w + di as usize;
        if let Some(v) = self.cov.get_mut(k) {
            let c = c as f32;
            if c > *v {
                *v = c;
            }
        }
    }

    /// Adds a capsule of radius `r` around segment `a–b`.
    pub(crate) fn segment(&mut self, a: (f64, f64), b: (f64, f64), r: f64) {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        let ext = r + 1.0;
        let (xa, xb) = (a.0.min(b.0) - ext, a.0.max(b.0) + ext);
        let (ya, yb) = (a.1.min(b.1) - ext, a.1.max(b.1) + ext);
        for j in (ya.floor() as i32)..=(yb.ceil() as i32) {
            for i in (xa.floor() as i32)..=(xb.ceil() as i32) {
                let (px, py) = (f64::from(i) - a.0, f64::from(j) - a.1);
                let t = if len2 > 0.0 {
                    ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = (px - t * dx).hypot(py - t * dy);
                let c = (r + 0.5 - d).clamp(0.0, 1.0);
                if c > 0.0 {
                    self.put(i, j, c);
                }
            }
        }
    }

    /// Adds a disc of radius `r` centred at `c`.
    pub(crate) fn disc(&mut self, c: (f64, f64), r: f64) {
        self.segment(c, c, r);
    }

    /// Blends `color` into `root` (absolute pixel coordinates) with alpha = coverage.
    pub(crate) fn flush<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        color: RGBColor,
    ) -> Result<(), DrawError> {
        let base = root.get_base_pixel();
        for (k, &c) in self.cov.iter().enumerate() {
            if c <= 0.0 {
                continue;
            }
            let i = self.x0 + (k % self.w) as i32;
            let j = self.y0 + (k / self.w) as i32;
            root.draw_pixel((i - base.0, j - base.1), &color.mix(f64::from(c)))
                .map_err(de)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Liang–Barsky on a unit square: a horizontal segment through it is cut at x = 0 and 1; one
    // entirely outside is rejected.
    #[test]
    fn clip_cuts_at_the_rectangle() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 1.0,
            y1: 1.0,
        };
        assert_eq!(
            clip((-1.0, 0.5), (2.0, 0.5), &r),
            Some(((0.0, 0.5), (1.0, 0.5)))
        );
        assert_eq!(clip((-1.0, 2.0), (2.0, 2.0), &r), None);
        let runs = clip_polyline(&[(0.5, 0.5), (0.5, 3.0), (0.6, 3.0), (0.6, 0.5)], &r);
        assert_eq!(runs.len(), 2);
    }

    // Coverage of a horizontal 1-px-radius stroke, c = clamp(r + ½ − d, 0, 1): on the
    // centre-line 1, one pixel away ½, two pixels away 0.
    #[test]
    fn capsule_coverage_follows_distance() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 20.0,
            y1: 20.0,
        };
        let mut m = Mask::new(&r);
        m.segment((2.0, 10.0), (18.0, 10.0), 1.0);
        let at = |i: usize, j: usize| m.cov[j * m.w + i];
        assert_eq!(at(10, 10), 1.0);
        assert_eq!(at(10, 11), 0.5);
        assert_eq!(at(10, 12), 0.0);
    }
}
