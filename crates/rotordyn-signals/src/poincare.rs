//! Once-per-revolution Poincaré sections.
//!
//! **Simulated series** with an integer number s of steps per revolution: the section
//! is the exact samples P_k = x\[o + k s\], k = 0, 1, …, o the phase offset in steps
//! (o = 0 … s−1 selects the shaft angle 2π o / s after the first sample). No
//! interpolation, so a period-n motion gives exactly n distinct points up to the
//! integration error.
//!
//! **Measured series** (f_s / f_rev not an integer): the section is interpolated at
//! the once-per-revolution instants t_k (from a tachometer, [`tach_instants`], or
//! t_k = t_0 + k/f_rev) by the 4-point Lagrange cubic through the samples around t_k
//! (error O(h⁴ x'''')), which also gives ẋ(t_k) from the cubic's derivative
//! (error O(h³)). Time origin t = 0 at sample 0.

use crate::error::{check_finite, check_positive, Result, SignalError};
use serde::{Deserialize, Serialize};

/// A Poincaré section: the section values of the displacement and, when known, of the
/// velocity at the same instants (phase plane (y, ẏ)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct PoincareSection {
    /// Displacement at each section instant, signal units.
    pub x: Vec<f64>,
    /// Velocity at the same instants, signal units per second (None: 1-D section).
    pub v: Option<Vec<f64>>,
}

impl PoincareSection {
    /// Number of section points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Keeps only the last `n` points (drops the earliest, transient-most ones).
    pub fn tail(&self, n: usize) -> PoincareSection {
        let start = self.x.len().saturating_sub(n);
        PoincareSection {
            x: self.x[start..].to_vec(),
            v: self.v.as_ref().map(|v| v[start.min(v.len())..].to_vec()),
        }
    }
}

fn check_spr(steps_per_rev: usize, offset: usize, len: usize) -> Result<()> {
    if steps_per_rev == 0 {
        return Err(SignalError::InvalidArgument {
            name: "steps_per_rev",
            value: 0.0,
            allowed: "≥ 1",
        });
    }
    if offset >= len.max(1) {
        return Err(SignalError::InvalidArgument {
            name: "offset",
            value: offset as f64,
            allowed: "< series length (normally 0 … steps_per_rev−1)",
        });
    }
    Ok(())
}

/// Exact once-per-revolution samples x\[offset + k·steps_per_rev\].
pub fn poincare(x: &[f64], steps_per_rev: usize, offset: usize) -> Result<Vec<f64>> {
    check_spr(steps_per_rev, offset, x.len())?;
    Ok(x.iter()
        .skip(offset)
        .step_by(steps_per_rev)
        .copied()
        .collect())
}

/// Exact once-per-revolution phase-plane points (x, v) at the same indices.
pub fn poincare_2d(
    x: &[f64],
    v: &[f64],
    steps_per_rev: usize,
    offset: usize,
) -> Result<Vec<[f64; 2]>> {
    if x.len() != v.len() {
        return Err(SignalError::LengthMismatch {
            what: "Poincaré x vs velocity",
            a: x.len(),
            b: v.len(),
        });
    }
    check_spr(steps_per_rev, offset, x.len())?;
    Ok(x.iter()
        .zip(v)
        .skip(offset)
        .step_by(steps_per_rev)
        .map(|(&a, &b)| [a, b])
        .collect())
}

/// Value and time derivative at `t_s` of the 4-point Lagrange cubic through the
/// samples of `x` (sampled at `fs_hz`, t = 0 at sample 0) around `t_s`. None when
/// `t_s` lies outside [0, (N−1)/f_s] or N < 4.
pub fn interpolate_cubic(x: &[f64], fs_hz: f64, t_s: f64) -> Option<(f64, f64)> {
    let n = x.len();
    if n < 4 {
        return None;
    }
    let u = t_s * fs_hz;
    if !(u >= 0.0 && u <= (n - 1) as f64) {
        return None;
    }
    let i1 = (u.floor() as usize).clamp(1, n - 3);
    let i0 = i1 - 1;
    let s = u - i1 as f64; // stencil nodes at −1, 0, 1, 2
    let (y0, y1, y2, y3) = (x[i0], x[i1], x[i1 + 1], x[i1 + 2]);
    let l0 = -s * (s - 1.0) * (s - 2.0) / 6.0;
    let l1 = (s + 1.0) * (s - 1.0) * (s - 2.0) / 2.0;
    let l2 = -(s + 1.0) * s * (s - 2.0) / 2.0;
    let l3 = (s + 1.0) * s * (s - 1.0) / 6.0;
    let d0 = -(3.0 * s * s - 6.0 * s + 2.0) / 6.0;
    let d1 = (3.0 * s * s - 4.0 * s - 1.0) / 2.0;
    let d2 = -(3.0 * s * s - 2.0 * s - 2.0) / 2.0;
    let d3 = (3.0 * s * s - 1.0) / 6.0;
    let val = l0 * y0 + l1 * y1 + l2 * y2 + l3 * y3;
    let der = (d0 * y0 + d1 * y1 + d2 * y2 + d3 * y3) * fs_hz;
    Some((val, der))
}

