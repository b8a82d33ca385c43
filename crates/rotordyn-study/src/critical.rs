//! Critical speeds of a model over the range a user expects without
//! naming one: `rotordyn critical` and the Python `Model.critical`.
//!
//! A forward or backward critical speed is a speed Ω where a damped natural
//! frequency ω_d(Ω) of the linearised rotor crosses the synchronous line
//! ω = Ω ([`rotordyn_linear::critical_speeds`] root-finds each crossing of
//! the tracked modes). Gyroscopic stiffening moves a forward mode's
//! frequency up with speed, so its crossing can lie above 60·f (rpm) of its
//! frequency f at rest; the default range ends at 1.25 × 60·f of the highest
//! of the tracked modes ([`CriticalOptions::new`]'s `n_modes`) at rest,
//! which holds every crossing of the paper rotor and of ROSS's example rotor.

use crate::error::{Error, Result};
use crate::settings::rpm_to_rad_s;
use rotordyn_fe::{Linearization, RotorSystem};
use rotordyn_linear::{CriticalOptions, CriticalSpeedsResult};

/// The speed range of a critical-speed search and why it ends where it does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriticalRange {
    /// Upper end of the search (rpm); the search starts at rest.
    pub max_rpm: f64,
    /// Number of modes followed (the lowest at rest).
    pub n_modes: usize,
    /// Damped natural frequency at rest of the highest followed mode (Hz);
    /// None when the rotor has no oscillatory mode at rest.
    pub top_hz: Option<f64>,
    /// The default upper end, 1.25 × 60 · `top_hz` (rpm); `max_rpm` below
    /// it means the user's range cuts crossings that may exist.
    pub auto_rpm: Option<f64>,
}

impl CriticalRange {
    /// Whether a user's `max_rpm` stops short of the default range.
    pub fn is_cut(&self) -> bool {
        self.auto_rpm.is_some_and(|a| self.max_rpm < a)
    }
}

/// The search range: `max_rpm` when given (finite, > 0), else the default
/// 1.25 × 60·f of the highest followed mode at rest. `name` (the model's
/// display name) leads the error when there is neither (no oscillatory
/// mode at rest and no `max_rpm`).
pub fn critical_range(
    sys: &RotorSystem,
    lin: Linearization,
    max_rpm: Option<f64>,
    name: &str,
) -> Result<CriticalRange> {
    let n_modes = CriticalOptions::new((0.0, 1.0)).n_modes;
    let at_rest = rotordyn_linear::modal(sys, 0.0, lin).map_err(linear(name))?;
    let n = n_modes.min(at_rest.modes.len());
    let top_hz = n.checked_sub(1).map(|i| at_rest.modes[i].wd_hz);
    let auto_rpm = top_hz.map(|f| 1.25 * 60.0 * f);
    let max_rpm = match (max_rpm, auto_rpm) {
        (Some(m), _) if !(m.is_finite() && m > 0.0) => {
            return Err(Error::input(format!(
                "--max-rpm {m}: must be a finite speed > 0 rpm"
            )))
        }
        (Some(m), _) => m,
        (None, Some(a)) => a,
        (None, None) => {
            return Err(Error::runtime(format!(
                "{name}: no oscillatory mode at rest, nothing to search"
            )))
        }
    };
    Ok(CriticalRange {
        max_rpm,
        n_modes: n,
        top_hz,
        auto_rpm,
    })
}

/// The 1X critical speeds (damped and undamped bearings) from rest to
/// `range.max_rpm`; `name` leads a failure's message.
pub fn critical_speeds(
    sys: &RotorSystem,
    lin: Linearization,
    range: &CriticalRange,
    name: &str,
) -> Result<CriticalSpeedsResult> {
    rotordyn_linear::critical_speeds(sys, (0.0, rpm_to_rad_s(range.max_rpm)), lin, 1)
        .map_err(linear(name))
}

/// A linear analysis' failure as the runtime error `NAME: message`.
fn linear(name: &str) -> impl Fn(rotordyn_linear::LinearError) -> Error + '_ {
    move |e| Error::runtime(format!("{name}: {e}"))
}
