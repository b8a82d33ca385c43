//! Set-up cost of a run on the paper model (`presets::get("paper")`, 4500
//! rpm) with 4, 16 and 32 shaft elements (21, 69, 133 DOFs), default
//! settings at 512 steps/rev, modal and physical propagators:
//!
//! - `fresh`: [`Integrator::new`] (plan + integrator: the eigen-
//!   decompositions of the state matrix, the step operators, the start);
//! - `shared`: [`Integrator::with_plan`] on a plan built once (what the
//!   Lyapunov pair's second trajectory, the Δt/2 twin's Lyapunov pair and
//!   same-speed sweep points pay).

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn_model::{presets, Model};
use rotordyn_transient::{
    elements_from_faults, Integrator, Plan, Propagator, Start, TransientSettings,
};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("setup");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for elements in [4, 16, 32] {
        let text = presets::toml("paper")
            .expect("paper preset")
            .replace("elements = 4", &format!("elements = {elements}"));
        let model = Model::from_toml_str(&text, "paper").expect("parses");
        let sys = rotordyn_fe::assemble(&model).expect("assembles");
        let omega = 4500.0 * std::f64::consts::PI / 30.0;
        let els = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
        let n = sys.dofs.len();
        for (label, propagator) in [
            ("modal", Propagator::Auto),
            ("physical", Propagator::Physical),
        ] {
            let settings = TransientSettings {
                steps_per_period: 512,
                propagator,
                ..Default::default()
            };
            g.bench_function(format!("fresh/{label}/{n}dof"), |b| {
                b.iter(|| {
                    black_box(
                        Integrator::new(&sys, omega, &els, &settings, &Start::Rest)
                            .expect("set-up")
                            .time(),
                    )
                })
            });
            let plan = Plan::new(&sys, omega, &els, None).expect("plan");
            // build the plan's lazily made parts once
            Integrator::with_plan(&plan, &els, &settings, &Start::Rest).expect("set-up");
            g.bench_function(format!("shared/{label}/{n}dof"), |b| {
                b.iter(|| {
                    black_box(
                        Integrator::with_plan(&plan, &els, &settings, &Start::Rest)
                            .expect("set-up")
                            .time(),
                    )
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
