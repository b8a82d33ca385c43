//! `rotordyn continue MODEL --param PATH=a:b --out DIR [--period N]`:
//! pseudo-arclength continuation of the periodic branch (see
//! `rotordyn_transient::continuation`) in one numeric model parameter.
//!
//! The model is rebuilt at every parameter value (the same dotted paths and
//! aliases as `sweep --param`); the branch starts from the linear steady
//! state at `a` and runs towards `b`. Writes, as one unit (a re-run
//! replaces the folder whole):
//!
//! - `branch.parquet`: one row per branch point — branch index, periods,
//!   parameter, the observed DOF's min/max/amplitude over the orbit,
//!   stability, leading |μ|, the critical multiplier's type, all multipliers
//!   (re, im lists) and the kind of a bifurcation located after the point;
//! - `branch.json`: the run's settings, each branch's stop reason and cost,
//!   and the located bifurcation points;
//! - `branch.svg/png`: amplitude against the parameter, stable solid,
//!   unstable dashed, bifurcation points marked.
//!
//! Jacobian: exact (propagated) when no step is split at a located event
//! (`--no-events`, or a model without switching elements), else central
//! differences of the map (see `rotordyn_transient::shooting`).

use super::common::{assemble, load_model, print_json, rpm_to_rad_s, staged_output};
use crate::error::{CliError, CliResult};
use rotordyn_io::{ColumnData, Table};
use rotordyn_transient::{
    continue_branch, elements_from_faults, BifurcationKind, Branch, ContinuationSettings,
    CriticalType, ForcedProblem, Jacobian, ShootingError, ShootingSettings,
};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Arguments of `rotordyn continue`.
#[derive(Clone, Debug, clap::Args)]
pub struct ContinueArgs {
    /// Model file or preset name.
    pub model: String,
    /// Continued parameter PATH=A:B (dotted model path or alias, e.g. speed=4000:6000 or rub.k_r=1e6:8e6).
    #[arg(long = "param")]
    pub param: String,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Forcing periods per orbit of the first branch (1: period-1).
    #[arg(long, default_value_t = 1)]
    pub period: usize,
    /// DOF whose amplitude is reported (default: the model's first probe).
    #[arg(long)]
    pub observe: Option<String>,
    /// Steps per revolution (default: the model's).
    #[arg(long)]
    pub steps_per_rev: Option<usize>,
    /// Points per branch at most.
    #[arg(long, default_value_t = 200)]
    pub max_points: usize,
    /// Integrate without event location (exact monodromy, cheaper; less accurate for stiff contacts).
    #[arg(long)]
    pub no_events: bool,
    /// Switch every fault off (a linear branch).
    #[arg(long)]
    pub no_faults: bool,
    /// Do not follow the period-doubled branches.
    #[arg(long)]
    pub no_switch: bool,
    /// Print branch.json on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `branch.json`.
#[derive(Serialize)]
struct BranchFile<'a> {
    program: &'static str,
    model: &'a str,
    param: &'a str,
    range: [f64; 2],
    observe: &'a str,
    steps_per_rev: usize,
    event_location: bool,
    jacobian: Jacobian,
    tolerance: f64,
    locate_tolerance: f64,
    branches: Vec<BranchSummary>,
}

#[derive(Serialize)]
struct BranchSummary {
    periods: usize,
    points: usize,
    stop: String,
    map_evaluations: u64,
    corrector_iterations_mean: f64,
    parent: Option<(usize, usize)>,
    bifurcations: Vec<BifurcationSummary>,
}

#[derive(Serialize)]
struct BifurcationSummary {
    kind: BifurcationKind,
    p: f64,
    p_bracket: f64,
    multiplier: [f64; 2],
    amplitude_m: f64,
}

