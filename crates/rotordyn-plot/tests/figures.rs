//! The other figure functions on synthetic data: both files written, axis texts present in the
//! SVG, PNG structurally valid with the documented size, identical bytes on identical input,
//! bad input rejected with an error (never a panic) and without leaving files.

mod support;

use std::path::Path;

use rotordyn_plot::*;
use support::*;

/// Renders with `Format::Both`, then checks SVG texts, PNG size and SVG/PNG determinism.
fn check<F: Fn(&Path) -> Result<()>>(name: &str, size: (u32, u32), texts: &[&str], f: F) {
    let dir = scratch(name);
    let a = dir.join("a");
    let b = dir.join("b");
    f(&a).unwrap();
    f(&b).unwrap();
    let svg = read_svg(&dir.join("a.svg"), size);
    assert_texts(&svg, texts);
    assert_eq!(check_png(&dir.join("a.png")), size);
    for ext in ["svg", "png"] {
        let x = std::fs::read(dir.join(format!("a.{ext}"))).unwrap();
        let y = std::fs::read(dir.join(format!("b.{ext}"))).unwrap();
        assert!(x == y, "{name}: {ext} bytes differ between identical calls");
    }
}

fn bode_data() -> BodeData {
    let speed: Vec<f64> = (1..=100).map(|i| i as f64 * 60.0).collect();
    let r: Vec<f64> = speed.iter().map(|n| n / 3000.0).collect();
    BodeData {
        title: "Bode".into(),
        curves: vec![BodeCurve {
            label: "node 4".into(),
            amplitude_um: r
                .iter()
                .map(|r| 10.0 * r * r / ((1.0 - r * r).powi(2) + (0.1 * r).powi(2)).sqrt())
                .collect(),
            phase_deg: r
                .iter()
                .map(|r| -(0.1 * r).atan2(1.0 - r * r).to_degrees())
                .collect(),
            speed_rpm: speed,
        }],
        amplitude_scale: AxisScale::Log,
        markers_rpm: vec![3000.0],
    }
}

#[test]
fn bode_writes_both_panels() {
    check(
        "bode",
        (1200, 900),
        &[
            "shaft speed (rpm)",
            "amplitude (µm)",
            "phase (deg)",
            "node 4",
            "Bode",
        ],
        |p| bode(&bode_data(), p, Format::Both),
    );
}

