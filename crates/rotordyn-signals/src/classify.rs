//! Motion classification: period-n, quasi-periodic, chaos or undetermined.
//!
//! Inputs: a once-per-revolution Poincaré section (1-D, or 2-D with velocity), and
//! optionally a (windowed, undecimated) amplitude spectrum of the same record and a
//! largest-Lyapunov-exponent estimate (two-trajectory from the simulator or Rosenstein).
//!
//! **Numbers** (all in [`ClassificationNumbers`]):
//! - period mismatch e(n) = max_c max(0, max_k |P_c(k+n) − P_c(k)| − a_q) / S_q, over
//!   the section coordinates c: the observed displacement and velocity, plus any
//!   further coordinates sampled at the same instants ([`ClassifyInput::extra`], e.g.
//!   the other axis of the orbit). **Scales are per physical quantity, not per axis**:
//!   every displacement coordinate shares one scale S_x, every velocity coordinate
//!   another S_v, the largest span (max − min) among the coordinates of that
//!   quantity, or the attractor spans given by the caller (the span of the whole
//!   signals, recommended) if larger. So a coordinate that barely moves (a pedestal
//!   DOF of 1e-9 m beside a shaft orbit of 1e-5 m) is judged against the motion's
//!   scale: its 1e-14 m ringing of a stiff mode is 1e-9 of the motion, not 1e-5 of
//!   its own span. `a_q` is the absolute accuracy floor of the quantity
//!   ([`ClassifyOptions::abs_tol`], [`ClassifyOptions::abs_tol_velocity`]): a mismatch
//!   below what the integrator resolves is not structure. Each scale is floored at
//!   1e-9·max|P| of its quantity, so that round-off of a constant section is not taken
//!   for structure. The period is the smallest n ≤ `max_period` with
//!   e(n) ≤ tol = `rel_tol` (a constant section is period-1). Tie `rel_tol` to the
//!   integration accuracy: a section that changes at Δt/2 by more than tol·S cannot be
//!   resolved at that tol.
//! - K of the 0-1 test on the displacement section ([`crate::chaos::zero_one`]).
//! - λ per revolution, λ/f_rev, from the given exponent.
//! - harmonic power fraction at f_rev/n (n the period, or the best n ≤ 8), line power
//!   fraction of the 32 strongest lines and spectral flatness over orders
//!   (0, `flatness_max_order`]
//!   ([`crate::spectrum::harmonic_power_fraction`] etc.).
//! - section dimension D = ln 4 / ln(r_{N/4} / r_N), r_M the median nearest-neighbour
//!   distance among M section points (normalised by span; a 1-D section is lifted to
//!   the delay plane (P_k, P_{k+1})): ≈ 0 for a finite set of points, ≈ 1 for points on
//!   a closed curve (torus section), ≈ 2 for a filled area. At most the last 2000 points.
//!
//! **Decision logic**, in order:
//! 1. fewer than `min_points` section points (or fewer than 2·`max_period`) →
//!    undetermined;
//! 2. a period n is found → period-n;
//! 3. fewer than `min_points_chaos` points → undetermined (0-1 test unreliable);
//! 4. K ≥ `k_chaos`: undetermined if the spectrum is noise-like (flatness over
//!    orders ≤ `flatness_max_order` at least `noise_flatness`: measurement noise also
//!    gives K ≈ 1 and a large Rosenstein exponent); else chaos if no λ is given or
//!    λ/f_rev > `lyapunov_min_per_rev`; otherwise undetermined (the tests conflict);
//! 5. K ≤ `k_regular`: quasi-periodic if the section lies on a closed curve — recognised
//!    geometrically from a few hundred points ([`crate::invariant_curve`]: ordered by angle
//!    about their centroid the points form a dense smooth closed curve and a rotation
//!    number exists) or by its dimension 0.5 < D < `dimension_max` — the
//!    spectrum (when given) is discrete (line fraction ≥ `line_fraction_min`) and λ (when
//!    given) is not positive; otherwise undetermined (a finite set with no period ≤
//!    max_period means a longer period or an unfinished transient);
//! 6. otherwise (K between the thresholds) undetermined.

