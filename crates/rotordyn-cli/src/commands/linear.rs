//! Linear-analysis commands: `modal`, `campbell`, `critical`, `unbalance`,
//! `static`. Each prints a human-readable table, or with `--json` the
//! library's result (documented serde types of `rotordyn-linear`).

use super::common::{assemble, linearization_label, load_model, print_json, rpm_to_rad_s};
use crate::error::{CliError, CliResult};
use crate::range::parse_speeds;
use rotordyn_io::{ColumnData, Table};
use rotordyn_linear as lin;
use rotordyn_linear::Whirl;
use rotordyn_model::fmt_fixed;
use std::path::Path;

fn lerr(name: &str) -> impl Fn(lin::LinearError) -> CliError + '_ {
    move |e| CliError::runtime(format!("{name}: {e}"))
}

/// Prints the linearisation line, on models that have a looseness support
/// (the only element it concerns).
fn print_linearization(sys: &rotordyn_fe::RotorSystem, l: rotordyn_fe::Linearization) {
    let loose = sys
        .faults
        .iter()
        .any(|f| matches!(f, rotordyn_fe::FaultSpec::Looseness(_)));
    if loose {
        println!("linearisation: {}", linearization_label(l));
    }
}

/// `rotordyn modal MODEL --speed RPM [--out DIR --shapes N]`.
pub fn modal(
    model_arg: &str,
    speed_rpm: Option<f64>,
    out: Option<&Path>,
    shapes: usize,
    json: bool,
) -> CliResult<()> {
    let lm = load_model(model_arg)?;
    let sys = assemble(&lm.model, &lm.name)?;
    let l = rotordyn_fe::linearization_of(&lm.model);
    let rpm = speed_rpm.unwrap_or(lm.model.operating.speed_rpm);
    let r = lin::modal(&sys, rpm_to_rad_s(rpm), l).map_err(lerr(&lm.name))?;
    if let Some(dir) = out {
        let data = super::mode_shapes::figure_data(&lm.name, &lm.model, &sys, &r, shapes);
        let staged = super::common::staged_output(dir, "modal")?;
        rotordyn_plot::mode_shapes(
            &data,
            &staged.path().join("mode_shapes"),
            rotordyn_plot::Format::Both,
        )
        .map_err(|e| CliError::runtime(e.to_string()))?;
        staged.commit()?;
        if !json {
            println!("mode shapes → {}", dir.join("mode_shapes.svg").display());
        }
    }
    if json {
        return print_json(&r);
    }
    println!("modal analysis of {} at {rpm} rpm", lm.name);
    print_linearization(&sys, l);
    println!(
        "{:>4} {:>12} {:>12} {:>10} {:>10} {:>9} {:>8}",
        "mode", "f_d [Hz]", "|λ|/2π [Hz]", "ζ", "log dec", "whirl", "fwd"
    );
    for m in &r.modes {
        println!(
            "{:>4} {:>12} {:>12} {:>10} {:>10} {:>9} {:>8}",
            m.index,
            fmt_fixed(m.wd_hz, 4),
            fmt_fixed(m.wn_hz, 4),
            fmt_fixed(m.damping_ratio, 5),
            fmt_fixed(m.log_dec, 5),
            m.whirl.as_str(),
            fmt_fixed(m.forward_share, 3)
        );
    }
    if !r.overdamped.is_empty() {
        println!("overdamped roots (listed apart):");
        for o in &r.overdamped {
            println!(
                "     |λ|/2π = {:.4} Hz, ζ = {}",
                o.wn_hz,
                fmt_fixed(o.damping_ratio, 4)
            );
        }
    }
    Ok(())
}

