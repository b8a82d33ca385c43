//! The paper's four-panel case figure (Figs. 6–8): (a) time waveform, (b) orbit,
//! (c) amplitude spectrum, (d) Poincaré section, with a title naming the case and the verdict.
//!
//! The orbit uses equal scales on both axes (one µm is the same number of pixels horizontally
//! and vertically), so an elliptical orbit is shown with its true eccentricity.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::axis::{Axis, AxisScale};
use crate::data::{any_finite_pair, drawable, segments, Ctx};
use crate::draw::{dots, order_guides, polylines, Dash};
use crate::error::Result;
use crate::ink::Target;
use crate::palette::series;
use crate::save::{de, render, DrawError, Figure, Format};
use crate::style::{captioned, chart, mesh, titled, Frame};

/// Time waveform of one displacement coordinate.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeWaveform {
    /// Time samples (s).
    pub t_s: Vec<f64>,
    /// Displacement at each sample (µm), same length as `t_s`.
    pub displacement_um: Vec<f64>,
    /// Name of the coordinate, e.g. `y4` (the axis reads `y4 (µm)`).
    pub coordinate: String,
}

/// Orbit (whirl path) of one station, or of a pair of coordinates such as `(x3, y6)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Orbit {
    /// Horizontal displacement (µm).
    pub x_um: Vec<f64>,
    /// Vertical displacement (µm), same length as `x_um`.
    pub y_um: Vec<f64>,
    /// Name of the horizontal coordinate, e.g. `x4`.
    pub x_name: String,
    /// Name of the vertical coordinate, e.g. `y4`.
    pub y_name: String,
}

/// How spectrum lines are drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpectrumStyle {
    /// A polyline through the bins (best for dense FFT spectra).
    #[default]
    Line,
    /// A vertical stem from the axis floor to each bin (best for a few discrete lines).
    Stem,
}

/// One-sided amplitude spectrum.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Bin frequencies (Hz), increasing.
    pub freq_hz: Vec<f64>,
    /// Amplitude of each bin (µm, zero-to-peak as produced by the signals crate).
    pub amplitude_um: Vec<f64>,
    /// Name of the coordinate, e.g. `y4` (the axis reads `amplitude of y4 (µm)`).
    pub coordinate: String,
    /// Line or stem drawing.
    pub style: SpectrumStyle,
    /// Linear or log amplitude axis (log drops zero bins).
    pub amplitude_scale: AxisScale,
    /// Shaft rotation frequency (Hz); when given, `orders` are marked as `kX` guides.
    pub rotor_freq_hz: Option<f64>,
    /// Orders to mark (multiples of the rotation frequency), e.g. `[0.5, 1, 2, 3]`.
    pub orders: Vec<f64>,
    /// Upper frequency limit of the panel (Hz); `None` shows all bins.
    pub max_freq_hz: Option<f64>,
}

/// What the Poincaré section's vertical axis holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PoincareOrdinate {
    /// A second displacement (µm), e.g. `(x4, y4)` sampled once per revolution.
    #[default]
    DisplacementUm,
    /// A velocity (mm/s), e.g. `(y6, ẏ6)` for the one-DOF pedestal node.
    VelocityMmPerS,
}

/// Poincaré section: the state sampled once per revolution.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Poincare {
    /// Horizontal coordinate (µm).
    pub x_um: Vec<f64>,
    /// Vertical coordinate (µm or mm/s, see `ordinate`), same length as `x_um`.
    pub y: Vec<f64>,
    /// Name of the horizontal coordinate, e.g. `y6`.
    pub x_name: String,
    /// Name of the vertical coordinate, e.g. `dy6/dt`.
    pub y_name: String,
    /// Unit of `y`.
    pub ordinate: PoincareOrdinate,
}

/// Input of [`four_panel`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FourPanelData {
    /// Case description, e.g. `k_r = 5×10⁶ N/m, node 4`.
    pub case_label: String,
    /// Motion verdict, e.g. `period-2` (appended to the title after an em dash).
    pub verdict: String,
    /// Panel (a).
    pub time: TimeWaveform,
    /// Panel (b).
    pub orbit: Orbit,
    /// Panel (c).
    pub spectrum: Spectrum,
    /// Panel (d).
    pub poincare: Poincare,
}

