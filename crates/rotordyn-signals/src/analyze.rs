//! Bundled analysis of one observation point: spectrum, order table, waveform and
//! orbit measures, Poincaré section, motion classification.
//!
//! **Record.** When f_s/f_rev is an integer s (to 1e-9, a simulated run with s steps
//! per revolution) the record is *coherent*: it is cut to the last whole multiple of
//! L revolutions (L = lcm of the requested order denominators, 12 for the standard
//! orders) aligned to revolution boundaries counted from sample 0, the spectrum uses
//! the rectangular window (exact order amplitudes) and the section takes exact
//! samples. Otherwise the whole record is used with the Hann window, and the section
//! is interpolated at the once-per-revolution instants (from a tachometer if given).
//! Spectrum phases refer to the first sample of the analysed record
//! ([`AnalysisResult::record_start`]). The classifier's spectral numbers always use a
//! Hann spectrum of the section channel (a rectangular window leaks every
//! non-synchronous line and would make a discrete spectrum look continuous).
//!
//! **Measured records.** With [`AnalyzeOptions::measured`] set (as `rotordyn
//! analyze` does), the record may first be band-limited, the period test gets
//! an absolute floor from the estimated measurement noise, and the section's
//! second coordinate is the displacement a quarter revolution later instead of
//! a differentiated velocity ([`crate::measured`]). Without it (simulated
//! records, the default) nothing of that runs.
//!
//! **Lyapunov exponent.** A two-trajectory estimate from the caller is used when given.
//! Otherwise, with [`LyapunovChoice::WhenAperiodic`] (default), Rosenstein's method runs
//! on the section channel subsampled to about 32 samples per revolution (last 40 000
//! samples at most) only when no period was found, and the classification is repeated
//! with it.

use crate::chaos::{rosenstein, LyapunovExponent, RosensteinOptions, RosensteinResult};
use crate::classify::{classify, Classification, ClassifyInput, ClassifyOptions};
use crate::classify::{Quantity, SectionCoordinate};
use crate::error::{check_finite, check_positive, Result, SignalError};
use crate::measured::{
    band_limit, noise_std, period_floor, MeasuredOptions, MeasuredReport, NoiseFloor,
};
use crate::orbit::{orbit_shape, OrbitShape};
use crate::poincare::{poincare_at_instants, uniform_instants, PoincareSection};
use crate::spectrum::{
    amplitude_spectrum, order_table, standard_orders, Order, OrderTable, Spectrum, Window,
};
use crate::waveform::{peak_measures, PeakMeasures, WaveformOptions};
use serde::{Deserialize, Serialize};

/// Which channel feeds the Poincaré section and the classification.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Channel {
    /// Horizontal x.
    X,
    /// Vertical y (the paper's y6 at the loose pedestal).
    #[default]
    Y,
}

/// Window selection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WindowChoice {
    /// Rectangular for coherent records, Hann otherwise.
    #[default]
    Auto,
    /// Always this window.
    Fixed(Window),
}

/// When to compute a Rosenstein exponent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LyapunovChoice {
    /// Never (unless the caller gives an estimate).
    Never,
    /// When no period is found and the caller gave no estimate.
    #[default]
    WhenAperiodic,
    /// Always (unless the caller gives an estimate).
    Always,
}

