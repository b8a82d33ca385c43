//! `rotordyn run MODEL --out DIR`: one nonlinear transient run.
//!
//! Writes `probes.parquet` (time and every probe after the discard; CSV too
//! with `--csv`), `poincare.parquet` (once-per-revolution state of the probed
//! DOFs), `summary.json` (solver summary, divergence diagnosis, motion
//! classification at the observation, the verdict's certificate with
//! `--certify dt|full` (or `--verify-dt`); with `--lyapunov` the
//! largest Lyapunov exponent among the classifier's numbers) and the 4-panel
//! figure `figure-nodeN.svg/png` at the observed DOF (`--figure NODE` moves
//! the observation, `--no-figure` leaves the figure out).
//!
//! `--no-faults` switches every fault off before assembly (each rub and
//! looseness support `enabled = false`; the summary's model hash is that of
//! the model without faults).
//!
//! The folder is written as one unit (see `rotordyn_io::staging`): a re-run
//! replaces it whole, a killed run leaves the earlier one. A run whose
//! transient fails (Newton) still writes `summary.json`, with the failure
//! and what to change, and exits with code 1; a failed certificate run keeps
//! the Δt run's files and records the failure in the summary.
//!
//! `--modes N` integrates the Craig–Bampton reduced model (see
//! `rotordyn_transient::reduction`); the summary's `settings.reduction` and
//! `solver.reduction` record it (method, DOFs kept, modes, their frequency
//! range). Everything written stays in physical DOFs.

use super::common::{assemble, load_model, print_json, staged_output};
use crate::case::{
    add_probes, run_case, settings_from_model, CaseError, CaseIntegrator, ModelValidity, Observe,
    SolverFailure, VerdictChecks,
};
use crate::error::{CliError, CliResult};
use rotordyn_io::{ColumnData, Table};
use serde::Serialize;
use std::path::Path;

/// Command-line options of `run`.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Speed (rpm); default: the model's operating speed.
    pub speed_rpm: Option<f64>,
    /// Revolutions in total (default: the model's).
    pub revs: Option<usize>,
    /// Revolutions discarded (default: the model's).
    pub discard: Option<usize>,
    /// Steps per revolution (default: the model's).
    pub steps_per_rev: Option<usize>,
    /// Also write CSV.
    pub csv: bool,
    /// Print the summary as JSON.
    pub json: bool,
    /// Node for the 4-panel figure and the classification (default: the first probe's node).
    pub figure: Option<String>,
    /// Draw no 4-panel figure (it is drawn by default, at the observed DOF).
    pub no_figure: bool,
    /// How much of the verdict's certificate runs (`--verify-dt` is `dt`).
    pub certify: crate::certify::Certify,
    /// Estimate the largest Lyapunov exponent for the classifier.
    pub lyapunov: bool,
    /// Craig–Bampton reduction with this many fixed-interface modes (None: full model).
    pub modes: Option<usize>,
    /// Linear propagator (None: automatic, modal where it applies).
    pub propagator: Option<rotordyn_transient::Propagator>,
    /// The time integrator.
    pub integrator: CaseIntegrator,
    /// Switch every fault off ([`rotordyn_model::Model::without_faults`]).
    pub no_faults: bool,
}

#[derive(Serialize)]
struct RunSummary<'a> {
    model: &'a str,
    model_hash: String,
    speed_rpm: f64,
    settings: &'a rotordyn_transient::TransientSettings,
    solver: &'a rotordyn_transient::Summary,
    diverged: &'a Option<rotordyn_transient::Divergence>,
    observe: &'a Observe,
    /// Whether the force laws stayed within their range over the kept
    /// window; outside it there is no motion verdict.
    model_validity: ModelValidity,
    classification: &'a Option<rotordyn_signals::classify::Classification>,
    orders: &'a Option<rotordyn_signals::spectrum::OrderTable>,
    /// The verdict's certificate (`--certify dt|full`): convergence under
    /// Δt halving, persistence, the reference integrator.
    certificate: &'a Option<rotordyn_signals::certificate::Certificate>,
    /// The Δt/2 check that failed (only then present).
    #[serde(skip_serializing_if = "Option::is_none")]
    failure: Option<&'a SolverFailure>,
}

/// The summary of a run whose own transient failed: no probes, no
/// classification, the failure and what to change.
#[derive(Serialize)]
struct FailedRunSummary<'a> {
    model: &'a str,
    model_hash: String,
    speed_rpm: f64,
    settings: &'a rotordyn_transient::TransientSettings,
    observe: &'a Observe,
    failure: &'a SolverFailure,
}

