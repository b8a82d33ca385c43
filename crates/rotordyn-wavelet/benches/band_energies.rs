//! Band energies of the paper's feature: db44, level 4, symmetric extension,
//! 2^20 = 1,048,576 samples (about 17 minutes at 1024 Hz), workspace reused.
//! The same computation in PyWavelets: `bench/pywt/run.sh` at the project root.
//!
//! Run once with a short measurement:
//! `cargo bench -p rotordyn-wavelet --bench band_energies -- --measurement-time 5 --warm-up-time 1`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn_wavelet::{
    band_energies_with, resample_poly, BandOrder, ExtensionMode, PacketWorkspace, Wavelet,
};

/// Rotor-like test record: 75/150/225 Hz at fs = 1024 Hz plus deterministic
/// pseudo-random noise (64-bit LCG), identical to `bench/pywt/bench_band_energies.py`.
fn record(n: usize) -> Vec<f64> {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    (0..n)
        .map(|i| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let t = i as f64 / 1024.0;
            let w = std::f64::consts::TAU;
            (w * 75.0 * t).sin()
                + 0.5 * (w * 150.0 * t + 1.1).sin()
                + 0.25 * (w * 225.0 * t + 2.0).sin()
                + 0.2 * u
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let x = record(1 << 20);
    let w = Wavelet::from_name("db44").expect("db44");
    let mut ws = PacketWorkspace::new();
    c.bench_function("band_energies db44 L4 sym n=2^20", |b| {
        b.iter(|| {
            band_energies_with(
                &mut ws,
                black_box(&x),
                &w,
                4,
                ExtensionMode::Symmetric,
                1024.0,
                BandOrder::Frequency,
            )
            .expect("band energies")
        })
    });
    let y: Vec<f64> = record(50_000);
    c.bench_function("resample_poly 128/625 n=50000 (10 s at 5 kHz)", |b| {
        b.iter(|| resample_poly(black_box(&y), 128, 625).expect("resample"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