/// Options of [`analyze`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalyzeOptions {
    /// Orders of the order table (default 1X, 2X, 3X, ½X, ⅓X, ¼X).
    pub orders: Vec<Order>,
    /// Window choice.
    pub window: WindowChoice,
    /// Highest order kept in the output spectrum (default 10).
    pub spectrum_max_order: Option<f64>,
    /// Maximum output spectrum points, peak-preserving (default 4096; 0 = all).
    pub spectrum_max_points: usize,
    /// Waveform peak options.
    pub waveform: WaveformOptions,
    /// Orbit dwell band (default 0.01).
    pub orbit_band: f64,
    /// Section shaft phase, revolutions in [0, 1) (default 0).
    pub poincare_phase: f64,
    /// Section channel.
    pub channel: Channel,
    /// Classifier thresholds.
    pub classify: ClassifyOptions,
    /// Rosenstein policy.
    pub lyapunov: LyapunovChoice,
    /// Rosenstein options.
    pub rosenstein: RosensteinOptions,
    /// Measured-data treatment (band, noise floor, delay section); None for
    /// simulated records (see the module doc).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<MeasuredOptions>,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        Self {
            orders: standard_orders(),
            window: WindowChoice::Auto,
            spectrum_max_order: Some(10.0),
            spectrum_max_points: 4096,
            waveform: WaveformOptions::default(),
            orbit_band: 0.01,
            poincare_phase: 0.0,
            channel: Channel::Y,
            classify: ClassifyOptions::default(),
            lyapunov: LyapunovChoice::WhenAperiodic,
            rosenstein: RosensteinOptions::default(),
            measured: None,
        }
    }
}

impl AnalyzeOptions {
    /// The defaults for measured data: [`MeasuredOptions::default`] (noise
    /// estimated, no band-limiting), a relative period tolerance of 1 %, the
    /// interpolation error of a once-per-revolution section between samples
    /// (a simulated record's 1e-6 is below any probe's resolution), and
    /// periods up to 8 revolutions: under noise, a quasi-periodic section
    /// comes within the noise floor of itself after the denominators of its
    /// rotation number's convergents (5, 8, 13, 21, … for the golden mean),
    /// so a longer period could not be told from a torus.
    pub fn measured() -> Self {
        let mut o = Self {
            measured: Some(MeasuredOptions::default()),
            ..Self::default()
        };
        o.classify.rel_tol = 0.01;
        o.classify.max_period = 8;
        o
    }
}

/// Optional extra inputs of [`analyze_input`].
#[derive(Debug, Clone, Copy, Default)]
pub struct AnalysisExtras<'a> {
    /// Velocity of the section channel (same sampling), for a (y, ẏ) section.
    pub velocity: Option<&'a [f64]>,
    /// Once-per-revolution instants, s from sample 0 (e.g. tachometer edges).
    pub rev_instants_s: Option<&'a [f64]>,
    /// Two-trajectory Lyapunov estimate from the simulator.
    pub lyapunov: Option<&'a LyapunovExponent>,
}

/// Spectrum, order table and peak measures of one channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelAnalysis {
    /// "x" or "y".
    pub name: String,
    /// Output (decimated) spectrum.
    pub spectrum: Spectrum,
    /// Order table.
    pub orders: OrderTable,
    /// Waveform peak measures.
    pub peaks: PeakMeasures,
}

/// Everything [`analyze`] computes for one observation point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalysisResult {
    /// Sampling frequency, Hz.
    pub fs_hz: f64,
    /// Running speed, Hz.
    pub rev_hz: f64,
    /// Integer samples per revolution, when coherent.
    pub samples_per_rev: Option<usize>,
    /// True when the analysed record is coherent (see module doc).
    pub coherent: bool,
    /// First sample of the analysed record (index into the input).
    pub record_start: usize,
    /// One past the last analysed sample.
    pub record_end: usize,
    /// Revolutions in the analysed record.
    pub revolutions: f64,
    /// x channel.
    pub x: ChannelAnalysis,
    /// y channel.
    pub y: ChannelAnalysis,
    /// Orbit shape of (x, y).
    pub orbit: OrbitShape,
    /// Channel used for the section.
    pub channel: Channel,
    /// Poincaré section.
    pub poincare: PoincareSection,
    /// Rosenstein result, when computed.
    pub rosenstein: Option<RosensteinResult>,
    /// Motion classification.
    pub classification: Classification,
    /// What the measured-data treatment found and used (None for simulated
    /// records).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<MeasuredReport>,
}