/// Runs the command.
pub fn run(model_arg: &str, out: &Path, o: &RunOptions) -> CliResult<()> {
    let mut lm = load_model(model_arg)?;
    if o.no_faults {
        // The faults are filtered out of the model before assembly: the
        // transient solver sees a system without fault elements.
        lm.model = lm.model.without_faults();
    }
    let sys = assemble(&lm.model, &lm.name)?;
    let mut settings = settings_from_model(&lm.model);
    crate::sweep::point::RunOverrides {
        revs: o.revs,
        discard: o.discard,
        steps_per_rev: o.steps_per_rev,
        modes: o.modes,
        propagator: o.propagator,
    }
    .apply(&mut settings, &lm.name)?;
    let probes: Vec<String> = lm.model.output.probes.clone();
    let probe_refs: Vec<&str> = probes.iter().map(String::as_str).collect();
    add_probes(&mut settings, &sys, &probe_refs)?;
    let first_y = probes.iter().find(|p| p.ends_with(".y")).or(probes.first());
    let observe = match (&o.figure, first_y) {
        (Some(f), _) => Observe::parse(&sys, f)?,
        (None, Some(p)) => Observe::parse(&sys, p)?,
        (None, None) => Observe::node(&sys, 1)?,
    };
    let speed = o.speed_rpm.unwrap_or(lm.model.operating.speed_rpm);
    crate::case::check_modes(&sys, speed, &settings)?;
    for w in crate::sanity::check(&lm.model, &sys, speed, settings.steps_per_period) {
        eprintln!("warning [{}]: {}", w.code, w.message);
    }
    let mut with_observe = settings.clone();
    add_probes(&mut with_observe, &sys, &[&observe.dof, &observe.orbit_x])?;
    crate::limits::check_record_memory(
        &sys,
        &with_observe,
        o.certify != crate::certify::Certify::None,
    )?;
    // every file goes to a staging folder that replaces `out` whole at the end
    let staged = staged_output(out, "run")?;
    let dir = staged.path().to_path_buf();
    let hash = lm.model.model_hash().unwrap_or_default();
    let result = run_case(
        &lm.model,
        &sys,
        speed,
        &settings,
        &observe,
        None,
        VerdictChecks {
            certify: o.certify,
            lyapunov: o.lyapunov,
            integrator: o.integrator,
        },
    );
    let (case, failure) = match result {
        Ok(case) => (case, None),
        Err(CaseError::Solver {
            failure,
            partial: Some(case),
            ..
        }) => (*case, Some(failure)),
        Err(CaseError::Solver {
            failure,
            partial: None,
            ..
        }) => {
            // nothing to analyse: the summary records the failure
            let summary = FailedRunSummary {
                model: &lm.name,
                model_hash: hash,
                speed_rpm: speed,
                settings: &settings,
                observe: &observe,
                failure: &failure,
            };
            rotordyn_io::write_json(&dir.join("summary.json"), &summary)?;
            staged.commit()?;
            if o.json {
                print_json(&summary)?;
            }
            return Err(CliError::runtime(format!(
                "run failed: {}; the summary with the failure is in {}",
                failure.line(speed),
                out.join("summary.json").display()
            )));
        }
        Err(CaseError::Other(e)) => return Err(e),
    };
    let r = &case.response;
    // Probes table.
    let mut t = Table::new("probes").with("t [s]", ColumnData::F64(r.t.clone()));
    for p in &r.probes {
        t = t.with(
            format!("{} [{}]", p.name, p.unit),
            ColumnData::F64(p.values.clone()),
        );
    }
    t = t
        .meta("program", concat!("rotordyn ", env!("CARGO_PKG_VERSION")))
        .meta("model", lm.name.clone())
        .meta("model_hash", hash.clone())
        .meta("speed_rpm", speed.to_string());
    t.write_parquet(&dir.join("probes.parquet"))?;
    if o.csv {
        t.write_csv(&dir.join("probes.csv"))?;
    }
    let mut pc = Table::new("poincare").with("t [s]", ColumnData::F64(r.poincare.t.clone()));
    for (k, name) in r.poincare.dofs.iter().enumerate() {
        let q = r.poincare.q.get(k).cloned().unwrap_or_default();
        let v = r.poincare.v.get(k).cloned().unwrap_or_default();
        pc = pc
            .with(format!("{name} [m]"), ColumnData::F64(q))
            .with(format!("{name}.vel [m/s]"), ColumnData::F64(v));
    }
    pc.write_parquet(&dir.join("poincare.parquet"))?;
    let summary = RunSummary {
        model: &lm.name,
        model_hash: hash,
        speed_rpm: speed,
        settings: &settings,
        solver: &r.summary,
        diverged: &r.diverged,
        observe: &observe,
        model_validity: ModelValidity::of(&case),
        classification: &case.classification,
        orders: &case.orders,
        certificate: &case.certificate,
        failure: failure.as_ref(),
    };
    rotordyn_io::write_json(&dir.join("summary.json"), &summary)?;
    if !o.no_figure {
        let node = observe.dof.split('.').next().unwrap_or("node").to_string();
        super::figures::four_panel(
            &case,
            &format!("{} at {speed} rpm, {}", lm.name, observe.dof),
            &dir.join(format!("figure-{node}")),
            settings.steps_per_period / settings.decimation.max(1),
            10,
        )?;
    }
    staged.commit()?;
    if o.json {
        print_json(&summary)?;
    } else {
        print_report(&lm.name, speed, out, &case, o.no_faults);
    }
    if let Some(d) = &r.diverged {
        return Err(CliError::runtime(format!(
            "run diverged at t = {:.4} s ({} = {:.3e}): {} — {}; the computed part is in {}",
            d.t_s,
            d.dof,
            d.value,
            d.trigger,
            d.cause,
            out.display()
        )));
    }
    if let Some(f) = &failure {
        return Err(CliError::runtime(format!(
            "verdict check failed: {}; the Δt run is in {}",
            f.line(speed),
            out.display()
        )));
    }
    Ok(())
}

