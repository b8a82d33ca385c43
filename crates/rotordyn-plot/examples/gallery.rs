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

fn bode_data() -> BodeData {
    // Jeffcott rotor unbalance response: |X| = e r² / √((1 − r²)² + (2ζr)²), φ = −atan2(2ζr, 1 − r²).
    let nc = 3000.0;
    let mut curves = Vec::new();
    for (zeta, name) in [(0.05, "ζ = 0.05"), (0.15, "ζ = 0.15")] {
        let speed: Vec<f64> = (1..=300).map(|i| i as f64 * 25.0).collect();
        let r: Vec<f64> = speed.iter().map(|n| n / nc).collect();
        curves.push(BodeCurve {
            label: name.into(),
            amplitude_um: r
                .iter()
                .map(|r| 20.0 * r * r / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt())
                .collect(),
            phase_deg: r
                .iter()
                .map(|r| -(2.0 * zeta * r).atan2(1.0 - r * r).to_degrees())
                .collect(),
            speed_rpm: speed,
        });
    }
    BodeData {
        title: "Unbalance response, node 4".into(),
        curves,
        amplitude_scale: AxisScale::Log,
        markers_rpm: vec![3000.0],
    }
}

fn waterfall_data() -> WaterfallData {
    let spectra = (0..16)
        .map(|i| {
            let n = 1000.0 + 250.0 * i as f64;
            let fr = n / 60.0;
            let f: Vec<f64> = (0..=1024).map(|k| k as f64 * 0.5).collect();
            let line = |f: f64, f0: f64, a: f64| a * (-((f - f0) / 1.2).powi(2)).exp();
            let sub = if n >= 3000.0 { 6.0 } else { 0.0 };
            let a = f
                .iter()
                .map(|&f| {
                    line(f, fr, 10.0 + 25.0 * (-((n - 3000.0) / 700.0).powi(2)).exp())
                        + line(f, 2.0 * fr, 4.0)
                        + line(f, 0.5 * fr, sub)
                        + line(f, 48.0, 3.0)
                        + 0.05
                })
                .collect();
            SpeedSpectrum {
                speed_rpm: n,
                freq_hz: f,
                amplitude_um: a,
                outside_validity: false,
            }
        })
        .collect();
    WaterfallData {
        title: "Waterfall — node 6".into(),
        spectra,
        orders: vec![0.5, 1.0, 2.0],
        max_freq_hz: Some(300.0),
        coordinate: "y6".into(),
        map_decades: Some(3.0),
    }
}

fn bifurcation_data() -> BifurcationData {
    // Logistic map x → r x (1 − x): the textbook period-doubling cascade.
    let (mut p, mut c, mut k) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..600 {
        let r = 2.8 + 1.2 * i as f64 / 599.0;
        let mut x = 0.5;
        for _ in 0..500 {
            x = r * x * (1.0 - x);
        }
        let mut orbit = Vec::new();
        for _ in 0..120 {
            x = r * x * (1.0 - x);
            orbit.push(x);
        }
        let distinct = {
            let mut v = orbit.clone();
            v.sort_by(f64::total_cmp);
            v.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
            v.len()
        };
        let cat = match distinct {
            1 => 0,
            2 => 1,
            4 => 2,
            8 => 3,
            _ => 4,
        };
        for x in orbit {
            p.push(r);
            c.push(x);
            k.push(cat);
        }
    }
    let cats = [
        MotionClass::Period(1),
        MotionClass::Period(2),
        MotionClass::Period(4),
        MotionClass::Period(8),
        MotionClass::Chaos,
    ]
    .iter()
    .map(|m| Category {
        label: m.label(),
        rgb: Some(m.rgb()),
    })
    .collect();
    BifurcationData {
        title: "Bifurcation diagram (logistic map)".into(),
        parameter_label: "r (–)".into(),
        coordinate_label: "x at each iterate (–)".into(),
        parameter: p,
        coordinate: c,
        parameter_scale: AxisScale::Linear,
        category: Some(k),
        categories: cats,
    }
}

fn motion_map_data() -> MotionMapData {
    let x: Vec<f64> = (0..30)
        .map(|i| 1e5 * 10f64.powf(i as f64 * 3.0 / 29.0))
        .collect();
    let y: Vec<f64> = (0..25).map(|j| 1000.0 + 250.0 * j as f64).collect();
    let mut cells = Vec::new();
    for (j, n) in y.iter().enumerate() {
        for (i, k) in x.iter().enumerate() {
            let s = k.log10() + n / 2000.0;
            let c = if (i + j) % 37 == 5 {
                None
            } else if s < 7.0 {
                Some(MotionClass::Period(1))
            } else if s < 7.8 {
                Some(MotionClass::Period(2))
            } else if s < 8.2 {
                Some(MotionClass::Period(4))
            } else if s < 8.6 {
                Some(MotionClass::QuasiPeriodic)
            } else if s < 9.6 {
                Some(MotionClass::Chaos)
            } else if s < 9.8 {
                Some(MotionClass::Undetermined)
            } else {
                Some(MotionClass::Diverged)
            };
            cells.push(c);
        }
    }
    MotionMapData {
        title: "Motion map: rub stiffness × speed".into(),
        x_label: "rub stiffness k_r (N/m)".into(),
        y_label: "shaft speed (rpm)".into(),
        x_values: x,
        y_values: y,
        cells,
        x_scale: AxisScale::Log,
        y_scale: AxisScale::Linear,
    }
}

