//! One sweep point: the model with the point's parameter values set →
//! assembly → transient run ([`crate::run_case`]) → [`PointRecord`].
//!
//! Continuation ([`IcPolicy::Continue`](super::grid::IcPolicy)) starts a point from its predecessor's final
//! state `(q, v)` and rotor angle θ = Ω₁·t_end mod 2π: the new run starts at
//! t₀ = θ/Ω₂, so the unbalance forcing `cos(Ω₂t₀) = cos θ` keeps its phase
//! across a speed step. Contact measures come from the transient summary: the
//! largest rub `penetration` output (m) and the share of the simulated time
//! (discard included) that a rub element spent in its `contact` state.

use super::record::{
    PointRecord, PointStatus, OUTSIDE_VALIDITY, SPECTRUM_MAX_BINS, SPECTRUM_MAX_ORDER,
};
use crate::error::{Error, Result};
use crate::{rpm_to_rad_s, run_case, settings_from_model, CaseOutcome, Observe};
use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use rotordyn_signals::classify::Motion;
use rotordyn_transient::{Start, TimeResponse, TransientSettings};

pub use crate::RunOverrides;

/// Everything needed to evaluate any point of a model-file sweep.
#[derive(Clone, Debug)]
pub struct PointSetup {
    /// The model's TOML text.
    pub text: String,
    /// Model display name (file path or `preset:NAME`), for messages.
    pub source: String,
    /// Values set before the swept ones at every point (dotted path,
    /// value): the overrides a model carried into the sweep (the Python
    /// `Model.with_values`); empty for a model file as written.
    pub fixed: Vec<(String, f64)>,
    /// Swept parameter paths, in grid order.
    pub paths: Vec<String>,
    /// Integrator overrides.
    pub run: RunOverrides,
    /// Observed DOF or node (see [`Observe::parse`]).
    pub observe: String,
    /// Evidence for the verdicts (Δt/2 re-run, Lyapunov exponent).
    pub checks: crate::VerdictChecks,
    /// Every fault switched off ([`Model::without_faults`]) after the
    /// point's values are applied.
    pub no_faults: bool,
}

/// A point's model, assembled system, settings and observation.
pub struct Prepared {
    /// Model with the point's values.
    pub model: Model,
    /// Assembled system.
    pub sys: RotorSystem,
    /// Transient settings (model's integrator + overrides).
    pub settings: TransientSettings,
    /// Observation.
    pub observe: Observe,
}

impl PointSetup {
    /// Builds the model for parameter `values`; a bad path or a value the
    /// model rejects is an input error.
    pub fn prepare(&self, values: &[f64]) -> Result<Prepared> {
        self.prepare_with(values, &|_| {})
    }

    /// As [`PointSetup::prepare`], handing the model's warnings (a rotor
    /// without bearings, see [`crate::load::free_free_warning`]) to `warn`
    /// once the point's system is assembled.
    pub fn prepare_with(&self, values: &[f64], warn: &dyn Fn(&str)) -> Result<Prepared> {
        let pairs: Vec<(&str, f64)> = self
            .fixed
            .iter()
            .map(|(p, v)| (p.as_str(), *v))
            .chain(
                self.paths
                    .iter()
                    .map(String::as_str)
                    .zip(values.iter().copied()),
            )
            .collect();
        let mut model = rotordyn_model::apply_overrides(&self.text, &self.source, &pairs)
            .map_err(|e| Error::input(e.to_string()))?;
        // a `start_file` is relative to the model file's folder
        if let Some(dir) = std::path::Path::new(&self.source).parent() {
            model.set_base_dir(dir);
        }
        if self.no_faults {
            model = model.without_faults();
        }
        let sys = crate::load::assemble(&model, &self.source)?;
        if let Some(w) = crate::load::free_free_warning(&model, &self.source) {
            warn(&w);
        }
        let mut settings = settings_from_model(&model);
        // a point's record reads the summary's extrema and state times, which
        // are kept anyway: no element time series; and it has no energy
        // balance column, so the per-step work integrals are not accumulated
        settings.record_elements = false;
        settings.energy_check = false;
        self.run.apply(&mut settings, &self.source)?;
        crate::check_modes(&sys, model.operating.speed_rpm, &settings)?;
        let observe = Observe::parse_in(&model, &sys, &self.observe)?;
        Ok(Prepared {
            model,
            sys,
            settings,
            observe,
        })
    }

