//! Light, stiff shafts (issue: event location fed energy into stiff,
//! nearly massless modes). A shaft of density 1 kg/m³ on 1e10 N/m bearings
//! has eigenvalues near 1.3e8 Hz: a located event's short sub-step, drifted
//! explicitly, multiplied that mode's round-off at every event until the
//! run "diverged" (node3.rx = 1.8e3 rad at t = 13.08 s). Such sub-steps are
//! now solved implicitly (see `Integrator::drift_stable`).
//!
//! Reference: with the shaft's mass negligible and its bearings rigid
//! against the forces involved, the model is the forced bilinear
//! oscillator — one DOF of the total mass on the looseness law, forced by
//! the unbalance — integrated here by the adaptive reference integrator.

mod common;

use common::*;
use rotordyn_fe::{LoosenessForm, LoosenessPieces, RotorSystem, UnbalanceLoad};
use rotordyn_transient::{
    elements_from_faults, simulate, simulate_reference, Plan, Probe, ProbeQuantity,
    ReferenceSettings, Start, TransientSettings,
};

const LIGHT: &str = r#"
title = "forced bilinear oscillator: a light, stiff shaft on a loose pedestal"
[operating]
speed_rpm = 572.9577951308232
[[materials]]
name = "light"
E = 2110000000000000.0
rho = 1.0
nu = 0.3
[shaft]
material = "light"
theory = "euler-bernoulli"
gyroscopic = false
[[shaft.sections]]
length = 0.2
outer_diameter = 0.01
elements = 2
[[unbalance]]
node = 2
magnitude = 0.002777777777777778
phase_deg = 90.0
[[bearings]]
node = 1
k = 10000000000.0
pedestal = "ped"
[[bearings]]
node = 3
k = 10000000000.0
pedestal = "ped"
[[pedestals]]
name = "ped"
directions = ["y"]
mass = 0.999984292036732
c_f = 4.0
[pedestals.support]
law = "looseness"
pieces = "two-piece"
form = "continuous"
gap = 1.0
kf2 = 90000.0
kf3 = 10000.0
[integrator]
steps_per_rev = 1024
revs = 1100
discard_revs = 100
"#;

/// Jeffcott-like rotor on a shaft of density 1e-3 kg/m³ (its rotational
/// DOFs nearly massless) with a slip-law rub of intermittent contact.
const JEFFCOTT_LIGHT: &str = r#"
title = "Jeffcott-like rotor: light shaft, slip-law rub"
[operating]
speed_rpm = 2600.0
[[materials]]
name = "light"
E = 2.11e11
rho = 1e-3
nu = 0.3
[shaft]
material = "light"
theory = "euler-bernoulli"
gyroscopic = false
[[shaft.sections]]
length = 0.4
outer_diameter = 0.01
elements = 2
[[disks]]
name = "disk"
node = 2
m = 1.0
Id = 1e-12
Ip = 2e-12
[[unbalance]]
node = 2
magnitude = 1e-4
[[bearings]]
node = 1
k = 1e10
c = 100.0
[[bearings]]
node = 3
k = 1e10
c = 100.0
[[faults.rub]]
name = "disk / casing"
node = 2
clearance = 3e-3
normal = "linear"
k_r = 1e6
friction_coefficient = 0.2
friction = "slip"
v_reg = 0.01
contact_radius = 0.04
"#;

fn assemble(text: &str) -> RotorSystem {
    let model = rotordyn_model::Model::from_toml_str(text, "light").expect("parses");
    rotordyn_fe::assemble(&model).expect("assembles")
}

