//! `rotordyn.analyze` and `rotordyn.bands` on numpy arrays: the analyses
//! of `rotordyn analyze` and `rotordyn bands`, returning the dicts their
//! `--json` prints.

use crate::{to_py, InputError};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use rotordyn_signals::analyze::{analyze_input, AnalysisExtras, AnalyzeOptions};
use rotordyn_wavelet::{analyse_bands, two_x_band, BandConfig, BandOrder, ExtensionMode};
use serde::Serialize;

/// Largest |value| accepted (the CLI's bound: squares of larger values
/// overflow the spectra).
const MAX_SIGNAL_ABS: f64 = 1e100;

/// The samples of a numpy array (copied: the analysis runs without the
/// GIL, when Python code could change the array).
fn samples(name: &str, a: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    if let Some(i) = v
        .iter()
        .position(|x| x.is_nan() || x.abs() > MAX_SIGNAL_ABS)
    {
        return Err(InputError::new_err(format!(
            "{name}: sample {i}: {} is not a finite number of magnitude ≤ {MAX_SIGNAL_ABS:e}; scale the signal (e.g. to m or µm)",
            v[i]
        )));
    }
    Ok(v)
}

fn positive(name: &str, unit: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(InputError::new_err(format!(
            "{name} = {v}: must be finite and > 0 {unit}"
        )))
    }
}

/// The paper's diagnosis signals of an orbit (x, y) sampled at `fs` (Hz)
/// at `rpm`: spectra and order tables, peak alternation, orbit shape, the
/// Poincaré section and the motion classification (`tol`: the period
/// test's tolerance, a fraction of the attractor span). The dict
/// `rotordyn analyze --json` prints.
#[pyfunction]
#[pyo3(signature = (x, y, *, fs, rpm, tol = 1e-2))]
pub fn analyze(
    py: Python<'_>,
    x: PyReadonlyArray1<'_, f64>,
    y: PyReadonlyArray1<'_, f64>,
    fs: f64,
    rpm: f64,
    tol: f64,
) -> PyResult<Py<PyAny>> {
    let fs = positive("fs", "Hz", fs)?;
    let rpm = positive("rpm", "rpm", rpm)?;
    if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
        return Err(InputError::new_err(format!(
            "tol = {tol}: must be in (0, 1)"
        )));
    }
    let (x, y) = (samples("x", &x)?, samples("y", &y)?);
    // the measured-data defaults of `rotordyn analyze` (noise floor, delay section)
    let mut options = AnalyzeOptions::measured();
    options.classify.rel_tol = tol;
    let extras = AnalysisExtras {
        velocity: None,
        rev_instants_s: None,
        lyapunov: None,
    };
    let r = py
        .detach(|| analyze_input(&x, &y, fs, rpm / 60.0, &extras, &options))
        .map_err(|e| InputError::new_err(e.to_string()))?;
    to_py(py, &r)
}

#[derive(Serialize)]
struct BandsOutput<'a> {
    analysis: &'a rotordyn_wavelet::BandAnalysis,
    two_x: Option<rotordyn_wavelet::HarmonicBand>,
}

/// Wavelet-packet band energies of `x` sampled at `fs` (Hz), resampled to
/// `resample` Hz (0: kept), `wavelet` (db1…db45, haar) at `level`,
/// extension `mode` (symmetric, periodization, zero), bands in `order`
/// (freq, natural); with `rpm` the band holding 2X. The dict
/// `{"analysis": …, "two_x": …}` of `rotordyn bands --json`.
#[pyfunction]
#[pyo3(signature = (x, *, fs, resample = 1024.0, wavelet = "db44", level = 4, mode = "symmetric", order = "freq", rpm = None))]
pub fn bands(
    py: Python<'_>,
    x: PyReadonlyArray1<'_, f64>,
    fs: f64,
    resample: f64,
    wavelet: &str,
    level: usize,
    mode: &str,
    order: &str,
    rpm: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let fs = positive("fs", "Hz", fs)?;
    if !(resample.is_finite() && resample >= 0.0) {
        return Err(InputError::new_err(format!(
            "resample = {resample}: must be finite and ≥ 0 Hz (0 keeps the input rate)"
        )));
    }
    let x = samples("x", &x)?;
    let mode: ExtensionMode = mode
        .parse()
        .map_err(|e| InputError::new_err(format!("mode: {e}")))?;
    let order: BandOrder = order
        .parse()
        .map_err(|e| InputError::new_err(format!("order: {e}")))?;
    let cfg = BandConfig {
        wavelet: wavelet.to_string(),
        level,
        mode,
        order,
        analysis_fs_hz: (resample > 0.0).then_some(resample),
    };
    let a = py
        .detach(|| analyse_bands(&x, fs, &cfg))
        .map_err(|e| InputError::new_err(e.to_string()))?;
    let two_x = match rpm {
        Some(rpm) => Some(
            two_x_band(&a.energies, rpm).map_err(|e| InputError::new_err(format!("rpm: {e}")))?,
        ),
        None => None,
    };
    to_py(
        py,
        &BandsOutput {
            analysis: &a,
            two_x,
        },
    )
}
