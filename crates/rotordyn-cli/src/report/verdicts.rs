//! What the report says of one run's verdict ([`Standing`]: certified,
//! artefact, transient, unresolved, uncertified, outside model validity,
//! diverged or failed) and the comparison with the paper (MODEL.md §7),
//! rebuilt from certified verdicts only.

use super::cases::{paper_cases, PaperMotion, Variant};
use super::doc::{Block, Doc};
use crate::error::CliResult;
use rotordyn_io::{ColumnData, Table};
use rotordyn_signals::certificate::Outcome;
use rotordyn_signals::classify::Motion;
use rotordyn_study::{validity_label, CaseOutcome};
use std::collections::BTreeMap;
use std::path::Path;

/// The report's results by job key.
pub type Results = BTreeMap<String, Result<CaseOutcome, String>>;

/// What a run's verdict is worth.
#[derive(Clone, Debug, PartialEq)]
pub enum Standing {
    /// A verdict with a certificate outcome.
    Verdict {
        /// The verdict at Δt.
        motion: Motion,
        /// Its certificate (None: not certified, e.g. a variant at Δt only).
        outcome: Option<Outcome>,
        /// The checks behind the certificate (empty without one).
        scope: String,
    },
    /// A force law left its range: no verdict.
    Outside(String),
    /// The run diverged (cause).
    Diverged(String),
    /// The run failed (message).
    Failed(String),
}

impl Standing {
    /// The standing of one result.
    pub fn of(r: &Result<CaseOutcome, String>) -> Standing {
        match r {
            Err(e) => Standing::Failed(e.clone()),
            Ok(c) => {
                if let Some(d) = &c.response.diverged {
                    return Standing::Diverged(d.cause.clone());
                }
                if let Some(b) = c.outside_validity() {
                    return Standing::Outside(validity_label(b));
                }
                match &c.classification {
                    Some(k) => Standing::Verdict {
                        motion: k.verdict,
                        outcome: c.certificate.as_ref().map(|x| x.outcome.clone()),
                        scope: c
                            .certificate
                            .as_ref()
                            .map(|x| x.scope())
                            .unwrap_or_default(),
                    },
                    None => Standing::Failed("not classified".into()),
                }
            }
        }
    }

    /// The certified verdict, if any.
    pub fn certified(&self) -> Option<Motion> {
        match self {
            Standing::Verdict {
                motion,
                outcome: Some(Outcome::Certified),
                ..
            } => Some(*motion),
            _ => None,
        }
    }

    /// The verdict cell: `period-2`, `outside model validity (…)`, ….
    pub fn verdict_cell(&self) -> String {
        match self {
            Standing::Verdict { motion, .. } => motion.to_string(),
            Standing::Outside(w) => w.clone(),
            Standing::Diverged(w) => format!("diverged ({w})"),
            Standing::Failed(w) => format!("failed: {w}"),
        }
    }

    /// The certificate cell: `certified`, `artefact (why)`, `uncertified`, `—`.
    pub fn certificate_cell(&self) -> String {
        match self {
            Standing::Verdict {
                outcome: Some(o),
                scope,
                ..
            } => format!("{o} [{scope}]"),
            Standing::Verdict { outcome: None, .. } => "uncertified (Δt only)".into(),
            _ => "— (no verdict)".into(),
        }
    }

    /// Short form for the comparison: `period-2 (certified)`.
    pub fn short(&self) -> String {
        match self {
            Standing::Verdict {
                motion, outcome, ..
            } => format!(
                "{motion} ({})",
                outcome.as_ref().map_or("uncertified", |o| o.label())
            ),
            Standing::Outside(_) => "outside model validity".into(),
            Standing::Diverged(_) => "diverged".into(),
            Standing::Failed(_) => "failed".into(),
        }
    }

    /// What kind of finding this is, for the comparison's last column.
    pub fn finding(&self) -> String {
        match self {
            Standing::Verdict {
                motion,
                outcome: Some(Outcome::Certified),
                ..
            } => format!("physics of the stated model: {motion}"),
            Standing::Verdict {
                motion,
                outcome: Some(Outcome::Artefact(w)),
                ..
            } => format!("numerical artefact: the {motion} ({w})"),
            Standing::Verdict {
                motion,
                outcome: Some(Outcome::Transient(w)),
                ..
            } => format!("slow transient, not a steady {motion} ({w})"),
            Standing::Verdict {
                motion,
                outcome: Some(Outcome::Unresolved(w)),
                ..
            } => format!("unresolved: {motion} not certified ({w})"),
            Standing::Verdict { motion, .. } => format!("{motion}, uncertified"),
            Standing::Outside(w) => format!("{w}: no verdict"),
            Standing::Diverged(w) => format!("diverged: {w}"),
            Standing::Failed(w) => format!("failed: {w}"),
        }
    }
}

