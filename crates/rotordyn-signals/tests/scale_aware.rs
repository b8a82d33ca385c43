//! Scale-aware classification (issue 15 item 2): tolerances relative to the
//! motion's scale per physical quantity, shared by all coordinates of that
//! quantity, with an absolute accuracy floor.
//!
//! The section is built from its closed form: a period-1 orbit sampled once
//! per revolution (constant section values) on a shaft axis of amplitude
//! 1e-5 m and a pedestal axis of amplitude 1e-9 m, with a stiff mode at
//! 64.1 × the running speed ringing at 1e-14 m on the pedestal. Sampled once
//! per revolution the ringing advances its phase by 0.1 turn a revolution:
//! exactly period-10 structure, at 1e-9 of the motion.

use rotordyn_signals::classify::{
    classify, ClassifyInput, ClassifyOptions, Motion, Quantity, SectionCoordinate,
};
use rotordyn_signals::poincare::PoincareSection;
use std::f64::consts::TAU;

const REV_HZ: f64 = 75.0;
const OMEGA: f64 = TAU * REV_HZ;
const RING: f64 = 1e-14;
const RING_ORDER: f64 = 64.1;
const N: usize = 400;

struct Sections {
    pedestal: PoincareSection,
    shaft_x: Vec<f64>,
    shaft_v: Vec<f64>,
    /// Spans of the pedestal's whole waveform (displacement, velocity).
    pedestal_span: [f64; 2],
}

/// `half`: amplitude of a ½X component on the shaft axis (0: period-1).
fn sections(half: f64) -> Sections {
    let w = RING_ORDER * OMEGA;
    let mut y = Vec::new();
    let mut vy = Vec::new();
    let mut x = Vec::new();
    let mut vx = Vec::new();
    for k in 0..N {
        let t = k as f64 / REV_HZ;
        // pedestal: 1e-9 cos(Ωt + 0.3) + ringing
        y.push(1e-9 * (OMEGA * t + 0.3).cos() + RING * (w * t).sin());
        vy.push(-1e-9 * OMEGA * (OMEGA * t + 0.3).sin() + RING * w * (w * t).cos());
        // shaft: 1e-5 cos(Ωt) + half·cos(Ωt/2)
        x.push(1e-5 * (OMEGA * t).cos() + half * (0.5 * OMEGA * t).cos());
        vx.push(-1e-5 * OMEGA * (OMEGA * t).sin() - half * 0.5 * OMEGA * (0.5 * OMEGA * t).sin());
    }
    Sections {
        pedestal: PoincareSection { x: y, v: Some(vy) },
        shaft_x: x,
        shaft_v: vx,
        pedestal_span: [2e-9, 2e-9 * OMEGA],
    }
}

fn verdict(s: &Sections, with_shaft: bool, opts: &ClassifyOptions) -> Motion {
    let extra = [
        SectionCoordinate {
            values: &s.shaft_x,
            quantity: Quantity::Displacement,
            span: Some(2e-5),
        },
        SectionCoordinate {
            values: &s.shaft_v,
            quantity: Quantity::Velocity,
            span: Some(2e-5 * OMEGA),
        },
    ];
    classify(
        &ClassifyInput {
            section: &s.pedestal,
            spectrum: None,
            lyapunov: None,
            rev_hz: REV_HZ,
            attractor_span: Some(s.pedestal_span),
            extra: if with_shaft { &extra } else { &[] },
        },
        opts,
    )
    .verdict
}

/// Judged on the pedestal axis's own scale, the ringing (5e-6 of its span)
/// is structure and the verdict is the ringing's period-10; judged on the
/// motion's displacement and velocity scales, shared with the shaft axis,
/// it is 1e-9 of the motion and the verdict is period-1.
#[test]
fn stiff_ringing_on_a_small_axis_is_not_structure() {
    let s = sections(0.0);
    let opts = ClassifyOptions::default();
    assert_eq!(verdict(&s, false, &opts), Motion::Period(10));
    assert_eq!(verdict(&s, true, &opts), Motion::Period(1));
}

/// The absolute accuracy floor alone does the same: a mismatch below what
/// the integrator resolves is not structure, and a floor below the ringing
/// leaves it structure.
#[test]
fn mismatch_below_the_accuracy_floor_is_not_structure() {
    let s = sections(0.0);
    let w = RING_ORDER * OMEGA;
    // the ringing's once-per-revolution excursion is ≤ 2·RING in
    // displacement and ≤ 2·RING·w in velocity
    let above = ClassifyOptions {
        abs_tol: 3.0 * RING,
        abs_tol_velocity: 3.0 * RING * w,
        ..Default::default()
    };
    assert_eq!(verdict(&s, false, &above), Motion::Period(1));
    let below = ClassifyOptions {
        abs_tol: 0.01 * RING,
        abs_tol_velocity: 0.01 * RING * w,
        ..Default::default()
    };
    assert_eq!(verdict(&s, false, &below), Motion::Period(10));
}

/// The shared scale does not hide real structure: a ½X component of 1e-3 of
/// the shaft amplitude is period-2, with or without the pedestal's ringing
/// in the section.
#[test]
fn a_genuine_subharmonic_survives_the_shared_scale() {
    let s = sections(1e-8);
    assert_eq!(
        verdict(&s, true, &ClassifyOptions::default()),
        Motion::Period(2)
    );
}