/// Revolutions dropped at each end of a band-limited record.
const TRIM_REVS: usize = 2;

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn span(v: &[f64]) -> f64 {
    v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - v.iter().cloned().fold(f64::INFINITY, f64::min)
}

/// Analyses the orbit (x, y) sampled at `fs_hz` with running speed `rev_hz` (Hz).
pub fn analyze(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    rev_hz: f64,
    options: &AnalyzeOptions,
) -> Result<AnalysisResult> {
    analyze_input(x, y, fs_hz, rev_hz, &AnalysisExtras::default(), options)
}

/// [`analyze`] with extra inputs (velocity, tachometer instants, Lyapunov estimate).
pub fn analyze_input(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    rev_hz: f64,
    extras: &AnalysisExtras<'_>,
    opts: &AnalyzeOptions,
) -> Result<AnalysisResult> {
    check_positive("fs_hz", fs_hz)?;
    check_positive("rev_hz", rev_hz)?;
    if x.len() != y.len() {
        return Err(SignalError::LengthMismatch {
            what: "analyze x vs y",
            a: x.len(),
            b: y.len(),
        });
    }
    check_finite("x", x)?;
    check_finite("y", y)?;
    if let Some(v) = extras.velocity {
        if v.len() != x.len() {
            return Err(SignalError::LengthMismatch {
                what: "analyze velocity vs x",
                a: v.len(),
                b: x.len(),
            });
        }
        check_finite("velocity", v)?;
    }
    if !(0.0..1.0).contains(&opts.poincare_phase) {
        return Err(SignalError::InvalidArgument {
            name: "poincare_phase",
            value: opts.poincare_phase,
            allowed: "[0, 1) revolutions",
        });
    }
    if fs_hz / rev_hz < 4.0 {
        return Err(SignalError::InvalidArgument {
            name: "fs_hz / rev_hz",
            value: fs_hz / rev_hz,
            allowed: "≥ 4 samples per revolution",
        });
    }
    if let Some(m) = &opts.measured {
        crate::measured::check(m)?;
    }
    // measured data: the raw section channel's noise, then the band
    let measured = opts.measured.as_ref();
    let raw_sig = match opts.channel {
        Channel::X => x,
        Channel::Y => y,
    };
    let (noise, noise_band_hz) = match measured.map(|m| m.noise) {
        Some(NoiseFloor::Estimate) => match noise_std(raw_sig, fs_hz, rev_hz)? {
            Some((s, band)) => (Some(s), Some(band)),
            None => (None, None),
        },
        Some(NoiseFloor::Given(s)) => (Some(s), None),
        Some(NoiseFloor::Off) | None => (None, None),
    };
    let band = measured.and_then(|m| m.band_orders);
    let limited;
    let (x, y, noise_share) = match band {
        Some(b) => {
            let (xb, bw) = band_limit(x, fs_hz, rev_hz, b)?;
            let (yb, _) = band_limit(y, fs_hz, rev_hz, b)?;
            limited = (xb, yb);
            (&limited.0[..], &limited.1[..], (bw / (fs_hz / 2.0)).sqrt())
        }
        None => (x, y, 1.0),
    };
    let n = x.len();
    let total_revs = n as f64 * rev_hz / fs_hz;
    let ratio = fs_hz / rev_hz;
    let spr = (ratio.round() >= 2.0 && (ratio - ratio.round()).abs() <= 1e-9 * ratio)
        .then(|| ratio.round() as usize);
    // a band-limited record loses TRIM_REVS revolutions at each end, where the
    // mirrored extension's kink is still felt (whole revolutions when coherent)
    let trim = match (band, spr) {
        (None, _) => 0,
        (Some(_), Some(s)) => TRIM_REVS * s,
        (Some(_), None) => (TRIM_REVS as f64 * ratio).ceil() as usize,
    };
    let needed = if band.is_some() { 2 + 2 * TRIM_REVS } else { 2 };
    if total_revs < needed as f64 || n < 2 * trim + 4 {
        return Err(SignalError::TooFewRevolutions {
            revolutions: total_revs,
            needed,
        });
    }
    let l = opts.orders.iter().fold(1u64, |acc, o| {
        let d = o.den.max(1) as u64;
        acc / gcd(acc, d) * d
    }) as usize;
    let n_kept = n - 2 * trim;
    let (start, end, coherent) = match spr {
        Some(s) if n_kept / s >= l && extras.rev_instants_s.is_none() => {
            let revs_total = n_kept / s;
            let revs = revs_total / l * l;
            (trim + (revs_total - revs) * s, trim + revs_total * s, true)
        }
        _ => (trim, trim + n_kept, false),
    };
    let window = match opts.window {
        WindowChoice::Fixed(w) => w,
        WindowChoice::Auto if coherent => Window::Rectangular,
        WindowChoice::Auto => Window::Hann,
    };
    let (xs, ys) = (&x[start..end], &y[start..end]);
    let vs = extras.velocity.map(|v| &v[start..end]);
    let channel_analysis = |name: &str, s: &[f64]| -> Result<(ChannelAnalysis, Spectrum)> {
        let full = amplitude_spectrum(s, fs_hz, rev_hz, window)?;
        Ok((
            ChannelAnalysis {
                name: name.to_string(),
                spectrum: full.decimated(opts.spectrum_max_order, opts.spectrum_max_points),
                orders: order_table(s, fs_hz, rev_hz, &opts.orders, window)?,
                peaks: peak_measures(s, &opts.waveform)?,
            },
            full,
        ))
    };
    let (xa, xfull) = channel_analysis("x", xs)?;
    let (ya, yfull) = channel_analysis("y", ys)?;
    let orbit = orbit_shape(xs, ys, opts.orbit_band)?;
    let (sig, full) = match opts.channel {
        Channel::X => (xs, &xfull),
        Channel::Y => (ys, &yfull),
    };
    let mut delayed = Vec::new();
    let mut poincare = match (spr, coherent) {
        (Some(s), true) => {
            let off = ((opts.poincare_phase * s as f64).round() as usize).min(s - 1);
            if measured.is_some() {
                delayed = sig.iter().skip(off + s / 4).step_by(s).copied().collect();
            }
            PoincareSection {
                x: sig.iter().skip(off).step_by(s).copied().collect(),
                v: vs.map(|v| v.iter().skip(off).step_by(s).copied().collect()),
            }
        }
        _ => {
            let instants = match extras.rev_instants_s {
                // instants are counted from the input's sample 0, the section
                // from the analysed record's (`start` > 0 only when band-limited)
                Some(t) => {
                    let shift = start as f64 / fs_hz;
                    let mut i = crate::poincare::phased_instants(t, opts.poincare_phase);
                    i.iter_mut().for_each(|v| *v -= shift);
                    i
                }
                None => uniform_instants(sig.len(), fs_hz, rev_hz, 0.0, opts.poincare_phase)?,
            };
            let mut sec = poincare_at_instants(sig, fs_hz, &instants)?;
            if let Some(v) = vs {
                sec.v = Some(poincare_at_instants(v, fs_hz, &instants)?.x);
            }
            if measured.is_some() {
                delayed = delayed_section(sig, fs_hz, &instants, extras.rev_instants_s, rev_hz);
            }
            sec
        }
    };
    if measured.is_some() {
        // the section's second coordinate is the delayed displacement, not a
        // differentiated (noise-amplifying) velocity; the last point goes when
        // its delayed partner falls past the record's end
        if vs.is_none() {
            poincare.v = None;
        }
        poincare.x.truncate(delayed.len());
        if let Some(v) = poincare.v.as_mut() {
            v.truncate(delayed.len());
        }
    }
    // attractor size: span of the signal and of its velocity (given, or the
    // first difference ×f_s when the section velocity comes from interpolation)
    let v_span = match vs {
        Some(v) => span(v),
        None if measured.is_some() => 0.0,
        None => {
            let d: Vec<f64> = sig.windows(2).map(|w| (w[1] - w[0]) * fs_hz).collect();
            span(&d)
        }
    };
    let attractor_span = Some([span(sig), v_span]);
    // measured data: the noise floor of the period test (module doc of
    // `measured`), over the section and delayed coordinates' differences
    let section_noise = noise.map_or(0.0, |s| s * noise_share);
    let (z, floor) = match measured {
        Some(m) => period_floor(section_noise, 2 * poincare.x.len(), m.false_alarm),
        None => (0.0, 0.0),
    };
    let mut class_opts = opts.classify;
    class_opts.abs_tol = class_opts.abs_tol.max(floor);
    let extra = [SectionCoordinate {
        values: &delayed,
        quantity: Quantity::Displacement,
        span: None,
    }];
    let extra: &[SectionCoordinate<'_>] = if measured.is_some() { &extra } else { &[] };
    // the classifier judges lines vs broadband: always on a Hann spectrum (the
    // rectangular window of a coherent record leaks any non-synchronous line)
    let hann;
    let class_spec = if full.window == Window::Hann {
        full
    } else {
        hann = amplitude_spectrum(sig, fs_hz, rev_hz, Window::Hann)?;
        &hann
    };
    let mut input = ClassifyInput {
        section: &poincare,
        spectrum: Some(class_spec),
        lyapunov: extras.lyapunov,
        rev_hz,
        attractor_span,
        extra,
    };
    let mut classification = classify(&input, &class_opts);
    let mut ros = None;
    let want = match opts.lyapunov {
        LyapunovChoice::Never => false,
        LyapunovChoice::Always => true,
        LyapunovChoice::WhenAperiodic => classification.numbers.period.is_none(),
    };
    let mut lyap_holder = None;
    if want && extras.lyapunov.is_none() {
        let step = ((ratio / 32.0).floor() as usize).max(1);
        let sub: Vec<f64> = sig.iter().step_by(step).copied().collect();
        let tail = &sub[sub.len().saturating_sub(40_000)..];
        if let Ok(r) = rosenstein(tail, fs_hz / step as f64, &opts.rosenstein) {
            lyap_holder = Some(r.exponent.clone());
            ros = Some(r);
        }
    }
    if lyap_holder.is_some() {
        input.lyapunov = lyap_holder.as_ref();
        classification = classify(&input, &class_opts);
    }
    Ok(AnalysisResult {
        fs_hz,
        rev_hz,
        samples_per_rev: spr,
        coherent,
        record_start: start,
        record_end: end,
        revolutions: (end - start) as f64 * rev_hz / fs_hz,
        x: xa,
        y: ya,
        orbit,
        channel: opts.channel,
        poincare,
        rosenstein: ros,
        classification,
        measured: measured.map(|m| MeasuredReport {
            band_orders: m.band_orders,
            noise_band_hz,
            noise_std: noise,
            section_noise_std: section_noise,
            z,
            period_floor: floor,
            delay_revolutions: 0.25,
            delayed,
        }),
    })
}

/// The section channel a quarter revolution after each section instant
/// (cubic interpolation; see [`crate::measured`]): with a tachometer, a
/// quarter of that revolution's own length; stops at the first instant whose
/// delayed partner lies past the record (or whose own value does).
fn delayed_section(
    sig: &[f64],
    fs_hz: f64,
    instants: &[f64],
    edges: Option<&[f64]>,
    rev_hz: f64,
) -> Vec<f64> {
    let period = |k: usize| match edges {
        Some(e) if k + 1 < e.len() => e[k + 1] - e[k],
        _ => 1.0 / rev_hz,
    };
    instants
        .iter()
        .enumerate()
        .filter(|(_, &t)| crate::poincare::interpolate_cubic(sig, fs_hz, t).is_some())
        .map_while(|(k, &t)| {
            crate::poincare::interpolate_cubic(sig, fs_hz, t + 0.25 * period(k)).map(|v| v.0)
        })
        .collect()
}
