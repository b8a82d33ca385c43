//! The `--certify` flag's values (`run`, `sweep`); the certificate's runs
//! are [`rotordyn_study::certify()`]'s.

pub use rotordyn_study::Certify;

/// The values of `--certify LEVEL`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum CertifyArg {
    /// No certificate: the verdict at Δt only.
    #[default]
    None,
    /// Convergence at Δt and Δt/2 (one more run at twice the steps).
    Dt,
    /// Convergence at Δt, Δt/2, Δt/4, persistence and the reference
    /// integrator (about 7.5 runs' worth of steps plus the reference run).
    Full,
}

impl From<CertifyArg> for Certify {
    fn from(a: CertifyArg) -> Certify {
        match a {
            CertifyArg::None => Certify::None,
            CertifyArg::Dt => Certify::Dt,
            CertifyArg::Full => Certify::Full,
        }
    }
}