use crate::chaos::{zero_one_test, LyapunovExponent, ZeroOneOptions};
use crate::poincare::PoincareSection;
use crate::spectrum::{
    harmonic_power_fraction, line_power_fraction, spectral_flatness_band, Spectrum,
};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Kind of steady motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// Periodic with minimal period n revolutions ("period-n").
    Period(u32),
    /// Quasi-periodic: incommensurate frequencies, section on a closed curve.
    QuasiPeriodic,
    /// Chaotic: K ≈ 1 and positive Lyapunov exponent.
    Chaos,
    /// Not decidable from this record.
    Undetermined,
}

impl fmt::Display for Motion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Motion::Period(n) => write!(f, "period-{n}"),
            Motion::QuasiPeriodic => write!(f, "quasi-periodic"),
            Motion::Chaos => write!(f, "chaos"),
            Motion::Undetermined => write!(f, "undetermined — lengthen the run"),
        }
    }
}

/// Thresholds of the classifier (see module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClassifyOptions {
    /// Largest period searched (default 32).
    pub max_period: usize,
    /// Relative period tolerance, fraction of the section span (default 1e-6).
    pub rel_tol: f64,
    /// Absolute accuracy floor of displacement coordinates, displacement units
    /// (default 0): a section mismatch below it is not structure.
    pub abs_tol: f64,
    /// Absolute accuracy floor of velocity coordinates, velocity units (default 0).
    #[serde(default)]
    pub abs_tol_velocity: f64,
    /// Minimum section points for any verdict (default 64).
    pub min_points: usize,
    /// Minimum section points for the 0-1 test (default 200).
    pub min_points_chaos: usize,
    /// K at or above which the series is chaotic (default 0.8).
    pub k_chaos: f64,
    /// K at or below which the series is regular (default 0.2).
    pub k_regular: f64,
    /// λ/f_rev above which the exponent counts as positive (default 0.01).
    pub lyapunov_min_per_rev: f64,
    /// Line power fraction required for a discrete spectrum (default 0.99).
    pub line_fraction_min: f64,
    /// Largest section dimension accepted as a closed curve (default 1.5).
    pub dimension_max: f64,
    /// Highest order of the band over which spectral flatness is taken (default 10).
    pub flatness_max_order: f64,
    /// Flatness at or above which the spectrum is noise-like (default 0.3; white
    /// noise gives 0.56): a would-be chaos verdict becomes undetermined.
    pub noise_flatness: f64,
    /// 0-1 test options.
    pub zero_one: ZeroOneOptions,
}

impl Default for ClassifyOptions {
    fn default() -> Self {
        Self {
            max_period: 32,
            rel_tol: 1e-6,
            abs_tol: 0.0,
            abs_tol_velocity: 0.0,
            min_points: 64,
            min_points_chaos: 200,
            k_chaos: 0.8,
            k_regular: 0.2,
            lyapunov_min_per_rev: 0.01,
            line_fraction_min: 0.99,
            dimension_max: 1.5,
            flatness_max_order: 10.0,
            noise_flatness: 0.3,
            zero_one: ZeroOneOptions::default(),
        }
    }
}

