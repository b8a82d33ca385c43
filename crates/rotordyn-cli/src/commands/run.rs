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
//! `end_state.json` holds the state the run ended in (time, q and q̇ of
//! every DOF, the system hash; see `rotordyn_study::end_state`): a model
//! with `start = "state"` and `start_file = "<this folder>/end_state.json"`
//! continues the run from it.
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

use super::common::{free_free_warning, load_model, print_json, staged_output};
use crate::error::{CliError, CliResult};
use rotordyn_io::{ColumnData, Table};
use rotordyn_study::{validity_label, CaseIntegrator};
use rotordyn_study::{Case, CaseConfig, CaseOutcome, Error, RunOverrides, VerdictChecks};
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
    pub certify: rotordyn_study::Certify,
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
    /// Record the probes every N-th step (a divisor of the steps per revolution).
    pub decimate: usize,
}

/// Runs the command: the case ([`rotordyn_study::Case`]) set up from the
/// flags, its pre-flight warnings on stderr, the run, then the files and
/// the report.
pub fn run(model_arg: &str, out: &Path, o: &RunOptions) -> CliResult<()> {
    let lm = load_model(model_arg)?;
    let config = CaseConfig {
        overrides: RunOverrides {
            revs: o.revs,
            discard: o.discard,
            steps_per_rev: o.steps_per_rev,
            modes: o.modes,
            propagator: o.propagator,
        },
        observe: o.figure.as_deref(),
        speed_rpm: o.speed_rpm,
        // The faults are filtered out of the model before assembly: the
        // transient solver sees a system without fault elements.
        no_faults: o.no_faults,
    };
    let mut case = Case::configure(lm, &config)?;
    if o.decimate != 1 {
        case = case
            .record_every(o.decimate)
            .map_err(|e| CliError::input(format!("--decimate {}: {e}", o.decimate)))?;
    }
    if let Some(w) = free_free_warning(case.model(), &case.loaded().name) {
        eprintln!("{w}");
    }
    let checks = VerdictChecks {
        certify: o.certify,
        lyapunov: o.lyapunov,
        integrator: o.integrator,
    };
    check_modes_first(&case)?;
    let warnings = case.preflight();
    for w in &warnings {
        eprintln!("warning [{}]: {}", w.code, w.message);
    }
    case.check(&checks)?;
    // every file goes to a staging folder that replaces `out` whole at the end
    let staged = staged_output(out, "run")?;
    let dir = staged.path().to_path_buf();
    let name = case.loaded().name.clone();
    let speed = case.speed_rpm();
    let run = match case.run_with_warnings(&checks, warnings) {
        Ok(run) => run,
        Err(Error::Solver { failure, .. }) => {
            // nothing to analyse: the summary records the failure
            let summary = case.failed_summary(&failure);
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
        Err(e) => return Err(e.into()),
    };
    let r = &run.outcome.response;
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
        .meta("model", name.clone())
        .meta("model_hash", run.model_hash.clone())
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
    let summary = run.summary();
    rotordyn_io::write_json(&dir.join("summary.json"), &summary)?;
    // the state the run ended in, for `start = "state"`, `start_file = ...`
    let end = rotordyn_study::EndState::of(case.model(), case.system(), r, speed);
    rotordyn_io::write_json(&dir.join("end_state.json"), &end)?;
    let observe = &run.outcome.observe;
    if !o.no_figure {
        let settings = &run.settings;
        let node = observe.dof.split('.').next().unwrap_or("node").to_string();
        super::figures::four_panel(
            &run.outcome,
            &format!("{name} at {speed} rpm, {}", observe.shown()),
            &dir.join(format!("figure-{node}")),
            settings.steps_per_period / settings.decimation.max(1),
            10,
        )?;
    }
    staged.commit()?;
    if o.json {
        print_json(&summary)?;
    } else {
        print_report(&name, speed, out, &run.outcome, o.no_faults);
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
    if let Some(f) = &run.failure {
        return Err(CliError::runtime(format!(
            "verdict check failed: {}; the Δt run is in {}",
            f.line(speed),
            out.display()
        )));
    }
    Ok(())
}

/// `--modes N` against the system before the pre-flight warnings, as
/// before the move (a bad N is refused without them).
fn check_modes_first(case: &Case) -> CliResult<()> {
    Ok(rotordyn_study::check_modes(
        case.system(),
        case.speed_rpm(),
        case.settings(),
    )?)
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
fn print_report(name: &str, speed: f64, out: &Path, case: &CaseOutcome, no_faults: bool) {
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
            case.observe.shown(),
            validity_label(b)
        );
    }
    if let Some(c) = &case.classification {
        println!(
            "  motion at {}: {} — {}",
            case.observe.shown(),
            c.verdict,
            c.reason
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
