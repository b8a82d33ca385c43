//! A linear-or-logarithmic axis with our own tick placement and labels.
//!
//! Mapping: a value `v` goes to the fraction `t = (v − lo)/(hi − lo)` (linear) or
//! `t = (log₁₀ v − log₁₀ lo)/(log₁₀ hi − log₁₀ lo)` (log) of the pixel range.
//!
//! Ticks: linear axes use steps `{1, 2, 5}·10ᵏ`, the smallest giving at most the requested
//! count, with minor steps of a fifth (a quarter for the `2` mantissa); log axes put major ticks
//! on every `k`-th decade (k chosen so the count fits) and minor ticks on `2…9·10ⁿ`; a log axis
//! narrower than a decade falls back to `{1, 2, 5}·10ⁿ` and then to linear ticks.
//!
//! Labels use a true minus sign (U+2212) and superscript exponents (`10⁻¹⁵`).

use std::ops::Range;

use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::ranged1d::{KeyPointHint, KeyPointWeight, NoDefaultFormatting, Ranged};
use serde::{Deserialize, Serialize};

/// Scale of a plot axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum AxisScale {
    /// Linear axis.
    #[default]
    Linear,
    /// Base-10 logarithmic axis; only strictly positive values are drawn.
    Log,
}

/// A plot axis: closed range `[lo, hi]` (`lo < hi`, both finite, both > 0 when log).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Axis {
    lo: f64,
    hi: f64,
    scale: AxisScale,
    max_ticks: usize,
    step: Option<f64>,
}

/// Default upper bound on the number of labelled ticks.
pub(crate) const DEFAULT_TICKS: usize = 7;

/// Pad fraction added on each side of a data range (of its span, or of its decades for log).
pub(crate) const PAD: f64 = 0.05;

impl Axis {
    /// Axis over `[lo, hi]` exactly. Degenerate or invalid ranges are widened:
    /// `lo == hi` becomes `lo ± max(|lo|·0.1, 1)` (linear) or `lo/√10 … lo·√10` (log).
    pub(crate) fn new(lo: f64, hi: f64, scale: AxisScale) -> Self {
        // Limits are kept within ±10³⁰⁰ (log: 10⁻³⁰⁰…10³⁰⁰) so spans, logarithms and tick
        // counts stay finite; NaN limits become 0 (linear) or 1 (log).
        let (lim_lo, lim_hi, nan) = match scale {
            AxisScale::Linear => (-1e300, 1e300, 0.0),
            AxisScale::Log => (1e-300, 1e300, 1.0),
        };
        let fix = |v: f64| {
            if v.is_nan() {
                nan
            } else {
                v.clamp(lim_lo, lim_hi)
            }
        };
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        // A non-positive lower limit on a log axis means "three decades below the top".
        let lo = if scale == AxisScale::Log && (lo <= 0.0 || lo.is_nan()) && hi > 0.0 {
            hi * 1e-3
        } else {
            lo
        };
        let (mut lo, mut hi) = (fix(lo), fix(hi));
        if lo > hi {
            std::mem::swap(&mut lo, &mut hi);
        }
        match scale {
            AxisScale::Linear => {
                let wide_enough = hi - lo > 1e-300 * lo.abs().max(hi.abs()).max(1.0);
                if !wide_enough {
                    let d = (lo.abs() * 0.1).max(1.0);
                    lo -= d;
                    hi += d;
                }
            }
            AxisScale::Log => {
                let wide_enough = hi > lo * (1.0 + 1e-12);
                if !wide_enough {
                    let c = lo.max(hi);
                    lo = c / 10f64.sqrt();
                    hi = c * 10f64.sqrt();
                }
            }
        }
        Axis {
            lo,
            hi,
            scale,
            max_ticks: DEFAULT_TICKS,
            step: None,
        }
    }

