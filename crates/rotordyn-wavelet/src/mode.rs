//! Signal extension modes at the record boundaries (MATLAB `dwtmode` / pywt `Modes`).
//!
//! For a record x[0..n) and a filter of length L:
//! * `Symmetric` (MATLAB `sym`, pywt `symmetric`, the MATLAB default): half-point
//!   symmetric extension `… x1 x0 | x0 x1 … x_{n−1} | x_{n−1} x_{n−2} …` by L−1 on
//!   each side, repeated for records shorter than the filter
//!   (index i ↦ k = i mod 2n, k ≥ n ⇒ 2n−1−k). Output length ⌊(n+L−1)/2⌋.
//! * `Periodization` (MATLAB `per`, pywt `periodization`): odd records get their
//!   last sample repeated once, then periodic extension by L/2; output length
//!   ⌈n/2⌉; an orthogonal transform for even n (Parseval holds).
//! * `Zero` (MATLAB `zpd`, pywt `zero`): zeros, by L−1, output as `Symmetric`.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::WaveletError;

/// Boundary extension used by each DWT step. See the module docs for the maths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ExtensionMode {
    /// Half-point symmetric (MATLAB `sym`, pywt `symmetric`); the default.
    #[default]
    Symmetric,
    /// Periodic after making the length even (MATLAB `per`, pywt `periodization`).
    Periodization,
    /// Zero padding (MATLAB `zpd`, pywt `zero`).
    Zero,
}

impl ExtensionMode {
    /// The pywt name (`symmetric`, `periodization`, `zero`).
    pub fn pywt_name(self) -> &'static str {
        match self {
            Self::Symmetric => "symmetric",
            Self::Periodization => "periodization",
            Self::Zero => "zero",
        }
    }

    /// The MATLAB `dwtmode` name (`sym`, `per`, `zpd`).
    pub fn matlab_name(self) -> &'static str {
        match self {
            Self::Symmetric => "sym",
            Self::Periodization => "per",
            Self::Zero => "zpd",
        }
    }
}

impl fmt::Display for ExtensionMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.pywt_name())
    }
}

impl FromStr for ExtensionMode {
    type Err = WaveletError;

    /// Accepts the pywt and the MATLAB names, case-insensitive.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "symmetric" | "sym" | "symh" => Ok(Self::Symmetric),
            "periodization" | "per" => Ok(Self::Periodization),
            "zero" | "zpd" => Ok(Self::Zero),
            _ => Err(WaveletError::UnknownMode {
                name: s.to_string(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in [
            ExtensionMode::Symmetric,
            ExtensionMode::Periodization,
            ExtensionMode::Zero,
        ] {
            assert_eq!(m.pywt_name().parse::<ExtensionMode>().unwrap(), m);
            assert_eq!(m.matlab_name().parse::<ExtensionMode>().unwrap(), m);
        }
        assert!(matches!(
            "reflect".parse::<ExtensionMode>(),
            Err(WaveletError::UnknownMode { .. })
        ));
        assert_eq!(ExtensionMode::default(), ExtensionMode::Symmetric);
    }
}