/// Parses `PATH=A:B`.
fn parse_param(text: &str) -> CliResult<(String, f64, f64)> {
    let bad = |why: &str| {
        CliError::input(format!(
            "--param `{text}`: {why}; expected PATH=A:B with two distinct finite numbers, e.g. speed=4000:6000"
        ))
    };
    let (path, range) = text.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let path = path.trim();
    if path.is_empty() {
        return Err(bad("empty parameter path"));
    }
    let parts: Vec<&str> = range.split(':').collect();
    if parts.len() != 2 {
        return Err(bad("the range must be A:B"));
    }
    let num = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let (a, b) = match (num(parts[0]), num(parts[1])) {
        (Some(a), Some(b)) if a != b => (a, b),
        _ => return Err(bad("A and B must be distinct finite numbers")),
    };
    Ok((path.to_string(), a, b))
}

fn amplitude(range: (f64, f64)) -> f64 {
    range.0.abs().max(range.1.abs())
}

/// Runs `rotordyn continue`.
pub fn run(args: &ContinueArgs) -> CliResult<()> {
    let (path, a, b) = parse_param(&args.param)?;
    if args.period == 0 || args.period > 64 {
        return Err(CliError::input(format!(
            "--period {}: must be 1..=64",
            args.period
        )));
    }
    if args.max_points < 2 {
        return Err(CliError::input(format!(
            "--max-points {}: must be >= 2",
            args.max_points
        )));
    }
    let lm = load_model(&args.model)?;
    let build = |p: f64| -> CliResult<(rotordyn_model::Model, rotordyn_fe::RotorSystem)> {
        let mut model = rotordyn_model::apply_overrides(&lm.text, &lm.name, &[(path.as_str(), p)])
            .map_err(|e| CliError::input(e.to_string()))?;
        // a `start_file` is relative to the model file's folder
        if let Some(dir) = Path::new(&lm.name).parent() {
            model.set_base_dir(dir);
        }
        if args.no_faults {
            model = model.without_faults();
        }
        let sys = assemble(&model, &lm.name)?;
        Ok((model, sys))
    };
    // the first point checks the path and gives the settings and DOF names
    let (model0, sys0) = build(a)?;
    let mut transient = crate::case::settings_from_model(&model0);
    if let Some(n) = args.steps_per_rev {
        if n < 4 {
            return Err(CliError::input(format!(
                "--steps-per-rev {n}: must be >= 4"
            )));
        }
        transient.steps_per_period = n;
    }
    if args.no_events {
        transient.event_location = false;
    }
    let observe = match &args.observe {
        Some(s) => s.clone(),
        None => model0
            .output
            .probes
            .first()
            .cloned()
            .or_else(|| {
                model0
                    .fault_probes()
                    .into_iter()
                    .find(|p| p.ends_with(".y"))
            })
            .unwrap_or_else(|| sys0.dofs.name(0)),
    };
    // a physical name (`disk2.y`) stands for a DOF of this mesh
    let dof_name = model0
        .probe_dof_name(&observe)
        .map_err(|why| CliError::input(format!("--observe `{observe}`: {why}")))?;
    let obs = sys0.dofs.index_by_name(&dof_name).ok_or_else(|| {
        CliError::input(format!(
            "--observe `{observe}`: no such DOF in {} (e.g. {})",
            lm.name,
            sys0.dofs.name(0)
        ))
    })?;
    let elements0 = elements_from_faults(&sys0.faults, &sys0.dofs)
        .map_err(|e| CliError::input(format!("{}: {e}", lm.name)))?;
    let switching = elements0.iter().any(|e| e.n_switching() > 0);
    let jacobian = if transient.event_location && switching {
        Jacobian::FiniteDifference
    } else {
        Jacobian::Exact
    };
    // `start = "state"`: the first orbit's guess is the given state (at its
    // time t0, the section's phase); otherwise the linear steady state
    let (z0, t0_s) = match model0.integrator.start {
        rotordyn_model::Start::State => {
            let omega0 = rpm_to_rad_s(model0.operating.speed_rpm);
            match rotordyn_study::start_state(&model0, &sys0, omega0)? {
                rotordyn_transient::Start::State { t0_s, q, v } => (Some([q, v].concat()), t0_s),
                rotordyn_transient::Start::Rest => (None, 0.0),
            }
        }
        _ => (None, 0.0),
    };
    let settings = ContinuationSettings {
        shooting: ShootingSettings {
            transient,
            periods: args.period,
            jacobian,
            t0_s,
            ..Default::default()
        },
        p_start: a,
        p_end: b,
        max_points: args.max_points,
        switch_at_period_doubling: !args.no_switch,
        ..Default::default()
    };
    let family = |p: f64| -> Result<ForcedProblem, ShootingError> {
        let (model, sys) = build(p).map_err(|e| ShootingError::Problem(e.message))?;
        let elements = elements_from_faults(&sys.faults, &sys.dofs)?;
        Ok(ForcedProblem {
            omega: rpm_to_rad_s(model.operating.speed_rpm),
            sys,
            elements,
        })
    };
    let started = std::time::Instant::now();
    let branches = continue_branch(&family, z0.as_deref(), &settings)
        .map_err(|e| CliError::runtime(format!("{}: continuation failed: {e}", lm.name)))?;
    let points: usize = branches.iter().map(|b| b.points.len()).sum();
    eprintln!(
        "continue: {} branches, {points} points, {:.3} s per point",
        branches.len(),
        started.elapsed().as_secs_f64() / points.max(1) as f64
    );
    let summary = BranchFile {
        program: concat!("rotordyn ", env!("CARGO_PKG_VERSION")),
        model: &lm.name,
        param: &path,
        range: [a, b],
        observe: &observe,
        steps_per_rev: settings.shooting.transient.steps_per_period,
        event_location: settings.shooting.transient.event_location,
        jacobian,
        tolerance: settings.shooting.tolerance,
        locate_tolerance: settings.locate_tolerance,
        branches: branches.iter().map(|b| summarise(b, obs)).collect(),
    };
    let staged = staged_output(&args.out, "continue")?;
    write_outputs(staged.path(), &branches, &summary, obs, &path)?;
    staged.commit()?;
    if args.json {
        print_json(&summary)?;
    }
    Ok(())
}

