//! Fuzz target `signal_csv`: arbitrary bytes → `read_signal_csv` with a few
//! option sets (defaults with f_s given, time column auto-detected, named
//! x/y/time/tachometer columns, `;` delimiter with a running speed).
//!
//! Properties: never panics; a successful read returns finite samples,
//! a positive finite f_s and equal x/y/time lengths.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotordyn_signals::csv_signal::{read_signal_csv, CsvOptions};

fn option_sets() -> Vec<CsvOptions> {
    vec![
        CsvOptions {
            fs_hz: Some(1024.0),
            min_revolutions: 0,
            ..Default::default()
        },
        CsvOptions::default(),
        CsvOptions {
            x_column: Some("x".into()),
            y_column: Some("y".into()),
            time_column: Some("t".into()),
            tach_column: Some("tach".into()),
            ..Default::default()
        },
        CsvOptions {
            fs_hz: Some(100.0),
            rev_hz: Some(25.0),
            delimiter: b';',
            min_revolutions: 1,
            ..Default::default()
        },
        CsvOptions {
            fs_hz: Some(1000.0),
            tach_column: Some("k".into()),
            tach_threshold: Some(0.5),
            min_revolutions: 2,
            max_gap: 3,
            ..Default::default()
        },
    ]
}

fuzz_target!(|data: &[u8]| {
    for opts in option_sets() {
        if let Ok(t) = read_signal_csv(data, &opts) {
            assert!(t.fs_hz.is_finite() && t.fs_hz > 0.0, "fs = {}", t.fs_hz);
            assert!(t.x.iter().all(|v| v.is_finite()));
            if let Some(y) = &t.y {
                assert_eq!(y.len(), t.x.len());
                assert!(y.iter().all(|v| v.is_finite()));
            }
            if let Some(tv) = &t.time_s {
                assert_eq!(tv.len(), t.x.len());
            }
        }
    }
});