/// `rotordyn campbell MODEL --speeds a:b:step --out DIR`.
pub fn campbell(
    model_arg: &str,
    speeds: &str,
    n_modes: usize,
    out: &Path,
    json: bool,
) -> CliResult<()> {
    let lm = load_model(model_arg)?;
    let sys = assemble(&lm.model, &lm.name)?;
    let l = rotordyn_fe::linearization_of(&lm.model);
    let rpm = parse_speeds(speeds, "--speeds")?;
    if rpm.iter().any(|&s| s < 0.0) {
        return Err(CliError::input("--speeds: speeds must be ≥ 0 rpm"));
    }
    let omegas: Vec<f64> = rpm.iter().map(|&s| rpm_to_rad_s(s)).collect();
    // The figure's critical-speed markers: the 1X crossings of the tracks
    // themselves, root-found (the full search of `critical` would track the
    // modes a second time, and the undamped system too).
    let (mut r, crit) =
        lin::campbell_with_criticals(&sys, &omegas, n_modes, l, 1.0).map_err(lerr(&lm.name))?;
    rotordyn_study::speeds_as_given(&mut r.speeds_rpm, &rpm);
    for w in &r.warnings {
        eprintln!("warning [campbell-track]: {w}");
    }
    let mut table =
        Table::new("campbell").with("speed [rpm]", ColumnData::F64(r.speeds_rpm.clone()));
    for t in &r.tracks {
        table = table
            .with(
                format!("mode{} f [Hz]", t.id),
                ColumnData::F64(t.frequencies_hz.clone()),
            )
            .with(
                format!("mode{} zeta", t.id),
                ColumnData::F64(t.damping_ratios.clone()),
            )
            .with(
                format!("mode{} whirl", t.id),
                ColumnData::Str(t.whirl.iter().map(|w| w.as_str().to_string()).collect()),
            );
    }
    table.write_csv(&out.join("campbell.csv"))?;
    let data = rotordyn_plot::CampbellData {
        title: format!("Campbell diagram — {}", lm.name),
        speed_rpm: r.speeds_rpm.clone(),
        modes: super::figures::campbell_modes(&r),
        excitation_orders: vec![1.0, 2.0],
        criticals: crit
            .iter()
            .map(|s| rotordyn_plot::CriticalSpeed {
                speed_rpm: s.speed_rpm,
                freq_hz: s.frequency_hz,
                label: format!("{:.0} rpm ({})", s.speed_rpm, s.whirl.as_str()),
            })
            .collect(),
        max_freq_hz: None,
    };
    rotordyn_plot::campbell(&data, &out.join("campbell"), rotordyn_plot::Format::Both)
        .map_err(|e| CliError::runtime(e.to_string()))?;
    if json {
        return print_json(&r);
    }
    println!(
        "Campbell diagram of {}: {} speeds, {} tracked modes (MAC) → {}",
        lm.name,
        r.speeds_rpm.len(),
        r.tracks.len(),
        out.display()
    );
    print_linearization(&sys, l);
    Ok(())
}

/// `rotordyn critical MODEL`: damped and undamped critical speeds, and where
/// the model's operating speed lies between them.
///
/// Range: 0 to `max_rpm`, by default 1.25 × 60·f of the highest tracked mode
/// at rest (f in Hz: the speed whose 1X equals it, with room for forward
/// modes stiffening with speed). A given `max_rpm` below that is reported as
/// a cut range.
pub fn critical(model_arg: &str, max_rpm: Option<f64>, json: bool) -> CliResult<()> {
    let lm = load_model(model_arg)?;
    let sys = assemble(&lm.model, &lm.name)?;
    let l = rotordyn_fe::linearization_of(&lm.model);
    let range = rotordyn_study::critical_range(&sys, l, max_rpm, &lm.name)?;
    let r = rotordyn_study::critical_speeds(&sys, l, &range, &lm.name)?;
    if json {
        return print_json(&r);
    }
    let op = lm.model.operating.speed_rpm;
    let (max_rpm, n) = (range.max_rpm, range.n_modes);
    println!(
        "critical speeds (1X crossings, root-found) of {} up to {max_rpm:.0} rpm",
        lm.name
    );
    if let (Some(f), Some(a)) = (range.top_hz, range.auto_rpm) {
        if range.is_cut() {
            println!(
                "range cut: the {n} tracked modes reach {f:.1} Hz at rest, whose 1X crossing can lie up to ~{a:.0} rpm; raise --max-rpm to search them all"
            );
        } else {
            println!(
                "range: up to 1.25 × 60·f of the highest of the {n} tracked modes ({f:.1} Hz at rest)"
            );
        }
    }
    print_linearization(&sys, l);
    for (label, list) in [
        ("damped bearings", &r.damped),
        ("undamped bearings (C = 0)", &r.undamped),
    ] {
        println!("{label}:");
        for c in list.iter() {
            println!(
                "  {:>10.1} rpm  {:>9.3} Hz  {:<8}  ζ = {}",
                c.speed_rpm,
                c.frequency_hz,
                c.whirl.as_str(),
                fmt_fixed(c.damping_ratio, 4)
            );
        }
        println!("  {}", between_sentence(list, op));
    }
    Ok(())
}

/// Where `op_rpm` lies relative to the forward critical speeds.
pub fn between_sentence(list: &[lin::CriticalSpeed], op_rpm: f64) -> String {
    let fwd: Vec<f64> = list
        .iter()
        .filter(|c| c.whirl != Whirl::Backward)
        .map(|c| c.speed_rpm)
        .collect();
    let below = fwd.iter().filter(|&&s| s < op_rpm).count();
    match (fwd.first(), fwd.get(1)) {
        (None, _) => format!("no forward critical speed in range; {op_rpm} rpm is below all"),
        (Some(&c1), Some(&c2)) if below == 1 => {
            format!("{op_rpm} rpm lies between the 1st ({c1:.0} rpm) and 2nd ({c2:.0} rpm) forward critical speeds: yes")
        }
        (Some(&c1), _) if below == 0 => format!("{op_rpm} rpm lies below the 1st forward critical speed ({c1:.0} rpm): not between 1st and 2nd"),
        _ => format!("{op_rpm} rpm lies above {below} forward critical speed(s): not between the 1st and 2nd"),
    }
}

