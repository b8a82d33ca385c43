//! The element extrema and state times of a run over its two time windows,
//! labelled: the whole run (the discarded start-up transient included) and
//! the kept window (after `discard_periods`), which the probes, the
//! Poincaré section and the verdict cover.
//!
//! The solver summary's `output_extrema` and `state_time` cover the whole
//! run: a rub that touches hard while the rotor runs up reports a maximum
//! normal force the analysed motion never reaches (the paper preset's 70 N
//! against 1.6 N). `summary.json` keeps those fields as they are and adds a
//! `windows` block with both, each with its time span.
//!
//! Kept-window extrema are the solver's ([`TimeResponse::kept_extrema`]):
//! every kept grid step `k ∈ [D·N, P·N]`, whatever the record decimation
//! (the whole run also counts event points inside steps). Kept-window state
//! times are read from the recorded state codes (`<element>.state`): each
//! record holds its state until the next record, so a transition is placed
//! to within one record interval (Δt × decimation); absent when the run
//! recorded no element series.

use rotordyn_transient::{OutputExtremum, StateTime, TimeResponse};
use serde::Serialize;

/// One time window's element extrema and state times.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WindowStats {
    /// Window start (s).
    pub from_s: f64,
    /// Window end (s).
    pub to_s: f64,
    /// Range of every element output over the window (units per entry).
    pub output_extrema: Vec<OutputExtremum>,
    /// Time (s) each element spent in each state over the window; `None`
    /// when it cannot be known (kept window without recorded element series).
    pub state_time: Option<Vec<StateTime>>,
}

/// Both windows of a run (`summary.json`'s `windows`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Windows {
    /// From the start of the integration to its end, transient included:
    /// the solver summary's `output_extrema` and `state_time`.
    pub whole_run: WindowStats,
    /// From the end of the discarded periods to the end of the run.
    pub kept_window: WindowStats,
}

impl Windows {
    /// The windows of a response whose first `discard_periods` periods of
    /// `period_s` (s) were discarded. The run starts D·T before its first
    /// record (at 0 s when nothing was recorded) and lasts the summary's
    /// `duration_s`.
    pub fn of(r: &TimeResponse, period_s: f64, discard_periods: usize) -> Windows {
        let s = &r.summary;
        let discarded = period_s * discard_periods as f64;
        let t0_s = r.t.first().map_or(0.0, |t| t - discarded);
        let kept_from = r.t.first().copied().unwrap_or(discarded);
        let end = t0_s + s.duration_s;
        Windows {
            whole_run: WindowStats {
                from_s: t0_s,
                to_s: end,
                output_extrema: s.output_extrema.clone(),
                state_time: Some(s.state_time.clone()),
            },
            kept_window: WindowStats {
                from_s: kept_from,
                to_s: end,
                output_extrema: kept_extrema(r),
                state_time: kept_state_time(r, end),
            },
        }
    }
}

/// The solver's kept-window ranges, named as the whole-run extrema (same
/// elements, outputs in the same order).
fn kept_extrema(r: &TimeResponse) -> Vec<OutputExtremum> {
    let mut out = Vec::new();
    for k in &r.kept_extrema {
        let whole = r
            .summary
            .output_extrema
            .iter()
            .filter(|e| e.element == k.element);
        for (named, &(min, max)) in whole.zip(&k.outputs) {
            out.push(OutputExtremum {
                min,
                max,
                ..named.clone()
            });
        }
    }
    out
}

/// State times over the kept window from the recorded state codes.
fn kept_state_time(r: &TimeResponse, end: f64) -> Option<Vec<StateTime>> {
    let mut out = Vec::new();
    for st in &r.summary.state_time {
        let name = format!("{}.state", st.element);
        let codes = &r.probes.iter().find(|p| p.name == name)?.values;
        let mut time = vec![0.0; st.time_s.len()];
        for (i, &c) in codes.iter().enumerate() {
            let next = r.t.get(i + 1).copied().unwrap_or(end);
            let held = next - r.t[i];
            if let Some(slot) = time.get_mut(c as usize) {
                *slot += held;
            }
        }
        out.push(StateTime {
            element: st.element.clone(),
            time_s: st
                .time_s
                .iter()
                .zip(time)
                .map(|((label, _), t)| (label.clone(), t))
                .collect(),
        });
    }
    Some(out)
}
