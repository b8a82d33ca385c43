//! The engine's parts as a library user sees them: a shared [`Plan`],
//! checkpoints, step outcomes, and the driver's observers on a stepper
//! that is not the integrator.

use rotordyn_fe::{DofMap, RotorSystem};
use rotordyn_transient::observe::{
    drive, DivergenceWatch, DriveEnd, Observer, PoincareSampler, Stepper,
};
use rotordyn_transient::{
    elements_from_faults, simulate, simulate_with_plan, Integrator, Plan, Propagator, Start,
    StepOutcome, TransientError, TransientSettings,
};

/// The paper preset (4 elements) with the looseness law in `form`;
/// Ω = 4500 rpm.
fn paper(form: &str) -> (RotorSystem, f64) {
    let text = rotordyn_model::presets::toml("paper")
        .expect("paper preset")
        .replacen("form = \"continuous\"", &format!("form = \"{form}\""), 1);
    let model = rotordyn_model::Model::from_toml_str(&text, "paper").expect("parses");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    (sys, 4500.0 * std::f64::consts::PI / 30.0)
}

fn bits(integ: &Integrator<'_>) -> Vec<u64> {
    let mut b: Vec<u64> = [integ.time()].iter().map(|x| x.to_bits()).collect();
    for s in [integ.q(), integ.v(), integ.a()] {
        b.extend(s.iter().map(|x| x.to_bits()));
    }
    b
}

/// Integrating on from a restored checkpoint repeats the original
/// continuation bit for bit — in the same integrator after it went on, and
/// in a second integrator made from the same plan — on the modal
/// propagator, the physical one with its event lattice, and the secant
/// law's force jumps. A checkpoint missing any part of the state (the
/// forcing-phase recurrence, the Newton predictor's force history, the
/// tangents, the modal form) breaks this.
#[test]
fn a_restored_checkpoint_repeats_the_continuation_bit_for_bit() {
    for (form, propagator) in [
        ("continuous", Propagator::Modal),
        ("continuous", Propagator::Physical),
        ("secant", Propagator::Physical),
    ] {
        let (sys, omega) = paper(form);
        let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
        let settings = TransientSettings {
            steps_per_period: 256,
            propagator,
            ..Default::default()
        };
        let plan = Plan::new(&sys, omega, &elements, None).expect("plan");
        let mut a = Integrator::with_plan(&plan, &elements, &settings, &Start::Rest).expect("a");
        for _ in 0..6 * 256 {
            a.step().expect("steps");
        }
        let cp = a.checkpoint();
        assert_eq!(cp.step_index(), 6 * 256);
        let steps = 3 * 256;
        let mut events = 0;
        for _ in 0..steps {
            events += a.step().expect("steps").events;
        }
        assert!(events > 0, "{form}/{propagator:?}: no crossing to test");
        let first = bits(&a);
        a.restore(&cp).expect("restores");
        assert_eq!(a.time().to_bits(), cp.time().to_bits());
        for _ in 0..steps {
            a.step().expect("steps");
        }
        assert!(bits(&a) == first, "{form}/{propagator:?}: same integrator");
        let mut b = Integrator::with_plan(&plan, &elements, &settings, &Start::Rest).expect("b");
        b.restore(&cp).expect("restores into a sibling");
        for _ in 0..steps {
            b.step().expect("steps");
        }
        assert!(
            bits(&b) == first,
            "{form}/{propagator:?}: sibling integrator"
        );
    }
}

