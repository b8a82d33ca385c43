//! `campbell`: files, texts, bad input, determinism.

mod support;

use rotordyn_plot::*;
use support::*;

fn data() -> CampbellData {
    let speed: Vec<f64> = (0..=40).map(|i| i as f64 * 250.0).collect();
    let fw: Vec<f64> = speed.iter().map(|n| 45.0 + 0.001 * n).collect();
    let bw: Vec<f64> = speed
        .iter()
        .map(|n| {
            if *n > 8000.0 {
                f64::NAN
            } else {
                45.0 - 0.001 * n
            }
        })
        .collect();
    CampbellData {
        title: "Campbell".into(),
        speed_rpm: speed,
        modes: vec![
            CampbellMode {
                label: "mode 1".into(),
                whirl: Whirl::Forward,
                freq_hz: fw,
            },
            CampbellMode {
                label: "mode 1".into(),
                whirl: Whirl::Backward,
                freq_hz: bw,
            },
        ],
        excitation_orders: vec![1.0, 2.0],
        criticals: vec![CriticalSpeed {
            speed_rpm: 2842.0,
            freq_hz: 47.4,
            label: "1st critical".into(),
        }],
        max_freq_hz: None,
    }
}

#[test]
fn writes_files_with_labels_and_legend() {
    let dir = scratch("campbell_ok");
    let stem = dir.join("campbell");
    campbell(&data(), &stem, Format::Both).unwrap();
    let svg = read_svg(&dir.join("campbell.svg"), (1200, 850));
    assert_texts(
        &svg,
        &[
            "shaft speed (rpm)",
            "natural frequency (Hz)",
            "mode 1 (forward)",
            "mode 1 (backward)",
            "1X",
            "2X",
            "1st critical",
            "critical speed",
        ],
    );
    assert_eq!(check_png(&dir.join("campbell.png")), (1200, 850));
    // issue 19: the legend's key is the marker the plot draws, an open
    // diamond (one per critical speed, one in the legend), not a dot
    let text = std::fs::read_to_string(dir.join("campbell.svg")).unwrap();
    assert!(!text.contains("<circle"), "a dot in the Campbell diagram");
    let diamonds = text
        .lines()
        .filter(|l| l.starts_with("<polygon") && l.contains("fill=\"#FFFFFF\""))
        .count();
    assert_eq!(diamonds, data().criticals.len() + 1, "{text}");
}

#[test]
fn deterministic_svg() {
    let dir = scratch("campbell_det");
    campbell(&data(), &dir.join("a"), Format::Svg).unwrap();
    campbell(&data(), &dir.join("b"), Format::Svg).unwrap();
    assert_eq!(
        std::fs::read(dir.join("a.svg")).unwrap(),
        std::fs::read(dir.join("b.svg")).unwrap()
    );
}

#[test]
fn bad_input() {
    let dir = scratch("campbell_bad");
    let stem = dir.join("x");
    let mut d = data();
    d.modes.clear();
    assert!(matches!(
        campbell(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    let mut d = data();
    d.modes[0].freq_hz.pop();
    assert!(matches!(
        campbell(&d, &stem, Format::Both),
        Err(PlotError::InvalidData { .. })
    ));
    let mut d = data();
    for m in &mut d.modes {
        m.freq_hz.iter_mut().for_each(|f| *f = f64::NAN);
    }
    assert!(matches!(
        campbell(&d, &stem, Format::Both),
        Err(PlotError::EmptyData { .. })
    ));
    assert_no_output(&stem);
}
