//! The verdict certificate: is a motion verdict physics of the stated model,
//! or a numerical artefact, an unfinished transient, or unresolved?
//!
//! A verdict (period-n, quasi-periodic, chaos) rests on *features*: the
//! subharmonic and harmonic amplitudes of the observed record (½X, ⅓X, ¼X,
//! 1X, 2X, 3X), the Poincaré cluster count n and spread e(n), the 0-1 test's
//! K and, when estimated, the largest Lyapunov exponent λ. The certificate
//! collects three kinds of evidence on them ([`Features`] at each level):
//!
//! - **convergence** ([`convergence`]): the features at Δt, Δt/2, Δt/4. A
//!   time-stepping scheme of order p converges as a(Δt) = a* + C·Δtᵖ, so under
//!   halving the change of a converging feature falls by 2ᵖ (Newmark average
//!   acceleration: p = 2). A component that is only a discretisation error
//!   (a* = 0) *shrinks toward zero* at that rate: its observed rate
//!   log₂(a(Δt)/a(Δt/2)) ≈ p, or more when the artefact is a resonance of the
//!   step that dies faster. A verdict resting on such a component is an
//!   **artefact**, named with its rates. A verdict is **certified** when it is the
//!   same at every level and its defining features converge to non-zero limits.
//! - **persistence** ([`persistence`]): the verdict of the last part of a longer
//!   run equals that of the first kept part. When it does not, the motion is a
//!   slow **transient**: the section's distance from its final period contracts as
//!   e^{μk} (k revolutions), and reaching a tolerance `tol` takes ln(1/tol)/|μ|
//!   revolutions.
//! - **independence**: a second integrator (the adaptive reference integrator)
//!   gives the same verdict.
//!
//! The outcome ([`Outcome`]) takes the strongest finding: artefact, then
//! transient, then unresolved; certified only when every check that ran
//! supports the verdict (and convergence ran on at least two levels).

mod convergence;
mod persistence;

pub use convergence::{judge_convergence, ComponentTrend, Convergence, SCHEME_ORDER};
pub use persistence::{contraction_rate, judge_persistence, Persistence};

use crate::classify::{Classification, Motion};
use crate::poincare::PoincareSection;
use crate::spectrum::{Order, OrderTable};
use serde::{Deserialize, Serialize};
use std::fmt;

/// What the certificate concludes about a verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "outcome", content = "why", rename_all = "kebab-case")]
pub enum Outcome {
    /// Physics of the stated model: same verdict at every level, defining
    /// features converging to non-zero limits, and (when run) persistent and
    /// confirmed by the reference integrator.
    Certified,
    /// A numerical artefact of the step (why: which component vanishes, at
    /// which observed rate).
    Artefact(String),
    /// A slow transient (why: the contraction rate and the run length it
    /// implies).
    Transient(String),
    /// The evidence does not decide (why).
    Unresolved(String),
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Outcome::Certified => write!(f, "certified"),
            Outcome::Artefact(w) => write!(f, "artefact ({w})"),
            Outcome::Transient(w) => write!(f, "transient ({w})"),
            Outcome::Unresolved(w) => write!(f, "unresolved ({w})"),
        }
    }
}

impl Outcome {
    /// Short label: `certified`, `artefact`, `transient`, `unresolved`.
    pub fn label(&self) -> &'static str {
        match self {
            Outcome::Certified => "certified",
            Outcome::Artefact(_) => "artefact",
            Outcome::Transient(_) => "transient",
            Outcome::Unresolved(_) => "unresolved",
        }
    }
}

/// The orders whose amplitudes are features (in this order).
pub const FEATURE_ORDERS: [(u32, u32); 6] = [(1, 1), (2, 1), (3, 1), (1, 2), (1, 3), (1, 4)];

/// The numbers a verdict rests on, from one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Features {
    /// Time steps per revolution of the run (the level).
    pub steps_per_rev: usize,
    /// The verdict.
    pub verdict: Motion,
    /// Amplitudes (signal units) at 1X, 2X, 3X, ½X, ⅓X, ¼X ([`FEATURE_ORDERS`]);
    /// NaN when not computed.
    pub orders: [f64; 6],
    /// Poincaré cluster count (the period n), when periodic.
    pub clusters: Option<u32>,
    /// Cluster spread: the period mismatch e(n) of the verdict's n (or of the
    /// best candidate), fraction of the motion's scale.
    pub spread: Option<f64>,
    /// Extent of the section, (max − min of the section displacement) / scale.
    pub section_extent: f64,
    /// 0-1 test K.
    pub zero_one_k: Option<f64>,
    /// λ per revolution.
    pub lyapunov_per_rev: Option<f64>,
    /// The motion's displacement scale S_x (signal units).
    pub scale: f64,
}

