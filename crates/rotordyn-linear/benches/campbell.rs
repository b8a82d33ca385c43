//! 100-speed Campbell diagram (0–10000 rpm, 8 modes) of the paper rotor
//! (preset `paper`, pedestal and looseness support linearised `closed`) meshed
//! with 32 shaft elements: 33 nodes × 4 DOF + pedestal y = 133 DOFs, i.e. a
//! 266 × 266 real eigenproblem per speed.
//!
//! Run: `cargo bench -p rotordyn-linear --bench campbell -- --measurement-time 10`.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn_linear::{campbell, modal, Linearization};
use rotordyn_model::{presets, Model};
use std::f64::consts::PI;
use std::hint::black_box;

fn paper_32() -> rotordyn_fe::RotorSystem {
    let text = presets::toml("paper")
        .expect("preset paper")
        .replace("elements = 4", "elements = 32");
    let model = Model::from_toml_str(&text, "paper-32").expect("paper preset with 32 elements");
    let sys = rotordyn_fe::assemble(&model).expect("assembly");
    assert_eq!(sys.dofs.len(), 133);
    sys
}

fn bench(cr: &mut Criterion) {
    let sys = paper_32();
    let speeds: Vec<f64> = (0..100)
        .map(|i| 10_000.0 * PI / 30.0 * i as f64 / 99.0)
        .collect();
    let mut group = cr.benchmark_group("campbell");
    group.sample_size(10);
    group.bench_function("paper_32el_133dof_one_speed_modal", |b| {
        b.iter(|| modal(black_box(&sys), 471.0, Linearization::Closed).expect("modal"))
    });
    group.bench_function("paper_32el_133dof_100speeds_8modes", |b| {
        b.iter(|| {
            campbell(
                black_box(&sys),
                black_box(&speeds),
                8,
                Linearization::Closed,
            )
            .expect("campbell")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