/// The numbers behind a verdict (None: not computed or not applicable).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct ClassificationNumbers {
    /// Number of section points used.
    pub n_points: usize,
    /// Shared scale S_x of the displacement coordinates used for the tolerance
    /// (attractor or section span, see module doc), signal units.
    pub span: f64,
    /// Shared scale S_v of the velocity coordinates (0: no velocity coordinate).
    #[serde(default)]
    pub velocity_span: f64,
    /// Normalised period tolerance used.
    pub tolerance: f64,
    /// Minimal period found, revolutions.
    pub period: Option<u32>,
    /// Smallest n ≤ max_period with the least mismatch, and that mismatch e(n).
    pub best_period_candidate: Option<(u32, f64)>,
    /// Median K of the 0-1 test.
    pub zero_one_k: Option<f64>,
    /// The Lyapunov estimate given.
    pub lyapunov: Option<LyapunovExponent>,
    /// λ / f_rev.
    pub lyapunov_per_rev: Option<f64>,
    /// Harmonic power fraction and the n (fundamental f_rev/n) it refers to.
    pub harmonic_power_fraction: Option<(u32, f64)>,
    /// Share of power in the 32 strongest spectral lines.
    pub line_power_fraction: Option<f64>,
    /// Spectral flatness over orders (0, `flatness_max_order`].
    pub spectral_flatness: Option<f64>,
    /// Nearest-neighbour dimension of the section.
    pub section_dimension: Option<f64>,
    /// The section recognised as a closed invariant curve (rotation number,
    /// gaps, roughness; [`crate::invariant_curve`]), when it is one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub closed_curve: Option<crate::invariant_curve::ClosedCurve>,
}

/// A verdict with its numbers and a one-paragraph reason.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    /// The verdict.
    pub verdict: Motion,
    /// The numbers.
    pub numbers: ClassificationNumbers,
    /// Why, in words.
    pub reason: String,
}

/// Inputs of [`classify`].
#[derive(Debug, Clone, Copy)]
pub struct ClassifyInput<'a> {
    /// Poincaré section (transient already discarded).
    pub section: &'a PoincareSection,
    /// Undecimated spectrum of the same record, if available. Use the **Hann** window:
    /// with the rectangular window every non-synchronous line leaks over the whole
    /// axis, so a quasi-periodic spectrum no longer looks discrete and the flatness
    /// rises ([`crate::analyze`] does this for you).
    pub spectrum: Option<&'a Spectrum>,
    /// Largest Lyapunov exponent, if available.
    pub lyapunov: Option<&'a LyapunovExponent>,
    /// Running speed, Hz.
    pub rev_hz: f64,
    /// Attractor size (max − min of the whole displacement and velocity signals, the
    /// largest over the coordinates of each quantity) used to scale the period
    /// tolerance; None: the section coordinates' own spans.
    pub attractor_span: Option<[f64; 2]>,
    /// Further section coordinates at the same instants (e.g. the other axis of the
    /// orbit and its velocity); each shares the scale of its quantity.
    pub extra: &'a [SectionCoordinate<'a>],
}

/// Physical quantity of a section coordinate: coordinates of one quantity share a
/// tolerance scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A displacement (m, or signal units).
    Displacement,
    /// A velocity (m/s, or signal units per second).
    Velocity,
}

/// One further section coordinate: its values at the section instants and quantity.
#[derive(Debug, Clone, Copy)]
pub struct SectionCoordinate<'a> {
    /// Values, one per section point (same length as the section).
    pub values: &'a [f64],
    /// What they measure.
    pub quantity: Quantity,
    /// Span (max − min) of the coordinate's whole waveform, if known: joins the
    /// attractor span of its quantity.
    pub span: Option<f64>,
}

fn span_of(v: &[f64]) -> f64 {
    let max = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = v.iter().cloned().fold(f64::INFINITY, f64::min);
    if max >= min {
        max - min
    } else {
        0.0
    }
}

/// Normalised period mismatch e(n) (see module doc): coordinates with their shared
/// scale S_q and absolute floor a_q.
fn mismatch(coords: &[(&[f64], f64, f64)], n: usize) -> f64 {
    let mut e: f64 = 0.0;
    for &(c, scale, floor) in coords {
        if scale <= 0.0 {
            continue;
        }
        let mut d: f64 = 0.0;
        for k in 0..c.len().saturating_sub(n) {
            d = d.max((c[k + n] - c[k]).abs());
        }
        e = e.max((d - floor).max(0.0) / scale);
    }
    e
}