    /// Runs one point. Never fails: a point that cannot be built or run is a
    /// `failed` record, a diverging run a `diverged` record.
    pub fn evaluate(&self, index: usize, values: &[f64], initial: Option<&[f64]>) -> PointRecord {
        self.evaluate_with(index, values, initial, &|_| {})
    }

    /// As [`PointSetup::evaluate`], handing the model's warnings to `warn`
    /// (see [`PointSetup::prepare_with`]).
    pub fn evaluate_with(
        &self,
        index: usize,
        values: &[f64],
        initial: Option<&[f64]>,
        warn: &dyn Fn(&str),
    ) -> PointRecord {
        let fail = |status, msg: String| PointRecord::failed(index, values.to_vec(), status, msg);
        let p = match self.prepare_with(values, warn) {
            Ok(p) => p,
            Err(e) => return fail(PointStatus::Failed, e.to_string()),
        };
        let speed = p.model.operating.speed_rpm;
        let start = initial.and_then(|s| continuation_start(s, p.sys.dofs.len(), speed));
        match run_case(
            &p.model,
            &p.sys,
            speed,
            &p.settings,
            &p.observe,
            start,
            self.checks,
        ) {
            Ok(case) => record_from_case(index, values, &case),
            Err(e) => fail(PointStatus::Failed, e.to_string()),
        }
    }
}

/// The start of a continued run from a predecessor's `final_state`
/// (q, v, θ; see [`PointRecord::final_state`]); None (cold start) when the
/// length does not match `n` DOFs or the speed is not positive.
pub fn continuation_start(state: &[f64], n: usize, speed_rpm: f64) -> Option<Start> {
    let omega = rpm_to_rad_s(speed_rpm);
    if state.len() != 2 * n + 1 || omega.is_nan() || omega <= 0.0 {
        return None;
    }
    let theta = *state.last()?;
    Some(Start::State {
        t0_s: theta / omega,
        q: state.get(..n)?.to_vec(),
        v: state.get(n..2 * n)?.to_vec(),
    })
}

/// The continuation state of a finished run: q, v, then Ω·t_end mod 2π.
pub fn final_state(r: &TimeResponse) -> Vec<f64> {
    let f = &r.final_state;
    let theta = (r.omega_rad_s * f.t_s).rem_euclid(std::f64::consts::TAU);
    let mut s = Vec::with_capacity(f.q.len() + f.v.len() + 1);
    s.extend_from_slice(&f.q);
    s.extend_from_slice(&f.v);
    s.push(theta);
    s
}

/// Short verdict label: `period-n`, `quasi-periodic`, `chaos`, `undetermined`.
pub fn verdict_label(m: Motion) -> String {
    match m {
        Motion::Period(n) => format!("period-{n}"),
        Motion::QuasiPeriodic => "quasi-periodic".to_string(),
        Motion::Chaos => "chaos".to_string(),
        Motion::Undetermined => "undetermined".to_string(),
    }
}

/// Largest rub penetration (m) over all rub elements; NaN without a rub.
pub fn max_penetration(r: &TimeResponse) -> f64 {
    r.summary
        .output_extrema
        .iter()
        .filter(|e| e.output == "penetration")
        .map(|e| e.max)
        .fold(f64::NAN, f64::max)
}

/// Largest share of the simulated time any element spent in a `contact`
/// state; NaN when no element has one.
pub fn contact_fraction(r: &TimeResponse) -> f64 {
    let total = r.summary.duration_s;
    if total.is_nan() || total <= 0.0 {
        return f64::NAN;
    }
    r.summary
        .state_time
        .iter()
        .filter_map(|s| {
            s.time_s
                .iter()
                .find(|(label, _)| label == "contact")
                .map(|(_, t)| t / total)
        })
        .fold(f64::NAN, f64::max)
}

/// Decimates a spectrum (orders, amplitudes) to bins of order in
/// (0, [`SPECTRUM_MAX_ORDER`]], at most [`SPECTRUM_MAX_BINS`] of them: each
/// output bin spans `g` input bins, sits at their mean order and keeps their
/// largest amplitude.
pub fn decimate_spectrum(order: &[f64], amp: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let kept: Vec<(f64, f64)> = order
        .iter()
        .zip(amp)
        .filter(|(o, _)| **o > 0.0 && **o <= SPECTRUM_MAX_ORDER + 1e-12)
        .map(|(o, a)| (*o, *a))
        .collect();
    let g = kept.len().div_ceil(SPECTRUM_MAX_BINS).max(1);
    kept.chunks(g)
        .map(|c| {
            let o = c.iter().map(|x| x.0).sum::<f64>() / c.len() as f64;
            let a = c.iter().map(|x| x.1).fold(f64::NAN, f64::max);
            (o, a)
        })
        .unzip()
}

