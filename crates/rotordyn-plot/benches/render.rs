//! Rendering cost of the heaviest figures, per output format.
//!
//! `cargo bench -p rotordyn-plot --bench render -- --measurement-time 3`

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn_plot::*;

/// A 4096-sample case (64 revolutions × 64 samples) with a 2048-bin spectrum.
fn four_panel_data() -> FourPanelData {
    let fr = 4000.0 / 60.0;
    let w = 2.0 * PI * fr;
    let n = 4096;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / (64.0 * fr)).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|t| 30.0 * (w * t).cos() + 8.0 * (0.5 * w * t).cos())
        .collect();
    let x: Vec<f64> = t
        .iter()
        .map(|t| 25.0 * (w * t).sin() + 6.0 * (0.5 * w * t).sin())
        .collect();
    let f: Vec<f64> = (0..2048).map(|k| k as f64 * 0.5).collect();
    let a: Vec<f64> = f
        .iter()
        .map(|f| 30.0 * (-((f - fr) / 1.0).powi(2)).exp() + 0.01)
        .collect();
    FourPanelData {
        case_label: "bench".into(),
        verdict: "period-2".into(),
        time: TimeWaveform {
            t_s: t,
            displacement_um: y.clone(),
            coordinate: "y4".into(),
        },
        orbit: Orbit {
            x_um: x.clone(),
            y_um: y.clone(),
            x_name: "x4".into(),
            y_name: "y4".into(),
        },
        spectrum: Spectrum {
            freq_hz: f,
            amplitude_um: a,
            rotor_freq_hz: Some(fr),
            orders: vec![0.5, 1.0, 2.0],
            max_freq_hz: Some(300.0),
            ..Default::default()
        },
        poincare: Poincare {
            x_um: y.iter().step_by(64).copied().collect(),
            y: x.iter().step_by(64).copied().collect(),
            ..Default::default()
        },
    }
}

/// 500 parameter values × 100 iterates of the logistic map (5·10⁴ points).
fn bifurcation_data() -> BifurcationData {
    let (mut p, mut c) = (Vec::new(), Vec::new());
    for i in 0..500 {
        let r = 2.8 + 1.2 * i as f64 / 499.0;
        let mut x = 0.5;
        for _ in 0..300 {
            x = r * x * (1.0 - x);
        }
        for _ in 0..100 {
            x = r * x * (1.0 - x);
            p.push(r);
            c.push(x);
        }
    }
    BifurcationData {
        parameter: p,
        coordinate: c,
        ..Default::default()
    }
}

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("rotordyn-plot-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fp = four_panel_data();
    let bf = bifurcation_data();
    c.bench_function("four_panel_svg", |b| {
        b.iter(|| four_panel(black_box(&fp), &dir.join("fp"), Format::Svg).unwrap())
    });
    c.bench_function("four_panel_png", |b| {
        b.iter(|| four_panel(black_box(&fp), &dir.join("fp"), Format::Png).unwrap())
    });
    c.bench_function("bifurcation_50k_svg", |b| {
        b.iter(|| bifurcation(black_box(&bf), &dir.join("bf"), Format::Svg).unwrap())
    });
    c.bench_function("bifurcation_50k_png", |b| {
        b.iter(|| bifurcation(black_box(&bf), &dir.join("bf"), Format::Png).unwrap())
    });
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