/// Shared scale of the coordinates `cs` of one quantity: the largest of their spans
/// and the attractor span `given`, floored at 1e-9·max|P| (see module doc).
fn shared_scale(cs: &[&[f64]], given: Option<f64>) -> f64 {
    let span = cs.iter().map(|c| span_of(c)).fold(0.0, f64::max);
    let amp = cs
        .iter()
        .flat_map(|c| c.iter())
        .fold(0.0f64, |m, a| m.max(a.abs()));
    given
        .filter(|s| *s > 0.0 && s.is_finite())
        .map_or(span, |g| g.max(span))
        .max(1e-9 * amp)
}

/// Median nearest-neighbour distance among `pts`.
fn median_nn(pts: &[[f64; 2]]) -> f64 {
    let mut d: Vec<f64> = pts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            pts.iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(0.0)
}

/// Nearest-neighbour dimension of a section (see module doc); None with < 64 points.
pub fn section_dimension(section: &PoincareSection) -> Option<f64> {
    let n = section.x.len().min(2000);
    if n < 64 {
        return None;
    }
    let x = &section.x[section.x.len() - n..];
    let sx = span_of(x);
    if sx <= 0.0 {
        return Some(0.0);
    }
    let pts: Vec<[f64; 2]> = match &section.v {
        Some(v) if v.len() == section.x.len() => {
            let v = &v[v.len() - n..];
            let sv = span_of(v).max(f64::MIN_POSITIVE);
            x.iter().zip(v).map(|(a, b)| [a / sx, b / sv]).collect()
        }
        _ => x.windows(2).map(|w| [w[0] / sx, w[1] / sx]).collect(),
    };
    let r_all = median_nn(&pts);
    let r_quarter = median_nn(&pts[..pts.len() / 4]);
    if r_all <= 1e-12 {
        return Some(0.0);
    }
    if r_quarter <= r_all {
        return Some(0.0);
    }
    Some(4f64.ln() / (r_quarter / r_all).ln())
}

fn undetermined(numbers: ClassificationNumbers, reason: String) -> Classification {
    Classification {
        verdict: Motion::Undetermined,
        numbers,
        reason,
    }
}

