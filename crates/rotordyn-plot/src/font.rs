//! The embedded font.
//!
//! plotters' `ab_glyph` text path has no access to system fonts: it rasterises glyphs from font
//! files registered at run time. The crate embeds DejaVu Sans (Bitstream Vera licence, see
//! `assets/LICENSE-DejaVu.txt`) and registers it once, under [`FONT_FAMILY`] and under the
//! generic `sans-serif` name (which plotters uses for any default text style).
//!
//! SVG output does not rasterise: it writes `font-family="DejaVu Sans, sans-serif"`, a CSS
//! font list, so a viewer uses DejaVu Sans when installed and its own sans-serif otherwise.

use std::sync::OnceLock;

use plotters::style::{register_font, FontStyle};

use crate::error::PlotError;

/// Font family name used by every text element (a CSS font list, valid as an SVG attribute).
pub(crate) const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

static PARSED: OnceLock<Option<ab_glyph::FontRef<'static>>> = OnceLock::new();

/// The embedded font parsed for direct rasterisation (see `glyph.rs`).
pub(crate) fn font_ref() -> Result<&'static ab_glyph::FontRef<'static>, PlotError> {
    PARSED
        .get_or_init(|| ab_glyph::FontRef::try_from_slice(DEJAVU_SANS).ok())
        .as_ref()
        .ok_or_else(|| PlotError::Font {
            detail: "DejaVuSans.ttf is not a valid TrueType font".to_string(),
        })
}

/// Registers the embedded font with plotters (idempotent, thread safe).
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    REGISTERED
        .get_or_init(|| {
            for name in [FONT_FAMILY, "sans-serif"] {
                register_font(name, FontStyle::Normal, DEJAVU_SANS)
                    .map_err(|_| "DejaVuSans.ttf is not a valid TrueType font".to_string())?;
            }
            Ok(())
        })
        .clone()
        .map_err(|detail| PlotError::Font { detail })
}