/// Smallest span of a Poincaré axis, relative to the axis magnitude: a cluster narrower than
/// 2 % of its magnitude is drawn as one dot on a readable axis instead of being magnified
/// into apparent scatter.
const POINCARE_MIN_REL_SPAN: f64 = 0.02;
/// Smallest absolute span of a Poincaré axis (µm or mm/s): 0.02 is far below any physical
/// vibration amplitude, and keeps a coordinate that is ≈ 0 at every sample from being
/// magnified to round-off (10⁻¹³) scale.
const POINCARE_MIN_ABS_SPAN: f64 = 0.02;

struct Prepared<'a> {
    d: &'a FourPanelData,
    t: (Axis, Axis),
    orbit: (Axis, Axis),
    spec: (Axis, Axis),
    poin: (Axis, Axis),
}

/// Writes the 2×2 case figure (1200×900 px) to `path_stem.svg` / `.png`.
///
/// Errors: [`crate::PlotError::EmptyData`] when a panel has no finite point (on the log
/// amplitude axis: no positive bin), [`crate::PlotError::InvalidData`] on mismatched lengths or a
/// non-positive `rotor_freq_hz`, I/O and render errors with the file path.
pub fn four_panel(data: &FourPanelData, path_stem: &Path, format: Format) -> Result<()> {
    let ctx = Ctx {
        figure: "four_panel",
        path: path_stem,
    };
    let d = data;
    ctx.same_len(
        "time.displacement_um",
        d.time.t_s.len(),
        d.time.displacement_um.len(),
    )?;
    ctx.same_len("orbit.y_um", d.orbit.x_um.len(), d.orbit.y_um.len())?;
    ctx.same_len(
        "spectrum.amplitude_um",
        d.spectrum.freq_hz.len(),
        d.spectrum.amplitude_um.len(),
    )?;
    ctx.same_len("poincare.y", d.poincare.x_um.len(), d.poincare.y.len())?;
    if !any_finite_pair(&d.time.t_s, &d.time.displacement_um) {
        return Err(ctx.empty("time.displacement_um"));
    }
    if !any_finite_pair(&d.orbit.x_um, &d.orbit.y_um) {
        return Err(ctx.empty("orbit"));
    }
    if !any_finite_pair(&d.poincare.x_um, &d.poincare.y) {
        return Err(ctx.empty("poincare"));
    }
    if let Some(f) = d.spectrum.rotor_freq_hz {
        if !(f.is_finite() && f > 0.0) {
            return Err(ctx.invalid(
                "spectrum.rotor_freq_hz",
                format!("{f} is not a positive finite frequency"),
            ));
        }
    }
    let fmax = match d.spectrum.max_freq_hz {
        Some(f) if f.is_finite() && f > 0.0 => f,
        Some(f) => {
            return Err(ctx.invalid(
                "spectrum.max_freq_hz",
                format!("{f} is not a positive finite frequency"),
            ));
        }
        None => f64::INFINITY,
    };

    let t = pair_axes(&d.time.t_s, &d.time.displacement_um, 0.0, 0.08);
    let orbit = pair_axes(&d.orbit.x_um, &d.orbit.y_um, 0.0, 0.0);
    let poin = (
        Axis::fit(
            d.poincare.x_um.iter().copied().filter(|v| v.is_finite()),
            AxisScale::Linear,
        ),
        Axis::fit(d.poincare.y.iter().copied(), AxisScale::Linear),
    );
    let poin = match poin {
        (Some(a), Some(b)) => (
            min_span(a, POINCARE_MIN_REL_SPAN, POINCARE_MIN_ABS_SPAN),
            min_span(b, POINCARE_MIN_REL_SPAN, POINCARE_MIN_ABS_SPAN),
        ),
        _ => return Err(ctx.empty("poincare")),
    };

    let sscale = d.spectrum.amplitude_scale;
    let bins: Vec<(f64, f64)> = d
        .spectrum
        .freq_hz
        .iter()
        .zip(&d.spectrum.amplitude_um)
        .filter(|(f, a)| {
            f.is_finite()
                && **f >= 0.0
                && **f <= fmax
                && a.is_finite()
                && (sscale == AxisScale::Linear || **a > 0.0)
        })
        .map(|(f, a)| (*f, *a))
        .collect();
    if bins.is_empty() {
        return Err(ctx.empty("spectrum.amplitude_um"));
    }
    let f_hi = if fmax.is_finite() {
        fmax
    } else {
        bins.iter().map(|b| b.0).fold(0.0, f64::max)
    };
    let sx = Axis::new(0.0, f_hi.max(1e-9), AxisScale::Linear);
    let a_max = bins.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
    let headroom = if d.spectrum.rotor_freq_hz.is_some() {
        1.18
    } else {
        1.06
    };
    let sy = match sscale {
        AxisScale::Linear => Axis::new(
            0.0,
            if a_max > 0.0 { a_max * headroom } else { 1.0 },
            sscale,
        ),
        AxisScale::Log => {
            let a_min = bins.iter().map(|b| b.1).fold(f64::INFINITY, f64::min);
            // Floor: at most 8 decades below the peak, so numerical-noise bins do not squash
            // the physical lines.
            let lo = a_min.max(a_max * 1e-8);
            {
                // Headroom as a fraction of the decades shown (the linear 18 % would be
                // invisible on an 8-decade axis and the order labels would sit on the peaks).
                let decades = (a_max / (lo / 2.0)).log10().max(1.0);
                let head = if d.spectrum.rotor_freq_hz.is_some() {
                    0.16
                } else {
                    0.05
                };
                Axis::new(lo / 2.0, a_max * 10f64.powf(head * decades), sscale)
            }
        }
    };

    let prepared = Prepared {
        d,
        t,
        orbit,
        spec: (sx, sy),
        poin,
    };
    render(&prepared, path_stem, format)
}

