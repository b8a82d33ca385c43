//! The report's stages: plan the nonlinear jobs, run them in parallel, then
//! turn results into report blocks, figures and data files.

use super::cases::{case_model, paper_cases, Study, Variant};
use super::doc::{Block, Doc};
use super::names;
use super::verdicts::{comparison_section, Results, Standing};
use super::{PaperOptions, Resolution, Stage};
use crate::certify::Certify;
use crate::commands::common::rpm_to_rad_s;
use crate::commands::figures;
use crate::error::{CliError, CliResult};
use rayon::prelude::*;
use rotordyn_io::{ColumnData, Table};
use rotordyn_linear::Whirl;
use rotordyn_model::{presets, Model, Support};
use rotordyn_plot as plot;
use rotordyn_signals::classify::Motion;
use rotordyn_study::{run_case, settings_from_model, CaseOutcome, Observe};
use std::path::Path;
use std::time::Instant;

/// One nonlinear run of the report.
struct Job {
    key: String,
    model: Model,
    node: usize,
    /// How much of the verdict's certificate runs.
    certify: Certify,
    /// Give the classifier the largest Lyapunov exponent (at Δt/2 too
    /// with `verify`).
    lyapunov: bool,
    keep_series: bool,
}

fn rt<E: std::fmt::Display>(e: E) -> CliError {
    CliError::runtime(e.to_string())
}

fn base_model(res: &Resolution) -> CliResult<Model> {
    let mut m = presets::get("paper").ok_or_else(|| CliError::runtime("preset `paper` missing"))?;
    m.integrator.steps_per_rev = res.steps_per_rev;
    m.integrator.revs = res.revs;
    m.integrator.discard_revs = res.discard;
    Ok(m)
}

/// The model hash of the preset `paper` as written (what `rotordyn run
/// paper` reports): SHA-256 of its canonical TOML.
fn preset_hash() -> String {
    presets::get("paper")
        .and_then(|m| m.model_hash().ok())
        .unwrap_or_default()
}

fn speeds(res: &Resolution) -> Vec<f64> {
    // 500 + k·step, not a running sum (which drifts off the round speeds)
    let n = ((8000.0 - 500.0) / res.speed_step_rpm + 1e-9).floor() as usize;
    (0..=n)
        .map(|k| 500.0 + res.speed_step_rpm * k as f64)
        .collect()
}

fn kr_values(res: &Resolution) -> Vec<f64> {
    let n = res.kr_points.max(2);
    (0..n)
        .map(|i| 10f64.powf(5.0 + 3.0 * i as f64 / (n - 1) as f64))
        .collect()
}

fn plan(full: &Model, res: &Resolution, stages: &[Stage]) -> Vec<Job> {
    let base = full;
    let mut jobs = Vec::new();
    let want = |s: Stage| stages.contains(&s);
    for case in paper_cases() {
        let in_study = match case.study {
            Study::RubStiffness => want(Stage::RubStiffness),
            Study::LoosenessStiffness => want(Stage::LoosenessStiffness),
            Study::Speed => want(Stage::Speed),
        };
        if in_study || want(Stage::Comparison) {
            for v in [Variant::Base, Variant::Secant] {
                jobs.push(Job {
                    key: format!("{}/{}", case.id, v.tag()),
                    model: case_model(base, &case, v),
                    node: case.node,
                    certify: res.certify,
                    lyapunov: res.lyapunov,
                    keep_series: in_study && v == Variant::Base,
                });
            }
        }
        if want(Stage::Comparison) && res.variants {
            for v in Variant::TESTS {
                jobs.push(Job {
                    key: format!("{}/{}", case.id, v.tag()),
                    model: case_model(base, &case, v),
                    node: case.node,
                    certify: Certify::None,
                    lyapunov: false,
                    keep_series: false,
                });
            }
        }
    }
    let mut sweep_base = base.clone();
    sweep_base.integrator.revs = res.sweep_revs.0;
    sweep_base.integrator.discard_revs = res.sweep_revs.1;
    let base = &sweep_base;
    if want(Stage::Waterfall) || want(Stage::Bifurcation) {
        for s in speeds(res) {
            let mut m = base.clone();
            m.operating.speed_rpm = s;
            jobs.push(Job {
                key: format!("speed/{s}"),
                model: m,
                node: 4,
                certify: Certify::None,
                lyapunov: false,
                keep_series: false,
            });
        }
    }
    if want(Stage::Bifurcation) {
        for (i, k) in kr_values(res).into_iter().enumerate() {
            let mut m = base.clone();
            m.faults.rub.iter_mut().for_each(|r| r.k_r = Some(k));
            jobs.push(Job {
                key: format!("kr/{i:03}"),
                model: m,
                node: 4,
                certify: Certify::None,
                lyapunov: false,
                keep_series: false,
            });
        }
    }
    if want(Stage::Bands) {
        for s in [1000.0, 2000.0, 3000.0, 4000.0] {
            let mut m = full.clone();
            m.operating.speed_rpm = s;
            jobs.push(Job {
                key: format!("bands/{s}"),
                model: m,
                node: 4,
                certify: Certify::None,
                lyapunov: false,
                keep_series: true,
            });
        }
    }
    jobs
}

