//! Band energies of the terminal wavelet packet nodes (the paper's §3.4 feature).
//!
//! For the level-j tree of a record sampled at fs:
//!
//! * energy of node p: E_p = Σ_i c_p[i]² (sum of squared coefficients, units of x²);
//! * ratio r_p = E_p / Σ_q E_q (the 2^j ratios sum to 1; MATLAB `wenergy(T)` is
//!   100·r in natural order);
//! * frequency order (Gray code): after each down-sampling the high-pass branch is
//!   spectrally mirrored, so frequency band f (0-based, lowest first) is natural
//!   node p = f XOR (f >> 1), and conversely f = inverse Gray code of p;
//! * band f covers [f·B, (f+1)·B] Hz with B = (fs/2)/2^j (32 Hz for fs = 1024 Hz,
//!   j = 4). These are the nominal ideal-filter limits; real filters leak into
//!   neighbours (reference README §2.4).
//!
//! Energies are accumulated on coefficients scaled by an exact power of two
//! (chosen from max|x|), so the ratios neither overflow nor underflow for any
//! finite record; the scaling is exact and does not change a single bit of the
//! ratios otherwise.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::{check_rate, Result, WaveletError};
use crate::mode::ExtensionMode;
use crate::packet::PacketWorkspace;
use crate::wavelet::Wavelet;

/// Order of [`BandEnergies::bands`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BandOrder {
    /// Increasing frequency: band 1 = 0..B Hz (pywt `get_level(.., 'freq')`,
    /// MATLAB `wpfrqord`); the paper's Table 1 order. Default.
    #[default]
    Frequency,
    /// Natural (Paley) node order: MATLAB `leaves`/`wenergy`, pywt `'natural'`.
    Natural,
}

impl fmt::Display for BandOrder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Frequency => "frequency",
            Self::Natural => "natural",
        })
    }
}

impl FromStr for BandOrder {
    type Err = WaveletError;

    /// `frequency`/`freq` or `natural`/`paley`, case-insensitive.
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "frequency" | "freq" => Ok(Self::Frequency),
            "natural" | "paley" => Ok(Self::Natural),
            _ => Err(WaveletError::UnknownOrder {
                name: s.to_string(),
            }),
        }
    }
}

/// One terminal band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// 1-based frequency-ordered band number, as in the paper (band 1 = lowest).
    pub index: usize,
    /// 0-based natural (Paley) node index p at the decomposition level — the
    /// MATLAB node (level, p) and the position in `leaves`/`wenergy`.
    pub natural_index: usize,
    /// Node path, `a`/`d` letters from the root (e.g. `aada`).
    pub path: String,
    /// Nominal lower band edge in Hz.
    pub f_lo_hz: f64,
    /// Nominal upper band edge in Hz.
    pub f_hi_hz: f64,
    /// Σ c² over the node's coefficients (units of x²). May be +∞ only if the
    /// record's energy itself exceeds the f64 range.
    pub energy: f64,
    /// energy / Σ energies (dimensionless; the ratios sum to 1).
    pub ratio: f64,
}

/// Band energies of one record. Plain serde data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandEnergies {
    /// 2^level bands in `order`.
    pub bands: Vec<Band>,
    /// Σ of the band energies (coefficient energy; equals `signal_energy` for
    /// `periodization` with n divisible by 2^level, exceeds it for the redundant
    /// `symmetric`/`zero` modes).
    pub total_energy: f64,
    /// Σ x² of the input record.
    pub signal_energy: f64,
    /// Sampling rate in Hz.
    pub fs_hz: f64,
    /// Decomposition level.
    pub level: usize,
    /// Wavelet name.
    pub wavelet: String,
    /// Extension mode.
    pub mode: ExtensionMode,
    /// Order of `bands`.
    pub order: BandOrder,
}

impl BandEnergies {
    /// The band with 1-based frequency index `index` (whatever `order` is).
    pub fn band(&self, index: usize) -> Option<&Band> {
        self.bands.iter().find(|b| b.index == index)
    }

    /// The ratios in the stored order.
    pub fn ratios(&self) -> Vec<f64> {
        self.bands.iter().map(|b| b.ratio).collect()
    }

    /// MATLAB `wenergy(wpdec(x, level, w))` equivalent: 100·ratio in natural
    /// (Paley) order, whatever `order` is (sums to 100).
    pub fn wenergy_percent(&self) -> Vec<f64> {
        let mut out = vec![0.0; self.bands.len()];
        for b in &self.bands {
            if let Some(slot) = out.get_mut(b.natural_index) {
                *slot = 100.0 * b.ratio;
            }
        }
        out
    }

    /// The energies in the stored order.
    pub fn energies(&self) -> Vec<f64> {
        self.bands.iter().map(|b| b.energy).collect()
    }
}

/// Natural (Paley) node index of 0-based frequency band f: the Gray code f ^ (f >> 1).
pub fn natural_index_of_band(f: usize) -> usize {
    f ^ (f >> 1)
}

