//! PNG text: a bitmap backend wrapper that lays out and rasterises text itself.
//!
//! plotters 0.3.7's `ab_glyph` text path places each glyph's coverage box at the pen position
//! without the glyph's left side bearing (so `1X` prints as `1 X`) and ignores kerning when
//! drawing. [`GlyphRaster`] delegates every drawing call to [`BitMapBackend`] except text:
//!
//! * layout: pen advances by `h_advance + kern` at `PxScale(size)` (the scale plotters uses, so
//!   text sizes match the rest of the crate's layout arithmetic);
//! * placement: each glyph is outlined at its pen position on the baseline and its coverage
//!   drawn at the outline's pixel bounds (bearing included);
//! * anchors: `Top` puts the ascent line at the anchor, `Center` centres the cap height on
//!   it, `Bottom` puts the descent line on it; `Left/Center/Right` use the advance width;
//! * rotation: offsets are rotated with plotters' own `FontTransform`, as the default
//!   implementation does, so rotated axis titles land where plotters expects them.

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use plotters::prelude::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// Bitmap backend whose text is drawn by [`draw_text`](DrawingBackend::draw_text) below.
pub(crate) struct GlyphRaster<'a> {
    inner: BitMapBackend<'a>,
    font: &'static FontRef<'static>,
}

impl<'a> GlyphRaster<'a> {
    pub(crate) fn new(inner: BitMapBackend<'a>, font: &'static FontRef<'static>) -> Self {
        GlyphRaster { inner, font }
    }
}

type E = plotters_bitmap::BitMapBackendError;

/// Horizontal layout of `text`: (pen x of each glyph, total advance width), in px.
pub(crate) fn layout(
    font: &FontRef<'static>,
    size: f64,
    text: &str,
) -> (Vec<(ab_glyph::GlyphId, f32)>, f32) {
    let sf = font.as_scaled(PxScale::from(size as f32));
    let mut x = 0.0f32;
    let mut prev = None;
    let mut out = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = sf.glyph_id(c);
        if let Some(p) = prev {
            x += sf.kern(p, id);
        }
        out.push((id, x));
        x += sf.h_advance(id);
        prev = Some(id);
    }
    (out, x)
}

impl DrawingBackend for GlyphRaster<'_> {
    type ErrorType = E;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<E>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<E>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<E>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<E>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<E>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<E>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<E>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<E>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<E>> {
        self.inner.blit_bitmap(pos, (iw, ih), src)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<E>> {
        let (_, w) = layout(self.font, style.size(), text);
        Ok((
            w.ceil().max(0.0) as u32,
            style.size().ceil().max(0.0) as u32,
        ))
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<E>> {
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        let size = style.size();
        let scale = PxScale::from(size as f32);
        let sf = self.font.as_scaled(scale);
        let (glyphs, width) = layout(self.font, size, text);
        let ascent = sf.ascent();
        let descent = sf.descent(); // negative
        let cap = self
            .font
            .outline_glyph(sf.scaled_glyph('H'))
            .map(|g| -g.px_bounds().min.y)
            .unwrap_or(ascent * 0.75);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let baseline = match style.anchor().v_pos {
            VPos::Top => ascent,
            VPos::Center => cap / 2.0,
            VPos::Bottom => descent,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        for (id, x) in glyphs {
            let g = id.with_scale_and_position(scale, point(x + dx, baseline));
            let Some(outline) = self.font.outline_glyph(g) else {
                continue;
            };
            let b = outline.px_bounds();
            let mut pixels: Vec<(i32, i32, f32)> = Vec::new();
            outline.draw(|px, py, c| {
                if c > 0.0 {
                    pixels.push((b.min.x as i32 + px as i32, b.min.y as i32 + py as i32, c));
                }
            });
            for (ox, oy, c) in pixels {
                let (rx, ry) = trans.transform(ox, oy);
                let (x, y) = (pos.0 + rx, pos.1 + ry);
                if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                    self.inner.draw_pixel(
                        (x, y),
                        BackendColor {
                            alpha: color.alpha * f64::from(c.min(1.0)),
                            rgb: color.rgb,
                        },
                    )?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;
    use plotters::style::text_anchor::Pos;

    fn render(text: &str, pos: (i32, i32), size: f64, w: u32, h: u32) -> Vec<u8> {
        let font = crate::font::font_ref().unwrap();
        crate::font::ensure_font().unwrap();
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = GlyphRaster::new(BitMapBackend::with_buffer(&mut buf, (w, h)), font)
                .into_drawing_area();
            let style = TextStyle::from((crate::font::FONT_FAMILY, size).into_font())
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Top));
            root.draw(&Text::new(text.to_string(), pos, style)).unwrap();
            root.present().unwrap();
        }
        buf
    }

    /// Columns/rows holding ink darker than mid-grey.
    fn ink(buf: &[u8], w: u32, h: u32) -> (Vec<u32>, Vec<u32>) {
        let dark = |x: u32, y: u32| buf[((y * w + x) * 3) as usize] < 128;
        let cols = (0..w).filter(|&x| (0..h).any(|y| dark(x, y))).collect();
        let rows = (0..h).filter(|&y| (0..w).any(|x| dark(x, y))).collect();
        (cols, rows)
    }

    // Reference: the font's own metrics through ab_glyph (outline pixel bounds at the pen
    // positions given by advance + kerning). The rendered ink must start at the left bearing
    // of '1', leave the metric gap between '1' and 'X', and put the cap top at
    // ascent − cap height below a Top anchor. Tolerance 1 px (coverage threshold ½ and
    // rounding of the bounds).
    #[test]
    fn glyphs_keep_bearings_kerning_and_baseline() {
        let (w, h, size, pos) = (200u32, 80u32, 40.0, (20, 10));
        let buf = render("1X", pos, size, w, h);
        let (cols, rows) = ink(&buf, w, h);
        let font = crate::font::font_ref().unwrap();
        let scale = PxScale::from(size as f32);
        let sf = font.as_scaled(scale);
        let (g, _) = layout(font, size, "1X");
        let bounds = |i: usize| {
            let (id, x) = g[i];
            font.outline_glyph(id.with_scale_and_position(scale, point(x, sf.ascent())))
                .unwrap()
                .px_bounds()
        };
        let (b1, bx) = (bounds(0), bounds(1));
        let first = *cols.first().unwrap() as f32 - pos.0 as f32;
        assert!(
            (first - b1.min.x).abs() <= 1.0,
            "ink starts at {first}, bearing {}",
            b1.min.x
        );
        // The blank run between the two glyphs.
        let gap_start = cols
            .windows(2)
            .find(|w| w[1] > w[0] + 1)
            .map(|w| w[0] + 1)
            .unwrap();
        let gap_end = cols.iter().copied().find(|&c| c > gap_start).unwrap();
        let gap = (gap_end - gap_start) as f32;
        let want = bx.min.x - b1.max.x;
        assert!(
            (gap - want).abs() <= 1.5,
            "gap {gap} px, font metrics give {want}"
        );
        let top = *rows.first().unwrap() as f32 - pos.1 as f32;
        assert!(
            (top - bx.min.y).abs() <= 1.0,
            "cap top at {top}, metrics {}",
            bx.min.y
        );
    }
}
