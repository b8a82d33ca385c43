//! Floquet multipliers: the eigenvalues μ of the monodromy matrix Φ.
//!
//! A periodic orbit of the forced (non-autonomous) system is
//! asymptotically stable when every |μ| < 1. It loses stability when a
//! multiplier leaves the unit circle: through +1 (cyclic fold, the branch
//! turns back in the parameter), through −1 (period doubling: a period-2nT
//! orbit branches off) or as a complex pair e^{±iθ} (Neimark–Sacker: a
//! torus, quasi-periodic motion). The *critical* multiplier is the one of
//! largest modulus; its type is read from where it sits in the plane.
//!
//! Test functions (used by the continuation to detect the three
//! bifurcations; each changes sign where its bifurcation happens):
//!
//! ```text
//! ψ_fold = Π_i (μ_i − 1) = det(Φ − I)
//! ψ_pd   = Π_i (μ_i + 1) = det(Φ + I)
//! ψ_ns   = Π_{complex pairs} (|μ|² − 1)
//! ```
//!
//! (complex pairs contribute |μ ∓ 1|² > 0 to the first two, so those
//! change sign only with real multipliers). Each product is computed as a
//! sign and a sum of log-moduli and returned as sign · exp(mean log), which
//! keeps the sign and stays finite for 2n factors.

use faer::Mat;
use serde::{Deserialize, Serialize};

/// One Floquet multiplier μ = re + i·im (–).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Multiplier {
    pub re: f64,
    pub im: f64,
}

impl Multiplier {
    /// |μ|.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// How the critical multiplier sits (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CriticalType {
    /// Real and positive: crossing +1 is a cyclic fold.
    Fold,
    /// Real and negative: crossing −1 is a period doubling.
    PeriodDoubling,
    /// A complex pair: crossing the unit circle is a Neimark–Sacker point.
    NeimarkSacker,
}

/// The multipliers of an orbit and what they say.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Floquet {
    /// All multipliers, largest modulus first (ties: larger real part
    /// first, then positive imaginary part first).
    pub multipliers: Vec<Multiplier>,
    /// max |μ| < 1.
    pub stable: bool,
    /// Type of the largest multiplier.
    pub critical: CriticalType,
    /// ψ_fold, ψ_pd, ψ_ns (see the module docs).
    pub test_functions: [f64; 3],
}

/// A multiplier counts as real when |Im μ| ≤ this × max(1, |μ|): faer
/// returns exact conjugate pairs, and the real ones with zero imaginary
/// part, so any threshold well above rounding works.
const REAL_TOL: f64 = 1e-10;

impl Floquet {
    /// The multipliers of the monodromy matrix `phi` (faer's real
    /// Schur-based eigenvalues). `None` when the eigenvalue solver fails.
    pub fn of(phi: &Mat<f64>) -> Option<Self> {
        let ev = phi.eigenvalues().ok()?;
        let mut mu: Vec<Multiplier> = ev
            .iter()
            .map(|z| Multiplier { re: z.re, im: z.im })
            .collect();
        mu.sort_by(|a, b| {
            b.modulus()
                .total_cmp(&a.modulus())
                .then(b.re.total_cmp(&a.re))
                .then(b.im.total_cmp(&a.im))
        });
        Some(Self::from_multipliers(mu))
    }

    /// Classification and test functions of given multipliers (sorted as
    /// in [`Self::multipliers`]).
    pub fn from_multipliers(mu: Vec<Multiplier>) -> Self {
        let is_real = |m: &Multiplier| m.im.abs() <= REAL_TOL * m.modulus().max(1.0);
        let lead = mu
            .first()
            .copied()
            .unwrap_or(Multiplier { re: 0.0, im: 0.0 });
        let critical = if !is_real(&lead) {
            CriticalType::NeimarkSacker
        } else if lead.re >= 0.0 {
            CriticalType::Fold
        } else {
            CriticalType::PeriodDoubling
        };
        let stable = lead.modulus() < 1.0;
        let prod = |f: &dyn Fn(&Multiplier) -> Option<f64>| {
            let (mut neg, mut logs, mut count) = (false, 0.0, 0usize);
            for m in &mu {
                if let Some(v) = f(m) {
                    neg ^= v < 0.0;
                    logs += v.abs().ln();
                    count += 1;
                }
            }
            let mag = if count == 0 {
                1.0
            } else {
                (logs / count as f64).exp()
            };
            if neg {
                -mag
            } else {
                mag
            }
        };
        // real multipliers: the factor μ − 1; a complex pair: |μ − 1|² > 0
        // (taken once per member as |μ − 1|)
        let fold = prod(&|m| {
            Some(if is_real(m) {
                m.re - 1.0
            } else {
                (m.re - 1.0).hypot(m.im)
            })
        });
        let pd = prod(&|m| {
            Some(if is_real(m) {
                m.re + 1.0
            } else {
                (m.re + 1.0).hypot(m.im)
            })
        });
        let ns = prod(&|m| (!is_real(m) && m.im > 0.0).then_some(m.re * m.re + m.im * m.im - 1.0));
        Self {
            multipliers: mu,
            stable,
            critical,
            test_functions: [fold, pd, ns],
        }
    }

    /// Largest |μ|.
    pub fn leading_modulus(&self) -> f64 {
        self.multipliers.first().map_or(0.0, Multiplier::modulus)
    }
}