/// Classifies the motion (see module doc for the decision logic).
pub fn classify(input: &ClassifyInput<'_>, opts: &ClassifyOptions) -> Classification {
    let sec = input.section;
    let n_points = sec.x.len();
    // the section's coordinates by quantity (finite, full length only)
    let usable = |c: &[f64]| c.len() == n_points && c.iter().all(|a| a.is_finite());
    let mut disp: Vec<&[f64]> = vec![&sec.x];
    let mut vel: Vec<&[f64]> = Vec::new();
    let mut given = input
        .attractor_span
        .map(|s| s.map(Some))
        .unwrap_or([None; 2]);
    if let Some(v) = sec.v.as_deref().filter(|v| usable(v)) {
        vel.push(v);
    }
    let join = |g: &mut Option<f64>, s: Option<f64>| {
        if let Some(s) = s.filter(|s| s.is_finite() && *s > 0.0) {
            *g = Some(g.filter(|g| g.is_finite()).map_or(s, |g| g.max(s)));
        }
    };
    for c in input.extra.iter().filter(|c| usable(c.values)) {
        match c.quantity {
            Quantity::Displacement => {
                disp.push(c.values);
                join(&mut given[0], c.span);
            }
            Quantity::Velocity => {
                vel.push(c.values);
                join(&mut given[1], c.span);
            }
        }
    }
    let span = shared_scale(&disp, given[0]);
    let velocity_span = if vel.is_empty() {
        0.0
    } else {
        shared_scale(&vel, given[1])
    };
    let tolerance = opts.rel_tol;
    let mut numbers = ClassificationNumbers {
        n_points,
        span,
        velocity_span,
        tolerance,
        lyapunov: input.lyapunov.cloned(),
        lyapunov_per_rev: input
            .lyapunov
            .filter(|_| input.rev_hz > 0.0)
            .map(|l| l.per_revolution(input.rev_hz)),
        ..Default::default()
    };
    if let Some(spec) = input.spectrum {
        numbers.line_power_fraction = Some(line_power_fraction(spec, 32));
        let band = opts.flatness_max_order * input.rev_hz;
        numbers.spectral_flatness = Some(spectral_flatness_band(
            spec,
            if band > 0.0 { band } else { f64::INFINITY },
        ));
    }
    let needed = opts.min_points.max(2 * opts.max_period);
    if n_points < needed {
        return undetermined(
            numbers,
            format!("only {n_points} Poincaré points (revolutions); at least {needed} are needed"),
        );
    }
    if sec.x.iter().any(|v| !v.is_finite()) {
        return undetermined(
            numbers,
            "the Poincaré section contains non-finite values".into(),
        );
    }
    let coords: Vec<(&[f64], f64, f64)> = disp
        .iter()
        .map(|c| (*c, span, opts.abs_tol.max(0.0)))
        .chain(
            vel.iter()
                .map(|c| (*c, velocity_span, opts.abs_tol_velocity.max(0.0))),
        )
        .collect();
    let mut best: Option<(u32, f64)> = None;
    let mut period = None;
    for n in 1..=opts.max_period {
        let e = if coords.iter().all(|c| c.1 <= 0.0) {
            0.0
        } else {
            mismatch(&coords, n)
        };
        if best.is_none_or(|b| e < b.1) {
            best = Some((n as u32, e));
        }
        if e <= tolerance {
            period = Some(n as u32);
            break;
        }
    }
    numbers.best_period_candidate = best;
    let harmonic = |n: u32| {
        input.spectrum.map(|s| {
            let h = s.window.main_lobe_half_width();
            (n, harmonic_power_fraction(s, input.rev_hz / n as f64, h))
        })
    };
    if let Some(n) = period {
        numbers.period = Some(n);
        numbers.harmonic_power_fraction = harmonic(n);
        let e = best.map(|b| b.1).unwrap_or(0.0);
        let spec_note = numbers
            .harmonic_power_fraction
            .map(|(_, h)| {
                format!(
                    "; {:.4} of the spectral power lies at multiples of 1/{n}X",
                    h
                )
            })
            .unwrap_or_default();
        return Classification {
            verdict: Motion::Period(n),
            reason: format!(
                "the {n_points} Poincaré points repeat every {n} revolution(s) to {e:.2e} of their span (tolerance {tolerance:.2e}){spec_note}"
            ),
            numbers,
        };
    }
    numbers.harmonic_power_fraction = (1..=8u32)
        .filter_map(harmonic)
        .max_by(|a, b| a.1.total_cmp(&b.1));
    numbers.section_dimension = section_dimension(sec);
    numbers.closed_curve = crate::invariant_curve::closed_curve(sec);
    let (bn, be) = best.unwrap_or((0, f64::NAN));
    if n_points < opts.min_points_chaos {
        return undetermined(
            numbers,
            format!(
                "no period ≤ {} (closest: period-{bn} at {be:.2e} of span); {n_points} points are too few for the 0-1 test (need {})",
                opts.max_period, opts.min_points_chaos
            ),
        );
    }
    let k = match zero_one_test(&sec.x, &opts.zero_one) {
        Ok(r) => r.k,
        Err(e) => return undetermined(numbers, format!("0-1 test failed: {e}")),
    };
    numbers.zero_one_k = Some(k);
    let lam = numbers.lyapunov_per_rev;
    let lam_txt = lam
        .map(|l| format!("λ = {l:.3} per revolution"))
        .unwrap_or_else(|| "no Lyapunov estimate given".into());
    if k >= opts.k_chaos {
        if let Some(fl) = numbers
            .spectral_flatness
            .filter(|&f| f >= opts.noise_flatness)
        {
            return undetermined(
                numbers,
                format!(
                    "0-1 test K = {k:.3} and {lam_txt}, but the spectrum is noise-like (flatness {fl:.3} ≥ {}): the tests cannot tell noise from chaos",
                    opts.noise_flatness
                ),
            );
        }
        if lam.is_some_and(|l| l <= opts.lyapunov_min_per_rev) {
            return undetermined(
                numbers,
                format!("0-1 test K = {k:.3} says chaos but {lam_txt} is not positive: the tests conflict"),
            );
        }
        return Classification {
            verdict: Motion::Chaos,
            reason: format!(
                "no period ≤ {} (closest: period-{bn} at {be:.2e} of span); 0-1 test K = {k:.3} ≥ {}; {lam_txt}",
                opts.max_period, opts.k_chaos
            ),
            numbers,
        };
    }
    if k <= opts.k_regular {
        let dim = numbers.section_dimension.unwrap_or(0.0);
        let lines = numbers.line_power_fraction;
        let discrete = lines.is_none_or(|l| l >= opts.line_fraction_min);
        let lam_ok = lam.is_none_or(|l| l <= opts.lyapunov_min_per_rev);
        let curve = numbers.closed_curve.clone();
        let on_curve = dim > 0.5 && dim < opts.dimension_max;
        if (on_curve || curve.is_some()) && discrete && lam_ok {
            let geometry = match (&curve, on_curve) {
                (Some(c), _) => format!(
                    "Poincaré points on a closed curve: ordered by angle about their centroid they form a smooth closed curve (largest gap {:.1}× the mean, radius roughness {:.3}), turning by a consistent angle each revolution (rotation number {:.5}, {:.0} % of the turns one way)",
                    c.max_gap,
                    c.roughness,
                    c.rotation_number,
                    100.0 * c.same_sign
                ),
                (None, _) => format!("Poincaré points on a closed curve (dimension {dim:.2})"),
            };
            return Classification {
                verdict: Motion::QuasiPeriodic,
                reason: format!(
                    "no period ≤ {}; 0-1 test K = {k:.3} ≤ {}; {geometry}; {}; {lam_txt}",
                    opts.max_period,
                    opts.k_regular,
                    lines
                        .map(|l| format!("{:.4} of the power in the 32 strongest lines", l))
                        .unwrap_or_else(|| "no spectrum given".into())
                ),
                numbers,
            };
        }
        let why = if dim <= 0.5 {
            format!(
                "the section is a finite set of points (dimension {dim:.2}) but no period ≤ {} was found: a longer period or an unfinished transient",
                opts.max_period
            )
        } else if !discrete {
            format!(
                "the spectrum is not discrete (line fraction {:.4})",
                lines.unwrap_or(0.0)
            )
        } else if !lam_ok {
            format!("{lam_txt} contradicts regular motion")
        } else {
            format!("the section is not a closed curve (dimension {dim:.2})")
        };
        return undetermined(
            numbers,
            format!("0-1 test K = {k:.3} indicates regular motion, but {why}"),
        );
    }
    undetermined(
        numbers,
        format!(
            "no period ≤ {}; 0-1 test K = {k:.3} lies between {} and {}",
            opts.max_period, opts.k_regular, opts.k_chaos
        ),
    )
}

/// Outcome of comparing the verdicts at Δt and Δt/2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerdictComparison {
    /// True when both verdicts are determined and equal.
    pub agree: bool,
    /// Explanation.
    pub message: String,
}

/// Compares a verdict at step Δt with the one at Δt/2: they agree when both are
/// determined and identical (same period). A verdict that changes when the step is
/// halved is a numerical artefact.
pub fn compare_verdicts(at_dt: &Classification, at_half_dt: &Classification) -> VerdictComparison {
    let (a, b) = (at_dt.verdict, at_half_dt.verdict);
    if a == Motion::Undetermined || b == Motion::Undetermined {
        return VerdictComparison {
            agree: false,
            message: format!("inconclusive: Δt gives {a}, Δt/2 gives {b}"),
        };
    }
    if a == b {
        VerdictComparison {
            agree: true,
            message: format!("{a} at Δt and at Δt/2"),
        }
    } else {
        VerdictComparison {
            agree: false,
            message: format!(
                "{a} at Δt but {b} at Δt/2: the verdict is a numerical artefact of the step"
            ),
        }
    }
}
