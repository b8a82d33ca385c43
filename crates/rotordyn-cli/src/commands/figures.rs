//! Adapters from analysis results to the plot crate's plain-data figures.

use crate::error::{CliError, CliResult};
use rotordyn_plot as plot;
use rotordyn_study::CaseOutcome;
use std::path::Path;

fn short(dof: &str) -> String {
    // node4.y → y4
    match dof.strip_prefix("node").and_then(|r| r.split_once('.')) {
        Some((n, d)) => format!("{d}{n}"),
        None => dof.to_string(),
    }
}

/// Dynamic range of the four-panel spectrum (dB below its peak): bins
/// below are drawn at the floor. 120 dB = 6 decades: a subharmonic of 1e-6
/// of the 1X line (the classifier's tolerance) is still on the axis, the
/// rounding noise of the FFT (≈ 1e-13 of the peak) is not.
pub const SPECTRUM_FLOOR_DB: f64 = 120.0;

/// Amplitudes (µm) raised to the floor `SPECTRUM_FLOOR_DB` below their
/// largest value.
fn floored(a: &[f64]) -> Vec<f64> {
    let peak = a
        .iter()
        .cloned()
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    let floor = peak * 10f64.powf(-SPECTRUM_FLOOR_DB / 20.0);
    a.iter()
        .map(|x| if x.is_finite() { x.max(floor) } else { *x })
        .collect()
}

/// The paper's 4-panel figure (waveform, orbit, spectrum, Poincaré) of a case.
/// `waveform_revs` limits the waveform panel to the last revolutions.
pub fn four_panel(
    case: &CaseOutcome,
    label: &str,
    stem: &Path,
    steps_per_rev: usize,
    waveform_revs: usize,
) -> CliResult<()> {
    let um = |v: &[f64]| v.iter().map(|a| a * 1e6).collect::<Vec<f64>>();
    let n = case.y.len();
    let keep = (waveform_revs * steps_per_rev).min(n);
    let t: Vec<f64> = case.response.t[case.response.t.len() - keep..].to_vec();
    let yname = short(&case.observe.dof);
    let xname = short(&case.observe.orbit_x);
    let rev_hz = case.speed_rpm / 60.0;
    let verdict = match (&case.classification, &case.certificate) {
        (Some(c), Some(cert)) => format!("{} ({})", c.verdict, cert.outcome.label()),
        (Some(c), None) => c.verdict.to_string(),
        (None, _) => match (&case.response.diverged, case.outside_validity()) {
            (Some(d), _) => format!("diverged: {}", d.cause),
            (None, Some(_)) => "outside model validity: no verdict".into(),
            (None, None) => "not classified".into(),
        },
    };
    let (freq, amp) = case
        .spectrum
        .as_ref()
        .map(|s| (s.freq_hz.clone(), floored(&um(&s.amplitude))))
        .unwrap_or_default();
    // a spectrum without a positive bin (no motion) keeps the linear axis
    let scale = if amp.iter().any(|a| *a > 0.0) {
        plot::AxisScale::Log
    } else {
        plot::AxisScale::Linear
    };
    let data = plot::FourPanelData {
        case_label: label.to_string(),
        verdict,
        time: plot::TimeWaveform {
            t_s: t,
            displacement_um: um(&case.y[n - keep..]),
            coordinate: yname.clone(),
        },
        orbit: plot::Orbit {
            x_um: um(&case.x[n - keep..]),
            y_um: um(&case.y[n - keep..]),
            x_name: xname,
            y_name: yname.clone(),
        },
        spectrum: plot::Spectrum {
            freq_hz: freq,
            amplitude_um: amp,
            coordinate: yname.clone(),
            style: plot::SpectrumStyle::Line,
            // log amplitude (20 dB a decade) floored SPECTRUM_FLOOR_DB below
            // the peak: the ½X, ⅓X, 2X lines a verdict rests on stay visible
            amplitude_scale: scale,
            rotor_freq_hz: Some(rev_hz),
            orders: vec![0.5, 1.0, 2.0, 3.0],
            max_freq_hz: Some(6.0 * rev_hz),
        },
        poincare: plot::Poincare {
            x_um: um(&case.section.x),
            y: case
                .section
                .v
                .as_ref()
                .map(|v| v.iter().map(|a| a * 1e3).collect())
                .unwrap_or_default(),
            x_name: yname.clone(),
            y_name: format!("d{yname}/dt"),
            ordinate: plot::PoincareOrdinate::VelocityMmPerS,
        },
    };
    plot::four_panel(&data, stem, plot::Format::Both).map_err(|e| CliError::runtime(e.to_string()))
}

/// Grouped band-energy bars (paper Fig. 11): one group per (label, ratios,
/// 1-based band to mark), log-scale ratio axis.
pub fn band_bars(
    title: &str,
    groups: &[(String, Vec<f64>, Option<usize>)],
    band_width_hz: Option<f64>,
    stem: &Path,
) -> CliResult<()> {
    let data = plot::BandBarsData {
        title: title.to_string(),
        groups: groups
            .iter()
            .map(|(label, ratios, mark)| plot::BandGroup {
                label: label.clone(),
                ratios: ratios.clone(),
                marker_band: mark.and_then(|b| b.checked_sub(1)),
            })
            .collect(),
        band_width_hz,
        y_scale: plot::AxisScale::Log,
        marker_label: "2X".into(),
    };
    plot::band_bars(&data, stem, plot::Format::Both).map_err(|e| CliError::runtime(e.to_string()))
}

/// The Campbell tracks as plot curves: a track is drawn as forward whirl when
/// its mean forward share over the speeds is at least ½.
pub fn campbell_modes(r: &rotordyn_linear::CampbellResult) -> Vec<plot::CampbellMode> {
    r.tracks
        .iter()
        .map(|t| {
            let fwd = t.forward_share.iter().sum::<f64>() / t.forward_share.len().max(1) as f64;
            plot::CampbellMode {
                label: format!("mode {}", t.id),
                whirl: if fwd >= 0.5 {
                    plot::Whirl::Forward
                } else {
                    plot::Whirl::Backward
                },
                freq_hz: t.frequencies_hz.clone(),
            }
        })
        .collect()
}
