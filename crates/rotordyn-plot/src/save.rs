//! The save layer: one drawing routine, two backends, atomic files.
//!
//! A figure implements [`Figure`] (its pixel size and a drawing routine generic over the
//! plotters backend). [`render`] draws it with the SVG backend into a string and/or with the
//! bitmap backend into a PNG, each written first to a temporary file in the destination
//! directory and then renamed over `stem.svg` / `stem.png` (a rename within one directory is
//! atomic on POSIX file systems: readers see the old file or the new one, never half of one).

use std::ffi::OsString;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{PlotError, Result};
use crate::font::{ensure_font, font_ref};
use crate::glyph::GlyphRaster;
use crate::ink::Target;

/// Which files a figure function writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Format {
    /// `stem.svg` only (vector; text stays text).
    Svg,
    /// `stem.png` only (raster, text rasterised with the embedded font).
    Png,
    /// Both `stem.svg` and `stem.png`.
    #[default]
    Both,
}

impl Format {
    fn svg(self) -> bool {
        matches!(self, Format::Svg | Format::Both)
    }

    fn png(self) -> bool {
        matches!(self, Format::Png | Format::Both)
    }
}

/// The files a figure function writes for `path_stem` and `format`, in the order written
/// (SVG first). The extension is appended, so a stem `out/k_r=5e6` gives `out/k_r=5e6.svg`.
pub fn output_paths(path_stem: &Path, format: Format) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if format.svg() {
        out.push(with_suffix(path_stem, ".svg"));
    }
    if format.png() {
        out.push(with_suffix(path_stem, ".png"));
    }
    out
}

fn with_suffix(stem: &Path, suffix: &str) -> PathBuf {
    let mut s: OsString = stem.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
}

/// Error text produced while drawing; the save layer attaches the file path.
pub(crate) type DrawError = String;

/// Converts any plotters error into [`DrawError`].
pub(crate) fn de<E: std::fmt::Display>(e: E) -> DrawError {
    e.to_string()
}

/// A figure that can be drawn on any plotters backend.
pub(crate) trait Figure {
    /// Canvas size in pixels (width, height); the SVG uses the same user units.
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root` (already filled white).
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> std::result::Result<(), DrawError>;
}

static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Temporary sibling of `target` (same directory, hidden, unique per process and call),
/// ending in `ext` so the bitmap encoder picks the right format.
fn temp_path(target: &Path, ext: &str) -> PathBuf {
    let n = TMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "figure".to_string());
    let tmp = format!(".{name}.{}.{n}.tmp.{ext}", std::process::id());
    match target.parent() {
        Some(dir) => dir.join(tmp),
        None => PathBuf::from(tmp),
    }
}

/// Draws `fig` into an SVG string (used by [`render`] and by tests).
pub(crate) fn svg_string<F: Figure>(fig: &F, path: &Path) -> Result<String> {
    ensure_font()?;
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, fig.size()).into_drawing_area();
        draw_on(fig, &root, Target::Svg, path)?;
        root.present().map_err(|e| PlotError::Render {
            path: path.to_path_buf(),
            detail: e.to_string(),
        })?;
    }
    Ok(buf)
}

/// Draws `fig` into an RGB8 buffer of `width·height·3` bytes (used by tests).
#[cfg(test)]
pub(crate) fn rgb_buffer<F: Figure>(fig: &F) -> Result<Vec<u8>> {
    ensure_font()?;
    let (w, h) = fig.size();
    let mut buf = vec![0u8; (w as usize) * (h as usize) * 3];
    {
        let font = font_ref()?;
        let root = GlyphRaster::new(BitMapBackend::with_buffer(&mut buf, (w, h)), font)
            .into_drawing_area();
        draw_on(fig, &root, Target::Raster, Path::new("<buffer>"))?;
        root.present().map_err(|e| PlotError::Render {
            path: PathBuf::from("<buffer>"),
            detail: e.to_string(),
        })?;
    }
    Ok(buf)
}

fn draw_on<F: Figure, DB: DrawingBackend>(
    fig: &F,
    root: &DrawingArea<DB, Shift>,
    target: Target,
    path: &Path,
) -> Result<()> {
    let err = |detail: String| PlotError::Render {
        path: path.to_path_buf(),
        detail,
    };
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    fig.draw(root, target).map_err(err)
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> PlotError + '_ {
    move |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Renders `fig` to the files selected by `format` (see [`output_paths`]).
pub(crate) fn render<F: Figure>(fig: &F, path_stem: &Path, format: Format) -> Result<()> {
    ensure_font()?;
    if format.svg() {
        let target = with_suffix(path_stem, ".svg");
        let svg = svg_string(fig, &target)?;
        let tmp = temp_path(&target, "svg");
        let written = (|| {
            let mut f = fs::File::create(&tmp).map_err(io_err(&tmp))?;
            f.write_all(svg.as_bytes()).map_err(io_err(&tmp))?;
            f.sync_all().map_err(io_err(&tmp))?;
            fs::rename(&tmp, &target).map_err(io_err(&target))
        })();
        if written.is_err() {
            let _ = fs::remove_file(&tmp);
        }
        written?;
    }
    if format.png() {
        let target = with_suffix(path_stem, ".png");
        let tmp = temp_path(&target, "png");
        let drawn = (|| {
            let font = font_ref()?;
            let root =
                GlyphRaster::new(BitMapBackend::new(&tmp, fig.size()), font).into_drawing_area();
            draw_on(fig, &root, Target::Raster, &target)?;
            root.present().map_err(|e| PlotError::Render {
                path: target.clone(),
                detail: e.to_string(),
            })?;
            drop(root);
            fs::rename(&tmp, &target).map_err(io_err(&target))
        })();
        if drawn.is_err() {
            let _ = fs::remove_file(&tmp);
        }
        drawn?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::style::titled;

    struct TitleOnly;

    impl Figure for TitleOnly {
        fn size(&self) -> (u32, u32) {
            (400, 120)
        }
        fn draw<DB: DrawingBackend>(
            &self,
            root: &DrawingArea<DB, Shift>,
            _target: Target,
        ) -> std::result::Result<(), DrawError> {
            titled(root, "Rotor µm Hz").map(|_| ())
        }
    }

    // The embedded font really rasterises: the title band (top 51 px) holds dark pixels,
    // with ink spread over a width comparable to the estimated text width (11 glyphs at
    // size 27 ≈ 140 px), and the rest of the canvas stays white.
    #[test]
    fn text_is_rasterised_with_the_embedded_font() {
        let buf = rgb_buffer(&TitleOnly).unwrap();
        let (w, h) = (400usize, 120usize);
        let dark = |x: usize, y: usize| buf[(y * w + x) * 3] < 128;
        let band = (crate::style::TITLE * 1.9) as usize;
        let cols: Vec<usize> = (0..w).filter(|&x| (0..band).any(|y| dark(x, y))).collect();
        assert!(cols.len() > 60, "only {} inked columns", cols.len());
        let span = cols.last().unwrap() - cols.first().unwrap();
        assert!((100..260).contains(&span), "ink spans {span} px");
        assert!((band + 2..h).all(|y| (0..w).all(|x| !dark(x, y))));
    }

    #[test]
    fn output_paths_append_the_extension() {
        let p = output_paths(Path::new("out/k_r=5e6.case"), Format::Both);
        assert_eq!(
            p,
            vec![
                PathBuf::from("out/k_r=5e6.case.svg"),
                PathBuf::from("out/k_r=5e6.case.png")
            ]
        );
        assert_eq!(
            output_paths(Path::new("a"), Format::Png),
            vec![PathBuf::from("a.png")]
        );
    }
}
