//! Sweep figures from the records: bifurcation diagram (1-D sweeps: the
//! parameter against every Poincaré point of the observed DOF, µm, coloured
//! by verdict), motion-type map (2-D sweeps: one cell per point, coloured by
//! verdict) and waterfall (1-D speed sweeps: the decimated spectrum of each
//! point, frequency = order × n/60 Hz, amplitude in µm).
//!
//! A point outside model validity is drawn as a grey column over the valid
//! points' range ([`hatch_column`]), not with its own section.
//!
//! A log axis is used for a parameter whose values are log-spaced ([`scale_of`]):
//! all positive and either geometric (constant ratio to 1e-9, as `a:b:N:log`
//! produces) or spread over at least a decade with steps far more even in
//! ratio than in difference (`2e5, 5e6, 8e7`). Axis labels carry the
//! parameter's unit ([`rotordyn_model::unit_of_path`]).

use super::output::SweepManifest;
use super::record::{PointRecord, PointStatus};
use crate::error::{CliError, CliResult};
use rotordyn_plot::{
    AxisScale, BifurcationData, Category, Format, MotionClass, MotionMapData, SpeedSpectrum,
    WaterfallData,
};
use std::path::{Path, PathBuf};

/// The motion class of a record, for colours.
pub fn motion_class(r: &PointRecord) -> MotionClass {
    match r.status {
        PointStatus::Diverged | PointStatus::Failed => MotionClass::Diverged,
        PointStatus::Ok => match r.verdict.as_str() {
            "chaos" => MotionClass::Chaos,
            "quasi-periodic" => MotionClass::QuasiPeriodic,
            super::record::OUTSIDE_VALIDITY => MotionClass::OutsideValidity,
            v => match v.strip_prefix("period-").and_then(|n| n.parse().ok()) {
                Some(n) => MotionClass::Period(n),
                None => MotionClass::Undetermined,
            },
        },
    }
}

/// Points drawn per parameter value outside model validity (see
/// [`hatch_column`]).
pub const HATCH_POINTS: usize = 25;

/// The ordinates of the grey column that marks a parameter value outside
/// model validity in a bifurcation diagram: [`HATCH_POINTS`] evenly spaced
/// over the range `(lo, hi)` of the valid points' ordinates (±1 without
/// any). Its own section is not drawn: it has no verdict, and its
/// millimetre orbit would squash the valid points' axis.
pub fn hatch_column(range: Option<(f64, f64)>) -> Vec<f64> {
    let (lo, hi) = range.filter(|(a, b)| b > a).unwrap_or((-1.0, 1.0));
    (0..HATCH_POINTS)
        .map(|i| lo + (hi - lo) * i as f64 / (HATCH_POINTS - 1) as f64)
        .collect()
}

/// Range of finite values, None when empty.
pub fn finite_range(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    v.filter(|x| x.is_finite()).fold(None, |r, x| match r {
        None => Some((x, x)),
        Some((a, b)) => Some((a.min(x), b.max(x))),
    })
}

/// How much more even (max/min) the steps must be in ratio than in
/// difference for [`scale_of`] to choose a log axis for an uneven grid.
pub const LOG_EVENNESS: f64 = 2.0;

/// Axis scale for a parameter's values. Log when every value is positive
/// and either (a) the sorted values are geometric (every ratio of
/// neighbours equal to 1e-9, and not also arithmetic), or (b) they span at
/// least a decade and the spread of their steps (largest over smallest) is
/// at least [`LOG_EVENNESS`] times larger in difference than in log ratio:
/// `2e5, 5e6, 8e7` steps by 4.8e6 and 7.5e7 (spread 15.6) but by ×25 and
/// ×16 (log spread 1.16). Two values: log when they are two decades or more
/// apart. Linear otherwise.
pub fn scale_of(values: &[f64]) -> AxisScale {
    let mut v: Vec<f64> = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.dedup();
    if v.len() < 2 || v.iter().any(|&x| !x.is_finite() || x <= 0.0) {
        return AxisScale::Linear;
    }
    let span = v[v.len() - 1] / v[0];
    if v.len() == 2 {
        return if span >= 100.0 {
            AxisScale::Log
        } else {
            AxisScale::Linear
        };
    }
    let spread = |s: &[f64]| {
        let (lo, hi) = s
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        hi / lo
    };
    let diffs: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    let logs: Vec<f64> = v.windows(2).map(|w| (w[1] / w[0]).ln()).collect();
    if span >= 10.0 && spread(&diffs) >= LOG_EVENNESS * spread(&logs) {
        return AxisScale::Log;
    }
    let r0 = v[1] / v[0];
    let geometric = v
        .windows(2)
        .all(|w| ((w[1] / w[0]) / r0 - 1.0).abs() < 1e-9);
    let d0 = v[1] - v[0];
    let arithmetic = v
        .windows(2)
        .all(|w| ((w[1] - w[0]) - d0).abs() <= 1e-9 * d0.abs());
    if geometric && !arithmetic {
        AxisScale::Log
    } else {
        AxisScale::Linear
    }
}

