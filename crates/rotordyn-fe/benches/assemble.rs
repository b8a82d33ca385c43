//! Assembly cost: the `paper` preset (21 DOFs) and a 64-element mesh of it
//! (261 DOFs), plus `k_linearized` at the operating speed.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn_fe::{assemble, Linearization};
use rotordyn_model::{apply_overrides, presets};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let text = presets::toml("paper").unwrap();
    let paper = presets::get("paper").unwrap();
    let fine = apply_overrides(text, "paper", &[("shaft.sections[0].elements", 64.0)]).unwrap();
    c.bench_function("parse+validate paper", |b| {
        b.iter(|| rotordyn_model::Model::from_toml_str(black_box(text), "paper").unwrap())
    });
    c.bench_function("assemble paper (21 dof)", |b| {
        b.iter(|| assemble(black_box(&paper)).unwrap())
    });
    c.bench_function("assemble paper 64 el (261 dof)", |b| {
        b.iter(|| assemble(black_box(&fine)).unwrap())
    });
    let sys = assemble(&paper).unwrap();
    c.bench_function("k_linearized paper", |b| {
        b.iter(|| sys.k_linearized(black_box(471.0), Linearization::Closed))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(1)).warm_up_time(std::time::Duration::from_millis(300)).sample_size(20);
    targets = bench
}
criterion_main!(benches);
