//! The analysis of a finished response at the observation: the
//! once-per-revolution Poincaré section, the amplitude spectra of a
//! coherent record (the last multiple of 12 whole revolutions, so 1X, 2X,
//! 3X, ½X, ⅓X and ¼X fall on exact bins of the rectangular window; the Hann
//! spectrum for the classifier's discreteness test), the order table and
//! the motion classification with the integrator's accuracy floor.

use crate::error::{Error, Result};
use crate::observe::Observe;
use rotordyn_signals::chaos::LyapunovExponent;
use rotordyn_signals::classify::{
    classify, Classification, ClassifyInput, ClassifyOptions, Quantity, SectionCoordinate,
};
use rotordyn_signals::poincare::PoincareSection;
use rotordyn_signals::spectrum::{
    amplitude_spectra, order_table_of_spectrum, standard_orders, OrderTable, Spectrum, Window,
};
use rotordyn_transient::{TimeResponse, TransientSettings};

fn series<'a>(r: &'a TimeResponse, name: &str) -> Result<&'a [f64]> {
    r.probes
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.values.as_slice())
        .ok_or_else(|| Error::runtime(format!("probe `{name}` missing from the response")))
}

/// The signals of a response at the observation, and what they show.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// Observed displacement (m).
    pub y: Vec<f64>,
    /// Orbit horizontal displacement (m).
    pub x: Vec<f64>,
    /// Observed velocity (m/s).
    pub vy: Vec<f64>,
    /// Once-per-revolution section (displacement, velocity).
    pub section: PoincareSection,
    /// Amplitude spectrum (None when diverged or too short).
    pub spectrum: Option<Spectrum>,
    /// Order amplitudes.
    pub orders: Option<OrderTable>,
    /// Motion classification.
    pub classification: Option<Classification>,
}

/// Analyses a finished response at the observation (`lyapunov`: the
/// run's largest Lyapunov exponent, when estimated, for the classifier).
pub fn analyse(
    r: &TimeResponse,
    observe: &Observe,
    settings: &TransientSettings,
    speed_rpm: f64,
    lyapunov: Option<&LyapunovExponent>,
) -> Result<Analysis> {
    let y = series(r, &observe.dof)?.to_vec();
    let x = series(r, &observe.orbit_x)?.to_vec();
    let vy = series(r, &format!("{}.vel", observe.dof))?.to_vec();
    let spr = settings.steps_per_period / settings.decimation.max(1);
    let take = |v: &[f64]| -> Vec<f64> { v.iter().step_by(spr.max(1)).copied().collect() };
    let section = PoincareSection {
        x: take(&y),
        v: Some(take(&vy)),
    };
    if r.diverged.is_some() || y.len() < 2 * spr {
        return Ok(Analysis {
            y,
            x,
            vy,
            section,
            spectrum: None,
            orders: None,
            classification: None,
        });
    }
    let rev_hz = speed_rpm / 60.0;
    let fs = rev_hz * spr as f64;
    // The last multiple of 12 whole revolutions: a coherent record on which
    // 1X, 2X, 3X, ½X, ⅓X and ¼X all fall on exact bins (rectangular window).
    let revs = (y.len() / spr / 12 * 12).max((y.len() / spr).min(12));
    let rec = &y[y.len() - revs * spr..];
    // rectangular (orders on exact bins) and Hann (the classifier judges
    // discreteness on it: no leakage floor for incommensurate lines) from
    // one FFT
    let (spectrum, hann) =
        match amplitude_spectra(rec, fs, rev_hz, &[Window::Rectangular, Window::Hann]) {
            Ok(mut s) => {
                let hann = s.pop();
                (s.pop(), hann)
            }
            Err(_) => (None, None),
        };
    let orders = spectrum.as_ref().and_then(|spec| {
        order_table_of_spectrum(
            rec,
            spec,
            fs,
            rev_hz,
            &standard_orders(),
            Window::Rectangular,
        )
        .ok()
    });
    // Tolerances are relative to the attractor's size (the whole recorded
    // waveforms), per quantity over both axes of the orbit, not to the
    // spread of the section itself.
    let span = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        hi - lo
    };
    let vx = series(r, &format!("{}.vel", observe.orbit_x))
        .map(<[f64]>::to_vec)
        .unwrap_or_default();
    let (sx, svx) = (take(&x), take(&vx));
    let extra = [
        SectionCoordinate {
            values: &sx,
            quantity: Quantity::Displacement,
            span: Some(span(&x)),
        },
        SectionCoordinate {
            values: &svx,
            quantity: Quantity::Velocity,
            span: (!vx.is_empty()).then(|| span(&vx)),
        },
    ];
    let extra = if observe.orbit_x == observe.dof {
        &extra[..0]
    } else {
        &extra[..]
    };
    let opts = accuracy_floor(settings, &[&y, &x], [span(&y).max(span(&x)), span(&vy)]);
    let classification = Some(classify(
        &ClassifyInput {
            section: &section,
            spectrum: hann.as_ref(),
            lyapunov,
            rev_hz,
            attractor_span: Some([span(&y), span(&vy)]),
            extra,
        },
        &opts,
    ));
    Ok(Analysis {
        y,
        x,
        vy,
        section,
        spectrum,
        orders,
        classification,
    })
}

/// The classifier's options with the integrator's absolute accuracy floor:
/// a section mismatch below what the run resolves is not structure. The
/// displacement floor is the Newton solve's rounding floor 1e3·ε·max|q|
/// plus its increment tolerance accumulated over one revolution,
/// `tol_increment`·(displacement travelled per revolution ≈ 2·span); the
/// velocity floor is the same fraction of the velocity span
/// (`spans` = [displacement, velocity] of the observed motion).
pub fn accuracy_floor(
    settings: &TransientSettings,
    displacements: &[&[f64]],
    spans: [f64; 2],
) -> ClassifyOptions {
    let q_max = displacements
        .iter()
        .flat_map(|d| d.iter())
        .fold(0.0f64, |m, a| m.max(a.abs()));
    let floor = 1e3 * f64::EPSILON * q_max + settings.newton.tol_increment * 2.0 * spans[0];
    let rel = if spans[0] > 0.0 {
        floor / spans[0]
    } else {
        0.0
    };
    ClassifyOptions {
        abs_tol: floor,
        abs_tol_velocity: rel * spans[1],
        ..ClassifyOptions::default()
    }
}
