//! Model validity (issue 15 item 4): each force law judges its range on the
//! kept window of a run (after the discarded transient), not on the whole
//! run.

use rotordyn_transient::{simulate, Start, TransientSettings};

/// The paper preset (MODEL.md §2) at 4500 rpm.
fn paper() -> (rotordyn_fe::RotorSystem, f64) {
    paper_with("")
}

/// The paper preset with one TOML line replaced (`from => to`, or none).
fn paper_with(replace: &str) -> (rotordyn_fe::RotorSystem, f64) {
    let mut text = rotordyn_model::presets::toml("paper")
        .expect("paper preset")
        .to_string();
    if let Some((from, to)) = replace.split_once(" => ") {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let model = rotordyn_model::Model::from_toml_str(&text, "paper").expect("parses");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    (sys, 4500.0 * std::f64::consts::PI / 30.0)
}

const CLEARANCE: f64 = 210e-6;

fn settings() -> TransientSettings {
    TransientSettings {
        steps_per_period: 256,
        periods: 40,
        discard_periods: 20,
        record_elements: true,
        ..Default::default()
    }
}

fn series<'a>(r: &'a rotordyn_transient::TimeResponse, name: &str) -> &'a [f64] {
    &r.probes
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("series {name}"))
        .values
}

/// A start with disk 2 displaced by 2 clearances: the first steps penetrate
/// deeply (the whole-run extremum is far outside ½c), the kept window (after
/// 20 revolutions, heavily damped rotor, frictionless contact) is back at
/// the shallow rub.
/// The kept-window maximum must equal the maximum of the independently
/// recorded penetration series over the same window (the recorder's grid
/// points, one fewer at the end), and no breach is reported.
#[test]
fn validity_is_judged_on_the_kept_window() {
    // with friction such a start lands on the coexisting full-annular-rub
    // attractor (orbit ≈ 6.7 mm at 4500 rpm, 4.4 mm at 3000 rpm): without
    // friction nothing drives a backward whirl
    let (sys, omega) = paper_with("friction_coefficient = 0.3 => friction_coefficient = 0.0");
    let n = sys.dofs.len();
    let mut q = vec![0.0; n];
    q[sys.dofs.index_by_name("node4.x").expect("node4.x")] = 2.0 * CLEARANCE;
    let start = Start::State {
        t0_s: 0.0,
        q,
        v: vec![0.0; n],
    };
    let r = simulate(&sys, omega, &settings(), &start).expect("runs");
    assert!(r.diverged.is_none());
    let whole = r
        .summary
        .output_extrema
        .iter()
        .find(|e| e.output == "penetration")
        .expect("rub penetration")
        .max;
    assert!(
        whole > 0.9 * CLEARANCE,
        "the start penetrates: whole-run max {whole:e}"
    );
    let kept = r
        .kept_extrema
        .iter()
        .find(|k| k.element.starts_with("rub"))
        .expect("rub kept extrema");
    let pen_max = kept.outputs[3].1;
    let recorded = series(&r, "rub@node4.penetration")
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(pen_max >= recorded, "{pen_max:e} < {recorded:e}");
    assert!(
        pen_max - recorded <= 1e-3 * CLEARANCE,
        "kept {pen_max:e} against recorded {recorded:e}"
    );
    assert!(
        pen_max < 0.5 * CLEARANCE,
        "kept window is shallow: {pen_max:e}"
    );
    assert!(r.validity.is_empty(), "{:?}", r.validity);
}

/// Above ≈ 5000 rpm the preset falls into full annular rub with a
/// millimetre orbit: outside validity, with the breach's value equal to the
/// largest orbit radius minus the clearance computed from the recorded
/// disk-2 displacements, and the ratio to the ½c limit.
#[test]
fn full_annular_rub_is_outside_validity() {
    let (sys, _) = paper();
    let omega = 6000.0 * std::f64::consts::PI / 30.0;
    let mut s = settings();
    s.steps_per_period = 512;
    let x4 = sys.dofs.index_by_name("node4.x").expect("x4");
    let y4 = sys.dofs.index_by_name("node4.y").expect("y4");
    for dof in [x4, y4] {
        s.probes.push(rotordyn_transient::Probe {
            dof,
            quantity: rotordyn_transient::ProbeQuantity::Displacement,
        });
    }
    let r = simulate(&sys, omega, &s, &Start::Rest).expect("runs");
    assert!(r.diverged.is_none());
    let (xs, ys) = (series(&r, "node4.x"), series(&r, "node4.y"));
    let r_max = xs
        .iter()
        .zip(ys)
        .map(|(x, y)| x.hypot(*y))
        .fold(0.0, f64::max);
    let b = r
        .validity
        .iter()
        .find(|b| b.element.starts_with("rub"))
        .expect("the rub is outside its validity");
    assert!(r_max - CLEARANCE > 10.0 * CLEARANCE, "orbit {r_max:e}");
    assert!(
        (b.value - (r_max - CLEARANCE)).abs() <= 1e-3 * b.value,
        "breach {} against orbit {}",
        b.value,
        r_max - CLEARANCE
    );
    assert_eq!(b.limit, 0.5 * CLEARANCE);
    assert!((b.ratio - b.value / b.limit).abs() < 1e-12);
}

/// The looseness support: the paper's pedestal stays within its play (travel
/// beyond [0, δ] ≈ 0.06δ), a pedestal pushed far into the foundation is not.
#[test]
fn looseness_travel_limit() {
    use rotordyn_transient::ElementWindow;
    let (sys, omega) = paper();
    let elements =
        rotordyn_transient::elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let loose = elements
        .iter()
        .find(|e| e.name().starts_with("looseness"))
        .expect("looseness");
    let gap = 10e-6;
    let w = |lo: f64, hi: f64| {
        let q = [(lo, hi)];
        loose.validity(&ElementWindow {
            q: &q,
            outputs: &[(0.0, 0.0)],
        })
    };
    assert!(w(-0.06 * gap, 1.06 * gap).is_none());
    assert!(w(-0.99 * gap, 1.5 * gap).is_none());
    let b = w(-3.0 * gap, 0.5 * gap).expect("3δ into the foundation");
    assert!((b.value - 3.0 * gap).abs() < 1e-18 && (b.ratio - 3.0).abs() < 1e-12);
    let b = w(0.0, 4.0 * gap).expect("3δ above the gap band");
    assert!((b.ratio - 3.0).abs() < 1e-9);
    // and the run at 4500 rpm keeps the paper's pedestal inside
    let r = simulate(&sys, omega, &settings(), &Start::Rest).expect("runs");
    assert!(r.validity.is_empty(), "{:?}", r.validity);
    let k = r
        .kept_extrema
        .iter()
        .find(|k| k.element.starts_with("looseness"))
        .expect("looseness extrema");
    let travel = (-k.q[0].0).max(k.q[0].1 - gap);
    assert!(travel > 0.0 && travel < 0.2 * gap, "travel {travel:e}");
}
