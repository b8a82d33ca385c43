//! Renders every figure on synthetic data into a directory (default `/tmp/rotordyn-plot-gallery`).
//!
//! `cargo run -p rotordyn-plot --example gallery -- <dir>`

use std::f64::consts::PI;
use std::path::PathBuf;

use rotordyn_plot::*;

fn dft_amplitude(x: &[f64], fs: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let mut f = Vec::new();
    let mut a = Vec::new();
    for k in 0..n / 2 {
        let (mut re, mut im) = (0.0, 0.0);
        for (j, v) in x.iter().enumerate() {
            let ph = -2.0 * PI * (k * j) as f64 / n as f64;
            re += v * ph.cos();
            im += v * ph.sin();
        }
        let scale = if k == 0 { 1.0 } else { 2.0 };
        f.push(k as f64 * fs / n as f64);
        a.push(scale * (re * re + im * im).sqrt() / n as f64);
    }
    (f, a)
}

fn four_panel_data() -> FourPanelData {
    let fr = 4000.0 / 60.0;
    let w = 2.0 * PI * fr;
    let fs = 32.0 * fr;
    let n = 1024;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|&t| {
            30.0 * (w * t).cos() + 9.0 * (0.5 * w * t + 0.3).cos() + 5.0 * (2.0 * w * t).cos()
        })
        .collect();
    let x: Vec<f64> = t
        .iter()
        .map(|&t| 26.0 * (w * t).sin() + 7.0 * (0.5 * w * t).sin() + 3.0 * (2.0 * w * t).sin())
        .collect();
    let (f, a) = dft_amplitude(&y, fs);
    let px: Vec<f64> = (0..n).step_by(32).map(|i| y[i]).collect();
    let py: Vec<f64> = (0..n).step_by(32).map(|i| x[i]).collect();
    FourPanelData {
        case_label: "k_r = 5×10⁶ N/m, node 4".into(),
        verdict: "period-2".into(),
        time: TimeWaveform {
            t_s: t.clone(),
            displacement_um: y.clone(),
            coordinate: "y4".into(),
        },
        orbit: Orbit {
            x_um: x,
            y_um: y,
            x_name: "x4".into(),
            y_name: "y4".into(),
        },
        spectrum: Spectrum {
            freq_hz: f,
            amplitude_um: a,
            coordinate: "y4".into(),
            style: SpectrumStyle::Line,
            amplitude_scale: AxisScale::Linear,
            rotor_freq_hz: Some(fr),
            orders: vec![0.5, 1.0, 1.5, 2.0, 3.0],
            max_freq_hz: Some(300.0),
        },
        poincare: Poincare {
            x_um: px,
            y: py,
            x_name: "y4".into(),
            y_name: "x4".into(),
            ordinate: PoincareOrdinate::DisplacementUm,
        },
    }
}

fn campbell_data() -> CampbellData {
    let speed: Vec<f64> = (0..=60).map(|i| i as f64 * 200.0).collect();
    let f1f: Vec<f64> = speed.iter().map(|n| 45.0 + 0.0012 * n).collect();
    let f1b: Vec<f64> = speed.iter().map(|n| 45.0 - 0.0010 * n).collect();
    let f2f: Vec<f64> = speed.iter().map(|n| 160.0 + 0.004 * n).collect();
    let f2b: Vec<f64> = speed
        .iter()
        .map(|n| {
            if *n > 9000.0 {
                f64::NAN
            } else {
                160.0 - 0.003 * n
            }
        })
        .collect();
    CampbellData {
        title: "Campbell diagram — dual-disk rotor".into(),
        speed_rpm: speed,
        modes: vec![
            CampbellMode {
                label: "mode 1".into(),
                whirl: Whirl::Forward,
                freq_hz: f1f,
            },
            CampbellMode {
                label: "mode 1".into(),
                whirl: Whirl::Backward,
                freq_hz: f1b,
            },
            CampbellMode {
                label: "mode 2".into(),
                whirl: Whirl::Forward,
                freq_hz: f2f,
            },
            CampbellMode {
                label: "mode 2".into(),
                whirl: Whirl::Backward,
                freq_hz: f2b,
            },
        ],
        excitation_orders: vec![1.0, 2.0],
        criticals: vec![
            CriticalSpeed {
                speed_rpm: 2894.0,
                freq_hz: 48.2,
                label: "1st critical 2894 rpm".into(),
            },
            CriticalSpeed {
                speed_rpm: 1393.0,
                freq_hz: 46.4,
                label: String::new(),
            },
        ],
        max_freq_hz: Some(250.0),
    }
}

fn main() -> Result<()> {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/tmp/rotordyn-plot-gallery"));
    std::fs::create_dir_all(&dir).map_err(|source| PlotError::Io {
        path: dir.clone(),
        source,
    })?;
    four_panel(&four_panel_data(), &dir.join("four_panel"), Format::Both)?;
    campbell(&campbell_data(), &dir.join("campbell"), Format::Both)?;
    println!("written to {}", dir.display());
    Ok(())
}
