//! The memory a transient run's records will take, estimated from its
//! settings before it starts, and the limit above which a run is refused.
//!
//! A run keeps every recorded series in memory until it ends: the time,
//! each probe (displacement and velocity of every probed DOF) and, with
//! `record_elements`, each fault element's outputs and state. Each holds
//! one f64 (8 bytes) per kept sample, kept samples = (revs − discard) ×
//! steps_per_rev / decimation. `run` then copies the series into the probe
//! table it writes (a second copy), and `--verify-dt` holds the Δt/2 run's
//! records beside the first (a third).

use crate::error::{Error, Result};
use rotordyn_fe::RotorSystem;
use rotordyn_transient::TransientSettings;

/// Largest estimated memory of one run's records (bytes): 2 GiB. A paper
/// run keeps 17 series × 102,400 samples × 8 bytes × 2 copies ≈ 28 MB; the
/// limit sits far above what the studies need and below the memory of a
/// small machine, so a mistyped `--revs 1000000` is refused at once
/// instead of growing until the machine runs out of memory.
pub const MAX_RECORD_BYTES: u64 = 2 << 30;

/// The estimate of a run's record memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RecordEstimate {
    /// Series recorded (time, probes, element outputs and states).
    pub series: u64,
    /// Samples kept per series.
    pub samples: u64,
    /// Copies held at once (the response, the written table, the Δt/2 run).
    pub copies: u64,
    /// series × samples × 8 bytes × copies (saturating).
    pub bytes: u64,
}

/// Estimates the record memory of a run of `sys` with `settings` (probes
/// as given, the observation's included), `half_dt`: with the Δt/2 check.
pub fn record_estimate(
    sys: &RotorSystem,
    settings: &TransientSettings,
    half_dt: bool,
) -> RecordEstimate {
    let mut series = 1 + settings.probes.len() as u64;
    if settings.record_elements {
        if let Ok(elements) = rotordyn_transient::elements_from_faults(&sys.faults, &sys.dofs) {
            series += elements
                .iter()
                .map(|e| e.output_specs().len() as u64 + 1)
                .sum::<u64>();
        }
    }
    let kept = settings.periods.saturating_sub(settings.discard_periods) as u64;
    let steps = kept.saturating_mul(settings.steps_per_period as u64);
    let samples = steps.div_ceil(settings.decimation.max(1) as u64);
    let copies = 2 + u64::from(half_dt);
    let bytes = series
        .saturating_mul(samples)
        .saturating_mul(8)
        .saturating_mul(copies);
    RecordEstimate {
        series,
        samples,
        copies,
        bytes,
    }
}

/// Refuses (bad input, exit code 2) a run whose estimate is above
/// [`MAX_RECORD_BYTES`], with the estimate and the ways out.
pub fn check_record_memory(
    sys: &RotorSystem,
    settings: &TransientSettings,
    half_dt: bool,
) -> Result<RecordEstimate> {
    let e = record_estimate(sys, settings, half_dt);
    if e.bytes <= MAX_RECORD_BYTES {
        return Ok(e);
    }
    let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
    Err(Error::input(format!(
        "this run would keep about {:.1} GiB of records ({} series × {} samples × 8 bytes × {} copies), above the limit of {:.0} GiB: keep fewer revolutions (--revs minus --discard: {} now), fewer steps per revolution (--steps-per-rev {}), or fewer probes ([output] probes)",
        gib(e.bytes),
        e.series,
        e.samples,
        e.copies,
        gib(MAX_RECORD_BYTES),
        settings.periods.saturating_sub(settings.discard_periods),
        settings.steps_per_period,
    )))
}