/// Widens a linear axis to at least `max(rel · max(|lo|, |hi|), abs)` (centred).
fn min_span(a: Axis, rel: f64, abs: f64) -> Axis {
    let mag = a.lo().abs().max(a.hi().abs());
    let need = (rel * mag).max(abs);
    if a.hi() - a.lo() >= need {
        a
    } else {
        let c = 0.5 * (a.lo() + a.hi());
        Axis::new(c - need / 2.0, c + need / 2.0, AxisScale::Linear)
    }
}

fn pair_axes(x: &[f64], y: &[f64], xpad: f64, ypad: f64) -> (Axis, Axis) {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    let xr =
        crate::axis::finite_range(pts.iter().map(|p| p.0), AxisScale::Linear).unwrap_or((0.0, 1.0));
    let yr =
        crate::axis::finite_range(pts.iter().map(|p| p.1), AxisScale::Linear).unwrap_or((0.0, 1.0));
    (
        Axis::padded(xr.0, xr.1, AxisScale::Linear, xpad),
        Axis::padded(yr.0, yr.1, AxisScale::Linear, ypad),
    )
}

/// Equal-aspect axes: the same data units per pixel on x and y, centred on the data.
pub(crate) fn equal_aspect(x: &Axis, y: &Axis, plot_w: f64, plot_h: f64, pad: f64) -> (Axis, Axis) {
    let u = ((x.hi() - x.lo()) / plot_w).max((y.hi() - y.lo()) / plot_h) * (1.0 + 2.0 * pad);
    let cx = 0.5 * (x.lo() + x.hi());
    let cy = 0.5 * (y.lo() + y.hi());
    (
        Axis::new(
            cx - u * plot_w / 2.0,
            cx + u * plot_w / 2.0,
            AxisScale::Linear,
        ),
        Axis::new(
            cy - u * plot_h / 2.0,
            cy + u * plot_h / 2.0,
            AxisScale::Linear,
        ),
    )
}

fn unit_name(name: &str, unit: &str) -> String {
    if name.is_empty() {
        format!("({unit})")
    } else {
        format!("{name} ({unit})")
    }
}

impl Figure for Prepared<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 900)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> std::result::Result<(), DrawError> {
        let d = self.d;
        let title = if d.verdict.is_empty() {
            d.case_label.clone()
        } else if d.case_label.is_empty() {
            d.verdict.clone()
        } else {
            format!("{} — {}", d.case_label, d.verdict)
        };
        let body = titled(root, &title)?;
        let panels = body.split_evenly((2, 2));
        let frame = Frame::default();
        let blue = series(0);