fn rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// The pedestal's y DOF (node 4) follows the forced bilinear oscillator
/// of the total mass through the first 3 revolutions (the motion is
/// chaotic, so only a finite window can agree) to 1 % of its span at 512
/// to 4096 steps/rev, approaching it at second order from 2048; and the
/// run stays bounded for all 1100 revolutions with event location on
/// (before the fix it "diverged" at t = 13.08 s) — every DOF within 10×
/// the oscillator's span.
#[test]
fn a_light_stiff_shaft_on_a_loose_pedestal_is_the_forced_bilinear_oscillator() {
    let sys = assemble(LIGHT);
    let omega = rad_s(572.9577951308232);
    let ped = sys.dofs.index_by_name("node4.y").expect("pedestal DOF");
    let total_mass: f64 = (0..sys.dofs.len())
        .filter(|&j| sys.dofs.dofs()[j].dir == rotordyn_fe::Direction::Y)
        .map(|j| (0..sys.dofs.len()).map(|i| sys.m[(i, j)]).sum::<f64>())
        .sum();
    assert!((total_mass - 1.0).abs() < 1e-9, "{total_mass}");

    // the oscillator: x is a linear dummy, y the pedestal
    let mut osc = system(
        xy_dofs(1),
        mat(2, &[(0, 0, total_mass), (1, 1, total_mass)]),
        mat(2, &[(0, 0, 4.0), (1, 1, 4.0)]),
        mat(2, &[(0, 0, 1e4)]),
        mat(2, &[]),
    );
    osc.unbalance.push(UnbalanceLoad {
        node: 1,
        dof_x: 0,
        dof_y: 1,
        magnitude_kg_m: sys.unbalance[0].magnitude_kg_m,
        phase_rad: sys.unbalance[0].phase_rad,
    });
    osc.faults.push(looseness(
        1,
        LoosenessPieces::TwoPiece,
        LoosenessForm::Continuous,
        1.0,
        0.0,
        9e4,
        1e4,
    ));

    let elements = elements_from_faults(&osc.faults, &osc.dofs).expect("elements");
    let plan = Plan::new(&osc, omega, &elements, None).expect("plan");
    let record = |dof: usize, steps_per_period: usize| TransientSettings {
        steps_per_period,
        periods: 3,
        discard_periods: 0,
        probes: vec![Probe {
            dof,
            quantity: ProbeQuantity::Displacement,
        }],
        ..Default::default()
    };
    let rs = ReferenceSettings {
        rtol: 1e-11,
        ..Default::default()
    };
    let reference = simulate_reference(&plan, &osc, &elements, &record(1, 4096), &Start::Rest, &rs)
        .expect("oscillator runs");
    let b = &reference.probes[0].values;
    let span = b.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x))
        - b.iter().fold(f64::INFINITY, |m, &x| m.min(x));
    let errors: Vec<f64> = [512, 1024, 2048, 4096]
        .iter()
        .map(|&spr| {
            let r = simulate(&sys, omega, &record(ped, spr), &Start::Rest).expect("light runs");
            assert!(r.diverged.is_none(), "{:?}", r.diverged);
            let a = &r.probes[0].values;
            let stride = 4096 / spr;
            a.iter()
                .enumerate()
                .fold(0.0_f64, |m, (k, x)| m.max((x - b[k * stride]).abs()))
                / span
        })
        .collect();
    println!("light shaft against the oscillator, 3 revolutions: errors {errors:?} of the span {span:.3e} m");
    // every resolution within 1 % of the span; second order from 2048
    // steps/rev (at 512 and 1024 the unresolved stiff modes, ≈ 1.3e8 Hz
    // against a 1.2e-4 s step, ring after the events' short sub-steps and
    // add crossings: 0.6 % and 0.45 % at 2.36 revolutions)
    assert!(errors.iter().all(|&e| e < 1e-2), "{errors:?}");
    let ratio = errors[2] / errors[3];
    assert!((3.5..4.5).contains(&ratio), "{errors:?}");

    let long = TransientSettings {
        steps_per_period: 1024,
        periods: 1100,
        discard_periods: 100,
        ..Default::default()
    };
    let r = simulate(&sys, omega, &long, &Start::Rest).expect("light model runs");
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    let qmax = r.final_state.q.iter().fold(0.0_f64, |m, &x| m.max(x.abs()));
    assert!(
        qmax < 10.0 * span,
        "|q| = {qmax:.3e} against span {span:.3e}"
    );
}

/// The Jeffcott-like rotor on a light shaft stays bounded through 400
/// revolutions of intermittent rub, and its time in contact agrees with
/// the run without event location to 2 % (the same motion).
#[test]
fn a_jeffcott_rotor_on_a_light_shaft_with_slip_rub_stays_bounded() {
    let sys = assemble(JEFFCOTT_LIGHT);
    let omega = rad_s(2600.0);
    let settings = |event_location: bool| TransientSettings {
        steps_per_period: 1024,
        periods: 400,
        discard_periods: 100,
        event_location,
        ..Default::default()
    };
    let contact = |event_location: bool| {
        let r = simulate(&sys, omega, &settings(event_location), &Start::Rest).expect("runs");
        assert!(r.diverged.is_none(), "{:?}", r.diverged);
        let st = &r.summary.state_time[0];
        let total: f64 = st.time_s.iter().map(|(_, t)| t).sum();
        let c = st
            .time_s
            .iter()
            .find(|(s, _)| s == "contact")
            .expect("contact state")
            .1;
        (c / total, r.summary.events)
    };
    let (with, events) = contact(true);
    let (without, _) = contact(false);
    println!(
        "contact fraction {with:.4} (events located: {events}), without location {without:.4}"
    );
    assert!(events > 100, "{events} events");
    assert!(with > 0.05 && with < 0.95, "{with}");
    assert!((with - without).abs() < 0.02, "{with} vs {without}");
}
