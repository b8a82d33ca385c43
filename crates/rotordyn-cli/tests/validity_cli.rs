//! Model validity in `run` and `sweep` (issue 15 item 4): a deep-penetration
//! run gets no motion verdict and says how far outside it is.

mod common;

use serde_json::Value;

fn summary(dir: &std::path::Path) -> Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("json")
}

/// The paper preset at 6000 rpm falls into full annular rub (disk-2 orbit
/// ≈ 9 mm against c = 210 µm): outside validity, no classification; the
/// stated value is the kept window's largest orbit radius minus the
/// clearance, checked against the probes of disk 2 (independent record of
/// the same motion). At 4500 rpm the same command is within validity.
#[test]
fn deep_penetration_run_has_no_verdict() {
    let base = common::scratch("validity", "run");
    let run = |speed: &str, out: &str| {
        let o = common::rotordyn(&[
            "run",
            "paper",
            "--speed",
            speed,
            "--revs",
            "60",
            "--discard",
            "30",
            "--steps-per-rev",
            "512",
            "--figure",
            "node4",
            "--csv",
            "--out",
            base.join(out).to_str().expect("utf-8"),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).expect("utf-8")
    };
    let text = run("6000", "deep");
    assert!(
        text.contains("no verdict — outside model validity (rub@node4"),
        "{text}"
    );
    let s = summary(&base.join("deep"));
    assert_eq!(s["model_validity"]["state"], "outside");
    assert!(s["classification"].is_null());
    let b = &s["model_validity"]["breaches"][0];
    let value = b["value"].as_f64().expect("value");
    // the orbit radius of disk 2 from the recorded probes
    let csv = std::fs::read_to_string(base.join("deep/probes.csv")).expect("csv");
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |n: &str| head.iter().position(|h| h.starts_with(n)).expect(n);
    let (ix, iy) = (col("node4.x ["), col("node4.y ["));
    let r_max = lines
        .map(|l| {
            let f: Vec<f64> = l
                .split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect();
            f[ix].hypot(f[iy])
        })
        .fold(0.0, f64::max);
    assert!(
        (value - (r_max - 210e-6)).abs() < 1e-3 * value,
        "breach {value:e}, probes {:e}",
        r_max - 210e-6
    );
    assert!(b["ratio"].as_f64().expect("ratio") > 20.0);
    let s = summary(&{
        run("4500", "shallow");
        base.join("shallow")
    });
    assert_eq!(s["model_validity"]["state"], "within");
    assert!(!s["classification"].is_null());
    let _ = std::fs::remove_dir_all(&base);
}

/// A speed sweep across the onset: the points above it carry the
/// `outside-validity` verdict and the validity column says what and how
/// far; the points below have an empty column and a motion verdict.
#[test]
fn sweep_marks_points_outside_validity() {
    let base = common::scratch("validity", "sweep");
    let out = base.join("s");
    let o = common::rotordyn(&[
        "sweep",
        "paper",
        "--param",
        "speed=4000:6000:2:lin",
        "--observe",
        "node4.y",
        "--revs",
        "40",
        "--discard",
        "20",
        "--steps-per-rev",
        "512",
        "--quiet",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("journal.jsonl")).expect("journal");
    let mut recs: Vec<Value> = text
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .map(|l| l["record"].clone())
        .collect();
    recs.sort_by_key(|r| r["index"].as_u64());
    assert_eq!(recs.len(), 2);
    assert_ne!(recs[0]["verdict"], "outside-validity");
    assert_eq!(recs[0]["validity"], "");
    assert_eq!(recs[1]["verdict"], "outside-validity");
    let v = recs[1]["validity"].as_str().expect("validity");
    assert!(
        v.starts_with("outside model validity (rub@node4: max penetration"),
        "{v}"
    );
    let _ = std::fs::remove_dir_all(&base);
}