#[test]
fn bode_bad_input() {
    let dir = scratch("bode_bad");
    let stem = dir.join("x");
    let mut d = bode_data();
    d.curves[0].phase_deg.pop();
    assert!(matches!(
        bode(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = bode_data();
    d.curves[0].amplitude_um.iter_mut().for_each(|a| *a = 0.0);
    assert!(
        matches!(
            bode(&d, &stem, Format::Both),
            Err(PlotError::EmptyData { .. })
        ),
        "zeros on a log axis"
    );
    let d = BodeData::default();
    assert!(matches!(
        bode(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    assert_no_output(&stem);
}

fn waterfall_data() -> WaterfallData {
    let spectra = (0..6)
        .map(|i| {
            let n = 1000.0 + 500.0 * i as f64;
            let f: Vec<f64> = (0..=400).map(|k| k as f64 * 0.5).collect();
            let a = f
                .iter()
                .map(|&f| {
                    5.0 * (-((f - n / 60.0) / 1.5).powi(2)).exp()
                        + 2.0 * (-((f - n / 30.0) / 1.5).powi(2)).exp()
                        + 0.01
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
        title: "Waterfall".into(),
        spectra,
        orders: vec![1.0, 2.0],
        max_freq_hz: None,
        coordinate: "y6".into(),
        map_decades: None,
    }
}

// Scale bar: the peak amplitude is 5.01 µm (1X line 5 + floor 0.01); the bar shows the
// largest {1, 2, 5}·10ᵏ ≤ 0.6 × 5.01 = 3.006, i.e. 2 µm.
#[test]
fn waterfall_stack_and_map() {
    check(
        "waterfall",
        (1200, 900),
        &[
            "frequency (Hz)",
            "shaft speed (rpm)",
            "1X",
            "2X",
            "2 µm amplitude of y6",
        ],
        |p| waterfall(&waterfall_data(), p, Format::Both),
    );
    check(
        "waterfall_map",
        (1200, 900),
        &[
            "frequency (Hz)",
            "shaft speed (rpm)",
            "amplitude of y6 (µm)",
            "1X",
        ],
        |p| waterfall_map(&waterfall_data(), p, Format::Both),
    );
}

#[test]
fn waterfall_bad_input() {
    let dir = scratch("waterfall_bad");
    let stem = dir.join("x");
    let mut d = waterfall_data();
    d.spectra[1].speed_rpm = d.spectra[0].speed_rpm;
    assert!(
        matches!(
            waterfall(&d, &stem, Format::Both),
            Err(PlotError::InvalidData { .. })
        ),
        "repeated speed"
    );
    let mut d = waterfall_data();
    for s in &mut d.spectra {
        s.amplitude_um.iter_mut().for_each(|a| *a = f64::NAN);
    }
    assert!(matches!(
        waterfall_map(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    let mut d = waterfall_data();
    d.map_decades = Some(0.0);
    assert!(matches!(
        waterfall_map(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    assert!(matches!(
        waterfall(&WaterfallData::default(), &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    assert_no_output(&stem);
}

fn bifurcation_data() -> BifurcationData {
    let (mut p, mut c, mut k) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..100 {
        let r = 2.9 + 0.6 * i as f64 / 99.0;
        let mut x = 0.5;
        for _ in 0..300 {
            x = r * x * (1.0 - x);
        }
        for _ in 0..16 {
            x = r * x * (1.0 - x);
            p.push(r);
            c.push(x);
            k.push(usize::from(r > 3.0));
        }
    }
    BifurcationData {
        title: "Logistic map".into(),
        parameter_label: "r (–)".into(),
        coordinate_label: "x (–)".into(),
        parameter: p,
        coordinate: c,
        parameter_scale: AxisScale::Linear,
        category: Some(k),
        categories: vec![
            Category {
                label: MotionClass::Period(1).label(),
                rgb: Some(MotionClass::Period(1).rgb()),
            },
            Category {
                label: "other".into(),
                rgb: None,
            },
        ],
    }
}

#[test]
fn bifurcation_with_categories() {
    check(
        "bifurcation",
        (1200, 800),
        &["r (–)", "x (–)", "period-1", "other"],
        |p| bifurcation(&bifurcation_data(), p, Format::Both),
    );
}

#[test]
fn bifurcation_bad_input() {
    let dir = scratch("bifurcation_bad");
    let stem = dir.join("x");
    let mut d = bifurcation_data();
    if let Some(k) = d.category.as_mut() {
        k[0] = 7;
    }
    assert!(
        matches!(
            bifurcation(&d, &stem, Format::Both),
            Err(PlotError::InvalidData { .. })
        ),
        "category index"
    );
    let mut d = bifurcation_data();
    d.parameter_scale = AxisScale::Log;
    d.parameter.iter_mut().for_each(|p| *p = -*p);
    assert!(
        matches!(
            bifurcation(&d, &stem, Format::Both),
            Err(PlotError::EmptyData { .. })
        ),
        "negative on log"
    );
    let mut d = bifurcation_data();
    d.coordinate.pop();
    assert!(matches!(
        bifurcation(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    assert_no_output(&stem);
}

fn motion_map_data() -> MotionMapData {
    let x: Vec<f64> = (0..8).map(|i| 1e5 * 10f64.powf(i as f64 / 2.0)).collect();
    let y: Vec<f64> = (0..5).map(|j| 2000.0 + 1000.0 * j as f64).collect();
    let classes = [
        Some(MotionClass::Period(1)),
        Some(MotionClass::Period(2)),
        Some(MotionClass::Chaos),
        Some(MotionClass::QuasiPeriodic),
        Some(MotionClass::Diverged),
        None,
    ];
    let cells = (0..40).map(|k| classes[(k / 7) % classes.len()]).collect();
    MotionMapData {
        title: "Motion map".into(),
        x_label: "k_r (N/m)".into(),
        y_label: "speed (rpm)".into(),
        x_values: x,
        y_values: y,
        cells,
        x_scale: AxisScale::Log,
        y_scale: AxisScale::Linear,
    }
}

#[test]
fn motion_map_with_legend() {
    check(
        "motion_map",
        (1200, 850),
        &[
            "k_r (N/m)",
            "speed (rpm)",
            "period-1",
            "period-2",
            "quasi-periodic",
            "chaos",
            "diverged",
        ],
        |p| motion_map(&motion_map_data(), p, Format::Both),
    );
    // Only classes present appear in the legend.
    let dir = scratch("motion_map_legend");
    motion_map(&motion_map_data(), &dir.join("m"), Format::Svg).unwrap();
    let svg = std::fs::read_to_string(dir.join("m.svg")).unwrap();
    assert!(!svg.contains("undetermined"));
}

#[test]
fn motion_map_bad_input() {
    let dir = scratch("motion_map_bad");
    let stem = dir.join("x");
    let mut d = motion_map_data();
    d.cells.pop();
    assert!(matches!(
        motion_map(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = motion_map_data();
    d.x_values.swap(0, 1);
    assert!(
        matches!(
            motion_map(&d, &stem, Format::Both),
            Err(PlotError::InvalidData { .. })
        ),
        "not increasing"
    );
    let mut d = motion_map_data();
    d.x_values[0] = 0.0;
    assert!(
        matches!(
            motion_map(&d, &stem, Format::Both),
            Err(PlotError::InvalidData { .. })
        ),
        "0 on log axis"
    );
    let mut d = motion_map_data();
    d.cells.iter_mut().for_each(|c| *c = None);
    assert!(matches!(
        motion_map(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    assert_no_output(&stem);
}

/// The paper's Table 1 (bands 1–5 at 1000–4000 rpm), padded to 16 bands with zeros and tiny
/// values.
fn band_data() -> BandBarsData {
    let table = [
        [0.9729, 0.0206, 0.0738, 0.1309],
        [0.0271, 0.9284, 0.5349, 0.1905],
        [2.183e-9, 0.0506, 0.2945, 0.5141],
        [3.43e-10, 3.149e-5, 0.0607, 0.0497],
        [1.138e-11, 1.778e-5, 0.0354, 0.1142],
    ];
    BandBarsData {
        title: "Band energy".into(),
        groups: (0..4)
            .map(|g| {
                let mut r: Vec<f64> = table.iter().map(|row| row[g]).collect();
                r.extend((5..16).map(|b| if b == 9 { 0.0 } else { 1e-15 * b as f64 }));
                BandGroup {
                    label: format!("{} rpm", 1000 * (g + 1)),
                    ratios: r,
                    marker_band: Some(g + 1),
                }
            })
            .collect(),
        band_width_hz: Some(32.0),
        y_scale: AxisScale::Log,
        marker_label: "2X".into(),
    }
}

#[test]
fn band_bars_log_and_linear() {
    check(
        "band_bars",
        (1400, 800),
        &[
            "wavelet-packet band (32 Hz each)",
            "energy ratio",
            "1000 rpm",
            "4000 rpm",
            "2X",
            "16",
            "10⁻¹⁵",
        ],
        |p| band_bars(&band_data(), p, Format::Both),
    );
    let mut d = band_data();
    d.y_scale = AxisScale::Linear;
    check("band_bars_lin", (1400, 800), &["energy ratio", "1"], |p| {
        band_bars(&d, p, Format::Both)
    });
}

#[test]
fn band_bars_bad_input() {
    let dir = scratch("band_bad");
    let stem = dir.join("x");
    let mut d = band_data();
    d.groups[1].ratios.pop();
    assert!(matches!(
        band_bars(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = band_data();
    d.groups[0].ratios[3] = f64::NAN;
    assert!(matches!(
        band_bars(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = band_data();
    d.groups[0].marker_band = Some(16);
    assert!(matches!(
        band_bars(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = band_data();
    d.groups
        .iter_mut()
        .for_each(|g| g.ratios.iter_mut().for_each(|r| *r = 0.0));
    assert!(matches!(
        band_bars(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    assert_no_output(&stem);
}

fn rotor_data() -> RotorDrawingData {
    RotorDrawingData {
        title: "Rotor".into(),
        shaft: vec![
            ShaftSection {
                z_start_m: 0.0,
                z_end_m: 0.4,
                outer_diameter_m: 0.01,
                inner_diameter_m: 0.0,
            },
            ShaftSection {
                z_start_m: 0.4,
                z_end_m: 0.8,
                outer_diameter_m: 0.014,
                inner_diameter_m: 0.006,
            },
        ],
        disks: vec![
            DiskMark {
                z_m: 0.1,
                outer_diameter_m: 0.075,
                width_m: 0.025,
                label: "disk 1".into(),
            },
            DiskMark {
                z_m: 0.7,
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
                z_m: 0.4,
                label: "k_b2".into(),
                pedestal: Some(PedestalMark {
                    loose: true,
                    label: "m6".into(),
                }),
            },
            BearingMark {
                z_m: 0.8,
                label: "k_b3".into(),
                pedestal: None,
            },
        ],
        rubs: vec![RubMark {
            z_m: 0.7,
            clearance_m: 1e-4,
            label: "casing".into(),
        }],
        nodes: [0.0, 0.1, 0.4, 0.7, 0.8]
            .iter()
            .enumerate()
            .map(|(i, z)| NodeMark {
                number: i + 1,
                z_m: *z,
            })
            .collect(),
    }
}

#[test]
fn rotor_drawing_labels() {
    check(
        "rotor",
        (1400, 700),
        &[
            "axial position z (m)",
            "disk 1",
            "disk 2",
            "k_b2",
            "m6",
            "loose",
            "casing, c = 100 µm",
            "1",
            "5",
        ],
        |p| rotor_drawing(&rotor_data(), p, Format::Both),
    );
}

#[test]
fn rotor_drawing_bad_input() {
    let dir = scratch("rotor_bad");
    let stem = dir.join("x");
    let mut d = rotor_data();
    d.shaft.clear();
    assert!(matches!(
        rotor_drawing(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    let mut d = rotor_data();
    d.shaft[0].z_end_m = -1.0;
    assert!(matches!(
        rotor_drawing(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = rotor_data();
    d.disks[0].outer_diameter_m = f64::NAN;
    assert!(matches!(
        rotor_drawing(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = rotor_data();
    d.rubs[0].clearance_m = -1e-4;
    assert!(matches!(
        rotor_drawing(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    assert_no_output(&stem);
}

fn xy_data() -> XyLinesData {
    let x: Vec<f64> = (1..=50).map(|i| i as f64).collect();
    XyLinesData {
        title: "Generic".into(),
        x_label: "x (m)".into(),
        y_label: "y (N)".into(),
        series: vec![
            Series {
                label: "square".into(),
                x: x.clone(),
                y: x.iter().map(|v| v * v).collect(),
                kind: LineKind::LinePoints,
            },
            Series {
                label: "linear".into(),
                x: x.clone(),
                y: x.clone(),
                kind: LineKind::Dashed,
            },
            Series {
                label: "with gaps".into(),
                x: x.clone(),
                y: x.iter()
                    .map(|v| {
                        if *v as i32 % 7 == 0 {
                            f64::NAN
                        } else {
                            3.0 * v
                        }
                    })
                    .collect(),
                kind: LineKind::Dotted,
            },
        ],
        x_scale: AxisScale::Log,
        y_scale: AxisScale::Log,
        legend: LegendPosition::UpperLeft,
    }
}

#[test]
fn xy_lines_log_log() {
    check(
        "xy",
        (1200, 800),
        &["x (m)", "y (N)", "square", "linear", "with gaps", "10¹"],
        |p| xy_lines(&xy_data(), p, Format::Both),
    );
}

#[test]
fn xy_lines_bad_input() {
    let dir = scratch("xy_bad");
    let stem = dir.join("x");
    let mut d = xy_data();
    d.series[0].y.pop();
    assert!(matches!(
        xy_lines(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = xy_data();
    for s in &mut d.series {
        s.y.iter_mut().for_each(|v| *v = f64::NAN);
    }
    assert!(matches!(
        xy_lines(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    let d = XyLinesData::default();
    assert!(matches!(
        xy_lines(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    assert_no_output(&stem);
}

/// Every data struct round-trips through serde (they are the crate's plain-data interface).
#[test]
fn data_structs_are_plain_serde_data() {
    fn round<T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug>(
        v: &T,
    ) {
        let s = serde_json::to_string(v).unwrap();
        let back: T = serde_json::from_str(&s).unwrap();
        assert_eq!(&back, v);
    }
    round(&bode_data());
    round(&waterfall_data());
    round(&bifurcation_data());
    round(&motion_map_data());
    round(&band_data());
    round(&rotor_data());
    // NaN is not representable in JSON (and NaN ≠ NaN), so drop the series with gaps.
    let mut xy = xy_data();
    xy.series.pop();
    round(&xy);
}
