//! The affine-branch shortcut (one linear solve per sub-step, no element
//! evaluation, while every element is affine on its current branch) against
//! full Newton on the same elements: wrapping the paper preset's elements so
//! that they never claim to be affine forces the Newton path everywhere.
//! Both solve the same discrete equations, so the trajectories must agree to
//! the Newton tolerance (1e-10 relative), not merely to the time-step error.

use rotordyn_transient::{
    elements_from_faults, simulate_with_elements, NonlinearElement, OutputSpec, Start,
    TransientSettings,
};

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// Delegates to the element and counts its evaluations; `affine_on_state`
/// is delegated when `affine`, else always `false`.
#[derive(Debug)]
struct Wrap {
    inner: Box<dyn NonlinearElement>,
    affine: bool,
    evals: Arc<AtomicU64>,
}

impl NonlinearElement for Wrap {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn affine_on_state(&self, code: usize) -> bool {
        self.affine && self.inner.affine_on_state(code)
    }
    fn dofs(&self) -> &[usize] {
        self.inner.dofs()
    }
    fn evaluate(
        &self,
        t: f64,
        omega: f64,
        q: &[f64],
        v: &[f64],
        force: &mut [f64],
        dfdq: &mut [f64],
        dfdv: &mut [f64],
    ) {
        self.evals.fetch_add(1, Ordering::Relaxed);
        self.inner.evaluate(t, omega, q, v, force, dfdq, dfdv)
    }
    fn n_switching(&self) -> usize {
        self.inner.n_switching()
    }
    fn switching(&self, omega: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        self.inner.switching(omega, q, v, out)
    }
    fn state_code(&self, q: &[f64], v: &[f64]) -> usize {
        self.inner.state_code(q, v)
    }
    fn state_labels(&self) -> &'static [&'static str] {
        self.inner.state_labels()
    }
    fn output_specs(&self) -> &'static [OutputSpec] {
        self.inner.output_specs()
    }
    fn outputs(&self, t: f64, omega: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        self.inner.outputs(t, omega, q, v, out)
    }
    fn length_scale(&self) -> f64 {
        self.inner.length_scale()
    }
}

#[test]
fn affine_shortcut_equals_full_newton() {
    let model = rotordyn_model::presets::get("paper").expect("paper preset");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let omega = model.operating.speed_rpm * std::f64::consts::PI / 30.0;
    let wrap = |affine: bool, evals: &Arc<AtomicU64>| -> Vec<Box<dyn NonlinearElement>> {
        elements_from_faults(&sys.faults, &sys.dofs)
            .unwrap()
            .into_iter()
            .map(|inner| {
                Box::new(Wrap {
                    inner,
                    affine,
                    evals: Arc::clone(evals),
                }) as Box<dyn NonlinearElement>
            })
            .collect()
    };
    let (n_fast, n_slow) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
    let fast = wrap(true, &n_fast);
    let slow = wrap(false, &n_slow);
    for spr in [256, 1024] {
        let settings = TransientSettings {
            steps_per_period: spr,
            periods: 20,
            discard_periods: 19,
            ..Default::default()
        };
        let a = simulate_with_elements(&sys, omega, &fast, &settings, &Start::Rest).unwrap();
        let b = simulate_with_elements(&sys, omega, &slow, &settings, &Start::Rest).unwrap();
        let (ea, eb) = (
            n_fast.swap(0, Ordering::Relaxed),
            n_slow.swap(0, Ordering::Relaxed),
        );
        let scale = b.final_state.q.iter().fold(0.0_f64, |m, &x| m.max(x.abs()));
        let d = a
            .final_state
            .q
            .iter()
            .zip(&b.final_state.q)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
            / scale;
        println!("spr {spr}: affine vs full Newton {d:.3e}; element evaluations {ea} vs {eb}");
        // the shortcut really replaced evaluations (most steps are affine:
        // rub free, pedestal on one piece) ...
        assert!(ea * 2 < eb, "{ea} vs {eb}");
        // ... and solved the same equations: the runs differ by no more than
        // the Newton tolerance 1e-10 (relative), far below the time-step
        // error (≈ 1e-4 of the orbit, see paper_model.rs). Measured 2.4e-14
        // (256 steps/rev) and 1.2e-14 (1024): the affine solve and Newton's
        // first iterate are the same linear solve, so they differ by rounding.
        assert!(d < 1e-10, "{d}");
    }
}