impl Features {
    /// The features of a classified run (`orders`: its order table, `section`:
    /// the section it was classified on).
    pub fn of(
        steps_per_rev: usize,
        c: &Classification,
        orders: Option<&OrderTable>,
        section: &PoincareSection,
    ) -> Features {
        let amp = |(k, m): (u32, u32)| {
            orders
                .and_then(|t| t.get(Order::new(k, m)))
                .map_or(f64::NAN, |l| l.amplitude)
        };
        let scale = c.numbers.span;
        let (lo, hi) = section
            .x
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let extent = if hi >= lo && scale > 0.0 {
            (hi - lo) / scale
        } else {
            0.0
        };
        Features {
            steps_per_rev,
            verdict: c.verdict,
            orders: FEATURE_ORDERS.map(amp),
            clusters: c.numbers.period,
            spread: c.numbers.best_period_candidate.map(|b| b.1),
            section_extent: extent,
            zero_one_k: c.numbers.zero_one_k,
            lyapunov_per_rev: c.numbers.lyapunov_per_rev,
            scale,
        }
    }

    /// Amplitude of the order k/m, if it is a feature.
    pub fn order(&self, k: u32, m: u32) -> Option<f64> {
        FEATURE_ORDERS
            .iter()
            .position(|&o| o == (k, m))
            .map(|i| self.orders[i])
    }
}

/// Verdicts of the Newmark run and of the reference integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Independence {
    /// The case's verdict (Newmark, at Δt).
    pub newmark: Motion,
    /// The reference integrator's verdict on the same grid.
    pub reference: Motion,
    /// Whether they are equal.
    pub agree: bool,
}

impl Independence {
    /// The comparison of two verdicts.
    pub fn of(newmark: Motion, reference: Motion) -> Independence {
        Independence {
            newmark,
            reference,
            agree: newmark == reference && newmark != Motion::Undetermined,
        }
    }
}

/// A verdict with its certificate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// The verdict certified (the run's at Δt).
    pub verdict: Motion,
    /// What the evidence says.
    #[serde(flatten)]
    pub outcome: Outcome,
    /// Convergence under Δt halving (None: not run).
    pub convergence: Option<Convergence>,
    /// Persistence over a longer run (None: not run).
    pub persistence: Option<Persistence>,
    /// The reference integrator's verdict (None: not run).
    pub independence: Option<Independence>,
    /// Checks skipped and why (e.g. the reference integrator on a force law
    /// with a jump).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub skipped: Vec<String>,
}

impl Certificate {
    /// Combines the evidence (see the module docs): artefact, then transient,
    /// then unresolved, else certified.
    pub fn combine(
        verdict: Motion,
        convergence: Option<(Option<Outcome>, Convergence)>,
        persistence: Option<(Option<Outcome>, Persistence)>,
        independence: Option<Independence>,
    ) -> Certificate {
        let (conv_outcome, convergence) = match convergence {
            Some((o, c)) => (o, Some(c)),
            None => (None, None),
        };
        let (pers_outcome, persistence) = match persistence {
            Some((o, p)) => (o, Some(p)),
            None => (None, None),
        };
        let rank = |o: &Outcome| match o {
            Outcome::Artefact(_) => 0,
            Outcome::Transient(_) => 1,
            Outcome::Unresolved(_) => 2,
            Outcome::Certified => 3,
        };
        let mut found: Vec<Outcome> = [conv_outcome, pers_outcome].into_iter().flatten().collect();
        if let Some(i) = &independence {
            if !i.agree {
                found.push(Outcome::Unresolved(format!(
                    "the reference integrator gives {} where Newmark gives {}",
                    i.reference, i.newmark
                )));
            }
        }
        if convergence.is_none() {
            found.push(Outcome::Unresolved(
                "no convergence check (the verdict at one step only)".into(),
            ));
        }
        if verdict == Motion::Undetermined {
            found.push(Outcome::Unresolved(
                "the classifier could not decide at Δt".into(),
            ));
        }
        let outcome = found
            .into_iter()
            .min_by_key(rank)
            .unwrap_or(Outcome::Certified);
        Certificate {
            verdict,
            outcome,
            convergence,
            persistence,
            independence,
            skipped: Vec::new(),
        }
    }

    /// Which checks ran, e.g. `Δt…Δt/4, persistence, independent integrator`
    /// (the levels are the case integrator's refinements: Δt halvings for
    /// Newmark, tolerance steps for the reference integrator).
    pub fn scope(&self) -> String {
        let mut parts = Vec::new();
        if let Some(c) = &self.convergence {
            let k = c.levels.len();
            parts.push(match k {
                0 | 1 => "Δt".to_string(),
                _ => format!("Δt…Δt/{}", 1 << (k - 1)),
            });
        }
        if self.persistence.is_some() {
            parts.push("persistence".into());
        }
        if self.independence.is_some() {
            parts.push("independent integrator".into());
        }
        for s in &self.skipped {
            parts.push(format!("skipped: {s}"));
        }
        parts.join(", ")
    }

    /// One line: `period-2: artefact (½X shrinks …) [Δt…Δt/4, persistence]`.
    pub fn line(&self) -> String {
        format!("{}: {} [{}]", self.verdict, self.outcome, self.scope())
    }
}
