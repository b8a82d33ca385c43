//! No input can make a figure function panic: series built from hostile values (NaN, ±inf,
//! ±f64::MAX, subnormals, ±0, huge and tiny magnitudes, constant series) must give `Ok` or a
//! `PlotError`. A small linear congruential generator (Knuth's MMIX constants) mixes the
//! values deterministically; 40 cases per figure, SVG only for speed plus a few PNGs.

mod support;

use rotordyn_plot::*;
use support::scratch;

const SPECIAL: [f64; 14] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    -f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    1e300,
    1e-300,
    42.0,
];

struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn value(&mut self) -> f64 {
        match self.next() % 3 {
            0 => SPECIAL[(self.next() % SPECIAL.len() as u64) as usize],
            1 => (self.next() % 2000) as f64 - 1000.0,
            _ => 10f64.powi((self.next() % 60) as i32 - 30),
        }
    }
    fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.value()).collect()
    }
    fn len(&mut self) -> usize {
        [0, 1, 2, 3, 17][(self.next() % 5) as usize]
    }
}

fn fmt(i: usize) -> Format {
    if i % 13 == 0 {
        Format::Both
    } else {
        Format::Svg
    }
}

#[test]
fn hostile_values_never_panic() {
    let dir = scratch("hostile");
    let seed = std::env::var("ROTORDYN_PLOT_HOSTILE_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x5eed);
    let mut r = Lcg(seed);
    let mut ok = 0usize;
    let mut err = 0usize;
    let mut tally = |res: Result<()>| match res {
        Ok(()) => ok += 1,
        Err(_) => err += 1,
    };
    // More cases on demand: ROTORDYN_PLOT_HOSTILE_CASES=2000 cargo test --test hostile
    let cases: usize = std::env::var("ROTORDYN_PLOT_HOSTILE_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40);
    for i in 0..cases {
        let stem = dir.join(format!("c{i}"));
        let n = r.len();
        let m = r.len();
        let d = FourPanelData {
            case_label: "hostile".into(),
            verdict: "?".into(),
            time: TimeWaveform {
                t_s: r.vec(n),
                displacement_um: r.vec(n),
                coordinate: "y".into(),
            },
            orbit: Orbit {
                x_um: r.vec(n),
                y_um: r.vec(n),
                x_name: "x".into(),
                y_name: "y".into(),
            },
            spectrum: Spectrum {
                freq_hz: r.vec(m),
                amplitude_um: r.vec(m),
                rotor_freq_hz: if i % 2 == 0 { Some(r.value()) } else { None },
                orders: r.vec(3),
                amplitude_scale: if i % 3 == 0 {
                    AxisScale::Log
                } else {
                    AxisScale::Linear
                },
                style: if i % 4 == 0 {
                    SpectrumStyle::Stem
                } else {
                    SpectrumStyle::Line
                },
                max_freq_hz: if i % 5 == 0 { Some(r.value()) } else { None },
                ..Default::default()
            },
            poincare: Poincare {
                x_um: r.vec(n),
                y: r.vec(n),
                ..Default::default()
            },
        };
        tally(four_panel(&d, &stem.with_extension("fp"), fmt(i)));

        let speed = r.vec(n);
        let c = CampbellData {
            title: "h".into(),
            modes: vec![CampbellMode {
                label: "m".into(),
                whirl: Whirl::Backward,
                freq_hz: r.vec(n),
            }],
            speed_rpm: speed,
            excitation_orders: r.vec(2),
            criticals: vec![CriticalSpeed {
                speed_rpm: r.value(),
                freq_hz: r.value(),
                label: String::new(),
            }],
            max_freq_hz: if i % 3 == 0 { Some(r.value()) } else { None },
        };
        tally(campbell(&c, &stem.with_extension("cb"), fmt(i)));

        let b = BodeData {
            title: "h".into(),
            curves: vec![BodeCurve {
                label: "c".into(),
                speed_rpm: r.vec(n),
                amplitude_um: r.vec(n),
                phase_deg: r.vec(n),
            }],
            amplitude_scale: if i % 2 == 0 {
                AxisScale::Log
            } else {
                AxisScale::Linear
            },
            markers_rpm: r.vec(2),
        };
        tally(bode(&b, &stem.with_extension("bo"), fmt(i)));

        let w = WaterfallData {
            title: "h".into(),
            spectra: (0..r.len())
                .map(|_| SpeedSpectrum {
                    speed_rpm: r.value(),
                    freq_hz: r.vec(m),
                    amplitude_um: r.vec(m),
                    outside_validity: i % 2 == 1,
                })
                .collect(),
            orders: r.vec(2),
            max_freq_hz: if i % 3 == 0 { Some(r.value()) } else { None },
            coordinate: String::new(),
            map_decades: if i % 2 == 0 { Some(r.value()) } else { None },
        };
        tally(waterfall(&w, &stem.with_extension("wf"), fmt(i)));
        tally(waterfall_map(&w, &stem.with_extension("wm"), fmt(i)));

        let bf = BifurcationData {
            parameter: r.vec(n),
            coordinate: r.vec(n),
            parameter_scale: if i % 2 == 0 {
                AxisScale::Log
            } else {
                AxisScale::Linear
            },
            category: if i % 3 == 0 {
                Some((0..n).map(|k| k % 2).collect())
            } else {
                None
            },
            categories: vec![
                Category::default(),
                Category {
                    label: "b".into(),
                    rgb: Some([1, 2, 3]),
                },
            ],
            ..Default::default()
        };
        tally(bifurcation(&bf, &stem.with_extension("bf"), fmt(i)));

        let nx = r.len();
        let ny = r.len();
        let mm = MotionMapData {
            x_values: r.vec(nx),
            y_values: r.vec(ny),
            cells: (0..nx * ny)
                .map(|k| {
                    if k % 3 == 0 {
                        None
                    } else {
                        Some(MotionClass::Period(k as u32))
                    }
                })
                .collect(),
            x_scale: if i % 2 == 0 {
                AxisScale::Log
            } else {
                AxisScale::Linear
            },
            ..Default::default()
        };
        tally(motion_map(&mm, &stem.with_extension("mm"), fmt(i)));

        let bb = BandBarsData {
            groups: (0..r.len())
                .map(|_| BandGroup {
                    label: "g".into(),
                    ratios: r.vec(m).iter().map(|v| v.abs()).collect(),
                    marker_band: Some(0),
                })
                .collect(),
            y_scale: if i % 2 == 0 {
                AxisScale::Log
            } else {
                AxisScale::Linear
            },
            ..Default::default()
        };
        tally(band_bars(&bb, &stem.with_extension("bb"), fmt(i)));

        let rd = RotorDrawingData {
            shaft: vec![ShaftSection {
                z_start_m: r.value(),
                z_end_m: r.value(),
                outer_diameter_m: r.value(),
                inner_diameter_m: 0.0,
            }],
            disks: vec![DiskMark {
                z_m: r.value(),
                outer_diameter_m: r.value(),
                width_m: r.value(),
                label: "d".into(),
            }],
            bearings: vec![BearingMark {
                z_m: r.value(),
                label: String::new(),
                pedestal: Some(PedestalMark::default()),
            }],
            rubs: vec![RubMark {
                z_m: r.value(),
                clearance_m: r.value(),
                label: String::new(),
            }],
            nodes: vec![NodeMark {
                number: 1,
                z_m: r.value(),
            }],
            ..Default::default()
        };
        tally(rotor_drawing(&rd, &stem.with_extension("rd"), fmt(i)));

        let xy = XyLinesData {
            series: vec![Series {
                label: "s".into(),
                x: r.vec(n),
                y: r.vec(n),
                kind: LineKind::LinePoints,
            }],
            x_scale: if i % 2 == 0 {
                AxisScale::Log
            } else {
                AxisScale::Linear
            },
            y_scale: if i % 3 == 0 {
                AxisScale::Log
            } else {
                AxisScale::Linear
            },
            ..Default::default()
        };
        tally(xy_lines(&xy, &stem.with_extension("xy"), fmt(i)));

        let ms = ModeShapesData {
            modes: vec![ModeShapeCurve {
                label: "m".into(),
                z_m: r.vec(n),
                amplitude: r.vec(if i % 7 == 0 { m } else { n }),
            }],
            stations: vec![Station {
                z_m: r.value(),
                label: "b".into(),
                kind: StationKind::Bearing,
            }],
            ..Default::default()
        };
        tally(mode_shapes(&ms, &stem.with_extension("ms"), fmt(i)));
    }
    // Both outcomes must occur, or the generator is not exercising the validation paths.
    assert!(ok > 20 && err > 20, "ok {ok}, err {err}");
}
