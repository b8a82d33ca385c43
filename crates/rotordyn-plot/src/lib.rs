//! # rotordyn-plot — the project's figures, as SVG and PNG
//!
//! Every figure is a function `fn name(data: &NameData, path_stem: &Path, format: Format)
//! -> Result<()>` taking plain `serde` data defined here, so the analysis crates never depend on
//! plotting. Each call writes `path_stem.svg` and/or `path_stem.png` (see [`Format`],
//! [`output_paths`]) atomically: a temporary file in the same directory renamed over the target.
//!
//! ## Units
//! Inputs carry their units in field names (`t_s`, `displacement_um`, `speed_rpm`, `freq_hz`):
//! the plots are at the edge of the program, where µm, rpm and Hz are what readers expect.
//! Converting from the SI results of the analyses (m, rad/s) is the caller's job.
//!
//! ## Text
//! DejaVu Sans is embedded and registered with plotters' `ab_glyph` renderer on first use: no
//! system font is needed. SVG text stays text (`font-family="DejaVu Sans, sans-serif"`).
//!
//! ## Bad data
//! Non-finite points are dropped (a NaN breaks a line); a series with nothing drawable, or
//! inconsistent lengths, is a [`PlotError`] naming the figure, the field and the output stem.
//! No input can make a figure function panic.
//!
//! ## Determinism
//! The same data gives byte-identical SVG and PNG files.

mod axis;
mod data;
mod draw;
mod error;
mod figures;
mod font;
mod glyph;
mod ink;
pub mod palette;
mod save;
mod style;

pub use axis::AxisScale;
pub use error::{PlotError, Result};
pub use figures::band_bars::{band_bars, BandBarsData, BandGroup};
pub use figures::bifurcation::{bifurcation, BifurcationData, Category};
pub use figures::bode::{bode, BodeCurve, BodeData};
pub use figures::campbell::{campbell, CampbellData, CampbellMode, CriticalSpeed, Whirl};
pub use figures::four_panel::{
    four_panel, FourPanelData, Orbit, Poincare, PoincareOrdinate, Spectrum, SpectrumStyle,
    TimeWaveform,
};
pub use figures::motion::MotionClass;
pub use figures::motion_map::{motion_map, MotionMapData};
pub use figures::rotor_drawing::{
    rotor_drawing, BearingMark, DiskMark, NodeMark, PedestalMark, RotorDrawingData, RubMark,
    ShaftSection,
};
pub use figures::waterfall::{waterfall, waterfall_map, SpeedSpectrum, WaterfallData};
pub use figures::xy_lines::{xy_lines, LegendPosition, LineKind, Series, XyLinesData};
pub use save::{output_paths, Format};