/// `rotordyn unbalance MODEL --speeds a:b:step --out DIR [--nodes 2,4]`:
/// `unbalance.csv` and the Bode plot `bode.svg` / `bode.png`.
pub fn unbalance(
    model_arg: &str,
    speeds: &str,
    nodes: &[usize],
    out: &Path,
    json: bool,
) -> CliResult<()> {
    let lm = load_model(model_arg)?;
    let sys = assemble(&lm.model, &lm.name)?;
    let l = rotordyn_fe::linearization_of(&lm.model);
    let rpm = parse_speeds(speeds, "--speeds")?;
    let omegas: Vec<f64> = rpm.iter().map(|&s| rpm_to_rad_s(s)).collect();
    for n in nodes {
        if !sys.dofs.nodes().contains(n) {
            return Err(CliError::input(format!(
                "--nodes: node {n} does not exist (nodes: {:?})",
                sys.dofs.nodes()
            )));
        }
    }
    let mut r = lin::unbalance_response(&sys, &omegas, nodes, l).map_err(lerr(&lm.name))?;
    rotordyn_study::speeds_as_given(&mut r.speeds_rpm, &rpm);
    let mut table =
        Table::new("unbalance").with("speed [rpm]", ColumnData::F64(r.speeds_rpm.clone()));
    for n in &r.nodes {
        let p = format!("node{}", n.node);
        table = table
            .with(
                format!("{p}.x amp [m]"),
                ColumnData::F64(n.amplitude_x_m.clone()),
            )
            .with(
                format!("{p}.x lag [deg]"),
                ColumnData::F64(n.phase_lag_x_deg.clone()),
            )
            .with(
                format!("{p}.y amp [m]"),
                ColumnData::F64(n.amplitude_y_m.clone()),
            )
            .with(
                format!("{p}.y lag [deg]"),
                ColumnData::F64(n.phase_lag_y_deg.clone()),
            )
            .with(format!("{p} major [m]"), ColumnData::F64(n.major_m.clone()))
            .with(format!("{p} minor [m]"), ColumnData::F64(n.minor_m.clone()));
    }
    table.write_csv(&out.join("unbalance.csv"))?;
    rotordyn_plot::bode(
        &bode_data(&lm.name, &r),
        &out.join("bode"),
        rotordyn_plot::Format::Both,
    )
    .map_err(|e| CliError::runtime(e.to_string()))?;
    if json {
        return print_json(&r);
    }
    println!(
        "unbalance response of {} ({} speeds) → {}",
        lm.name,
        rpm.len(),
        out.display()
    );
    print_linearization(&sys, l);
    for n in &r.nodes {
        let (i, amax) =
            n.major_m.iter().enumerate().fold(
                (0, 0.0),
                |acc, (i, &a)| if a > acc.1 { (i, a) } else { acc },
            );
        println!(
            "  node {:>2}: peak major semi-axis {:.3e} m at {:.0} rpm",
            n.node, amax, r.speeds_rpm[i]
        );
    }
    Ok(())
}

/// The Bode plot of an unbalance response: per node the y response (x where
/// the node has no y DOF), 0-peak amplitude in µm on a log axis (the nodes'
/// responses differ by decades) and the phase lag in degrees (unwrapped by
/// the figure), as the CSV holds them.
fn bode_data(name: &str, r: &lin::UnbalanceResult) -> rotordyn_plot::BodeData {
    let curves = r
        .nodes
        .iter()
        .map(|n| {
            let y = n.dof_y.is_some();
            let (amp, lag) = if y {
                (&n.amplitude_y_m, &n.phase_lag_y_deg)
            } else {
                (&n.amplitude_x_m, &n.phase_lag_x_deg)
            };
            rotordyn_plot::BodeCurve {
                label: format!("node{}.{}", n.node, if y { "y" } else { "x" }),
                speed_rpm: r.speeds_rpm.clone(),
                amplitude_um: amp.iter().map(|a| a * 1e6).collect(),
                phase_deg: lag.clone(),
            }
        })
        .collect();
    rotordyn_plot::BodeData {
        title: format!("Unbalance response of {name} (linear)"),
        curves,
        amplitude_scale: rotordyn_plot::AxisScale::Log,
        markers_rpm: Vec::new(),
    }
}

/// `rotordyn static MODEL`: gravity deflection and bearing reactions.
pub fn statics(model_arg: &str, json: bool) -> CliResult<()> {
    let lm = load_model(model_arg)?;
    let sys = assemble(&lm.model, &lm.name)?;
    let l = rotordyn_fe::linearization_of(&lm.model);
    let r = lin::static_deflection(&sys, l).map_err(lerr(&lm.name))?;
    if json {
        return print_json(&r);
    }
    println!(
        "static deflection of {} (gravity {})",
        lm.name,
        if lm.model.gravity.enabled {
            "on"
        } else {
            "OFF: enable [gravity] for sag"
        }
    );
    print_linearization(&sys, l);
    for (name, v) in r.dof_names.iter().zip(&r.deflection) {
        if name.ends_with(".y") || name.ends_with(".x") {
            println!("  {name:<10} {v:>12.4e} m");
        }
    }
    println!("bearing reactions:");
    for s in &r.reactions {
        println!(
            "  {:<20} node {:>2}: Fx = {:>10.4} N, Fy = {:>10.4} N",
            s.name, s.node, s.fx_n, s.fy_n
        );
    }
    Ok(())
}