    /// Axis covering finite `values` (non-positive ones ignored on a log axis), padded by
    /// [`PAD`] on each side; `None` when no usable value exists.
    pub(crate) fn fit<I: IntoIterator<Item = f64>>(values: I, scale: AxisScale) -> Option<Self> {
        let (lo, hi) = finite_range(values, scale)?;
        Some(Self::padded(lo, hi, scale, PAD))
    }

    /// Axis over `[lo, hi]` widened by `pad` of the span (of the decades for log) each side.
    pub(crate) fn padded(lo: f64, hi: f64, scale: AxisScale, pad: f64) -> Self {
        match scale {
            AxisScale::Linear => {
                let span = hi - lo;
                if span > 0.0 {
                    Self::new(lo - pad * span, hi + pad * span, scale)
                } else {
                    Self::new(lo, hi, scale)
                }
            }
            AxisScale::Log => {
                let (a, b) = (lo.log10(), hi.log10());
                let span = b - a;
                if span > 0.0 {
                    Self::new(
                        10f64.powf(a - pad * span),
                        10f64.powf(b + pad * span),
                        scale,
                    )
                } else {
                    Self::new(lo, hi, scale)
                }
            }
        }
    }

    /// Same axis with at most `n` labelled ticks (at least 2).
    pub(crate) fn with_ticks(mut self, n: usize) -> Self {
        self.max_ticks = n.max(2);
        self
    }

    /// Same (linear) axis with ticks on multiples of `step`, doubled until they fit
    /// (e.g. 90° for phase, 1 for band numbers). Ignored on log axes.
    pub(crate) fn with_step(mut self, step: f64) -> Self {
        if step.is_finite() && step > 0.0 {
            self.step = Some(step);
        }
        self
    }

    /// Step of the linear major ticks.
    fn linear_step(&self, max_n: usize) -> f64 {
        match self.step {
            Some(mut s) => {
                while ticks_with_step(self.lo, self.hi, s).len() > max_n.max(2) {
                    s *= 2.0;
                }
                s
            }
            None => linear_ticks(self.lo, self.hi, max_n).1,
        }
    }

    pub(crate) fn lo(&self) -> f64 {
        self.lo
    }

    pub(crate) fn hi(&self) -> f64 {
        self.hi
    }

    pub(crate) fn scale(&self) -> AxisScale {
        self.scale
    }