/// The record of a finished case (diverged or classified).
pub fn record_from_case(index: usize, values: &[f64], case: &CaseOutcome) -> PointRecord {
    let r = &case.response;
    if let Some(d) = &r.diverged {
        let msg = format!(
            "{} at t = {:.6} s ({} = {:e}): {}",
            d.trigger, d.t_s, d.dof, d.value, d.cause
        );
        let mut rec = PointRecord::failed(index, values.to_vec(), PointStatus::Diverged, msg);
        rec.max_penetration_m = max_penetration(r);
        rec.contact_fraction = contact_fraction(r);
        return rec;
    }
    let mut rec = PointRecord::failed(index, values.to_vec(), PointStatus::Ok, String::new());
    if let Some(b) = case.outside_validity() {
        rec.verdict = OUTSIDE_VALIDITY.to_string();
        rec.validity = crate::validity_label(b);
    }
    match &case.classification {
        Some(c) => {
            rec.verdict = verdict_label(c.verdict);
            rec.period = match c.verdict {
                Motion::Period(n) => i64::from(n),
                _ => 0,
            };
            rec.k_01 = c.numbers.zero_one_k.unwrap_or(f64::NAN);
            rec.lyapunov = c
                .numbers
                .lyapunov
                .as_ref()
                .map_or(f64::NAN, |l| l.per_second);
        }
        None if rec.validity.is_empty() => rec.verdict = "undetermined".to_string(),
        None => {}
    }
    if let Some(t) = &case.orders {
        for (slot, line) in rec.orders.iter_mut().zip(&t.lines) {
            *slot = line.amplitude;
        }
    }
    if let Some(s) = &case.spectrum {
        let (o, a) = decimate_spectrum(&s.order, &s.amplitude);
        rec.spectrum_order = o;
        rec.spectrum_amp = a;
    }
    rec.max_penetration_m = max_penetration(r);
    rec.contact_fraction = contact_fraction(r);
    rec.poincare = case.section.x.clone();
    rec.poincare_velocity = case.section.v.clone().unwrap_or_default();
    if let Some(h) = case.half_dt_verdict() {
        rec.verdict_half_dt = verdict_label(h);
        rec.dt_sensitive = case.classification.as_ref().is_some_and(|c| c.verdict != h);
    }
    if let Some(cert) = &case.certificate {
        rec.certificate = format!("{} [{}]", cert.outcome, cert.scope());
    }
    rec.final_state = final_state(r);
    rec
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_line_heights() {
        // 2000 bins at orders k/500 (k = 0..1999), one line of height 3 at order 1:
        // the kept range (0, 4] holds 1999 bins → groups of 5, 400 bins, and the
        // group holding order 1 must still read 3 (max, not mean).
        let order: Vec<f64> = (0..2000).map(|k| k as f64 / 500.0).collect();
        let amp: Vec<f64> = (0..2000)
            .map(|k| if k == 500 { 3.0 } else { 0.01 })
            .collect();
        let (o, a) = decimate_spectrum(&order, &amp);
        assert_eq!(o.len(), 400);
        assert_eq!(a.iter().cloned().fold(0.0, f64::max), 3.0);
        assert!(o.iter().all(|&x| x > 0.0 && x <= 4.0));
    }

    #[test]
    fn continuation_phase() {
        // θ = 1 rad at 60 rpm (Ω = 2π rad/s) → t₀ = 1/(2π) s.
        let s = [0.1, 0.2, 0.3, 0.4, 1.0];
        match continuation_start(&s, 2, 60.0) {
            Some(Start::State { t0_s, q, v }) => {
                assert!((t0_s - 1.0 / std::f64::consts::TAU).abs() < 1e-15);
                assert_eq!(q, vec![0.1, 0.2]);
                assert_eq!(v, vec![0.3, 0.4]);
            }
            _ => panic!("expected a state start"),
        }
        assert!(continuation_start(&s, 3, 60.0).is_none());
    }
}
