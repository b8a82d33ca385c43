//! Convergence of a verdict's features under Δt halving (see the module docs
//! of [`super`]).
//!
//! Levels are runs at Δt, Δt/2, Δt/4, … (finest last). For a feature a with
//! values a₀, a₁, a₂ the observed rate of each halving is
//! `log₂(a_i / a_{i+1})` and the Richardson limit with the scheme's order p is
//! `a* = a_last + (a_last − a_prev)/(2ᵖ − 1)`.
//!
//! Rules, in order:
//! 1. *artefact*: a level's verdict is period-n (n = 2, 3, 4) and its 1/n X
//!    component shrinks at every halving with an observed rate ≥ p − ½
//!    ([`VANISHING_RATE`]): the component is a discretisation error, the
//!    period-n a numerical artefact;
//! 2. *unresolved*: the verdicts differ between levels, or are undetermined;
//! 3. *unresolved*: the defining feature (the 1/n X component of period-n,
//!    n = 2, 3, 4; 1X of period-1; the section's extent for other periods and
//!    quasi-periodic motion; K for chaos) changes by more than
//!    [`CONVERGED_CHANGE`] over the last halving, or its limit is below the
//!    classifier's tolerance (1e-6 of the motion's scale): not converged, or
//!    converged to zero;
//! 4. otherwise the verdict converges (no finding).

use super::{Features, Outcome, FEATURE_ORDERS};
use crate::classify::Motion;
use crate::spectrum::Order;
use serde::{Deserialize, Serialize};

/// Order of Newmark's average-acceleration scheme (and of HHT-α).
pub const SCHEME_ORDER: f64 = 2.0;

/// Observed rate at or above which a shrinking component vanishes at the
/// scheme's order: p − ½ (a factor ≥ 2.8 per halving for p = 2).
pub const VANISHING_RATE: f64 = SCHEME_ORDER - 0.5;

/// Largest relative change of a defining feature over the last halving for
/// it to count as converged (a converging O(Δt²) feature changes by 1/3 of
/// its remaining error per halving; 10 % means the verdict's evidence is
/// settled, while a vanishing component changes by ≥ 65 %).
pub const CONVERGED_CHANGE: f64 = 0.1;

/// A limit below this fraction of the motion's scale is zero (the
/// classifier's default relative tolerance).
pub const ZERO_LIMIT: f64 = 1e-6;

/// One feature across the levels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComponentTrend {
    /// Feature name (`1/2X`, `1X`, `section extent`, `0-1 K`).
    pub feature: String,
    /// Its value at each level (coarsest first).
    pub values: Vec<f64>,
    /// Observed rates log₂(a_i/a_{i+1}) of each halving (NaN when undefined).
    pub rates: Vec<f64>,
    /// Richardson limit at the scheme's order (None with one level).
    pub limit: Option<f64>,
}

impl ComponentTrend {
    fn new(feature: impl Into<String>, values: Vec<f64>) -> ComponentTrend {
        let rates = values
            .windows(2)
            .map(|w| {
                if w[0] > 0.0 && w[1] > 0.0 {
                    (w[0] / w[1]).log2()
                } else {
                    f64::NAN
                }
            })
            .collect();
        let limit = match values.as_slice() {
            [.., a, b] => Some(b + (b - a) / (2f64.powf(SCHEME_ORDER) - 1.0)),
            _ => None,
        };
        ComponentTrend {
            feature: feature.into(),
            values,
            rates,
            limit,
        }
    }

    /// Whether it shrinks toward zero at the scheme's order at every halving.
    pub fn vanishes(&self) -> bool {
        !self.rates.is_empty() && self.rates.iter().all(|r| *r >= VANISHING_RATE)
    }

    /// Relative change over the last halving.
    pub fn last_change(&self) -> f64 {
        match self.values.as_slice() {
            [.., a, b] => (a - b).abs() / b.abs().max(f64::MIN_POSITIVE),
            _ => f64::NAN,
        }
    }

    fn describe(&self) -> String {
        let vals: Vec<String> = self.values.iter().map(|v| format!("{v:.3e}")).collect();
        let rates: Vec<String> = self.rates.iter().map(|r| format!("{r:.2}")).collect();
        format!(
            "{} {} (observed rates {})",
            self.feature,
            vals.join(" → "),
            rates.join(", ")
        )
    }
}

