//! Measured signals from CSV: happy paths and every error with its line/column.

use rotordyn_signals::csv_signal::{read_signal_csv, read_signal_csv_path, CsvOptions};
use rotordyn_signals::SignalError;
use std::f64::consts::TAU;

fn opts() -> CsvOptions {
    CsvOptions {
        rev_hz: Some(10.0),
        ..Default::default()
    }
}

/// time,x,y with 1 kHz sampling: fs recovered to round-off of the written digits
/// (times written with 17 significant digits: relative 1e-12).
#[test]
fn reads_time_x_y() {
    let mut s = String::from("time,x,y\n");
    for i in 0..500 {
        let t = i as f64 / 1000.0;
        s += &format!(
            "{t:.17e},{},{}\n",
            (TAU * 10.0 * t).cos(),
            (TAU * 10.0 * t).sin()
        );
    }
    let t = read_signal_csv(s.as_bytes(), &opts()).unwrap();
    assert_eq!(t.x.len(), 500);
    assert!((t.fs_hz - 1000.0).abs() < 1e-9);
    assert_eq!(t.x_name, "x");
    assert_eq!(t.y_name.as_deref(), Some("y"));
    assert!((t.revolutions.unwrap() - 5.0).abs() < 1e-12);
}

/// Default choice without x/y names: first two numeric columns after `time`,
/// skipping a text column; tachometer edges give the speed: a pulse at each
/// revolution of 12.5 Hz at 1 kHz → rev_hz 12.5 to the edge interpolation (exact for
/// a linear ramp between samples: 1e-9).
#[test]
fn default_columns_and_tachometer() {
    let mut s = String::from("Time,label,probe_a,probe_b,key\n");
    let fs = 1000.0;
    for i in 0..1000 {
        let t = i as f64 / fs;
        let ph = (t * 12.5).fract();
        let key = if ph < 0.1 { 5.0 } else { 0.0 };
        s += &format!("{t},run1,{},{},{key}\n", ph, -ph);
    }
    let o = CsvOptions {
        tach_column: Some("key".into()),
        ..Default::default()
    };
    let t = read_signal_csv(s.as_bytes(), &o).unwrap();
    assert_eq!(t.x_name, "probe_a");
    assert_eq!(t.y_name.as_deref(), Some("probe_b"));
    let e = t.tach_edges_s.as_ref().unwrap();
    assert!(e.len() >= 12);
    assert!((t.rev_hz.unwrap() - 12.5).abs() < 1e-6, "{:?}", t.rev_hz);
    assert_eq!(t.revolution_instants(0.5).len(), e.len() - 1);
}

#[test]
fn empty_inputs() {
    assert!(matches!(
        read_signal_csv("".as_bytes(), &opts()),
        Err(SignalError::CsvEmpty { .. })
    ));
    assert!(matches!(
        read_signal_csv("time,x,y\n".as_bytes(), &opts()),
        Err(SignalError::CsvEmpty { .. })
    ));
}

