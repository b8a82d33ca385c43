//! `rotordyn analyze SIGNAL.csv --fs HZ --rpm RPM`: the paper's diagnosis
//! signals for measured data — amplitude spectrum and order table, waveform
//! peak alternation, orbit shape, Poincaré section (interpolated at
//! once-per-revolution instants from the running speed or a key-phasor
//! column) and the motion classification with its numbers.

use super::common::print_json;
use crate::error::{CliError, CliResult};
use rotordyn_signals::analyze::{analyze_input, AnalysisExtras, AnalyzeOptions};
use rotordyn_signals::csv_signal::CsvOptions;
use std::path::Path;

/// Options of `analyze`.
#[derive(Clone, Debug, Default)]
pub struct AnalyzeArgs {
    /// Sampling rate (Hz); required without a time column.
    pub fs_hz: Option<f64>,
    /// Time column (None: the first time header; see `rotordyn_signals::csv_signal::time_header`).
    pub time: Option<String>,
    /// Running speed (rpm); required without a tachometer column.
    pub rpm: Option<f64>,
    /// x column (default `x`, else the first numeric column that is not time).
    pub x: Option<String>,
    /// y column (default `y`, else the second numeric column).
    pub y: Option<String>,
    /// Tachometer / key-phasor column (one pulse per revolution).
    pub tach: Option<String>,
    /// Relative tolerance of the period test (fraction of the attractor span).
    pub tol: f64,
    /// Print JSON.
    pub json: bool,
}

/// Runs the command.
pub fn run(signal: &Path, a: &AnalyzeArgs) -> CliResult<()> {
    if let Some(fs) = a.fs_hz {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(CliError::input(format!(
                "--fs {fs}: the sampling rate must be finite and > 0 Hz"
            )));
        }
    }
    let rev_hz = match a.rpm {
        Some(r) if r.is_finite() && r > 0.0 => Some(r / 60.0),
        Some(r) => {
            return Err(CliError::input(format!(
                "--rpm {r}: the running speed must be finite and > 0 rpm"
            )))
        }
        None => None,
    };
    if rev_hz.is_none() && a.tach.is_none() {
        return Err(CliError::input(
            "analyze: give the running speed with --rpm, or a key-phasor column with --tach",
        ));
    }
    let opts = CsvOptions {
        x_column: a.x.clone(),
        y_column: a.y.clone(),
        tach_column: a.tach.clone(),
        time_column: a.time.clone(),
        fs_hz: a.fs_hz,
        rev_hz,
        ..Default::default()
    };
    let t = super::signal_file::read_signal(signal, &opts)?;
    let y = t.y.clone().ok_or_else(|| {
        CliError::input(format!(
            "{}: a second signal column (y) is needed for the orbit",
            signal.display()
        ))
    })?;
    crate::limits::check_signal(signal, &t.x_name, &t.x)?;
    crate::limits::check_signal(signal, t.y_name.as_deref().unwrap_or("y"), &y)?;
    let rev = t
        .rev_hz
        .or(rev_hz)
        .ok_or_else(|| CliError::input(format!("{}: running speed unknown", signal.display())))?;
    let instants = t.revolution_instants(0.0);
    let extras = AnalysisExtras {
        velocity: None,
        rev_instants_s: t.tach_edges_s.as_ref().map(|_| instants.as_slice()),
        lyapunov: None,
    };
    if !(a.tol.is_finite() && a.tol > 0.0 && a.tol < 1.0) {
        return Err(CliError::input(format!(
            "--tol {}: must be in (0, 1)",
            a.tol
        )));
    }
    let mut options = AnalyzeOptions::default();
    // Measured data: noise and the interpolation of once-per-revolution
    // samples between samples set the floor, not round-off.
    options.classify.rel_tol = a.tol;
    let r = analyze_input(&t.x, &y, t.fs_hz, rev, &extras, &options)
        .map_err(|e| CliError::input(format!("{}: {e}", signal.display())))?;
    if a.json {
        return print_json(&r);
    }
    println!(
        "{}: x = `{}`, y = `{}`, {} samples at {} Hz, {:.1} revolutions at {:.1} rpm",
        signal.display(),
        t.x_name,
        t.y_name.as_deref().unwrap_or("y"),
        t.x.len(),
        t.fs_hz,
        r.revolutions,
        rev * 60.0
    );
    println!(
        "order amplitudes of {} ({:?} window):",
        r.y.name, r.y.orders.window
    );
    for l in &r.y.orders.lines {
        println!(
            "  {:>5}  {:>10.4e} at {:.2} Hz",
            l.label, l.amplitude, l.freq_hz
        );
    }
    let opt = |v: Option<f64>| v.map(|v| format!("{v:.3}")).unwrap_or_else(|| "—".into());
    println!(
        "waveform: peak alternation index {}, low/high peak ratio {}, {} distinct peak level(s)",
        opt(r.y.peaks.alternation_index),
        opt(r.y.peaks.pair_ratio),
        r.y.peaks.distinct_levels
    );
    println!(
        "orbit: clipping index {:.2} (≈1 ellipse, >3 clipped/trapezoidal)",
        r.orbit.clipping_index
    );
    println!("Poincaré section: {} points", r.poincare.x.len());
    println!(
        "motion: {} — {}",
        r.classification.verdict, r.classification.reason
    );
    Ok(())
}
