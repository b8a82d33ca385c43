//! Newmark step throughput on the paper model (`presets::get("paper")`,
//! 4500 rpm, linear rub k_r = 5e6 N/m, continuous looseness) with 4, 16 and
//! 32 shaft elements (21, 69, 133 DOFs).
//!
//! Each measured iteration is one run of 100 revolutions (a short
//! production run: `run` and sweep points keep 100–300) at 256 and at 1024
//! steps/rev (the sanity check asks ≥ 512 for the paper's 4.8 kHz pedestal
//! contact) from the steady contact state reached after a 40-revolution
//! warm-up, without recording probes, set-up included (one eigen-
//! decomposition under the modal propagator, ≈ 1 ms at 21 DOF: ≈ 2 % of
//! such a run); throughput = steps / time. Variants, all with
//! the default (modal, see `Propagator`) propagator where it applies:
//! `events` (default settings: event location, energy balance), `sweep`
//! (event location without the energy integrals: what a sweep point runs),
//! `plain` (no event location, no energy balance: the pure step loop),
//! `physical` (the `events` settings on the physical propagator with its
//! event lattice, for comparison), and on the 69- and 133-DOF meshes
//! `reduced20` (the `events` settings on the Craig–Bampton model with 20
//! fixed-interface modes: 9 physical + 20 modal coordinates, physical
//! propagator; the full warm-up state projected onto the basis; physical
//! q, q̇, q̈ recovered after every step).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rotordyn_model::{presets, Model};
use rotordyn_transient::{simulate, Propagator, Start, TransientSettings};
use std::hint::black_box;
use std::time::Duration;

/// Revolutions per measured run.
const REVS: usize = 100;

fn paper(elements: usize) -> (rotordyn_fe::RotorSystem, f64) {
    let text = presets::toml("paper")
        .expect("paper preset")
        .replace("elements = 4", &format!("elements = {elements}"));
    let model = Model::from_toml_str(&text, "paper").expect("paper preset parses");
    let sys = rotordyn_fe::assemble(&model).expect("paper model assembles");
    (sys, 4500.0 * std::f64::consts::PI / 30.0)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("newmark");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for (elements, spr) in [4, 16, 32].into_iter().flat_map(|e| [(e, 256), (e, 1024)]) {
        let (sys, omega) = paper(elements);
        let n = sys.dofs.len();
        let warm = TransientSettings {
            steps_per_period: spr,
            periods: 41,
            discard_periods: 40,
            record_elements: false,
            event_location: false,
            ..Default::default()
        };
        let r = simulate(&sys, omega, &warm, &Start::Rest).expect("warm-up");
        let start = Start::State {
            t0_s: r.final_state.t_s,
            q: r.final_state.q.clone(),
            v: r.final_state.v.clone(),
        };
        let contact: f64 = r
            .summary
            .state_time
            .iter()
            .filter(|s| s.element.starts_with("rub"))
            .map(|s| s.time_s[1].1)
            .sum();
        eprintln!(
            "paper {elements} el ({n} DOF), {spr} steps/rev: contact time fraction in warm-up {:.3}",
            contact / r.summary.duration_s
        );
        // (label, event location, energy integrals, reduction, propagator)
        let mut variants = vec![
            ("events", true, true, None, Propagator::Auto),
            ("sweep", true, false, None, Propagator::Auto),
            ("plain", false, false, None, Propagator::Auto),
            ("physical", true, true, None, Propagator::Physical),
        ];
        if elements >= 16 {
            variants.push(("reduced20", true, true, Some(20), Propagator::Auto));
        }
        for (label, events, energy, reduction, propagator) in variants {
            let settings = TransientSettings {
                steps_per_period: spr,
                periods: REVS,
                discard_periods: REVS - 1,
                record_elements: false,
                event_location: events,
                energy_check: energy,
                reduction,
                propagator,
                ..Default::default()
            };
            g.throughput(Throughput::Elements(REVS as u64 * spr as u64));
            g.bench_function(format!("{label}/{n}dof/{spr}spr"), |b| {
                b.iter(|| {
                    black_box(
                        simulate(&sys, omega, &settings, &start)
                            .expect("run")
                            .summary
                            .steps,
                    )
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