fn summarise(b: &Branch, obs: usize) -> BranchSummary {
    let iters: usize = b.points.iter().map(|p| p.iterations).sum();
    BranchSummary {
        periods: b.periods,
        points: b.points.len(),
        stop: b.stop.clone(),
        map_evaluations: b.map_evaluations,
        corrector_iterations_mean: iters as f64 / b.points.len().max(1) as f64,
        parent: b.parent,
        bifurcations: b
            .bifurcations
            .iter()
            .map(|x| BifurcationSummary {
                kind: x.kind,
                p: x.p,
                p_bracket: x.p_bracket,
                multiplier: [x.multiplier.re, x.multiplier.im],
                amplitude_m: x
                    .point
                    .q_range
                    .get(obs)
                    .copied()
                    .map_or(f64::NAN, amplitude),
            })
            .collect(),
    }
}

fn kind_label(k: BifurcationKind) -> &'static str {
    match k {
        BifurcationKind::Fold => "fold",
        BifurcationKind::PeriodDoubling => "period-doubling",
        BifurcationKind::NeimarkSacker => "neimark-sacker",
    }
}

fn write_outputs(
    dir: &Path,
    branches: &[Branch],
    summary: &BranchFile<'_>,
    obs: usize,
    path: &str,
) -> CliResult<()> {
    let (mut branch_ix, mut periods) = (Vec::new(), Vec::new());
    let (mut param, mut qmin, mut qmax, mut amp) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut stable = Vec::new();
    let mut lead = Vec::new();
    let mut critical = Vec::new();
    let mut mre = Vec::new();
    let mut mim = Vec::new();
    let mut bif = Vec::new();
    for (bi, b) in branches.iter().enumerate() {
        for (k, p) in b.points.iter().enumerate() {
            let r = p.q_range.get(obs).copied().unwrap_or((f64::NAN, f64::NAN));
            branch_ix.push(bi as i64);
            periods.push(b.periods as i64);
            param.push(p.p);
            qmin.push(r.0);
            qmax.push(r.1);
            amp.push(amplitude(r));
            stable.push(p.floquet.stable);
            lead.push(p.floquet.leading_modulus());
            critical.push(
                match p.floquet.critical {
                    CriticalType::Fold => "real-positive",
                    CriticalType::PeriodDoubling => "real-negative",
                    CriticalType::NeimarkSacker => "complex",
                }
                .to_string(),
            );
            mre.push(p.floquet.multipliers.iter().map(|m| m.re).collect());
            mim.push(p.floquet.multipliers.iter().map(|m| m.im).collect());
            let kinds: Vec<&str> = b
                .bifurcations
                .iter()
                .filter(|x| x.after_index == k)
                .map(|x| kind_label(x.kind))
                .collect();
            bif.push(kinds.join(","));
        }
    }
    let table = Table::new("branch")
        .with("branch", ColumnData::I64(branch_ix))
        .with("periods", ColumnData::I64(periods))
        .with(path.to_string(), ColumnData::F64(param))
        .with("q_min [m]", ColumnData::F64(qmin))
        .with("q_max [m]", ColumnData::F64(qmax))
        .with("amplitude [m]", ColumnData::F64(amp))
        .with("stable", ColumnData::Bool(stable))
        .with("leading_modulus", ColumnData::F64(lead))
        .with("critical", ColumnData::Str(critical))
        .with("multipliers_re", ColumnData::ListF64(mre))
        .with("multipliers_im", ColumnData::ListF64(mim))
        .with("bifurcation_after", ColumnData::Str(bif))
        .meta("observe", summary.observe)
        .meta("param", path);
    table.write_parquet(&dir.join("branch.parquet"))?;
    rotordyn_io::write_json(&dir.join("branch.json"), summary)?;
    figure(dir, branches, obs, path)
}