/// Whether a certified verdict matches the paper's finding.
pub fn matches_paper(paper: PaperMotion, ours: Motion) -> bool {
    match (paper, ours) {
        (PaperMotion::Period(n), Motion::Period(m)) => n == m,
        (PaperMotion::Chaos, Motion::Chaos) => true,
        (PaperMotion::Many, Motion::Period(m)) => m > 4,
        (PaperMotion::Many, Motion::QuasiPeriodic | Motion::Chaos) => true,
        _ => false,
    }
}

/// The comparison with the paper, from certified verdicts only.
///
/// Cases are named by their observed DOF's physical probe name (`disk2.y`,
/// `pedestal.y`, [`super::names`]) in `model`.
pub fn comparison_section(
    doc: &mut Doc,
    model: &rotordyn_model::Model,
    results: &Results,
    out: &Path,
) -> CliResult<()> {
    doc.push(Block::H2("7. Comparison with the paper".into()));
    doc.push(Block::P("Each row of MODEL.md §7: the paper's finding and this implementation's verdict with the `continuous` and the paper-literal `secant` looseness law, each with its certificate (convergence at Δt, Δt/2, Δt/4; persistence over a second kept window; the reference integrator — see section 3). Only a **certified** verdict is compared with the paper: **agree** / **differ** is said of certified verdicts only; an artefact, a transient or an unresolved verdict is no finding about the model, and a run outside model validity has no verdict. The last column says, per row, which finding is physics of the stated model, which an artefact and which outside validity. The variants that test an unstated choice run at Δt only (uncertified); a variant that reproduces the paper's verdict is a hint to certify with `rotordyn run --certify full`, not a finding.".into()));
    let mut rows = Vec::new();
    let mut csv: Vec<[String; 5]> = Vec::new();
    for case in paper_cases() {
        let Some(base) = results.get(&format!("{}/base", case.id)) else {
            continue;
        };
        let standing = |v: Variant| {
            results
                .get(&format!("{}/{}", case.id, v.tag()))
                .map(Standing::of)
        };
        let base = Standing::of(base);
        let secant = standing(Variant::Secant);
        let judged = |s: &Standing| match s.certified() {
            Some(m) if matches_paper(case.motion, m) => "agree",
            Some(_) => "differ",
            None => "— (not certified)",
        };
        let mut findings = vec![format!("continuous: {}", base.finding())];
        if let Some(s) = &secant {
            findings.push(format!("secant: {}", s.finding()));
        }
        let hints: Vec<&str> = Variant::TESTS
            .iter()
            .filter(|v| {
                standing(**v).is_some_and(|s| match s {
                    Standing::Verdict { motion, .. } => matches_paper(case.motion, motion),
                    _ => false,
                })
            })
            .map(|v| v.label())
            .collect();
        let mut row = vec![
            format!(
                "{} ({})",
                case.label,
                super::names::probe_name(model, case.node, "y")
            ),
            case.paper.to_string(),
            base.short(),
            judged(&base).into(),
            secant.as_ref().map_or("—".into(), Standing::short),
            secant.as_ref().map_or("—", judged).into(),
        ];
        for v in Variant::TESTS {
            row.push(standing(v).map_or("—".into(), |s| s.short()));
        }
        row.push(if hints.is_empty() {
            "none".into()
        } else {
            hints.join(", ")
        });
        row.push(findings.join("; "));
        csv.push([
            case.id.to_string(),
            case.paper.to_string(),
            base.short(),
            secant.as_ref().map_or("—".into(), Standing::short),
            findings.join("; "),
        ]);
        rows.push(row);
    }
    let mut headers: Vec<String> = [
        "case",
        "paper",
        "ours: continuous",
        "vs paper",
        "ours: secant",
        "vs paper",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for v in Variant::TESTS {
        headers.push(format!("{} (Δt only)", v.label()));
    }
    headers.push("variants with the paper's verdict (uncertified)".into());
    headers.push("what each finding is".into());
    doc.push(Block::Table { headers, rows });
    let col = |i: usize| ColumnData::Str(csv.iter().map(|r| r[i].clone()).collect());
    Table::new("comparison")
        .with("case", col(0))
        .with("paper", col(1))
        .with("continuous", col(2))
        .with("secant", col(3))
        .with("findings", col(4))
        .write_csv(&out.join("data/comparison.csv"))?;
    doc.push(Block::P("The band-energy row (Table 1) is compared in section 5: the paper's shares are rig measurements, ours come from the simulated rotor, so only the band that holds 2X is expected to agree.".into()));
    Ok(())
}
