//! One-call band-energy analysis from a serde configuration (for the CLI and
//! model files): optional resampling to the analysis rate, then the wavelet
//! packet band energies. The defaults are the seed paper's §3.4 settings: resample
//! to 1024 Hz, `db44`, level 4, `symmetric` (MATLAB's default `dwtmode`),
//! frequency order — 16 bands of 32 Hz.

use serde::{Deserialize, Serialize};

use crate::bands::{band_energies_with, BandEnergies, BandOrder};
use crate::error::{check_rate, Result};
use crate::mode::ExtensionMode;
use crate::packet::PacketWorkspace;
use crate::resample::{resample_factors, resample_poly};
use crate::wavelet::Wavelet;

/// Settings of a band-energy analysis. Every field has the paper's default, so
/// an empty TOML table / JSON object is valid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BandConfig {
    /// Wavelet name for [`Wavelet::from_name`] (default `db44`).
    pub wavelet: String,
    /// Decomposition level (default 4 → 16 bands).
    pub level: usize,
    /// Boundary extension (default `symmetric`).
    pub mode: ExtensionMode,
    /// Order of the returned bands (default `frequency`).
    pub order: BandOrder,
    /// Analysis rate in Hz; the record is resampled to it with
    /// [`crate::resample_to`]'s factors unless it already has that rate.
    /// `None`: analyse at the input rate. Default `Some(1024.0)`.
    pub analysis_fs_hz: Option<f64>,
}

impl Default for BandConfig {
    fn default() -> Self {
        Self {
            wavelet: "db44".to_string(),
            level: 4,
            mode: ExtensionMode::Symmetric,
            order: BandOrder::Frequency,
            analysis_fs_hz: Some(1024.0),
        }
    }
}

/// Result of [`analyse_bands`]: the band energies plus how the record was resampled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandAnalysis {
    /// Input rate in Hz.
    pub fs_in_hz: f64,
    /// Interpolation factor used (1 if not resampled).
    pub up: usize,
    /// Decimation factor used (1 if not resampled).
    pub down: usize,
    /// Number of samples analysed (after resampling).
    pub n_samples: usize,
    /// The band energies; `energies.fs_hz` is the analysis rate fs_in·up/down.
    pub energies: BandEnergies,
}

/// Resamples (if configured) and computes the band energies of `x` sampled at
/// `fs_in_hz`.
///
/// ```
/// use rotordyn_wavelet::{analyse_bands, BandConfig};
/// let fs = 2048.0;
/// let x: Vec<f64> = (0..8192).map(|i| (std::f64::consts::TAU * 100.0 * i as f64 / fs).sin()).collect();
/// let a = analyse_bands(&x, fs, &BandConfig::default())?;
/// assert_eq!((a.up, a.down, a.energies.fs_hz), (1, 2, 1024.0));
/// assert_eq!(a.energies.bands.len(), 16);
/// // 100 Hz lies in band 4 (96..128 Hz), which holds most of the energy.
/// let top = a.energies.bands.iter().max_by(|p, q| p.ratio.total_cmp(&q.ratio)).unwrap();
/// assert_eq!(top.index, 4);
/// # Ok::<(), rotordyn_wavelet::WaveletError>(())
/// ```
///
/// # Errors
/// Any error of [`Wavelet::from_name`], [`resample_factors`], [`resample_poly`]
/// and [`band_energies_with`].
pub fn analyse_bands(x: &[f64], fs_in_hz: f64, config: &BandConfig) -> Result<BandAnalysis> {
    check_rate(fs_in_hz, "fs_in_hz")?;
    let wavelet = Wavelet::from_name(&config.wavelet)?;
    let (up, down) = match config.analysis_fs_hz {
        Some(fs_out) => resample_factors(fs_in_hz, fs_out)?,
        None => (1, 1),
    };
    let resampled;
    let samples: &[f64] = if up == down {
        x
    } else {
        resampled = resample_poly(x, up, down)?;
        &resampled
    };
    let fs = fs_in_hz * up as f64 / down as f64;
    let energies = band_energies_with(
        &mut PacketWorkspace::new(),
        samples,
        &wavelet,
        config.level,
        config.mode,
        fs,
        config.order,
    )?;
    Ok(BandAnalysis {
        fs_in_hz,
        up,
        down,
        n_samples: samples.len(),
        energies,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Defaults are the paper's settings; an empty JSON object deserialises to them;
    /// unknown keys are rejected (typos in model files must not pass silently).
    fn from_map(
        entries: Vec<(&'static str, &'static str)>,
    ) -> std::result::Result<BandConfig, String> {
        // serde's value deserializer stands in for TOML/JSON (no format crate in
        // [dependencies]).
        use serde::de::value::{Error, MapDeserializer};
        let de = MapDeserializer::<_, Error>::new(entries.into_iter());
        BandConfig::deserialize(de).map_err(|e| e.to_string())
    }

    #[test]
    fn defaults_and_serde() {
        let c = from_map(vec![]).unwrap();
        assert_eq!(c, BandConfig::default());
        assert_eq!((c.wavelet.as_str(), c.level), ("db44", 4));
        assert_eq!(c.analysis_fs_hz, Some(1024.0));
        let c = from_map(vec![("wavelet", "db10"), ("mode", "periodization")]).unwrap();
        assert_eq!(
            (c.wavelet.as_str(), c.mode),
            ("db10", ExtensionMode::Periodization)
        );
        let e = from_map(vec![("wavelett", "db10")]).unwrap_err();
        assert!(e.contains("unknown field"), "{e}");
    }

    #[test]
    fn no_resampling_when_rates_match() {
        let x: Vec<f64> = (0..256).map(|i| (0.3 * i as f64).sin()).collect();
        let a = analyse_bands(&x, 1024.0, &BandConfig::default()).unwrap();
        assert_eq!((a.up, a.down, a.n_samples), (1, 1, 256));
        let cfg = BandConfig {
            analysis_fs_hz: None,
            ..BandConfig::default()
        };
        let b = analyse_bands(&x, 500.0, &cfg).unwrap();
        assert_eq!(b.energies.fs_hz, 500.0);
        let bad = BandConfig {
            wavelet: "sym4".into(),
            ..BandConfig::default()
        };
        assert!(analyse_bands(&x, 1024.0, &bad).is_err());
    }
}