/// The integrator of `run --integrator NAME [--rtol RTOL]` (bad input:
/// an unknown name, --rtol without `reference` or outside [1e-13, 1e-3],
/// --lyapunov with `reference`).
pub fn parse_integrator(
    name: &str,
    rtol: Option<f64>,
    lyapunov: bool,
) -> CliResult<CaseIntegrator> {
    match name {
        "newmark" => match rtol {
            None => Ok(CaseIntegrator::Newmark),
            Some(_) => Err(CliError::input(
                "--rtol applies to --integrator reference only".to_string(),
            )),
        },
        "reference" => {
            if lyapunov {
                return Err(CliError::input(
                    "--lyapunov runs on the Newmark integrator: drop it with --integrator reference"
                        .to_string(),
                ));
            }
            let mut r = rotordyn_transient::ReferenceSettings::default();
            if let Some(rtol) = rtol {
                if !(1e-13..=1e-3).contains(&rtol) {
                    return Err(CliError::input(format!(
                        "--rtol {rtol:e}: must be in [1e-13, 1e-3]"
                    )));
                }
                r.rtol = rtol;
            }
            Ok(CaseIntegrator::Reference(r))
        }
        other => Err(CliError::input(format!(
            "--integrator {other}: must be `newmark` or `reference`"
        ))),
    }
}

/// The human-readable lines of a finished run.
fn print_report(
    name: &str,
    speed: f64,
    out: &Path,
    case: &crate::case::CaseOutcome,
    no_faults: bool,
) {
    let r = &case.response;
    println!(
        "run of {name} at {speed} rpm: {} steps, {} Newton iterations (max {}), {} events → {}",
        r.summary.steps,
        r.summary.newton_iterations,
        r.summary.newton_max,
        r.summary.events,
        out.display()
    );
    println!("  propagator: {}", r.summary.propagator);
    if no_faults {
        println!("  faults: off (--no-faults: rubs left out, looseness supports on kf3)");
    }
    if let Some(red) = &r.summary.reduction {
        println!(
            "  reduction: {} with {} physical DOFs + {} fixed-interface modes ({:.1}–{:.1} Hz) = {} of {} DOFs",
            red.method,
            red.boundary_dofs,
            red.modes,
            red.lowest_mode_hz,
            red.highest_mode_hz,
            red.reduced_dofs,
            red.full_dofs
        );
    }
    for st in &r.summary.state_time {
        let parts: Vec<String> = st
            .time_s
            .iter()
            .map(|(s, t)| format!("{s} {t:.4} s"))
            .collect();
        println!("  {}: {}", st.element, parts.join(", "));
    }
    let revs = (r.summary.duration_s * r.omega_rad_s / std::f64::consts::TAU).max(1e-300);
    for s in &r.summary.surfaces {
        println!(
            "  {} force jump (switching function {}): {} crossings ({:.1} per revolution), {} rests ({:.2} per revolution), resting {:.4} s ({:.2} %)",
            s.element,
            s.surface,
            s.crossings,
            s.crossings as f64 / revs,
            s.rests,
            s.rests as f64 / revs,
            s.rest_time_s,
            100.0 * s.rest_time_s / r.summary.duration_s.max(1e-300)
        );
    }
    if let Some(b) = case.outside_validity() {
        println!(
            "  motion at {}: no verdict — {}",
            case.observe.dof,
            crate::case::validity_label(b)
        );
    }
    if let Some(c) = &case.classification {
        println!(
            "  motion at {}: {} — {}",
            case.observe.dof, c.verdict, c.reason
        );
        if let (Some(l), Some(per_rev)) = (&c.numbers.lyapunov, c.numbers.lyapunov_per_rev) {
            println!(
                "  largest Lyapunov exponent: {:.4e} 1/s ({per_rev:.4} per revolution, over {:.3} s)",
                l.per_second, l.averaging_time_s
            );
        }
    }
    if let Some(cert) = &case.certificate {
        println!("  certificate [{}]: {}", cert.scope(), cert.outcome);
    }
}

/// Parses `--propagator` (`run`, `sweep`).
pub fn parse_propagator(s: &str) -> Result<rotordyn_transient::Propagator, String> {
    use rotordyn_transient::Propagator;
    match s {
        "auto" => Ok(Propagator::Auto),
        "modal" => Ok(Propagator::Modal),
        "physical" => Ok(Propagator::Physical),
        _ => Err(format!("'{s}': allowed values are auto, modal, physical")),
    }
}