        if let [pa, pb, pc, pd] = panels.as_slice() {
            // (a) time waveform
            let a = captioned(pa, "(a) time waveform")?;
            let mut ch = chart(&a, frame, self.t.0, self.t.1)?;
            mesh(&mut ch, "t (s)", &unit_name(&d.time.coordinate, "µm"))?;
            let segs = segments(&d.time.t_s, &d.time.displacement_um, &self.t.0, &self.t.1);
            polylines(&mut ch, target, &segs, blue, 2.0, Dash::Solid)?;

            // (b) orbit, equal aspect
            let b = captioned(pb, "(b) orbit")?;
            let (pw, ph) = frame.plot_size(&b);
            let (ox, oy) = equal_aspect(&self.orbit.0, &self.orbit.1, pw, ph, 0.05);
            let mut ch = chart(&b, frame, ox, oy)?;
            mesh(
                &mut ch,
                &unit_name(&d.orbit.x_name, "µm"),
                &unit_name(&d.orbit.y_name, "µm"),
            )?;
            let segs = segments(&d.orbit.x_um, &d.orbit.y_um, &ox, &oy);
            polylines(&mut ch, target, &segs, blue, 2.0, Dash::Solid)?;

            // (c) spectrum
            let c = captioned(pc, "(c) amplitude spectrum")?;
            let (sx, sy) = self.spec;
            let mut ch = chart(&c, frame, sx, sy)?;
            let ylab = if d.spectrum.coordinate.is_empty() {
                "amplitude (µm)".to_string()
            } else {
                format!("amplitude of {} (µm)", d.spectrum.coordinate)
            };
            mesh(&mut ch, "frequency (Hz)", &ylab)?;
            if let Some(fr) = d.spectrum.rotor_freq_hz {
                order_guides(&mut ch, target, &sx, &sy, fr, &d.spectrum.orders)?;
            }
            let floor = sy.lo();
            match d.spectrum.style {
                SpectrumStyle::Line => {
                    let segs: Vec<Vec<(f64, f64)>> =
                        segments(&d.spectrum.freq_hz, &d.spectrum.amplitude_um, &sx, &sy)
                            .into_iter()
                            .map(|s| s.into_iter().filter(|p| p.0 <= sx.hi()).collect::<Vec<_>>())
                            .filter(|s| !s.is_empty())
                            .collect();
                    polylines(&mut ch, target, &segs, blue, 2.0, Dash::Solid)?;
                }
                SpectrumStyle::Stem => {
                    let pts = drawable(&d.spectrum.freq_hz, &d.spectrum.amplitude_um, &sx, &sy);
                    let stems: Vec<Vec<(f64, f64)>> = pts
                        .iter()
                        .filter(|p| p.0 <= sx.hi())
                        .map(|p| vec![(p.0, floor), (p.0, p.1.max(floor))])
                        .collect();
                    polylines(&mut ch, target, &stems, blue, 2.0, Dash::Solid)?;
                }
            }

            // (d) Poincaré section
            let dd = captioned(pd, "(d) Poincaré section")?;
            let (px, py) = self.poin;
            let mut ch = chart(&dd, frame, px, py)?;
            let yunit = match d.poincare.ordinate {
                PoincareOrdinate::DisplacementUm => "µm",
                PoincareOrdinate::VelocityMmPerS => "mm/s",
            };
            mesh(
                &mut ch,
                &unit_name(&d.poincare.x_name, "µm"),
                &unit_name(&d.poincare.y_name, yunit),
            )?;
            let pts = drawable(&d.poincare.x_um, &d.poincare.y, &px, &py);
            dots(&mut ch, target, &pts, series(1), 4.0)?;
        }
        root.present().map_err(de)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Equal aspect: the same data units per pixel on both axes, and the data range inside.
    #[test]
    fn equal_aspect_has_equal_units_per_pixel() {
        let x = Axis::new(-30.0, 30.0, AxisScale::Linear);
        let y = Axis::new(-10.0, 50.0, AxisScale::Linear);
        let (ax, ay) = equal_aspect(&x, &y, 465.0, 297.0, 0.05);
        let ux = (ax.hi() - ax.lo()) / 465.0;
        let uy = (ay.hi() - ay.lo()) / 297.0;
        assert!((ux / uy - 1.0).abs() < 1e-12, "{ux} vs {uy}");
        assert!(ax.lo() <= -30.0 && ax.hi() >= 30.0 && ay.lo() <= -10.0 && ay.hi() >= 50.0);
    }

    // A Poincaré cluster of spread 1e-9 around 35 µm is shown on an axis of at least 2 % of
    // 35 µm; a coordinate that is ≈ 0 everywhere gets the 0.02 absolute floor.
    #[test]
    fn poincare_axes_have_a_minimum_span() {
        let a = min_span(Axis::new(35.0, 35.0 + 1e-9, AxisScale::Linear), 0.02, 0.02);
        assert!(a.hi() - a.lo() >= 0.7 - 1e-12);
        let b = min_span(Axis::new(-1e-13, 1e-13, AxisScale::Linear), 0.02, 0.02);
        assert!((b.hi() - b.lo() - 0.02).abs() < 1e-12);
    }
}