/// A checkpoint belongs to its plan and step: restoring it elsewhere is an
/// error naming the checkpoint, never a silent mix.
#[test]
fn a_checkpoint_of_another_plan_or_step_is_refused() {
    let (sys, omega) = paper("continuous");
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let settings = TransientSettings::default();
    let a = Integrator::new(&sys, omega, &elements, &settings, &Start::Rest).expect("a");
    let cp = a.checkpoint();
    let mut other = Integrator::new(&sys, omega, &elements, &settings, &Start::Rest).expect("b");
    let err = other.restore(&cp).expect_err("another plan");
    assert!(matches!(
        err,
        TransientError::InvalidSetting {
            field: "checkpoint",
            ..
        }
    ));
    let plan = Plan::new(&sys, omega, &elements, None).expect("plan");
    let half = TransientSettings {
        steps_per_period: 2 * settings.steps_per_period,
        ..settings.clone()
    };
    let p1 = Integrator::with_plan(&plan, &elements, &settings, &Start::Rest).expect("p1");
    let mut p2 = Integrator::with_plan(&plan, &elements, &half, &Start::Rest).expect("p2");
    assert!(p2.restore(&p1.checkpoint()).is_err(), "another Δt");
    let err = Integrator::with_plan(
        &plan,
        &elements,
        &TransientSettings {
            reduction: Some(5),
            ..settings
        },
        &Start::Rest,
    )
    .err()
    .expect("a plan is for one reduction");
    assert!(matches!(
        err,
        TransientError::InvalidSetting {
            field: "reduction",
            ..
        }
    ));
}

/// Runs on a shared plan are the runs on fresh set-ups, bit for bit, in
/// any order (the plan keeps no run state): Δt, then Δt/2, then Δt again.
#[test]
fn runs_sharing_a_plan_equal_fresh_runs() {
    let (sys, omega) = paper("continuous");
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let plan = Plan::new(&sys, omega, &elements, None).expect("plan");
    for propagator in [Propagator::Auto, Propagator::Physical] {
        let s1 = TransientSettings {
            steps_per_period: 256,
            periods: 8,
            discard_periods: 4,
            propagator,
            ..Default::default()
        };
        let s2 = TransientSettings {
            steps_per_period: 512,
            ..s1.clone()
        };
        for s in [&s1, &s2, &s1] {
            let shared = simulate_with_plan(&plan, &sys, &elements, s, &Start::Rest).expect("runs");
            let fresh = simulate(&sys, omega, s, &Start::Rest).expect("runs");
            assert_eq!(
                shared, fresh,
                "{propagator:?}, {} steps/rev",
                s.steps_per_period
            );
        }
    }
}

/// Step outcomes add up to the run's counters, and every located crossing
/// lies inside the step that reports it, on an element of the run.
#[test]
fn step_outcomes_add_up_to_the_summary() {
    let (sys, omega) = paper("secant");
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let settings = TransientSettings {
        steps_per_period: 256,
        periods: 4,
        discard_periods: 0,
        ..Default::default()
    };
    let summary = simulate(&sys, omega, &settings, &Start::Rest)
        .expect("runs")
        .summary;
    let mut integ =
        Integrator::new(&sys, omega, &elements, &settings, &Start::Rest).expect("set-up");
    let mut sum = StepOutcome::default();
    for k in 1..=4 * 256u64 {
        let t0 = integ.time();
        let out = integ.step().expect("steps");
        assert_eq!(out.k, k);
        assert_eq!(out.t.to_bits(), integ.time().to_bits());
        assert_eq!(out.events as usize, integ.events().len());
        for e in integ.events() {
            assert!(
                e.t > t0 && e.t <= out.t,
                "event at {} outside ({t0}, {}]",
                e.t,
                out.t
            );
            assert!(e.element < elements.len());
        }
        sum.substeps += out.substeps;
        sum.events += out.events;
        sum.cuts += out.cuts;
        sum.crossings += out.crossings;
        sum.newton_iterations += out.newton_iterations;
    }
    assert!(sum.events > 0);
    assert_eq!(
        (
            sum.substeps,
            sum.events,
            sum.cuts,
            sum.crossings,
            sum.newton_iterations
        ),
        (
            summary.substeps,
            summary.events,
            summary.step_cuts,
            summary.crossings,
            summary.newton_iterations
        )
    );
}

/// A stepper that is not the integrator: the exact solution of
/// `ẍ + 2ζω ẋ + ω² x = 0` (one DOF) sampled every Δt, optionally with
/// negative damping (ζ < 0, growing).
struct ExactOscillator {
    k: u64,
    h: f64,
    omega: f64,
    zeta: f64,
    x0: f64,
    q: [f64; 1],
    v: [f64; 1],
}