fn band_bars_data() -> BandBarsData {
    // The paper's Table 1 (bands 1–5); bands 6–16 filled with small synthetic values.
    let table = [
        [0.9729, 0.0206, 0.0738, 0.1309],
        [0.0271, 0.9284, 0.5349, 0.1905],
        [2.183e-9, 0.0506, 0.2945, 0.5141],
        [3.43e-10, 3.149e-5, 0.0607, 0.0497],
        [1.138e-11, 1.778e-5, 0.0354, 0.1142],
    ];
    let groups = (0..4)
        .map(|g| {
            let mut r: Vec<f64> = table.iter().map(|row| row[g]).collect();
            for b in 5..16 {
                r.push(10f64.powf(-(6.0 + b as f64 * 0.55 + g as f64 * 0.3)));
            }
            BandGroup {
                label: format!("{} rpm", 1000 * (g + 1)),
                ratios: r,
                marker_band: Some(g + 1),
            }
        })
        .collect();
    BandBarsData {
        title: "Wavelet-packet band energy ratios (db44, 4 levels)".into(),
        groups,
        band_width_hz: Some(32.0),
        y_scale: AxisScale::Log,
        marker_label: "2X".into(),
    }
}

fn xy_data() -> XyLinesData {
    let dt: Vec<f64> = (0..8).map(|i| 1e-4 / 2f64.powi(i)).collect();
    XyLinesData {
        title: "Convergence of the Newmark period error".into(),
        x_label: "time step Δt (s)".into(),
        y_label: "relative period error (–)".into(),
        series: vec![
            Series {
                label: "measured".into(),
                x: dt.clone(),
                y: dt
                    .iter()
                    .map(|h| 3.3e5 * h * h * (1.0 + 20.0 * h))
                    .collect(),
                kind: LineKind::LinePoints,
            },
            Series {
                label: "slope 2 reference".into(),
                x: dt.clone(),
                y: dt.iter().map(|h| 3.3e5 * h * h).collect(),
                kind: LineKind::Dashed,
            },
        ],
        x_scale: AxisScale::Log,
        y_scale: AxisScale::Log,
        legend: LegendPosition::LowerRight,
    }
}

fn rotor_data() -> RotorDrawingData {
    // The paper's Fig. 1/5 layout with l = 0.1 m: bearings at 0, 0.4, 0.8 m (nodes 1, 3, 5),
    // disks at 0.1 and 0.7 m (nodes 2, 4), pedestal node 6 under the middle bearing.
    let l = 0.1;
    RotorDrawingData {
        title: "Dual-disk, three-bearing rotor (paper Fig. 5)".into(),
        shaft: vec![
            ShaftSection {
                z_start_m: 0.0,
                z_end_m: 4.0 * l,
                outer_diameter_m: 0.01,
                inner_diameter_m: 0.0,
            },
            ShaftSection {
                z_start_m: 4.0 * l,
                z_end_m: 8.0 * l,
                outer_diameter_m: 0.012,
                inner_diameter_m: 0.0,
            },
        ],
        disks: vec![
            DiskMark {
                z_m: l,
                outer_diameter_m: 0.075,
                width_m: 0.025,
                label: "disk 1".into(),
            },
            DiskMark {
                z_m: 7.0 * l,
                outer_diameter_m: 0.075,
                width_m: 0.025,
                label: "disk 2".into(),
            },
        ],
        bearings: vec![
            BearingMark {
                z_m: 0.0,
                label: "k_b1".into(),
                pedestal: None,
            },
            BearingMark {
                z_m: 4.0 * l,
                label: "k_b2".into(),
                pedestal: Some(PedestalMark {
                    loose: true,
                    label: "m6".into(),
                }),
            },
            BearingMark {
                z_m: 8.0 * l,
                label: "k_b3".into(),
                pedestal: None,
            },
        ],
        rubs: vec![RubMark {
            z_m: 7.0 * l,
            clearance_m: 1e-4,
            label: "casing".into(),
        }],
        nodes: (1..=5)
            .map(|i| NodeMark {
                number: i,
                z_m: [0.0, l, 4.0 * l, 7.0 * l, 8.0 * l][i - 1],
            })
            .collect(),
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
    // Variant: log-amplitude stem spectrum and a (displacement, velocity) Poincaré section.
    let mut v = four_panel_data();
    v.spectrum.style = SpectrumStyle::Stem;
    v.spectrum.amplitude_scale = AxisScale::Log;
    v.poincare.ordinate = PoincareOrdinate::VelocityMmPerS;
    v.poincare.y_name = "dy4/dt".into();
    v.poincare.y = v.poincare.y.iter().map(|y| y * 4.0e-1 + 3.0).collect();
    four_panel(&v, &dir.join("four_panel_log"), Format::Both)?;
    campbell(&campbell_data(), &dir.join("campbell"), Format::Both)?;
    bode(&bode_data(), &dir.join("bode"), Format::Both)?;
    waterfall(&waterfall_data(), &dir.join("waterfall"), Format::Both)?;
    waterfall_map(&waterfall_data(), &dir.join("waterfall_map"), Format::Both)?;
    bifurcation(&bifurcation_data(), &dir.join("bifurcation"), Format::Both)?;
    motion_map(&motion_map_data(), &dir.join("motion_map"), Format::Both)?;
    band_bars(&band_bars_data(), &dir.join("band_bars"), Format::Both)?;
    xy_lines(&xy_data(), &dir.join("xy_lines"), Format::Both)?;
    rotor_drawing(&rotor_data(), &dir.join("rotor_drawing"), Format::Both)?;
    println!("written to {}", dir.display());
    Ok(())
}