fn is_speed(path: &str) -> bool {
    matches!(path, "speed" | "speed_rpm" | "operating.speed_rpm")
}

/// Axis label of a parameter: `shaft speed (rpm)` for the speed aliases,
/// else the path with its unit (`faults.rub[0].k_r (N/m)`), or "(model-file
/// units)" for a path the unit table does not know.
pub fn label_of(path: &str) -> String {
    if is_speed(path) {
        return "shaft speed (rpm)".to_string();
    }
    match rotordyn_model::unit_of_path(path) {
        Some("-") => format!("{path} (dimensionless)"),
        Some(u) => format!("{path} ({u})"),
        None => format!("{path} (model-file units)"),
    }
}

fn plot_err(what: &str, e: rotordyn_plot::PlotError) -> CliError {
    CliError::runtime(format!("{what}: {e}"))
}

/// Draws the figures that fit the sweep's dimension into `dir`; returns the
/// stems written. `records` must be the whole sweep, sorted by index.
pub fn draw(
    dir: &Path,
    manifest: &SweepManifest,
    records: &[PointRecord],
    format: Format,
) -> CliResult<Vec<PathBuf>> {
    let params = &manifest.grid.params;
    let mut written = Vec::new();
    let title = format!("{} — {}", manifest.model_name, manifest.observe);
    match params.as_slice() {
        [p] => {
            let mut data = BifurcationData {
                title: title.clone(),
                parameter_label: label_of(&p.path),
                coordinate_label: format!(
                    "{} at once-per-revolution samples (µm)",
                    manifest.observe
                ),
                parameter_scale: scale_of(&p.values),
                ..Default::default()
            };
            let mut classes: Vec<MotionClass> = Vec::new();
            let mut cat = Vec::new();
            let valid_range = finite_range(
                records
                    .iter()
                    .filter(|r| motion_class(r) != MotionClass::OutsideValidity)
                    .flat_map(|r| r.poincare.iter().map(|y| y * 1e6)),
            );
            for r in records {
                let c = motion_class(r);
                let k = match classes.iter().position(|x| *x == c) {
                    Some(k) => k,
                    None => {
                        classes.push(c);
                        classes.len() - 1
                    }
                };
                if c == MotionClass::OutsideValidity {
                    for y in hatch_column(valid_range) {
                        data.parameter
                            .push(r.values.first().copied().unwrap_or(f64::NAN));
                        data.coordinate.push(y);
                        cat.push(k);
                    }
                    continue;
                }
                for &y in r.poincare.iter().filter(|y| y.is_finite()) {
                    data.parameter
                        .push(r.values.first().copied().unwrap_or(f64::NAN));
                    data.coordinate.push(y * 1e6);
                    cat.push(k);
                }
            }
            data.categories = classes
                .iter()
                .map(|c| Category {
                    label: c.label(),
                    rgb: Some(c.rgb()),
                })
                .collect();
            data.category = Some(cat);
            if !data.parameter.is_empty() {
                let stem = dir.join("bifurcation");
                rotordyn_plot::bifurcation(&data, &stem, format)
                    .map_err(|e| plot_err("bifurcation diagram", e))?;
                written.push(stem);
            }
            if is_speed(&p.path) {
                let spectra: Vec<SpeedSpectrum> = records
                    .iter()
                    .filter(|r| !r.spectrum_order.is_empty())
                    .filter_map(|r| {
                        let rpm = *r.values.first()?;
                        Some(SpeedSpectrum {
                            speed_rpm: rpm,
                            freq_hz: r.spectrum_order.iter().map(|o| o * rpm / 60.0).collect(),
                            amplitude_um: r.spectrum_amp.iter().map(|a| a * 1e6).collect(),
                            outside_validity: !r.validity.is_empty(),
                        })
                    })
                    .collect();
                if spectra.len() >= 2 {
                    let data = WaterfallData {
                        title,
                        spectra,
                        orders: vec![0.5, 1.0, 2.0, 3.0],
                        max_freq_hz: None,
                        coordinate: manifest.observe.clone(),
                        map_decades: None,
                    };
                    let stem = dir.join("waterfall");
                    rotordyn_plot::waterfall(&data, &stem, format)
                        .map_err(|e| plot_err("waterfall", e))?;
                    written.push(stem);
                }
            }
        }
        [px, py] => {
            let sorted = |v: &[f64]| {
                let mut s = v.to_vec();
                s.sort_by(f64::total_cmp);
                s.dedup();
                s
            };
            let (xs, ys) = (sorted(&px.values), sorted(&py.values));
            let mut cells = vec![None; xs.len() * ys.len()];
            for r in records {
                let (Some(&x), Some(&y)) = (r.values.first(), r.values.get(1)) else {
                    continue;
                };
                let ix = xs.iter().position(|v| v.to_bits() == x.to_bits());
                let iy = ys.iter().position(|v| v.to_bits() == y.to_bits());
                if let (Some(ix), Some(iy)) = (ix, iy) {
                    if let Some(c) = cells.get_mut(iy * xs.len() + ix) {
                        *c = Some(motion_class(r));
                    }
                }
            }
            let data = MotionMapData {
                title,
                x_label: label_of(&px.path),
                y_label: label_of(&py.path),
                x_scale: scale_of(&xs),
                y_scale: scale_of(&ys),
                x_values: xs,
                y_values: ys,
                cells,
            };
            let stem = dir.join("motion-map");
            rotordyn_plot::motion_map(&data, &stem, format)
                .map_err(|e| plot_err("motion map", e))?;
            written.push(stem);
        }
        _ => {}
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales() {
        // 1, 10, 100: ratio 10 everywhere, differences 9 and 90 → log.
        assert_eq!(scale_of(&[1.0, 10.0, 100.0]), AxisScale::Log);
        assert_eq!(scale_of(&[500.0, 1000.0, 1500.0]), AxisScale::Linear);
        assert_eq!(scale_of(&[-1.0, 1.0, 3.0]), AxisScale::Linear);
        // uneven but log-spaced: differences spread 15.6, ratios' logs 1.16
        assert_eq!(scale_of(&[2e5, 5e6, 8e7]), AxisScale::Log);
        // within a decade, slightly uneven: linear
        assert_eq!(scale_of(&[1000.0, 2000.0, 3500.0]), AxisScale::Linear);
        assert_eq!(scale_of(&[2e5, 8e7]), AxisScale::Log);
        assert_eq!(scale_of(&[3000.0, 5000.0]), AxisScale::Linear);
    }

    #[test]
    fn labels_carry_units() {
        assert_eq!(label_of("faults.rub[0].k_r"), "faults.rub[0].k_r (N/m)");
        assert_eq!(label_of("speed"), "shaft speed (rpm)");
        assert_eq!(
            label_of("rub.friction_coefficient"),
            "rub.friction_coefficient (dimensionless)"
        );
        assert_eq!(label_of("what.ever"), "what.ever (model-file units)");
    }

    #[test]
    fn classes() {
        let mut r = PointRecord::failed(0, vec![1.0], PointStatus::Ok, String::new());
        r.verdict = "period-3".into();
        assert_eq!(motion_class(&r), MotionClass::Period(3));
        r.status = PointStatus::Diverged;
        assert_eq!(motion_class(&r), MotionClass::Diverged);
    }
}
