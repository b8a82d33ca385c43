//! Timings of the main signal operations (run once with a short measurement time:
//! `cargo bench -p rotordyn-signals -- --measurement-time 2`).

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn_signals::analyze::{analyze, AnalyzeOptions, LyapunovChoice};
use rotordyn_signals::chaos::{rosenstein, zero_one_test, RosensteinOptions, ZeroOneOptions};
use rotordyn_signals::spectrum::{order_table, standard_orders, SpectrumPlan, Window};
use std::f64::consts::TAU;
use std::hint::black_box;

fn signal(n: usize, spr: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let th = TAU * i as f64 / spr as f64;
            th.cos() + 0.3 * (th / 2.0).cos() + 0.1 * (3.3 * th).sin()
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let x = signal(65_536, 256);
    let mut plan = SpectrumPlan::new(x.len(), Window::Hann).unwrap();
    let mut a = vec![0.0; plan.n_bins()];
    let mut p = vec![0.0; plan.n_bins()];
    c.bench_function("spectrum 65536 Hann (plan reused)", |b| {
        b.iter(|| plan.compute_into(black_box(&x), &mut a, &mut p).unwrap())
    });
    c.bench_function("order table 65536 non-coherent (6 orders)", |b| {
        b.iter(|| {
            order_table(
                black_box(&x),
                256.0 * 1.01,
                1.0,
                &standard_orders(),
                Window::Hann,
            )
            .unwrap()
        })
    });
    let mut v = 0.3;
    let logi: Vec<f64> = (0..5000)
        .map(|_| {
            v = 4.0 * v * (1.0 - v);
            v
        })
        .collect();
    c.bench_function("0-1 test 5000 points, 100 c", |b| {
        b.iter(|| zero_one_test(black_box(&logi), &ZeroOneOptions::default()).unwrap())
    });
    let r = signal(32 * 1000, 32);
    c.bench_function("Rosenstein 32000 samples dim 4", |b| {
        b.iter(|| rosenstein(black_box(&r), 32.0, &RosensteinOptions::default()).unwrap())
    });
    let y = signal(200 * 600, 200);
    let xx = signal(200 * 600, 200);
    let o = AnalyzeOptions {
        lyapunov: LyapunovChoice::Never,
        ..Default::default()
    };
    c.bench_function("analyze 120000 samples (600 rev, period-2)", |b| {
        b.iter(|| analyze(black_box(&xx), black_box(&y), 200.0 * 75.0, 75.0, &o).unwrap())
    });
}

criterion_group!(g, benches);
criterion_main!(g);