fn run_job(job: &Job) -> Result<CaseOutcome, String> {
    let sys = rotordyn_fe::assemble(&job.model).map_err(|e| e.to_string())?;
    let observe = Observe::node(&sys, job.node).map_err(|e| e.to_string())?;
    let mut settings = settings_from_model(&job.model);
    // Both observation points of the paper are recorded in every run.
    rotordyn_study::add_probes(
        &mut settings,
        &sys,
        &["node4.y", "node4.x", "node6.y", "node3.x"],
    )
    .map_err(|e| e.to_string())?;
    let mut out = run_case(
        &job.model,
        &sys,
        job.model.operating.speed_rpm,
        &settings,
        &observe,
        None,
        rotordyn_study::VerdictChecks {
            certify: job.certify,
            lyapunov: job.lyapunov,
            ..Default::default()
        },
    )
    .map_err(|e| CliError::from(e).message)?;
    if let Some(s) = &out.spectrum {
        out.spectrum = Some(s.decimated(Some(6.0), 3000));
    }
    if !job.keep_series {
        out.response.probes.clear();
        out.response.t.clear();
        out.y.clear();
        out.x.clear();
        out.vy.clear();
    }
    Ok(out)
}

/// Builds the report document (runs every job of the selected stages).
pub fn build(o: &PaperOptions, stages: &[Stage]) -> CliResult<Doc> {
    let started = Instant::now();
    let res = Resolution::new(o.quick);
    let base = base_model(&res)?;
    let jobs = plan(&base, &res, stages);
    let bar = if o.progress {
        let b = indicatif::ProgressBar::new(jobs.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} paper study [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let results: Results = jobs
        .par_iter()
        .map(|j| {
            let r = run_job(j);
            bar.inc(1);
            (j.key.clone(), r)
        })
        .collect();
    bar.finish_and_clear();
    let run_secs = started.elapsed().as_secs_f64();

    let mut doc = Doc {
        title: "Looseness–rubbing coupling fault in a dual-disk rotor: the study reproduced".into(),
        ..Default::default()
    };
    let hash = preset_hash();
    let study_hash = base.model_hash().unwrap_or_default();
    doc.push(Block::P(format!(
        "Reproduction of Liu, Tai, Li, Dong, Wen, *Characteristic analysis of looseness-rubbing coupling fault in dual-disk rotor system*, on rotordyn's built-in `paper` model, read as documented in MODEL.md. Produced by rotordyn {} ({}). Model hash `{}`: the preset `paper` as written, the hash `rotordyn run paper` gives; with the study's integrator settings ({} steps/rev, {} revolutions, {} discarded) written into it the hash is `{}`.",
        env!("CARGO_PKG_VERSION"),
        if o.quick { "quick mode: coarse time step and short records, for a first look only" } else { "full resolution" },
        &hash[..hash.len().min(16)],
        base.integrator.steps_per_rev,
        base.integrator.revs,
        base.integrator.discard_revs,
        &study_hash[..study_hash.len().min(16)]
    )));
    let out = &o.out;
    for s in stages {
        match s {
            Stage::Model => model_section(&mut doc, &base, out)?,
            Stage::Linear => linear_section(&mut doc, &base, &res, out)?,
            Stage::RubStiffness => {
                study_section(&mut doc, &base, Study::RubStiffness, &results, &res, out)?
            }
            Stage::LoosenessStiffness => study_section(
                &mut doc,
                &base,
                Study::LoosenessStiffness,
                &results,
                &res,
                out,
            )?,
            Stage::Speed => study_section(&mut doc, &base, Study::Speed, &results, &res, out)?,
            Stage::Waterfall => waterfall_section(&mut doc, &results, &res, out)?,
            Stage::Bands => bands_section(&mut doc, &results, &res, out)?,
            Stage::Bifurcation => bifurcation_section(&mut doc, &base, &results, &res, out)?,
            Stage::Comparison => comparison_section(&mut doc, &base, &results, out)?,
        }
    }
    provenance(
        &mut doc,
        &base,
        &res,
        jobs.len(),
        run_secs,
        started.elapsed().as_secs_f64(),
    );
    Ok(doc)
}

fn fig(doc: &mut Doc, stem: &str, caption: String) {
    doc.push(Block::Figure {
        stem: format!("figures/{stem}"),
        caption,
    });
}

/// The node the rub-stiffness cases observe (paper Fig. 6: disk 2).
fn rub_study_node() -> usize {
    paper_cases()
        .iter()
        .find(|c| c.study == Study::RubStiffness)
        .map_or(4, |c| c.node)
}

/// Where the (first) rub contact acts, by physical name: `disk 2 (disk2.x, disk2.y)`.
fn rub_at(m: &Model) -> String {
    let node = m
        .items()
        .into_iter()
        .find(|it| it.kind == rotordyn_model::ItemKind::Rub)
        .and_then(|it| it.node);
    match node {
        Some(n) => format!(
            "at {} ({}, {})",
            names::item_name(m, n),
            names::probe_name(m, n, "x"),
            names::probe_name(m, n, "y")
        ),
        None => "no rub".into(),
    }
}

/// The drawing's label of the pedestal named `name`: its name, probe and
/// looseness gap, from the model (`middle pedestal (pedestal.y, looseness
/// δ = 10 µm)`).
fn pedestal_label(m: &Model, name: &str) -> String {
    let Some(i) = m.pedestals.iter().position(|p| p.name == name) else {
        return name.to_string();
    };
    let node = m.pedestal_node(i);
    let gap = match &m.pedestals[i].support {
        Support::Looseness { gap, direction, .. } => Some((*gap, direction)),
        _ => None,
    };
    match gap {
        Some((g, dir)) => {
            let d = match dir {
                rotordyn_model::PedestalDirection::X => "x",
                rotordyn_model::PedestalDirection::Y => "y",
            };
            format!(
                "{name} ({}, looseness δ = {} µm)",
                names::probe_name(m, node, d),
                rotordyn_model::fmt_num(g * 1e6)
            )
        }
        None => format!("{name} ({})", names::probe_name(m, node, "y")),
    }
}

fn model_section(doc: &mut Doc, m: &Model, out: &Path) -> CliResult<()> {
    doc.push(Block::H2("1. The model".into()));
    let mesh = m.mesh();
    let mut shaft = Vec::new();
    for e in &mesh.elements {
        let z0 = mesh.nodes_z[e.left_node - 1];
        shaft.push(plot::ShaftSection {
            z_start_m: z0,
            z_end_m: z0 + e.length,
            outer_diameter_m: e.outer_diameter,
            inner_diameter_m: e.inner_diameter,
        });
    }
    let sys = crate::commands::common::assemble(m, "paper")?;
    let disks = m
        .disks
        .iter()
        .map(|d| plot::DiskMark {
            z_m: d.z.unwrap_or_else(|| {
                d.node
                    .and_then(|n| mesh.nodes_z.get(n - 1).copied())
                    .unwrap_or(0.0)
            }),
            outer_diameter_m: d.outer_diameter.unwrap_or(0.08),
            width_m: d.width.unwrap_or(0.015),
            label: d.name.clone().unwrap_or_default(),
        })
        .collect();
    let bearings = m
        .bearings
        .iter()
        .map(|b| plot::BearingMark {
            z_m: b.z.unwrap_or_else(|| {
                b.node
                    .and_then(|n| mesh.nodes_z.get(n - 1).copied())
                    .unwrap_or(0.0)
            }),
            label: b.name.clone().unwrap_or_default(),
            pedestal: b.pedestal.as_ref().map(|p| plot::PedestalMark {
                loose: true,
                label: pedestal_label(m, p),
            }),
        })
        .collect();
    let rubs = m
        .faults
        .rub
        .iter()
        .map(|r| plot::RubMark {
            z_m: r.z.unwrap_or(0.48),
            clearance_m: r.clearance,
            // the drawing adds the clearance (`casing, c = 210 µm`)
            label: "casing".into(),
        })
        .collect();
    let nodes = sys
        .nodes
        .iter()
        .filter(|n| n.kind == rotordyn_fe::NodeKind::Shaft)
        .map(|n| plot::NodeMark {
            number: n.number,
            z_m: n.z_m,
        })
        .collect();
    let data = plot::RotorDrawingData {
        title: "Dual-disk, triple-bearing rotor with a loose middle pedestal and rub at disk 2"
            .into(),
        shaft,
        disks,
        bearings,
        rubs,
        nodes,
    };
    plot::rotor_drawing(&data, &out.join("figures/rotor"), plot::Format::Both).map_err(rt)?;
    fig(doc, "rotor", "The rotor (paper Figs. 1 and 5): shaft nodes 1–5, disks at nodes 2 and 4, bearings at 1, 3, 5; the middle bearing sits on pedestal node 6 (vertical DOF y6) with the looseness support; the casing clearance is at disk 2.".into());
    let rows = vec![
        vec!["shaft".into(), "d = 10 mm, L = 640 mm, 4 Timoshenko elements (Cowper κ), gyroscopic".into(), "paper §3".into()],
        vec!["steel".into(), "E = 2.11e11 Pa, ρ = 7810 kg/m³, ν = 0.3".into(), "**not stated** (MODEL.md §2)".into()],
        vec!["disks".into(), "⌀80 mm × 15 mm, bore 10 mm: m = 0.5797 kg, Id = 2.464e-4, Ip = 4.710e-4 kg·m²".into(), "paper §3, inertias from geometry".into()],
        vec!["bearings".into(), "k = 2e5 N/m, c = 2e3 N·s/m at nodes 1, 3, 5 (paper writes \"N/m\" for c)".into(), "paper §3".into()],
        vec!["pedestal".into(), "m6 = 1.1 kg, kf2 = 8e5 N/m, kf3 = 1e9 N/m, δ = 10 µm, two-piece law (Eq. 2)".into(), "paper §3".into()],
        vec!["pedestal damping".into(), "c_f = 2e3 N·s/m".into(), "**not stated**".into()],
        vec!["looseness force".into(), "`continuous` (slope k_f on each piece); `secant` (F = −k_f(y)·y, jump at δ) shown beside it".into(), "**choice** (MODEL.md §3)".into()],
        vec!["rub".into(), format!("{}, c = 210 µm, f = 0.3, linear k_r (2e5, 5e6, 8e7 N/m)", rub_at(m)), "paper §3".into()],
        vec!["friction direction".into(), "`slip`: opposes the slip velocity Ω·R + whirl; Eq. 8 (fixed sign) as a variant".into(), "**choice** (MODEL.md §4)".into()],
        vec!["unbalance".into(), "156e-6 kg·m on each disk, phases 0° and 0°".into(), "magnitude stated, **phase not stated**".into()],
        vec!["journal masses m1, m3, m5".into(), "0".into(), "**not stated**".into()],
        vec!["gravity".into(), "off (the paper's equations have none); on as a variant".into(), "**not stated**".into()],
        vec!["speed".into(), "4500 rpm".into(), "paper §3".into()],
        vec!["linear analyses".into(), "looseness support linearised `closed` (kf3)".into(), "**choice** (MODEL.md §3)".into()],
    ];
    doc.push(Block::Table {
        headers: vec!["item".into(), "value".into(), "source".into()],
        rows,
    });
    Ok(())
}

fn linear_section(doc: &mut Doc, m: &Model, res: &Resolution, out: &Path) -> CliResult<()> {
    doc.push(Block::H2("2. Linear analysis".into()));
    let sys = crate::commands::common::assemble(m, "paper")?;
    let lin = rotordyn_fe::linearization_of(m);
    let n = (10000.0 / res.campbell_step_rpm).round() as usize;
    let rpm: Vec<f64> = (0..=n).map(|i| i as f64 * res.campbell_step_rpm).collect();
    let om: Vec<f64> = rpm.iter().map(|&r| rpm_to_rad_s(r)).collect();
    let camp = rotordyn_linear::campbell(&sys, &om, 8, lin).map_err(rt)?;
    let crit =
        rotordyn_linear::critical_speeds(&sys, (0.0, rpm_to_rad_s(10000.0)), lin, 1).map_err(rt)?;
    let open = rotordyn_linear::critical_speeds(
        &sys,
        (0.0, rpm_to_rad_s(10000.0)),
        rotordyn_fe::Linearization::Open,
        1,
    )
    .map_err(rt)?;
    let data = plot::CampbellData {
        title: "Campbell diagram (looseness support closed, kf3)".into(),
        speed_rpm: camp.speeds_rpm.clone(),
        modes: figures::campbell_modes(&camp),
        excitation_orders: vec![1.0, 2.0],
        criticals: crit
            .damped
            .iter()
            .filter(|c| c.whirl == Whirl::Forward)
            .map(|c| plot::CriticalSpeed {
                speed_rpm: c.speed_rpm,
                freq_hz: c.frequency_hz,
                label: format!("{:.0} rpm", c.speed_rpm),
            })
            .collect(),
        max_freq_hz: Some(400.0),
    };
    plot::campbell(&data, &out.join("figures/campbell"), plot::Format::Both).map_err(rt)?;
    fig(doc, "campbell", "Campbell diagram, 0–10000 rpm, modes tracked by shape (MAC); forward solid, backward dashed; 1X and 2X lines; damped forward critical speeds marked.".into());
    let mut t =
        Table::new("campbell").with("speed [rpm]", ColumnData::F64(camp.speeds_rpm.clone()));
    for tr in &camp.tracks {
        t = t.with(
            format!("mode{} f [Hz]", tr.id),
            ColumnData::F64(tr.frequencies_hz.clone()),
        );
    }
    t.write_csv(&out.join("data/campbell.csv"))?;
    let und = rotordyn_linear::undamped(&sys);
    let crit_und =
        rotordyn_linear::critical_speeds(&und, (0.0, rpm_to_rad_s(10000.0)), lin, 1).map_err(rt)?;
    let mut rows = Vec::new();
    for (label, list) in [
        ("damped (c = 2e3), closed", &crit.damped),
        ("undamped (c = 0), closed", &crit_und.undamped),
        ("damped, open (kf2)", &open.damped),
    ] {
        let text: Vec<String> = list
            .iter()
            .map(|c| {
                format!(
                    "{:.0} ({})",
                    c.speed_rpm,
                    if c.whirl == Whirl::Forward {
                        "F"
                    } else if c.whirl == Whirl::Backward {
                        "B"
                    } else {
                        "M"
                    }
                )
            })
            .collect();
        rows.push(vec![
            label.to_string(),
            text.join(", "),
            crate::commands::linear::between_sentence(list, 4500.0),
        ]);
    }
    doc.push(Block::H3(
        "Critical speeds (1X crossings, root-found)".into(),
    ));
    doc.push(Block::Table {
        headers: vec![
            "bearings / linearisation".into(),
            "critical speeds [rpm] (F forward, B backward)".into(),
            "4500 rpm between 1st and 2nd?".into(),
        ],
        rows,
    });
    doc.push(Block::P(format!(
        "**Finding:** the paper says 4500 rpm lies between the 1st and 2nd critical speeds. With the stated (heavy) bearing damping the 1st critical is at {:.0} rpm — 4500 rpm sits essentially *on* it — and the 2nd at {:.0} rpm; with undamped bearings both members of the first pair ({}) lie *below* 4500 rpm. The claim holds only loosely (damped: 4500 rpm is at the 1st critical, below the 2nd); this is stated, not assumed, in what follows.",
        crit.damped.iter().find(|c| c.whirl == Whirl::Forward).map(|c| c.speed_rpm).unwrap_or(f64::NAN),
        crit.damped.iter().filter(|c| c.whirl == Whirl::Forward).nth(1).map(|c| c.speed_rpm).unwrap_or(f64::NAN),
        crit_und.undamped.iter().filter(|c| c.whirl == Whirl::Forward).take(2).map(|c| format!("{:.0} rpm", c.speed_rpm)).collect::<Vec<_>>().join(", ")
    )));
    let srpm: Vec<f64> = (0..=400).map(|i| i as f64 * 20.0).collect();
    let som: Vec<f64> = srpm.iter().map(|&r| rpm_to_rad_s(r)).collect();
    let ub = rotordyn_linear::unbalance_response(&sys, &som, &[2, 4, 6], lin).map_err(rt)?;
    let curves = ub
        .nodes
        .iter()
        .map(|n| {
            let y = n.dof_y.is_some();
            plot::BodeCurve {
                label: names::probe_name(m, n.node, if y { "y" } else { "x" }),
                speed_rpm: ub.speeds_rpm.clone(),
                amplitude_um: (if y {
                    &n.amplitude_y_m
                } else {
                    &n.amplitude_x_m
                })
                .iter()
                .map(|a| a * 1e6)
                .collect(),
                phase_deg: (if y {
                    &n.phase_lag_y_deg
                } else {
                    &n.phase_lag_x_deg
                })
                .clone(),
            }
        })
        .collect();
    let bode = plot::BodeData {
        title: "Unbalance response (linear, faults inactive)".into(),
        curves,
        amplitude_scale: plot::AxisScale::Log,
        markers_rpm: vec![4500.0],
    };
    plot::bode(&bode, &out.join("figures/bode"), plot::Format::Both).map_err(rt)?;
    let at: Vec<String> = ub
        .nodes
        .iter()
        .map(|n| {
            let dir = if n.dof_y.is_some() { "y" } else { "x" };
            format!(
                "{} ({})",
                names::item_name(m, n.node),
                names::probe_name(m, n.node, dir)
            )
        })
        .collect();
    fig(doc, "bode", format!("Unbalance response (0-peak amplitude and phase lag) at {}; 4500 rpm marked. The linear disk-2 amplitude at 4500 rpm is to be compared with the 210 µm clearance.", at.join(", ")));
    if let Some(n4) = ub.nodes.iter().find(|n| n.node == 4) {
        let i = ub
            .speeds_rpm
            .iter()
            .position(|&s| (s - 4500.0).abs() < 1e-9)
            .unwrap_or(0);
        doc.push(Block::P(format!("At 4500 rpm the linear orbit of disk 2 has a major semi-axis of {:.1} µm against the 210 µm rub clearance.", n4.major_m[i] * 1e6)));
    }
    Ok(())
}

fn amp(c: &CaseOutcome, label: &str) -> String {
    c.orders
        .as_ref()
        .and_then(|t| t.lines.iter().find(|l| l.label == label))
        .map(|l| format!("{:.1}", l.amplitude * 1e6))
        .unwrap_or_else(|| "—".into())
}

fn contact(c: &CaseOutcome, element_prefix: &str, state: &str) -> String {
    let total = c.response.summary.duration_s.max(f64::MIN_POSITIVE);
    c.response
        .summary
        .state_time
        .iter()
        .find(|s| s.element.starts_with(element_prefix))
        .and_then(|s| {
            s.time_s
                .iter()
                .find(|(n, _)| n == state)
                .map(|(_, t)| format!("{:.1} %", 100.0 * t / total))
        })
        .unwrap_or_else(|| "—".into())
}

fn study_section(
    doc: &mut Doc,
    m: &Model,
    study: Study,
    results: &Results,
    res: &Resolution,
    out: &Path,
) -> CliResult<()> {
    let observed = paper_cases()
        .into_iter()
        .find(|c| c.study == study)
        .map(|c| names::item_name(m, c.node))
        .unwrap_or_default();
    let (title, intro) = match study {
        Study::RubStiffness => ("3.1 Influence of the rub stiffness", "kf2 = 8e5 N/m, 4500 rpm, k_r = 2e5, 5e6, 8e7 N/m (paper Fig. 6)."),
        Study::LoosenessStiffness => ("3.2 Influence of the looseness stiffness", "k_r = 5e6 N/m, 4500 rpm, kf2 = 1e5, 5e5, 5e6 N/m (paper Fig. 7); orbit (x3, y6), Poincaré (y6, ẏ6)."),
        Study::Speed => ("3.3 Influence of the rotational speed", "kf2 = 8e5 N/m, k_r = 5e6 N/m, 3500, 4000, 6000 rpm (paper Fig. 8)."),
    };
    doc.push(Block::H2(format!("{title} ({observed})")));
    doc.push(Block::P(format!(
        "{intro} Newmark average acceleration with Newton and event location, {} steps/rev, {} revolutions of which {} discarded. {} Spectrum panels: log amplitude axis (20 dB a decade) floored {:.0} dB below the peak.{}",
        res.steps_per_rev,
        res.revs,
        res.discard,
        certificate_note(res),
        figures::SPECTRUM_FLOOR_DB,
        if res.lyapunov && study != Study::RubStiffness {
            " λ: the largest Lyapunov exponent per revolution, as in 3.1."
        } else if res.lyapunov {
            " λ is the largest Lyapunov exponent per revolution (two trajectories from the same start, separation 10⁻⁶ of the fault length scale, renormalised every revolution, averaged over the kept revolutions), given to the classifier: chaos needs λ > 0.01 besides the 0-1 test's K ≥ 0.8. λ near 13–14 = ln(attractor size / separation) means the separation reaches the attractor's size within one revolution: strong divergence whose rate one-revolution renormalisation cannot resolve."
        } else {
            " (λ, the Lyapunov exponent, is estimated in the full report only.)"
        }
    )));
    let mut rows = Vec::new();
    for case in paper_cases().into_iter().filter(|c| c.study == study) {
        let key = format!("{}/base", case.id);
        if let Some(Ok(c)) = results.get(&key) {
            if !c.y.is_empty() {
                figures::four_panel(
                    c,
                    &format!("{} — continuous looseness law", case.label),
                    &out.join(format!("figures/{}", case.id)),
                    res.steps_per_rev,
                    10,
                )?;
                fig(doc, case.id, format!("{} at {} ({}): waveform (last 10 revolutions), orbit, amplitude spectrum, Poincaré section. Paper: {}.", case.label, names::item_name(m, case.node), names::probe_name(m, case.node, "y"), case.paper));
                write_series(c, &out.join(format!("data/{}.parquet", case.id)))?;
            }
        }
        for v in [Variant::Base, Variant::Secant] {
            let r = results.get(&format!("{}/{}", case.id, v.tag()));
            let Some(r) = r else { continue };
            let standing = Standing::of(r);
            let (k, lam, amps, cont, gap) = match r {
                Ok(c) => (
                    c.classification
                        .as_ref()
                        .and_then(|c| c.numbers.zero_one_k)
                        .map(|k| format!("{k:.2}"))
                        .unwrap_or_else(|| "—".into()),
                    c.classification
                        .as_ref()
                        .and_then(|c| c.numbers.lyapunov_per_rev)
                        .map(|l| format!("{l:+.3}"))
                        .unwrap_or_else(|| "—".into()),
                    format!(
                        "{} / {} / {} / {} / {}",
                        amp(c, "1X"),
                        amp(c, "2X"),
                        amp(c, "1/2X"),
                        amp(c, "1/3X"),
                        amp(c, "1/4X")
                    ),
                    contact(c, "rub", "contact"),
                    contact(c, "looseness", "in_gap"),
                ),
                Err(_) => ("—".into(), "—".into(), "—".into(), "—".into(), "—".into()),
            };
            rows.push(vec![
                case.label.to_string(),
                v.label().to_string(),
                standing.verdict_cell(),
                standing.certificate_cell(),
                k,
                lam,
                amps,
                cont,
                gap,
            ]);
        }
    }
    doc.push(Block::Table {
        headers: [
            "case",
            "looseness law",
            "verdict (Δt)",
            "certificate",
            "0-1 K",
            "λ per rev",
            "1X / 2X / ½X / ⅓X / ¼X [µm]",
            "time in rub contact",
            "pedestal in gap",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows,
    });
    Ok(())
}

/// What the verdict tables' certificate column rests on.
fn certificate_note(res: &Resolution) -> String {
    match res.certify {
        Certify::Full => format!("Every verdict carries its certificate: the features it rests on (½X, ⅓X, ¼X and harmonic amplitudes, Poincaré clusters, 0-1 K) at Δt, Δt/2 and Δt/4 ({}, {} and {} steps/rev) — a component shrinking toward zero at the scheme's order (2) is an **artefact**, named with its observed rates; the kept {} revolutions continued for {} more — a verdict that changes is a **transient**, with its contraction rate; and the reference integrator (Dormand–Prince 5(4), rtol 1e-8) from the run's final state, 30 revolutions to settle and 64 (200 for an aperiodic verdict) kept; on the `secant` law's force jump its bounces that die out come to rest on the stop with the force that holds them there (the Filippov sliding mode). **certified** means every check that ran supports the verdict; **unresolved** that they do not decide. A run whose force law leaves its range (rub penetration > ½ clearance, pedestal travel > δ beyond its gap band) is **outside model validity** and has no verdict.", res.steps_per_rev, 2 * res.steps_per_rev, 4 * res.steps_per_rev, res.revs - res.discard, res.revs - res.discard),
        Certify::Dt => format!("Quick mode: the certificate is its cheap part only — convergence at Δt and Δt/2 ({} and {} steps/rev); the Δt/4 level, the persistence run and the reference integrator are skipped, so no verdict here is more than a two-step check (run the full report for certified verdicts). A run outside model validity has no verdict.", res.steps_per_rev, 2 * res.steps_per_rev),
        Certify::None => "No certificate (verdicts at Δt only).".into(),
    }
}

fn write_series(c: &CaseOutcome, path: &Path) -> CliResult<()> {
    let mut t = Table::new("series").with("t [s]", ColumnData::F64(c.response.t.clone()));
    for p in &c.response.probes {
        t = t.with(
            format!("{} [{}]", p.name, p.unit),
            ColumnData::F64(p.values.clone()),
        );
    }
    t.write_parquet(path)?;
    Ok(())
}

fn waterfall_section(
    doc: &mut Doc,
    results: &Results,
    res: &Resolution,
    out: &Path,
) -> CliResult<()> {
    doc.push(Block::H2("4. Waterfall (paper Fig. 10)".into()));
    let mut spectra = Vec::new();
    let mut failed = Vec::new();
    for s in speeds(res) {
        match results.get(&format!("speed/{s}")) {
            Some(Ok(c)) => {
                if let Some(sp) = &c.spectrum {
                    spectra.push(plot::SpeedSpectrum {
                        speed_rpm: s,
                        freq_hz: sp.freq_hz.clone(),
                        amplitude_um: sp.amplitude.iter().map(|a| a * 1e6).collect(),
                        outside_validity: c.outside_validity().is_some(),
                    });
                }
            }
            _ => failed.push(format!("{s:.0}")),
        }
    }
    let data = plot::WaterfallData {
        title: "Spectrum of y4 against speed".into(),
        spectra,
        orders: vec![0.5, 1.0, 2.0, 3.0],
        max_freq_hz: Some(400.0),
        coordinate: "y4".into(),
        map_decades: Some(4.0),
    };
    plot::waterfall(&data, &out.join("figures/waterfall"), plot::Format::Both).map_err(rt)?;
    plot::waterfall_map(
        &data,
        &out.join("figures/waterfall-map"),
        plot::Format::Both,
    )
    .map_err(rt)?;
    fig(doc, "waterfall", format!("Amplitude spectrum of y4 from 500 to 8000 rpm (step {} rpm), coupled fault, continuous looseness law.", res.speed_step_rpm));
    fig(
        doc,
        "waterfall-map",
        "The same as a colour map (log amplitude), with ½X, 1X, 2X, 3X order lines.".into(),
    );
    if !failed.is_empty() {
        doc.push(Block::P(format!(
            "Speeds without a spectrum (diverged or failed): {} rpm.",
            failed.join(", ")
        )));
    }
    Ok(())
}

fn bands_section(doc: &mut Doc, results: &Results, res: &Resolution, out: &Path) -> CliResult<()> {
    doc.push(Block::H2(
        "5. Wavelet packet band energies (paper §3.4, Table 1, Fig. 11)".into(),
    ));
    doc.push(Block::P("Simulated y4 (disk 2) after the transient, resampled to 1024 Hz (polyphase Kaiser sinc, = MATLAB `resample`), db44, 4 levels, symmetric extension, 16 bands of 32 Hz in frequency order. The paper's Table 1 comes from rig measurements; its 2X-band shares are shown for comparison.".into()));
    let paper_2x = [
        (1000.0, 2, 0.0271),
        (2000.0, 3, 0.0506),
        (3000.0, 4, 0.0607),
        (4000.0, 5, 0.1142),
    ];
    let cfg = rotordyn_wavelet::BandConfig::default();
    let mut groups = Vec::new();
    let mut table_rows: Vec<Vec<String>> = (1..=16).map(|b| vec![b.to_string()]).collect();
    let mut rows2x = Vec::new();
    let mut headers = vec!["band".to_string()];
    for (s, paper_band, paper_share) in paper_2x {
        let Some(Ok(c)) = results.get(&format!("bands/{s}")) else {
            continue;
        };
        let fs = s / 60.0 * res.steps_per_rev as f64;
        let a = rotordyn_wavelet::analyse_bands(&c.y, fs, &cfg).map_err(rt)?;
        let h = rotordyn_wavelet::two_x_band(&a.energies, s).map_err(rt)?;
        headers.push(format!("{s:.0} rpm"));
        for (i, b) in a.energies.bands.iter().enumerate() {
            table_rows[i].push(format!(
                "{:.4e}{}",
                b.ratio,
                if b.index == h.band.index {
                    " ← 2X"
                } else {
                    ""
                }
            ));
        }
        groups.push((
            format!("{s:.0} rpm"),
            a.energies
                .bands
                .iter()
                .map(|b| b.ratio)
                .collect::<Vec<f64>>(),
            Some(h.band.index),
        ));
        rows2x.push(vec![
            format!("{s:.0}"),
            format!("{:.1} Hz", h.frequency_hz),
            h.band.index.to_string(),
            format!("{:.4}", h.band.ratio),
            paper_band.to_string(),
            format!("{paper_share:.4}"),
        ]);
    }
    figures::band_bars(
        "Wavelet packet band energy ratios of y4 (db44, level 4, 1024 Hz)",
        &groups,
        Some(32.0),
        &out.join("figures/bands"),
    )?;
    fig(doc, "bands", "Band energy ratios at 1000–4000 rpm (log scale), the band holding 2X marked (Fig. 11 style).".into());
    doc.push(Block::Table {
        headers,
        rows: table_rows.clone(),
    });
    doc.push(Block::Table {
        headers: [
            "speed [rpm]",
            "2X",
            "2X band (ours)",
            "2X band share (ours)",
            "2X band (paper)",
            "share (paper, measured)",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: rows2x,
    });
    let mut t = Table::new("bands").with("band", ColumnData::I64((1..=16).collect()));
    for (label, ratios, _) in &groups {
        t = t.with(format!("ratio {label}"), ColumnData::F64(ratios.clone()));
    }
    t.write_csv(&out.join("data/bands.csv"))?;
    Ok(())
}

fn motion_category(c: &Result<CaseOutcome, String>) -> (usize, String) {
    match c {
        Ok(c) if c.response.diverged.is_none() && c.outside_validity().is_some() => {
            (7, "outside model validity".into())
        }
        Ok(c) if c.response.diverged.is_none() => {
            match c.classification.as_ref().map(|k| k.verdict) {
                Some(Motion::Period(1)) => (0, "period-1".into()),
                Some(Motion::Period(2)) => (1, "period-2".into()),
                Some(Motion::Period(_)) => (2, "period-n (n ≥ 3)".into()),
                Some(Motion::QuasiPeriodic) => (3, "quasi-periodic".into()),
                Some(Motion::Chaos) => (4, "chaos".into()),
                _ => (5, "undetermined".into()),
            }
        }
        _ => (6, "diverged / failed".into()),
    }
}

fn bifurcation_section(
    doc: &mut Doc,
    m: &Model,
    results: &Results,
    res: &Resolution,
    out: &Path,
) -> CliResult<()> {
    doc.push(Block::H2("6. Bifurcation diagrams".into()));
    let cats: Vec<plot::Category> = [
        "period-1",
        "period-2",
        "period-n (n ≥ 3)",
        "quasi-periodic",
        "chaos",
        "undetermined",
        "diverged / failed",
        "outside model validity",
    ]
    .iter()
    .map(|l| plot::Category {
        label: l.to_string(),
        // greyed: no verdict is claimed there
        rgb: (*l == "outside model validity").then_some([150, 150, 150]),
    })
    .collect();
    type Sweep<'a> = (String, Vec<(f64, String)>, plot::AxisScale, &'a str);
    let sweeps: Vec<Sweep> = vec![
        (
            "speed".into(),
            speeds(res)
                .into_iter()
                .map(|s| (s, format!("speed/{s}")))
                .collect(),
            plot::AxisScale::Linear,
            "speed (rpm)",
        ),
        (
            "kr".into(),
            kr_values(res)
                .into_iter()
                .enumerate()
                .map(|(i, k)| (k, format!("kr/{i:03}")))
                .collect(),
            plot::AxisScale::Log,
            "rub stiffness k_r (N/m)",
        ),
    ];
    for (name, points, scale, xlabel) in sweeps {
        for dof in ["node4.y", "node6.y"] {
            let (mut p, mut q, mut cat) = (Vec::new(), Vec::new(), Vec::new());
            let mut rows = Vec::new();
            let section = |c: &CaseOutcome| -> Vec<f64> {
                c.response
                    .poincare
                    .dofs
                    .iter()
                    .position(|d| d == dof)
                    .map(|k| c.response.poincare.q[k].iter().map(|v| v * 1e6).collect())
                    .unwrap_or_default()
            };
            let valid_range = crate::sweep::figures::finite_range(
                points
                    .iter()
                    .filter_map(|(_, key)| results.get(key)?.as_ref().ok())
                    .filter(|c| c.outside_validity().is_none())
                    .flat_map(section),
            );
            for (x, key) in &points {
                let Some(r) = results.get(key) else { continue };
                let (ci, label) = motion_category(r);
                let outside = matches!(r, Ok(c) if c.outside_validity().is_some());
                if outside {
                    for v in crate::sweep::figures::hatch_column(valid_range) {
                        p.push(*x);
                        q.push(v);
                        cat.push(ci);
                    }
                } else if let Ok(c) = r {
                    if let Some(k) = c.response.poincare.dofs.iter().position(|d| d == dof) {
                        for v in &c.response.poincare.q[k] {
                            p.push(*x);
                            q.push(v * 1e6);
                            cat.push(ci);
                        }
                    }
                }
                if dof == "node4.y" {
                    rows.push((*x, label));
                }
            }
            if p.is_empty() {
                continue;
            }
            let short = if dof == "node4.y" { "y4" } else { "y6" };
            let data = plot::BifurcationData {
                title: format!(
                    "Bifurcation diagram of {short} over {}",
                    if name == "speed" {
                        "speed"
                    } else {
                        "k_r (4500 rpm)"
                    }
                ),
                parameter_label: xlabel.into(),
                coordinate_label: format!("{short} once per revolution (µm)"),
                parameter: p.clone(),
                coordinate: q.clone(),
                parameter_scale: scale,
                category: Some(cat.clone()),
                categories: cats.clone(),
            };
            let stem = format!("bifurcation-{name}-{short}");
            plot::bifurcation(
                &data,
                &out.join(format!("figures/{stem}")),
                plot::Format::Both,
            )
            .map_err(rt)?;
            fig(doc, &stem, format!("Poincaré points of {short} against {xlabel}, coloured by the motion verdict at {} (cold start at every point, Δt only: these points are not certified). A grey column marks a value outside model validity (no verdict; its own orbit, in millimetres, is not drawn).", names::probe_name(m, rub_study_node(), "y")));
            Table::new("bifurcation")
                .with(xlabel, ColumnData::F64(p))
                .with(format!("{short} [um]"), ColumnData::F64(q))
                .with(
                    "category",
                    ColumnData::I64(cat.iter().map(|&c| c as i64).collect()),
                )
                .write_csv(&out.join(format!("data/{stem}.csv")))?;
            if !rows.is_empty() {
                let mut runs: Vec<String> = Vec::new();
                let mut start = rows[0].0;
                for i in 1..=rows.len() {
                    if i == rows.len() || rows[i].1 != rows[i - 1].1 {
                        runs.push(format!(
                            "{} for {}–{}",
                            rows[i - 1].1,
                            fmt_param(start),
                            fmt_param(rows[i - 1].0)
                        ));
                        if i < rows.len() {
                            start = rows[i].0;
                        }
                    }
                }
                doc.push(Block::P(format!(
                    "Motion at {} along the sweep: {}.",
                    names::probe_name(m, rub_study_node(), "y"),
                    runs.join("; ")
                )));
            }
        }
    }
    Ok(())
}

fn fmt_param(x: f64) -> String {
    if x >= 1e5 {
        format!("{x:.2e}")
    } else {
        format!("{x:.0}")
    }
}

fn provenance(
    doc: &mut Doc,
    base: &Model,
    res: &Resolution,
    jobs: usize,
    run_secs: f64,
    total_secs: f64,
) {
    doc.push(Block::H2("How this report was produced".into()));
    let i = &base.integrator;
    doc.push(Block::List(vec![
        format!("rotordyn {} — `rotordyn paper{}`", env!("CARGO_PKG_VERSION"), if res.quick { " --quick" } else { "" }),
        format!("model: preset `paper`, hash `{}` (SHA-256 of the canonical TOML of the preset as written, as in `rotordyn run paper`'s summary); with the study's integrator settings `{}`", preset_hash(), base.model_hash().unwrap_or_default()),
        format!("integrator: {:?}, γ = {}, β = {}, {} steps/rev, {} revolutions, {} discarded, Newton tolerances {:.0e} (residual) / {:.0e} (increment), event location {}", i.scheme, i.gamma(), i.beta(), res.steps_per_rev, res.revs, res.discard, i.tol_residual, i.tol_increment, if i.event_location { "on" } else { "off" }),
        format!("certificate of the nine cases' verdicts (both looseness laws): {}", match res.certify {
            Certify::Full => format!("full — Δt, Δt/2, Δt/4 ({}, {}, {} steps/rev), persistence over {} more revolutions, reference integrator", res.steps_per_rev, 2 * res.steps_per_rev, 4 * res.steps_per_rev, res.revs - res.discard),
            Certify::Dt => "quick mode: Δt and Δt/2 only (Δt/4, persistence and the reference integrator skipped)".into(),
            Certify::None => "none".into(),
        }),
        format!("{jobs} nonlinear runs (+ their certificate runs{}) in {run_secs:.1} s; report written in {total_secs:.1} s on {} threads", if res.lyapunov { " and the Lyapunov pairs of the main cases" } else { "" }, rayon::current_num_threads()),
        "data behind every figure: `data/` (CSV, Parquet)".into(),
    ]));
}