    /// Fraction of the axis at which `v` lies (0 at `lo`, 1 at `hi`); values outside the range
    /// give fractions outside `[0, 1]`, clamped to `[-4, 5]` so pixel maths cannot overflow.
    pub(crate) fn fraction(&self, v: f64) -> f64 {
        let t = match self.scale {
            AxisScale::Linear => (v - self.lo) / (self.hi - self.lo),
            AxisScale::Log => {
                if v > 0.0 {
                    (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
                } else {
                    -4.0
                }
            }
        };
        if t.is_nan() {
            -4.0
        } else {
            t.clamp(-4.0, 5.0)
        }
    }

    /// Whether `v` can be drawn on this axis at all (finite, and > 0 when log).
    pub(crate) fn accepts(&self, v: f64) -> bool {
        v.is_finite() && (self.scale == AxisScale::Linear || v > 0.0)
    }

    /// Whether `v` lies inside the closed range (with a relative tolerance of 1e-9 of the span).
    pub(crate) fn contains(&self, v: f64) -> bool {
        let t = self.fraction(v);
        self.accepts(v) && (-1e-9..=1.0 + 1e-9).contains(&t)
    }

    /// Major tick values (at most `max_n`, at least 2 when the range allows).
    pub(crate) fn major_ticks(&self, max_n: usize) -> Vec<f64> {
        let max_n = max_n.max(2);
        match self.scale {
            AxisScale::Linear => ticks_with_step(self.lo, self.hi, self.linear_step(max_n)),
            AxisScale::Log => self.log_ticks(max_n).0,
        }
    }

    /// Minor tick values (a superset of the major ones), at most `limit`; empty if too many.
    pub(crate) fn minor_ticks(&self, max_major: usize, limit: usize) -> Vec<f64> {
        let max_major = max_major.max(2);
        let v = match self.scale {
            AxisScale::Linear => {
                let step = self.linear_step(max_major);
                if self.step.is_some() {
                    return Vec::new();
                }
                let m = mantissa(step);
                let minor = if (m - 2.0).abs() < 1e-9 {
                    step / 4.0
                } else {
                    step / 5.0
                };
                ticks_with_step(self.lo, self.hi, minor)
            }
            AxisScale::Log => {
                let (_, kind) = self.log_ticks(max_major);
                match kind {
                    LogKind::Decades(1) => {
                        let (a, b) = (
                            self.lo.log10().floor() as i32,
                            self.hi.log10().ceil() as i32,
                        );
                        let mut out = Vec::new();
                        for e in a..=b {
                            for m in 1..=9 {
                                let v = f64::from(m) * 10f64.powi(e);
                                if self.contains(v) {
                                    out.push(v);
                                }
                            }
                        }
                        out
                    }
                    LogKind::Decades(_) => {
                        let (a, b) = (
                            self.lo.log10().ceil() as i32,
                            self.hi.log10().floor() as i32,
                        );
                        (a..=b)
                            .map(|e| 10f64.powi(e))
                            .filter(|&v| self.contains(v))
                            .collect()
                    }
                    LogKind::Mantissas | LogKind::Linear(_) => Vec::new(),
                }
            }
        };
        if v.len() > limit {
            Vec::new()
        } else {
            v
        }
    }

    fn log_ticks(&self, max_n: usize) -> (Vec<f64>, LogKind) {
        let (la, lb) = (self.lo.log10(), self.hi.log10());
        let (a, b) = (la.ceil() as i32, lb.floor() as i32);
        let n_dec = if b >= a { (b - a + 1) as usize } else { 0 };
        if n_dec >= 2 {
            let k = n_dec.div_ceil(max_n).max(1);
            // Keep decades whose exponent is a multiple of k, so 10⁰ is always a candidate.
            let v: Vec<f64> = (a..=b)
                .filter(|e| e.rem_euclid(k as i32) == 0)
                .map(|e| 10f64.powi(e))
                .collect();
            if v.len() >= 2 {
                return (v, LogKind::Decades(k));
            }
        }
        let mut v = Vec::new();
        for e in (la.floor() as i32)..=(lb.ceil() as i32) {
            for m in [1.0, 2.0, 5.0] {
                let x = m * 10f64.powi(e);
                if self.contains(x) {
                    v.push(x);
                }
            }
        }
        if v.len() >= 2 && v.len() <= max_n {
            return (v, LogKind::Mantissas);
        }
        let (v, step) = linear_ticks(self.lo, self.hi, max_n);
        (v, LogKind::Linear(step))
    }

    /// Tick label for `v`, with a precision suited to the tick spacing.
    pub(crate) fn label(&self, v: f64) -> String {
        match self.scale {
            AxisScale::Linear => {
                let step = self.linear_step(self.max_ticks);
                format_with_step(v, step, self.lo.abs().max(self.hi.abs()))
            }
            AxisScale::Log => {
                let wide = self.hi / self.lo >= 999.0;
                let e = v.log10().round();
                let is_decade = (v / 10f64.powf(e) - 1.0).abs() < 1e-9;
                if is_decade && (wide || !(-3.0..=4.0).contains(&e)) {
                    format!("10{}", superscript(e as i64))
                } else {
                    format_plain(v)
                }
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum LogKind {
    Decades(usize),
    Mantissas,
    Linear(f64),
}

/// `(min, max)` of the finite values (positive ones on a log axis).
pub(crate) fn finite_range<I: IntoIterator<Item = f64>>(
    values: I,
    scale: AxisScale,
) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values {
        if v.is_finite() && (scale == AxisScale::Linear || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

fn mantissa(step: f64) -> f64 {
    step / 10f64.powf(step.log10().floor())
}

/// Nice linear ticks in `[lo, hi]` and their step.
fn linear_ticks(lo: f64, hi: f64, max_n: usize) -> (Vec<f64>, f64) {
    let span = hi - lo;
    let raw = span / max_n.max(1) as f64;
    let mut e = raw.log10().floor();
    let mut step = f64::NAN;
    'search: for _ in 0..3 {
        for m in [1.0, 2.0, 5.0, 10.0] {
            let s = m * 10f64.powf(e);
            if s >= raw * (1.0 - 1e-12) {
                let n = ticks_with_step(lo, hi, s).len();
                if n <= max_n.max(2) {
                    step = s;
                    break 'search;
                }
            }
        }
        e += 1.0;
    }
    if !step.is_finite() || step <= 0.0 {
        return (vec![lo, hi], span);
    }
    (ticks_with_step(lo, hi, step), step)
}

/// Multiples of `step` inside `[lo, hi]` (snapped to the grid so 0 prints as 0).
fn ticks_with_step(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let usable = step > 0.0 && step.is_finite();
    if !usable {
        return Vec::new();
    }
    let tol = step * 1e-9;
    let first = ((lo - tol) / step).ceil();
    let last = ((hi + tol) / step).floor();
    // Multiples must be exactly representable counts (|k| < 2⁵³) and few (< 10⁵): anything
    // else (an axis of 10³⁰⁰ with a step of 1, or rounding at extreme magnitudes) has no
    // usable ticks.
    let sane = first.is_finite() && last.is_finite() && first.abs() < 9e15 && last.abs() < 9e15;
    if !sane || last - first > 1e5 {
        return Vec::new();
    }
    let (first, last) = (first as i64, last as i64);
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < tol {
                0.0
            } else {
                v
            }
        })
        .collect()
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// Exponent in superscript digits, with a superscript minus (U+207B).
pub(crate) fn superscript(e: i64) -> String {
    let mut s = String::new();
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        let d = c.to_digit(10).unwrap_or(0) as usize;
        s.push(SUPERSCRIPT[d]);
    }
    s
}

/// Replaces an ASCII leading hyphen by a true minus sign.
fn typographic_minus(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

/// Label of a tick at `v` on a grid of spacing `step`; scientific (m×10ⁿ) when the axis
/// magnitude is ≥ 10⁶ or < 10⁻³.
fn format_with_step(v: f64, step: f64, magnitude: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if !(1e-3..1e6).contains(&magnitude) {
        let e = magnitude.log10().floor();
        let scale = 10f64.powf(e);
        let digits = (-(step / scale).log10().floor()).max(0.0) as usize;
        let m = format!("{:.*}", digits, v / scale);
        return typographic_minus(format!("{m}×10{}", superscript(e as i64)));
    }
    let digits = (-(step.log10().floor())).max(0.0) as usize;
    typographic_minus(format!("{:.*}", digits, v))
}

/// Shortest plain decimal for a 1-significant-digit value like 0.002 or 5000.
fn format_plain(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return typographic_minus(format!("{v}"));
    }
    if !(1e-4..1e5).contains(&v) {
        let e = v.log10().floor();
        let m = v / 10f64.powf(e);
        let m = format!("{:.1}", m);
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}×10{}", superscript(e as i64));
    }
    let digits = (-(v.log10().floor())).max(0.0) as usize + 1;
    let s = format!("{:.*}", digits, v);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    typographic_minus(s)
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = self.fraction(*value);
        let span = f64::from(limit.1) - f64::from(limit.0);
        (f64::from(limit.0) + t * span).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        match hint.weight() {
            KeyPointWeight::Bold => self.major_ticks(self.max_ticks.min(hint.max_num_points())),
            KeyPointWeight::Any => self.minor_ticks(
                self.max_ticks.min(hint.bold_points()),
                hint.max_num_points().max(10 * self.max_ticks),
            ),
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Axis {
    fn format(value: &f64) -> String {
        format_plain(*value)
    }

    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Ticks are multiples of a {1,2,5}·10ᵏ step inside the range; checked by hand for 0..10.
    #[test]
    fn linear_ticks_are_nice() {
        let a = Axis::new(0.0, 10.0, AxisScale::Linear);
        assert_eq!(a.major_ticks(6), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(a.major_ticks(11).len(), 11);
        let b = Axis::new(-3.3, 7.1, AxisScale::Linear);
        assert_eq!(b.major_ticks(6), vec![-2.0, 0.0, 2.0, 4.0, 6.0]);
        assert_eq!(b.label(-2.0), "\u{2212}2");
    }

    // 1e-15..1 has 16 decades: at most 6 labels → every third decade, 10⁰ included.
    #[test]
    fn log_ticks_thin_decades() {
        let a = Axis::new(1e-15, 1.0, AxisScale::Log);
        let t = a.major_ticks(6);
        assert_eq!(t.len(), 6);
        assert!(t.iter().any(|&v| (v - 1.0).abs() < 1e-12));
        assert_eq!(a.label(1e-15), "10⁻¹⁵");
        assert_eq!(a.label(1.0), "10⁰");
    }

    // A log axis inside one decade (2..8) gets 2, 5 as ticks.
    #[test]
    fn narrow_log_axis_uses_mantissas() {
        let a = Axis::new(1.5, 8.0, AxisScale::Log);
        assert_eq!(a.major_ticks(6), vec![2.0, 5.0]);
        assert_eq!(a.label(5.0), "5");
    }

    // fraction() is the closed-form map; at the geometric mean of a log axis it is 1/2.
    #[test]
    fn fraction_matches_closed_form() {
        let a = Axis::new(1e-2, 1e2, AxisScale::Log);
        assert!((a.fraction(1.0) - 0.5).abs() < 1e-12);
        let b = Axis::new(-1.0, 3.0, AxisScale::Linear);
        assert!((b.fraction(0.0) - 0.25).abs() < 1e-12);
        assert_eq!(a.fraction(-1.0), -4.0);
        assert_eq!(b.fraction(f64::NAN), -4.0);
    }

    // Phase axis −200°..10° with a 90° step: ticks −180, −90, 0.
    #[test]
    fn fixed_step_ticks() {
        let a = Axis::new(-200.0, 10.0, AxisScale::Linear).with_step(90.0);
        assert_eq!(a.major_ticks(7), vec![-180.0, -90.0, 0.0]);
        let b = Axis::new(0.5, 16.5, AxisScale::Linear)
            .with_step(1.0)
            .with_ticks(20);
        assert_eq!(b.major_ticks(20).len(), 16);
        assert_eq!(b.label(3.0), "3");
    }

    // Infinite and NaN limits never reach the tick arithmetic.
    #[test]
    fn limits_are_bounded() {
        let a = Axis::new(f64::NEG_INFINITY, f64::INFINITY, AxisScale::Linear);
        assert!(a.lo().is_finite() && a.hi().is_finite() && a.hi() > a.lo());
        let b = Axis::new(-5.0, f64::INFINITY, AxisScale::Log);
        assert!(b.lo() > 0.0 && b.hi().is_finite());
        let c = Axis::new(f64::NAN, f64::NAN, AxisScale::Linear);
        assert!(c.hi() > c.lo());
        assert!(a.major_ticks(7).len() <= 7);
        assert!(b.major_ticks(7).len() <= 7);
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        let a = Axis::new(5.0, 5.0, AxisScale::Linear);
        assert!(a.lo() < 5.0 && a.hi() > 5.0);
        let b = Axis::new(3.0, 3.0, AxisScale::Log);
        assert!((b.hi() / b.lo() - 10.0).abs() < 1e-9);
    }

    #[test]
    fn scientific_labels_for_large_values() {
        let a = Axis::new(0.0, 8e7, AxisScale::Linear);
        assert_eq!(a.label(2e7), "2×10⁷");
        let b = Axis::new(0.0, 0.5, AxisScale::Linear);
        assert_eq!(b.label(0.1), "0.1");
    }
}
