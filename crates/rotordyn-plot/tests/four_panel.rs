//! `four_panel`: files, texts, PNG structure, bad input, determinism.

mod support;

use std::f64::consts::PI;

use rotordyn_plot::*;
use support::*;

/// A period-2-like case: 1X + 1/2X + 2X, sampled 64 times per revolution at 4000 rpm.
fn data() -> FourPanelData {
    let fr = 4000.0 / 60.0;
    let w = 2.0 * PI * fr;
    let n = 512;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / (64.0 * fr)).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|t| 30.0 * (w * t).cos() + 8.0 * (0.5 * w * t).cos())
        .collect();
    let x: Vec<f64> = t
        .iter()
        .map(|t| 25.0 * (w * t).sin() + 6.0 * (0.5 * w * t).sin())
        .collect();
    let f: Vec<f64> = (0..200).map(|k| k as f64 * 2.0).collect();
    let a: Vec<f64> = f
        .iter()
        .map(|f| {
            let line = |f0: f64, a0: f64| a0 * (-((f - f0) / 2.0).powi(2)).exp();
            line(fr, 30.0) + line(fr / 2.0, 8.0) + 1e-3
        })
        .collect();
    FourPanelData {
        case_label: "k_r = 5e6 N/m, node 4".into(),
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
            coordinate: "y4".into(),
            rotor_freq_hz: Some(fr),
            orders: vec![0.5, 1.0, 2.0],
            ..Default::default()
        },
        poincare: Poincare {
            x_um: y.iter().step_by(64).copied().collect(),
            y: x.iter().step_by(64).copied().collect(),
            x_name: "y4".into(),
            y_name: "x4".into(),
            ordinate: PoincareOrdinate::DisplacementUm,
        },
    }
}

#[test]
fn writes_svg_and_png_with_axis_labels() {
    let dir = scratch("four_panel_ok");
    let stem = dir.join("case.k_r=5e6");
    four_panel(&data(), &stem, Format::Both).unwrap();
    let paths = output_paths(&stem, Format::Both);
    assert_eq!(
        paths,
        vec![dir.join("case.k_r=5e6.svg"), dir.join("case.k_r=5e6.png")]
    );
    let svg = read_svg(&paths[0], (1200, 900));
    assert_texts(
        &svg,
        &[
            "k_r = 5e6 N/m, node 4 — period-2",
            "t (s)",
            "y4 (µm)",
            "x4 (µm)",
            "frequency (Hz)",
            "amplitude of y4 (µm)",
            "1/2X",
            "1X",
            "2X",
            "(d) Poincaré section",
        ],
    );
    assert_eq!(check_png(&paths[1]), (1200, 900));
    // No temporary file is left behind by the atomic write.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn velocity_ordinate_and_log_stem_spectrum() {
    let dir = scratch("four_panel_variants");
    let mut d = data();
    d.poincare.ordinate = PoincareOrdinate::VelocityMmPerS;
    d.poincare.y_name = "dy6/dt".into();
    d.spectrum.style = SpectrumStyle::Stem;
    d.spectrum.amplitude_scale = AxisScale::Log;
    let stem = dir.join("v");
    four_panel(&d, &stem, Format::Svg).unwrap();
    let svg = read_svg(&output_paths(&stem, Format::Svg)[0], (1200, 900));
    assert_texts(&svg, &["dy6/dt (mm/s)"]);
    assert!(
        !dir.join("v.png").exists(),
        "Format::Svg must not write a PNG"
    );
}

#[test]
fn same_input_gives_identical_bytes() {
    let dir = scratch("four_panel_det");
    four_panel(&data(), &dir.join("a"), Format::Both).unwrap();
    four_panel(&data(), &dir.join("b"), Format::Both).unwrap();
    for ext in ["svg", "png"] {
        let a = std::fs::read(dir.join(format!("a.{ext}"))).unwrap();
        let b = std::fs::read(dir.join(format!("b.{ext}"))).unwrap();
        assert!(a == b, "{ext} differs between identical calls");
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let dir = scratch("four_panel_bad");
    let stem = dir.join("bad");

    let mut d = data();
    d.time.t_s.clear();
    d.time.displacement_um.clear();
    assert!(
        matches!(four_panel(&d, &stem, Format::Both), Err(PlotError::EmptyData { ref field, .. }) if field.starts_with("time"))
    );

    let mut d = data();
    d.spectrum
        .amplitude_um
        .iter_mut()
        .for_each(|a| *a = f64::NAN);
    let e = four_panel(&d, &stem, Format::Both).unwrap_err();
    assert!(
        matches!(e, PlotError::EmptyData { ref field, .. } if field == "spectrum.amplitude_um"),
        "{e}"
    );
    assert!(
        e.to_string().contains("bad"),
        "error names the output stem: {e}"
    );

    let mut d = data();
    d.orbit.y_um.pop();
    assert!(matches!(
        four_panel(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));

    let mut d = data();
    d.spectrum.rotor_freq_hz = Some(-1.0);
    assert!(matches!(
        four_panel(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));

    // All-NaN Poincaré section.
    let mut d = data();
    d.poincare.x_um.iter_mut().for_each(|a| *a = f64::NAN);
    assert!(matches!(
        four_panel(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    assert_no_output(&stem);

    // Scattered NaN and infinities are dropped, not fatal.
    let mut d = data();
    d.time.displacement_um[3] = f64::NAN;
    d.orbit.x_um[10] = f64::INFINITY;
    d.spectrum.amplitude_um[0] = f64::NEG_INFINITY;
    four_panel(&d, &stem, Format::Svg).unwrap();
}

#[test]
fn missing_directory_is_an_io_error_with_the_path() {
    let dir = scratch("four_panel_io");
    let stem = dir.join("no_such_dir").join("x");
    let e = four_panel(&data(), &stem, Format::Png).unwrap_err();
    match e {
        PlotError::Io { path, .. } | PlotError::Render { path, .. } => {
            assert!(
                path.starts_with(dir.join("no_such_dir")),
                "{}",
                path.display()
            )
        }
        other => panic!("unexpected error {other}"),
    }
}