/// The convergence evidence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Convergence {
    /// The features at each level (Δt first).
    pub levels: Vec<Features>,
    /// Every order amplitude across the levels, then the defining feature
    /// when it is not an order amplitude.
    pub trends: Vec<ComponentTrend>,
    /// The verdict at each level.
    pub verdicts: Vec<Motion>,
}

fn subharmonic(n: u32) -> Option<usize> {
    (2..=4)
        .contains(&n)
        .then(|| FEATURE_ORDERS.iter().position(|&o| o == (1, n)))
        .flatten()
}

/// Judges the levels (coarsest first; see the module docs for the rules).
/// Returns the finding (None: the verdict converges) and the evidence.
pub fn judge_convergence(levels: &[Features]) -> (Option<Outcome>, Convergence) {
    let verdicts: Vec<Motion> = levels.iter().map(|f| f.verdict).collect();
    let mut trends: Vec<ComponentTrend> = FEATURE_ORDERS
        .iter()
        .enumerate()
        .map(|(i, &(k, m))| {
            ComponentTrend::new(
                Order::new(k, m).label(),
                levels.iter().map(|f| f.orders[i]).collect(),
            )
        })
        .collect();
    let mut finding = None;
    // 1. a period-n verdict whose 1/n X component vanishes at the scheme's order
    for v in &verdicts {
        if let Motion::Period(n) = v {
            if let Some(i) = subharmonic(*n) {
                if trends[i].vanishes() {
                    finding = Some(Outcome::Artefact(format!(
                        "{} shrinks toward zero under Δt halving: {}, scheme order {SCHEME_ORDER}: the {v} is a numerical artefact of the step",
                        trends[i].feature,
                        trends[i].describe()
                    )));
                    break;
                }
            }
        }
    }
    let first = verdicts.first().copied().unwrap_or(Motion::Undetermined);
    if finding.is_none() && levels.len() >= 2 {
        let list: Vec<String> = levels
            .iter()
            .map(|f| format!("{} at {} steps/rev", f.verdict, f.steps_per_rev))
            .collect();
        if verdicts.iter().any(|v| *v != first) {
            finding = Some(Outcome::Unresolved(format!(
                "the verdict changes with the step ({}) and no component vanishes at the scheme's order",
                list.join(", ")
            )));
        } else if first == Motion::Undetermined {
            finding = Some(Outcome::Unresolved("undetermined at every step".into()));
        }
    }
    // 3. the defining feature converges to a non-zero limit
    if levels.len() >= 2 {
        let scale = levels.last().map_or(0.0, |f| f.scale);
        let defining: Option<usize> = match first {
            Motion::Period(n) => subharmonic(n).or((n == 1).then_some(0)),
            _ => None,
        };
        let idx = match defining {
            Some(i) => i,
            None => {
                let (name, values): (&str, Vec<f64>) = match first {
                    Motion::Chaos => (
                        "0-1 K",
                        levels
                            .iter()
                            .map(|f| f.zero_one_k.unwrap_or(f64::NAN))
                            .collect(),
                    ),
                    _ => (
                        "section extent",
                        levels.iter().map(|f| f.section_extent * f.scale).collect(),
                    ),
                };
                trends.push(ComponentTrend::new(name, values));
                trends.len() - 1
            }
        };
        let t = &trends[idx];
        let zero_floor = if t.feature == "0-1 K" {
            0.5
        } else {
            ZERO_LIMIT * scale
        };
        if finding.is_none() {
            let limit = t.limit.unwrap_or(f64::NAN);
            if !t.values.iter().all(|v| v.is_finite()) {
                finding = Some(Outcome::Unresolved(format!(
                    "the defining feature {} was not computed at every step",
                    t.feature
                )));
            } else if t.last_change() > CONVERGED_CHANGE {
                finding = Some(Outcome::Unresolved(format!(
                    "the defining feature is not converged: {}, changing by {:.0} % over the last halving (converged: ≤ {:.0} %)",
                    t.describe(),
                    100.0 * t.last_change(),
                    100.0 * CONVERGED_CHANGE
                )));
            } else if limit.is_nan() || limit.abs() <= zero_floor {
                finding = Some(Outcome::Unresolved(format!(
                    "the defining feature {} converges to {limit:.3e}, not distinguishable from zero (≤ {zero_floor:.1e})",
                    t.feature
                )));
            }
        }
    }
    (
        finding,
        Convergence {
            levels: levels.to_vec(),
            trends,
            verdicts,
        },
    )
}