/// 0-based frequency band of natural node p: the inverse Gray code
/// (p ^ p>>1 ^ p>>2 ^ …); MATLAB `wpfrqord`.
pub fn band_of_natural_index(p: usize) -> usize {
    let mut f = p;
    let mut s = p >> 1;
    while s != 0 {
        f ^= s;
        s >>= 1;
    }
    f
}

fn path_of(p: usize, level: usize) -> String {
    (0..level)
        .rev()
        .map(|b| if (p >> b) & 1 == 0 { 'a' } else { 'd' })
        .collect()
}

/// Level-`level` band energies and ratios of `x` sampled at `fs_hz` (allocating
/// wrapper around [`band_energies_with`]).
///
/// # Errors
/// As [`band_energies_with`].
pub fn band_energies(
    x: &[f64],
    wavelet: &Wavelet,
    level: usize,
    mode: ExtensionMode,
    fs_hz: f64,
    order: BandOrder,
) -> Result<BandEnergies> {
    band_energies_with(
        &mut PacketWorkspace::new(),
        x,
        wavelet,
        level,
        mode,
        fs_hz,
        order,
    )
}

/// Level-`level` band energies and ratios of `x` sampled at `fs_hz`, reusing `ws`.
///
/// The paper's feature is `band_energies_with(ws, x, &Wavelet::from_name("db44")?,
/// 4, ExtensionMode::Symmetric, 1024.0, BandOrder::Frequency)`.
///
/// # Errors
/// [`WaveletError::InvalidRate`] (fs ≤ 0 or not finite), [`WaveletError::EmptySignal`],
/// [`WaveletError::NonFiniteSample`], [`WaveletError::LevelZero`],
/// [`WaveletError::LevelTooDeep`], and [`WaveletError::ZeroEnergy`] for an
/// all-zero record (ratios would be 0/0; no NaN is ever returned).
pub fn band_energies_with(
    ws: &mut PacketWorkspace,
    x: &[f64],
    wavelet: &Wavelet,
    level: usize,
    mode: ExtensionMode,
    fs_hz: f64,
    order: BandOrder,
) -> Result<BandEnergies> {
    check_rate(fs_hz, "fs_hz")?;
    let leaves = ws.decompose(x, wavelet, level, mode)?;
    let max_abs = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if max_abs == 0.0 {
        return Err(WaveletError::ZeroEnergy { n: x.len() });
    }
    // Exact power-of-two scale s ≈ 1/max|x| (exponent clamped to the normal range).
    let e = max_abs.log2().round().clamp(-1000.0, 1000.0) as i32;
    let s = 2f64.powi(-e);
    let inv_s2 = 2f64.powi(2 * e);

    let n_bands = leaves.n_nodes();
    let scaled: Vec<f64> = leaves
        .nodes()
        .map(|c| c.iter().map(|v| (v * s) * (v * s)).sum::<f64>())
        .collect();
    let total_scaled: f64 = scaled.iter().sum();
    if !(total_scaled > 0.0 && total_scaled.is_finite()) {
        return Err(WaveletError::ZeroEnergy { n: x.len() });
    }
    let signal_energy = x.iter().map(|v| (v * s) * (v * s)).sum::<f64>() * inv_s2;
    let bw = 0.5 * fs_hz / n_bands as f64;
    let make = |p: usize| {
        let f = band_of_natural_index(p);
        Band {
            index: f + 1,
            natural_index: p,
            path: path_of(p, level),
            f_lo_hz: f as f64 * bw,
            f_hi_hz: (f + 1) as f64 * bw,
            energy: scaled[p] * inv_s2,
            ratio: scaled[p] / total_scaled,
        }
    };
    let bands: Vec<Band> = match order {
        BandOrder::Natural => (0..n_bands).map(make).collect(),
        BandOrder::Frequency => (0..n_bands)
            .map(|f| make(natural_index_of_band(f)))
            .collect(),
    };
    Ok(BandEnergies {
        bands,
        total_energy: total_scaled * inv_s2,
        signal_energy,
        fs_hz,
        level,
        wavelet: wavelet.name.clone(),
        mode,
        order,
    })
}

/// Largest level accepted by [`band_of_frequency`] (2^32 bands).
pub const MAX_BAND_LEVEL: usize = 32;