fn figure(dir: &Path, branches: &[Branch], obs: usize, path: &str) -> CliResult<()> {
    use rotordyn_plot::{xy_lines, Format, LineKind, Series, XyLinesData};
    let mut series = Vec::new();
    for (bi, b) in branches.iter().enumerate() {
        if b.points.is_empty() {
            continue;
        }
        let x: Vec<f64> = b.points.iter().map(|p| p.p).collect();
        let amp: Vec<f64> = b
            .points
            .iter()
            .map(|p| p.q_range.get(obs).copied().map_or(f64::NAN, amplitude) * 1e6)
            .collect();
        // a segment between two points is drawn in the style of its end
        // point; neighbours overlap by one point so the curve is unbroken
        let pick = |want: bool| -> Vec<f64> {
            (0..amp.len())
                .map(|i| {
                    let here = b.points[i].floquet.stable == want;
                    let next = b
                        .points
                        .get(i + 1)
                        .is_some_and(|q| q.floquet.stable == want);
                    if here || next {
                        amp[i]
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        };
        let tag = format!("period-{}", b.periods);
        series.push(Series {
            label: format!("{tag} stable (branch {bi})"),
            x: x.clone(),
            y: pick(true),
            kind: LineKind::Solid,
        });
        series.push(Series {
            label: format!("{tag} unstable (branch {bi})"),
            x,
            y: pick(false),
            kind: LineKind::Dashed,
        });
        if !b.bifurcations.is_empty() {
            series.push(Series {
                label: format!("bifurcations (branch {bi})"),
                x: b.bifurcations.iter().map(|x| x.p).collect(),
                y: b.bifurcations
                    .iter()
                    .map(|x| {
                        x.point
                            .q_range
                            .get(obs)
                            .copied()
                            .map_or(f64::NAN, amplitude)
                            * 1e6
                    })
                    .collect(),
                kind: LineKind::Points,
            });
        }
    }
    // a series with nothing drawable (e.g. no unstable part) is left out
    series.retain(|s| s.y.iter().any(|v| v.is_finite()));
    let data = XyLinesData {
        title: "Periodic branch (continuation)".into(),
        x_label: path.to_string(),
        y_label: "amplitude max|q| (µm)".into(),
        series,
        ..Default::default()
    };
    xy_lines(&data, &dir.join("branch"), Format::Both)
        .map_err(|e| CliError::runtime(format!("figure: {e}")))
}
