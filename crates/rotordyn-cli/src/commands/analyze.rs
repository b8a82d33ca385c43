//! `rotordyn analyze SIGNAL.csv --fs HZ --rpm RPM`: the paper's diagnosis
//! signals for measured data — amplitude spectrum and order table, waveform
//! peak alternation, orbit shape, Poincaré section (interpolated at
//! once-per-revolution instants from the running speed or a key-phasor
//! column) and the motion classification with its numbers.
//!
//! Measured data: the period test ignores section differences below the
//! measurement noise (estimated from the record's upper band, or given with
//! `--noise`), the section's second coordinate is the displacement a quarter
//! revolution later (no differentiated noise), and `--band LO:HI` keeps only
//! those orders (`rotordyn_signals::measured`). Amplitudes are printed in the
//! unit the column header names (`x [m]`, `y (mm)`), metres as µm.

use super::common::print_json;
use crate::error::{CliError, CliResult};
use rotordyn_signals::analyze::{analyze_input, AnalysisExtras, AnalyzeOptions};
use rotordyn_signals::csv_signal::CsvOptions;
use rotordyn_signals::measured::NoiseFloor;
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
    /// Band kept, `LO:HI` in orders (None: the whole record).
    pub band: Option<String>,
    /// Noise floor: `auto`, `off` or a standard deviation in signal units.
    pub noise: String,
    /// Longest run of missing samples filled (0: none).
    pub fill_gaps: usize,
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
        max_gap: a.fill_gaps,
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
    // Measured data: noise and the interpolation of once-per-revolution
    // samples between samples set the floor, not round-off.
    let mut options = AnalyzeOptions::measured();
    options.classify.rel_tol = a.tol;
    if let Some(m) = options.measured.as_mut() {
        m.noise = noise_floor(&a.noise)?;
        m.band_orders = a.band.as_deref().map(band_orders).transpose()?;
    }
    let r = analyze_input(&t.x, &y, t.fs_hz, rev, &extras, &options)
        .map_err(|e| CliError::input(format!("{}: {e}", signal.display())))?;
    if a.json {
        return print_json(&r);
    }
    let unit = Unit::of(t.y_name.as_deref().unwrap_or("y"));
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
    if t.filled.0 > 0 {
        println!(
            "gaps: {} missing sample(s) in {} gap(s) filled by linear interpolation",
            t.filled.0, t.filled.1
        );
    }
    println!(
        "order amplitudes of {} ({:?} window){}:",
        r.y.name,
        r.y.orders.window,
        unit.heading()
    );
    for l in &r.y.orders.lines {
        println!(
            "  {:>5}  {:>10.4e}{} at {:.2} Hz",
            l.label,
            l.amplitude,
            unit.suffix(l.amplitude),
            l.freq_hz
        );
    }
    if let Some(m) = &r.measured {
        if let Some([lo, hi]) = m.band_orders {
            println!("band: orders {lo} to {hi} kept (zero-phase)");
        }
        match (m.noise_std, m.noise_band_hz) {
            (Some(s), band) => println!(
                "noise: σ = {:.4e}{}{}; the period test ignores section differences below {:.4e}{} (z = {:.2}, σ in the analysed band {:.4e})",
                s,
                unit.suffix(s),
                band.map(|[a, b]| format!(" (estimated from {a:.0}–{b:.0} Hz)"))
                    .unwrap_or_else(|| " (given)".into()),
                m.period_floor,
                unit.suffix(m.period_floor),
                m.z,
                m.section_noise_std
            ),
            (None, _) if a.noise == "off" => println!("noise: off (--noise off)"),
            (None, _) => println!(
                "noise: not estimated (the rate is below 67× the running speed, so the motion may fill the spectrum); give it with --noise SIGMA"
            ),
        }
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
    println!(
        "Poincaré section: {} points{}",
        r.poincare.x.len(),
        if r.measured.is_some() {
            " (displacement and the displacement ¼ revolution later)"
        } else {
            ""
        }
    );
    println!(
        "motion: {} — {}",
        r.classification.verdict, r.classification.reason
    );
    Ok(())
}

/// `--noise`: `auto`, `off` or a standard deviation ≥ 0.
fn noise_floor(text: &str) -> CliResult<NoiseFloor> {
    match text.trim() {
        "auto" => Ok(NoiseFloor::Estimate),
        "off" => Ok(NoiseFloor::Off),
        v => match v.parse::<f64>() {
            Ok(s) if s.is_finite() && s >= 0.0 => Ok(NoiseFloor::Given(s)),
            _ => Err(CliError::input(format!(
                "--noise {text}: allowed `auto`, `off`, or a standard deviation ≥ 0 in the signal's units"
            ))),
        },
    }
}

/// `--band LO:HI` in orders, 0 ≤ LO < HI.
fn band_orders(text: &str) -> CliResult<[f64; 2]> {
    let bad = || {
        CliError::input(format!(
            "--band {text}: allowed LO:HI in orders of the running speed, 0 ≤ LO < HI (e.g. 0:10)"
        ))
    };
    let (lo, hi) = text.split_once(':').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    );
    if lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo {
        Ok([lo, hi])
    } else {
        Err(bad())
    }
}

/// The unit a column header names (`y [m]`, `y (mm)`), for printing.
struct Unit(Option<String>);

impl Unit {
    fn of(header: &str) -> Unit {
        let h = header.trim_end();
        let inner = [('[', ']'), ('(', ')')].iter().find_map(|&(open, close)| {
            let body = h.strip_suffix(close)?;
            let at = body.rfind(open)?;
            Some(body[at + open.len_utf8()..].trim().to_string())
        });
        Unit(inner.filter(|u| !u.is_empty()))
    }

    fn heading(&self) -> String {
        match &self.0 {
            Some(u) => format!(", in {u}"),
            None => ", in the signal's units (no unit in the column header)".into(),
        }
    }

    fn suffix(&self, v: f64) -> String {
        match self.0.as_deref() {
            Some("m") => format!(" m ({:.3} µm)", v * 1e6),
            Some(u) => format!(" {u}"),
            None => String::new(),
        }
    }
}
