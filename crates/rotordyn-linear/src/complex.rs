//! A plain serde complex number for results.

use faer::c64;
use serde::{Deserialize, Serialize};

/// Complex amplitude `re + i·im` as plain data (the phasor of `Re(z·e^{iΩt})`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComplexValue {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl ComplexValue {
    /// Modulus |z|.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// Argument arg z (rad), in (−π, π].
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }
}

impl From<c64> for ComplexValue {
    fn from(z: c64) -> Self {
        ComplexValue { re: z.re, im: z.im }
    }
}

impl From<ComplexValue> for c64 {
    fn from(z: ComplexValue) -> Self {
        c64::new(z.re, z.im)
    }
}
