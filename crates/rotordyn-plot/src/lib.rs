//! # rotordyn-plot — the project's figures, as SVG and PNG
//!
//! Every figure is a function `fn name(data: &NameData, path_stem: &Path, format: Format)
//! -> Result<()>` taking plain `serde` data defined here, so the analysis crates never depend on
//! plotting. Each call writes `path_stem.svg` and/or `path_stem.png` (see [`Format`],
//! [`output_paths`]) atomically: a temporary file in the same directory renamed over the target.
//!
//! ## Usage
//!
//! ```
//! use rotordyn_plot::{xy_lines, output_paths, AxisScale, Format, Series, XyLinesData};
//!
//! let dir = std::env::temp_dir().join(format!("rotordyn-plot-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let x: Vec<f64> = (0..50).map(|i| i as f64 * 0.01).collect();
//! let y: Vec<f64> = x.iter().map(|t| (40.0 * t).sin()).collect();
//! let data = XyLinesData {
//!     title: "Free decay".into(),
//!     x_label: "t (s)".into(),
//!     y_label: "y4 (µm)".into(),
//!     series: vec![Series::new("y4", x, y)],
//!     ..Default::default()
//! };
//! let stem = dir.join("decay");
//! xy_lines(&data, &stem, Format::Both)?;
//! for p in output_paths(&stem, Format::Both) {
//!     assert!(std::fs::metadata(&p).unwrap().len() > 0);
//! }
//! # std::fs::remove_dir_all(&dir).unwrap();
//! # Ok::<(), rotordyn_plot::PlotError>(())
//! ```
//!
//! ## Figures
//!
//! | function | content | size (px) |
//! |---|---|---|
//! | [`four_panel`] | paper Figs. 6–8: waveform, orbit (equal aspect), spectrum with order marks, Poincaré | 1200×900 |
//! | [`campbell`] | modes vs speed, forward solid / backward dashed, kX lines, critical speeds | 1200×850 |
//! | [`bode`] | amplitude (lin/log) and phase vs speed | 1200×900 |
//! | [`waterfall`] | spectra stacked by speed (paper Fig. 10), order lines, scale bar | 1200×900 |
//! | [`waterfall_map`] | colour map of log amplitude over (frequency, speed), colour bar | 1200×900 |
//! | [`bifurcation`] | parameter vs Poincaré coordinate, optional categories | 1200×800 |
//! | [`motion_map`] | parameter grid coloured by [`MotionClass`] | 1200×850 |
//! | [`band_bars`] | wavelet-packet band energy ratios (paper Fig. 11), 2X marker | 1400×800 |
//! | [`rotor_drawing`] | schematic: stepped shaft, disks, bearings, pedestal, casing, nodes | 1400×700 |
//! | [`mode_shapes`] | normalised mode shapes along z, bearings and disks marked | 1200×800 |
//! | [`xy_lines`] | generic curves, lin/log axes | 1200×800 |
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

#![warn(missing_docs)]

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
pub use figures::mode_shapes::{mode_shapes, ModeShapeCurve, ModeShapesData, Station, StationKind};
pub use figures::motion::MotionClass;
pub use figures::motion_map::{motion_map, MotionMapData};
pub use figures::rotor_drawing::{
    rotor_drawing, BearingMark, DiskMark, NodeMark, PedestalMark, RotorDrawingData, RubMark,
    ShaftSection,
};
pub use figures::waterfall::{waterfall, waterfall_map, SpeedSpectrum, WaterfallData};
pub use figures::xy_lines::{xy_lines, LegendPosition, LineKind, Series, XyLinesData};
pub use save::{output_paths, Format};