/// Section of a measured series at the given instants (s), by cubic interpolation;
/// instants outside the record are skipped. Returns displacement and velocity.
pub fn poincare_at_instants(x: &[f64], fs_hz: f64, instants_s: &[f64]) -> Result<PoincareSection> {
    check_positive("fs_hz", fs_hz)?;
    check_finite("Poincaré input", x)?;
    if x.len() < 4 {
        return Err(SignalError::TooShort {
            what: "interpolated Poincaré section",
            found: x.len(),
            needed: 4,
        });
    }
    let mut xs = Vec::with_capacity(instants_s.len());
    let mut vs = Vec::with_capacity(instants_s.len());
    for &t in instants_s {
        if let Some((a, b)) = interpolate_cubic(x, fs_hz, t) {
            xs.push(a);
            vs.push(b);
        }
    }
    Ok(PoincareSection { x: xs, v: Some(vs) })
}

/// Once-per-revolution instants t_k = t0 + (k + phase)/f_rev inside a record of
/// `n_samples` at `fs_hz`; `phase` ∈ [0, 1) is the section's shaft-angle offset in
/// revolutions.
pub fn uniform_instants(
    n_samples: usize,
    fs_hz: f64,
    rev_hz: f64,
    t0_s: f64,
    phase: f64,
) -> Result<Vec<f64>> {
    check_positive("fs_hz", fs_hz)?;
    check_positive("rev_hz", rev_hz)?;
    if rev_hz > fs_hz {
        return Err(SignalError::InvalidArgument {
            name: "rev_hz",
            value: rev_hz,
            allowed: "≤ fs_hz (at least one sample per revolution)",
        });
    }
    let t_end = n_samples.saturating_sub(1) as f64 / fs_hz;
    let mut out = Vec::new();
    let mut k = 0.0;
    loop {
        let t = t0_s + (k + phase) / rev_hz;
        if t > t_end + 1e-12 / fs_hz {
            break;
        }
        if t >= 0.0 {
            out.push(t);
        }
        k += 1.0;
    }
    Ok(out)
}

/// Rising edges of a key-phasor / tachometer pulse train: instants (s, t = 0 at sample
/// 0) where `tach` crosses `threshold` upwards, located by linear interpolation between
/// the two samples. To reject chatter an edge re-arms only after the signal has fallen
/// below `threshold − hysteresis`. Default threshold: midpoint of min and max;
/// hysteresis: 10 % of the range.
pub fn tach_instants(tach: &[f64], fs_hz: f64, threshold: Option<f64>) -> Result<Vec<f64>> {
    check_positive("fs_hz", fs_hz)?;
    check_finite("tachometer", tach)?;
    let max = tach.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = tach.iter().cloned().fold(f64::INFINITY, f64::min);
    let th = threshold.unwrap_or(0.5 * (max + min));
    let hyst = 0.1 * (max - min);
    let mut armed = tach.first().is_some_and(|&v| v < th);
    let mut out = Vec::new();
    for i in 1..tach.len() {
        let (a, b) = (tach[i - 1], tach[i]);
        if !armed {
            if b < th - hyst || (hyst == 0.0 && b < th) {
                armed = true;
            }
            continue;
        }
        if a < th && b >= th {
            let frac = (th - a) / (b - a);
            out.push((i as f64 - 1.0 + frac) / fs_hz);
            armed = false;
        }
    }
    Ok(out)
}

/// Instants at shaft phase `phase` ∈ [0, 1) revolutions after each tachometer edge,
/// linearly interpolated within each revolution: t = t_k + phase·(t_{k+1} − t_k).
pub fn phased_instants(edges_s: &[f64], phase: f64) -> Vec<f64> {
    edges_s
        .windows(2)
        .map(|w| w[0] + phase * (w[1] - w[0]))
        .collect()
}