#[test]
fn ragged_row_reports_line() {
    let s = "time,x,y\n0,1,2\n0.001,1\n";
    match read_signal_csv(s.as_bytes(), &opts()) {
        Err(SignalError::CsvRagged {
            line,
            expected,
            found,
        }) => {
            assert_eq!((line, expected, found), (3, 3, 2));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_numeric_reports_line_and_column() {
    let mut s = String::from("time,x,y\n");
    for i in 0..100 {
        s += &format!(
            "{},{},{}\n",
            i as f64 * 1e-3,
            i,
            if i == 41 {
                "abc".to_string()
            } else {
                "0.5".into()
            }
        );
    }
    match read_signal_csv(s.as_bytes(), &CsvOptions::default()) {
        Err(SignalError::CsvNotNumeric {
            line,
            column,
            name,
            value,
        }) => {
            assert_eq!(
                (line, column, name.as_str(), value.as_str()),
                (43, 3, "y", "abc")
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn missing_named_column() {
    let o = CsvOptions {
        x_column: Some("disp".into()),
        ..Default::default()
    };
    let e = read_signal_csv("time,x,y\n0,1,2\n0.1,1,2\n".as_bytes(), &o).unwrap_err();
    assert!(matches!(e, SignalError::CsvMissingColumn { ref name, .. } if name == "disp"));
    assert!(e.to_string().contains("time, x, y"));
}

/// f_s ≤ 0: explicit fs_hz ≤ 0, and a time axis that does not increase (line named).
#[test]
fn bad_sampling_rate() {
    let o = CsvOptions {
        fs_hz: Some(0.0),
        ..Default::default()
    };
    assert!(matches!(
        read_signal_csv("x,y\n1,2\n3,4\n".as_bytes(), &o),
        Err(SignalError::InvalidArgument { name: "fs_hz", .. })
    ));
    let o = CsvOptions {
        fs_hz: Some(-5.0),
        ..Default::default()
    };
    assert!(matches!(
        read_signal_csv("x,y\n1,2\n3,4\n".as_bytes(), &o),
        Err(SignalError::InvalidArgument { name: "fs_hz", .. })
    ));
    match read_signal_csv("x,y\n1,2\n3,4\n".as_bytes(), &CsvOptions::default()) {
        Err(e @ SignalError::CsvNoTime { .. }) => {
            let m = e.to_string();
            assert!(
                m.contains("x, y") && m.contains("--fs") && m.contains("--time"),
                "{m}"
            );
        }
        other => panic!("{other:?}"),
    }
    match read_signal_csv(
        "time,x\n0,1\n0.1,2\n0.1,3\n".as_bytes(),
        &CsvOptions::default(),
    ) {
        Err(SignalError::CsvBadTime { line, column, .. }) => assert_eq!((line, column), (4, 1)),
        other => panic!("{other:?}"),
    }
}

/// 1.5 revolutions (150 samples at 1 kHz, 10 Hz) < 2 → TooFewRevolutions.
#[test]
fn too_short_record() {
    let mut s = String::from("time,x,y\n");
    for i in 0..150 {
        s += &format!("{},{},{}\n", i as f64 / 1000.0, i, i);
    }
    match read_signal_csv(s.as_bytes(), &opts()) {
        Err(SignalError::TooFewRevolutions {
            revolutions,
            needed,
        }) => {
            assert!((revolutions - 1.5).abs() < 1e-12);
            assert_eq!(needed, 2);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        read_signal_csv_path("/nonexistent/file.csv", &opts()),
        Err(SignalError::CsvIo { .. })
    ));
}

/// Time headers with units: the same record written with `time`, `t [s]`,
/// `Time (s)`, `time_s` (seconds) and `time [ms]`, `t (us)` (values scaled by
/// 1e3, 1e6) reads to the same sampling rate, the same signals and time axes
/// equal within the rounding of the written decimals; the time column is never
/// a signal (even with `fs_hz` given), and naming it as one is an error.
#[test]
fn time_headers_with_units_read_to_the_same_record() {
    let n = 64;
    let fs = 2000.0;
    let write = |head: &str, scale: f64| {
        let mut s = format!("{head},disp_a,disp_b\n");
        for i in 0..n {
            let t = i as f64 / fs;
            s.push_str(&format!(
                "{},{},{}\n",
                t * scale,
                (7.0 * t).sin(),
                (3.0 * t).cos()
            ));
        }
        s
    };
    let base = read_signal_csv(write("time", 1.0).as_bytes(), &CsvOptions::default()).unwrap();
    assert!((base.fs_hz - fs).abs() < 1e-9 * fs, "fs {}", base.fs_hz);
    for (head, scale) in [
        ("t [s]", 1.0),
        ("Time (s)", 1.0),
        ("time_s", 1.0),
        ("TIME [sec]", 1.0),
        ("time [ms]", 1e3),
        ("t (us)", 1e6),
        ("time [µs]", 1e6),
    ] {
        for fs_hz in [None, Some(fs)] {
            let o = CsvOptions {
                fs_hz,
                ..Default::default()
            };
            let t = read_signal_csv(write(head, scale).as_bytes(), &o)
                .unwrap_or_else(|e| panic!("{head}: {e}"));
            assert_eq!(
                (t.x_name.as_str(), t.y_name.as_deref()),
                ("disp_a", Some("disp_b")),
                "{head}"
            );
            assert_eq!((&t.x, &t.y), (&base.x, &base.y), "{head}");
            assert!((t.fs_hz - fs).abs() < 1e-9 * fs, "{head}: fs {}", t.fs_hz);
            let (a, b) = (t.time_s.as_ref().unwrap(), base.time_s.as_ref().unwrap());
            for (u, v) in a.iter().zip(b) {
                assert!(
                    (u - v).abs() <= 1e-15 + 1e-14 * v.abs(),
                    "{head}: {u} vs {v}"
                );
            }
        }
        // named explicitly, the same
        let o = CsvOptions {
            time_column: Some(head.to_string()),
            ..Default::default()
        };
        let t = read_signal_csv(write(head, scale).as_bytes(), &o).unwrap();
        assert_eq!(t.x, base.x, "{head}");
    }
    // a named time column without a unit is in seconds
    let o = CsvOptions {
        time_column: Some("stamp".into()),
        ..Default::default()
    };
    let t = read_signal_csv(write("stamp", 1.0).as_bytes(), &o).unwrap();
    assert_eq!((t.x_name.as_str(), t.x.clone()), ("disp_a", base.x.clone()));
    // a time header with a unit that is not time: an error naming it
    match read_signal_csv(write("time [h]", 1.0).as_bytes(), &CsvOptions::default()) {
        Err(SignalError::CsvTimeUnit {
            column: 1, unit, ..
        }) => assert_eq!(unit, "h"),
        other => panic!("{other:?}"),
    }
    // the time axis as the x or y signal: an error naming the column
    for (x, y) in [(Some("t [s]"), None), (None, Some("t [s]"))] {
        let o = CsvOptions {
            x_column: x.map(str::to_string),
            y_column: y.map(str::to_string),
            fs_hz: Some(fs),
            ..Default::default()
        };
        match read_signal_csv(write("t [s]", 1.0).as_bytes(), &o) {
            Err(SignalError::CsvTimeAsSignal { column: 1, .. }) => {}
            other => panic!("{x:?} {y:?}: {other:?}"),
        }
    }
    // `T` (a temperature) and `t_1` are signals, not time
    let t = read_signal_csv(
        "T [°C],t_1\n1,2\n3,4\n5,6\n".as_bytes(),
        &CsvOptions {
            fs_hz: Some(10.0),
            min_revolutions: 0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!((t.x, t.y), (vec![1.0, 3.0, 5.0], Some(vec![2.0, 4.0, 6.0])));
    assert!(t.time_s.is_none());
}

/// Short gaps (empty or NaN cells of the signal columns) are filled by linear
/// interpolation when `max_gap` allows: exact for a linear signal (x = 2 + 3t
/// to round-off), within (ωh)²/8 of the amplitude for a sine over a 3-sample
/// gap (h = 4 samples between the neighbours); the same from columns
/// (Parquet/`.npy`) as from CSV. A longer gap, a gap at either end, and any
/// gap with the default `max_gap = 0` are errors naming the first missing
/// sample's line.
#[test]
fn short_gaps_are_filled_and_long_ones_refused() {
    use rotordyn_signals::columnar::{read_signal_columns, ColumnValues};
    let fs = 1000.0;
    let n = 400;
    let missing = |i: usize| matches!(i, 50 | 120..=122 | 300..=301);
    let mut text = String::from("time,x,y\n");
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for i in 0..n {
        let t = i as f64 / fs;
        let (x, y) = (2.0 + 3.0 * t, (TAU * 10.0 * t).sin());
        let cell = |v: f64, empty: bool| match (missing(i), empty) {
            (true, true) => String::new(),
            (true, false) => "NaN".into(),
            _ => format!("{v}"),
        };
        text.push_str(&format!("{t},{},{}\n", cell(x, true), cell(y, false)));
        xs.push(if missing(i) { f64::NAN } else { x });
        ys.push(if missing(i) { f64::NAN } else { y });
    }
    let o = CsvOptions {
        max_gap: 3,
        ..opts()
    };
    let t = read_signal_csv(text.as_bytes(), &o).unwrap();
    assert_eq!(t.filled, (12, 6), "6 samples in 3 gaps, in x and in y");
    let h = 4.0 / fs;
    let sine_bound = (TAU * 10.0 * h).powi(2) / 8.0;
    for i in (0..n).filter(|&i| missing(i)) {
        let tt = i as f64 / fs;
        assert!((t.x[i] - (2.0 + 3.0 * tt)).abs() < 1e-12, "x[{i}]");
        let y = t.y.as_ref().unwrap()[i];
        assert!((y - (TAU * 10.0 * tt).sin()).abs() <= sine_bound, "y[{i}]");
    }
    let time: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let cols = vec![
        ("time".to_string(), ColumnValues::F64(time.clone())),
        ("x".to_string(), ColumnValues::F64(xs.clone())),
        ("y".to_string(), ColumnValues::F64(ys.clone())),
    ];
    let c = read_signal_columns("Parquet", cols, &o).unwrap();
    assert_eq!((c.x, c.y, c.filled), (t.x, t.y, t.filled));
    // refused: the default, a 3-sample gap with max_gap 2, a gap at an end
    match read_signal_csv(text.as_bytes(), &opts()) {
        Err(SignalError::CsvNotNumeric { line, .. }) => assert_eq!(line, 52),
        other => panic!("{other:?}"),
    }
    let two = CsvOptions {
        max_gap: 2,
        ..opts()
    };
    match read_signal_csv(text.as_bytes(), &two) {
        Err(SignalError::CsvGap { line, column, .. }) => assert_eq!((line, column), (122, 2)),
        other => panic!("{other:?}"),
    }
    let mut ends = String::from("time,x,y\n0,,0\n");
    for i in 1..n {
        ends.push_str(&format!("{},{i},0\n", i as f64 / fs));
    }
    match read_signal_csv(ends.as_bytes(), &o) {
        Err(SignalError::CsvGap {
            line: 2, detail, ..
        }) => {
            assert!(detail.contains("start"), "{detail}")
        }
        other => panic!("{other:?}"),
    }
}