impl ExactOscillator {
    fn new(omega: f64, zeta: f64, h: f64, x0: f64) -> Self {
        let mut s = Self {
            k: 0,
            h,
            omega,
            zeta,
            x0,
            q: [0.0],
            v: [0.0],
        };
        s.set(0.0);
        s
    }
    /// x(t) = x₀ e^{−ζωt} (cos ω_d t + ζω/ω_d sin ω_d t), ẋ(t) likewise.
    fn set(&mut self, t: f64) {
        let (w, z) = (self.omega, self.zeta);
        let wd = w * (1.0 - z * z).sqrt();
        let e = (-z * w * t).exp();
        let (s, c) = (wd * t).sin_cos();
        self.q[0] = self.x0 * e * (c + z * w / wd * s);
        self.v[0] = -self.x0 * e * (w * w / wd) * s;
    }
}

impl Stepper for ExactOscillator {
    fn advance(&mut self) -> Result<StepOutcome, TransientError> {
        self.k += 1;
        let t = self.k as f64 * self.h;
        self.set(t);
        Ok(StepOutcome {
            t,
            k: self.k,
            ..Default::default()
        })
    }
    fn time(&self) -> f64 {
        self.k as f64 * self.h
    }
    fn omega(&self) -> f64 {
        self.omega
    }
    fn q(&self) -> &[f64] {
        &self.q
    }
    fn v(&self) -> &[f64] {
        &self.v
    }
    fn sync(&mut self) {}
    fn sync_rows(&mut self, _rows: &[usize]) {}
    fn is_lean(&self) -> bool {
        false
    }
    fn nonlinear_rows_within(&self, _bound: f64) -> bool {
        true
    }
    fn q_bound(&mut self) -> f64 {
        f64::NAN
    }
    fn energy(&self) -> f64 {
        0.5 * (self.v[0] * self.v[0] + self.omega * self.omega * self.q[0] * self.q[0])
    }
    fn nonlinear_dofs(&self) -> &[usize] {
        &[]
    }
}

/// The observers work on any stepper: on the exact undamped oscillator
/// with the forcing period 2π/ω the Poincaré samples all equal x₀ (to
/// rounding), and on the negatively damped one the divergence watch stops
/// at the first grid point where the closed-form |x(t)| exceeds the bound.
#[test]
fn observers_drive_a_stepper_that_is_not_the_integrator() {
    let (w, spp) = (2.0 * std::f64::consts::PI * 10.0, 64u64);
    let h = 2.0 * std::f64::consts::PI / w / spp as f64;
    let mut dofs = DofMap::new();
    dofs.push(rotordyn_fe::Dof {
        node: 1,
        dir: rotordyn_fe::Direction::X,
        kind: rotordyn_fe::NodeKind::Shaft,
    });
    let mut osc = ExactOscillator::new(w, 0.0, h, 1e-3);
    let mut pc = PoincareSampler::new(vec![0], &dofs, spp, 2 * spp, 11);
    let end = {
        let obs: &mut [&mut dyn Observer<ExactOscillator>] = &mut [&mut pc];
        drive(&mut osc, 12 * spp, obs).expect("drives")
    };
    assert_eq!(end, DriveEnd::Finished);
    let section = pc.into_section();
    assert_eq!(section.t.len(), 11);
    for (&q, &v) in section.q[0].iter().zip(&section.v[0]) {
        assert!((q - 1e-3).abs() < 1e-15 && v.abs() < 1e-12, "q {q}, v {v}");
    }

    let (zeta, bound) = (-0.02, 1e-1);
    let mut grow = ExactOscillator::new(w, zeta, h, 1e-3);
    let mut watch = DivergenceWatch::new(bound, spp);
    let end = {
        let obs: &mut [&mut dyn Observer<ExactOscillator>] = &mut [&mut watch];
        drive(&mut grow, 100_000, obs).expect("drives")
    };
    let DriveEnd::Stopped { observer: 0, k } = end else {
        panic!("the watch must stop the run: {end:?}")
    };
    let mut probe = ExactOscillator::new(w, zeta, h, 1e-3);
    let first = (1..)
        .find(|_| {
            probe.advance().expect("steps");
            probe.q[0].abs() > bound
        })
        .expect("grows");
    assert_eq!(k, first);
    let trig = watch.trigger().expect("trigger");
    assert!(trig.what.starts_with("runaway"), "{}", trig.what);
    assert_eq!(trig.value.to_bits(), probe.q[0].to_bits());
}
