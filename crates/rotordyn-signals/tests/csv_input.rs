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
    assert!(matches!(
        read_signal_csv("x,y\n1,2\n3,4\n".as_bytes(), &CsvOptions::default()),
        Err(SignalError::InvalidArgument { name: "fs_hz", .. })
    ));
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