/// 1-based frequency-ordered band that holds `f_hz` at `level` for rate `fs_hz`.
///
/// Bands are half-open [f_lo, f_hi) with width B = (fs/2)/2^level, except that
/// f = fs/2 belongs to the last band. So with fs = 1024 Hz and level 4, 32 Hz is
/// band 2 and 512 Hz is band 16.
///
/// # Errors
/// [`WaveletError::InvalidRate`], [`WaveletError::LevelZero`],
/// [`WaveletError::InvalidParameter`] (level > [`MAX_BAND_LEVEL`]),
/// [`WaveletError::FrequencyOutOfRange`] (f < 0, f > fs/2 or not finite).
pub fn band_of_frequency(f_hz: f64, fs_hz: f64, level: usize) -> Result<usize> {
    check_rate(fs_hz, "fs_hz")?;
    if level == 0 {
        return Err(WaveletError::LevelZero);
    }
    if level > MAX_BAND_LEVEL {
        return Err(WaveletError::InvalidParameter {
            field: "level (max 32)",
            value: level as f64,
        });
    }
    let nyquist_hz = 0.5 * fs_hz;
    if !(f_hz >= 0.0 && f_hz <= nyquist_hz) {
        return Err(WaveletError::FrequencyOutOfRange {
            field: "f_hz",
            f_hz,
            nyquist_hz,
        });
    }
    let n_bands = 1usize << level;
    let idx = (f_hz / nyquist_hz * n_bands as f64).floor() as usize;
    Ok(idx.min(n_bands - 1) + 1)
}

/// The band holding a running-speed harmonic and its share of the energy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicBand {
    /// Running speed in rpm.
    pub speed_rpm: f64,
    /// Harmonic order (2 for 2X).
    pub harmonic: f64,
    /// harmonic · speed_rpm / 60, in Hz.
    pub frequency_hz: f64,
    /// The band (1-based frequency index, edges, energy and ratio).
    pub band: Band,
}

/// Band of the `harmonic`·X component (frequency harmonic·rpm/60 Hz) in `be` and
/// its energy share.
///
/// # Errors
/// [`WaveletError::InvalidParameter`] (rpm or harmonic not finite and > 0),
/// [`WaveletError::FrequencyOutOfRange`] (above fs/2).
pub fn harmonic_band(be: &BandEnergies, speed_rpm: f64, harmonic: f64) -> Result<HarmonicBand> {
    for (field, value) in [("speed_rpm", speed_rpm), ("harmonic", harmonic)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(WaveletError::InvalidParameter { field, value });
        }
    }
    let frequency_hz = harmonic * speed_rpm / 60.0;
    let index = band_of_frequency(frequency_hz, be.fs_hz, be.level).map_err(|e| match e {
        WaveletError::FrequencyOutOfRange {
            f_hz, nyquist_hz, ..
        } => WaveletError::FrequencyOutOfRange {
            field: "harmonic * speed_rpm / 60",
            f_hz,
            nyquist_hz,
        },
        other => other,
    })?;
    let band = be
        .band(index)
        .cloned()
        .ok_or(WaveletError::InvalidParameter {
            field: "band index (inconsistent BandEnergies)",
            value: index as f64,
        })?;
    Ok(HarmonicBand {
        speed_rpm,
        harmonic,
        frequency_hz,
        band,
    })
}

/// The 2X band (twice the running frequency) — the paper's looseness–rubbing
/// feature (§3.4: bands 2, 3, 4, 5 at 1000..4000 rpm with fs = 1024 Hz).
///
/// # Errors
/// As [`harmonic_band`].
pub fn two_x_band(be: &BandEnergies, speed_rpm: f64) -> Result<HarmonicBand> {
    harmonic_band(be, speed_rpm, 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tables from reference README §2.2 / wpd_cases.json `_meta.orders`.
    #[test]
    fn gray_code_tables() {
        let nat = [0, 1, 3, 2, 6, 7, 5, 4, 12, 13, 15, 14, 10, 11, 9, 8];
        let frq = [0, 1, 3, 2, 7, 6, 4, 5, 15, 14, 12, 13, 8, 9, 11, 10];
        for f in 0..16 {
            assert_eq!(natural_index_of_band(f), nat[f]);
            assert_eq!(band_of_natural_index(f), frq[f]);
        }
        for p in 0..4096 {
            assert_eq!(natural_index_of_band(band_of_natural_index(p)), p);
        }
        assert_eq!(path_of(2, 4), "aada");
    }

    /// The paper's §3.4 reading: 2X at 1000/2000/3000/4000 rpm (33.3, 66.7, 100,
    /// 133.3 Hz) falls in bands 2, 3, 4, 5 at fs = 1024 Hz, level 4 (32 Hz bands).
    #[test]
    fn paper_two_x_bands() {
        for (rpm, band) in [(1000.0, 2), (2000.0, 3), (3000.0, 4), (4000.0, 5)] {
            assert_eq!(
                band_of_frequency(2.0 * rpm / 60.0, 1024.0, 4).unwrap(),
                band
            );
        }
        assert_eq!(band_of_frequency(32.0, 1024.0, 4).unwrap(), 2);
        assert_eq!(band_of_frequency(0.0, 1024.0, 4).unwrap(), 1);
        assert_eq!(band_of_frequency(512.0, 1024.0, 4).unwrap(), 16);
        assert!(band_of_frequency(512.1, 1024.0, 4).is_err());
        assert!(band_of_frequency(-1.0, 1024.0, 4).is_err());
        assert!(band_of_frequency(f64::NAN, 1024.0, 4).is_err());
        assert!(band_of_frequency(10.0, 0.0, 4).is_err());
        assert!(band_of_frequency(10.0, 1024.0, 0).is_err());
    }
}
