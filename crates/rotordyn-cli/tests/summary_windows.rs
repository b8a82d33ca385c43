//! `summary.json`'s `windows` (issue 19): the kept window's element extrema
//! and state times against the run's own recorded element series in
//! `probes.csv` (every kept grid step, decimation 1), and the whole run's
//! against the solver summary fields they label.

mod common;

fn column(rows: &[Vec<f64>], header: &[String], name: &str) -> Vec<f64> {
    let j = header
        .iter()
        .position(|h| h.starts_with(&format!("{name} [")))
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[j]).collect()
}

#[test]
fn kept_window_extrema_and_state_times_match_the_recorded_series() {
    let out = common::scratch("windows", "paper");
    let o = common::rotordyn(&[
        "run",
        "paper",
        "--out",
        out.to_str().unwrap(),
        "--revs",
        "24",
        "--discard",
        "12",
        "--steps-per-rev",
        "512",
        "--no-figure",
        "--csv",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let mut rd = csv::Reader::from_path(out.join("probes.csv")).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<f64>> = rd
        .records()
        .map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    let t = column(&rows, &header, "t");
    let w = &summary["windows"];
    let kept = &w["kept_window"];
    // the kept window starts at the first record: 12 revolutions at 4500 rpm
    let period = 60.0 / 4500.0;
    assert!((kept["from_s"].as_f64().unwrap() - 12.0 * period).abs() < 1e-12);
    assert!((kept["to_s"].as_f64().unwrap() - 24.0 * period).abs() < 1e-12);
    assert_eq!(kept["from_s"].as_f64().unwrap(), t[0]);
    let mut compared = 0;
    for e in kept["output_extrema"].as_array().unwrap() {
        let name = format!(
            "{}.{}",
            e["element"].as_str().unwrap(),
            e["output"].as_str().unwrap()
        );
        let series = column(&rows, &header, &name);
        let max = series.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = series.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(e["max"].as_f64().unwrap(), max, "{name} max");
        assert_eq!(e["min"].as_f64().unwrap(), min, "{name} min");
        compared += 1;
    }
    assert_eq!(compared, 6, "the looseness support force and 5 rub outputs");
    // the whole run is the solver summary's, and contains the kept window
    let whole = &w["whole_run"];
    assert_eq!(whole["output_extrema"], summary["solver"]["output_extrema"]);
    assert_eq!(whole["state_time"], summary["solver"]["state_time"]);
    for (a, b) in whole["output_extrema"]
        .as_array()
        .unwrap()
        .iter()
        .zip(kept["output_extrema"].as_array().unwrap())
    {
        assert!(a["max"].as_f64().unwrap() >= b["max"].as_f64().unwrap());
        assert!(a["min"].as_f64().unwrap() <= b["min"].as_f64().unwrap());
    }
    // the start-up transient rubs harder than the kept motion
    let rub_max = |win: &serde_json::Value| {
        win["output_extrema"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["output"] == "normal_force")
            .unwrap()["max"]
            .as_f64()
            .unwrap()
    };
    assert!(rub_max(whole) > 10.0 * rub_max(kept).max(1e-3));
    // kept state times: each record's state held for one record interval
    let dt = period / 512.0;
    for st in kept["state_time"].as_array().unwrap() {
        let codes = column(
            &rows,
            &header,
            &format!("{}.state", st["element"].as_str().unwrap()),
        );
        let times = st["time_s"].as_array().unwrap();
        let total: f64 = times.iter().map(|p| p[1].as_f64().unwrap()).sum();
        assert!((total - 12.0 * period).abs() < 1e-9, "{total}");
        for (code, pair) in times.iter().enumerate() {
            let n = codes.iter().filter(|&&c| c as usize == code).count();
            let want = n as f64 * dt;
            assert!(
                (pair[1].as_f64().unwrap() - want).abs() < 1e-9,
                "{pair} vs {want}"
            );
        }
    }
}
