//! The library's case (`rotordyn_study::Case`) is a second path to the
//! answer `rotordyn run` gives: for the same model file and flags its
//! summary is byte for byte the `summary.json` the binary writes (verdict,
//! certificate, solver counts, model validity), and its probes are the
//! columns of `probes.parquet`, bit for bit. The model's `start` is
//! honoured: from the linear steady state a fault-free run follows the
//! harmonic response from its first sample.

use rotordyn_study::{Case, Certify, RunOverrides, VerdictChecks};

mod common;

/// The paper preset as the binary prints it, with `edit` applied.
fn paper_text(edit: Option<(&str, &str)>) -> String {
    let o = common::rotordyn(&["preset", "paper"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).expect("utf-8");
    match edit {
        Some((old, new)) => {
            assert!(text.contains(old), "preset lacks `{old}`");
            text.replacen(old, new, 1)
        }
        None => text,
    }
}

/// Both paths on one model file: `rotordyn run FILE --speed 4300 --revs 40
/// --discard 20 --steps-per-rev 512 --certify dt` and
/// `Case::from_file(FILE)?.speed(4300).with_overrides(..)?.run(..)`. The
/// start is the linear steady state (the model's `start`), the observation
/// the model's first `.y` probe (node 4).
#[test]
fn the_library_case_writes_what_rotordyn_run_writes() {
    let dir = common::scratch("study", "equivalence");
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let model = dir.join("steady.toml");
    let text = paper_text(Some(("start = \"rest\"", "start = \"linear-steady\"")));
    std::fs::write(&model, text).expect("model file");
    let model_arg = model.to_str().expect("utf-8 path");
    let out = dir.join("out");
    let o = common::rotordyn(&[
        "run",
        model_arg,
        "--speed",
        "4300",
        "--revs",
        "40",
        "--discard",
        "20",
        "--steps-per-rev",
        "512",
        "--certify",
        "dt",
        "--no-figure",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");

    let checks = VerdictChecks {
        certify: Certify::Dt,
        ..VerdictChecks::default()
    };
    let run = Case::from_file(&model)
        .expect("model file")
        .speed(4300.0)
        .with_overrides(RunOverrides {
            revs: Some(40),
            discard: Some(20),
            steps_per_rev: Some(512),
            ..RunOverrides::default()
        })
        .expect("overrides")
        .observe("node4")
        .expect("node 4")
        .run(&checks)
        .expect("the case runs");
    assert_eq!(run.summary_json().expect("JSON"), written);

    // the verdict the library gives is the one in the binary's summary
    let summary: serde_json::Value = serde_json::from_str(&written).expect("JSON");
    let verdict = run.verdict().expect("a verdict within model validity");
    assert_eq!(
        summary["classification"]["verdict"],
        serde_json::to_value(verdict).expect("verdict as JSON")
    );
    assert!(
        run.certificate().is_some(),
        "--certify dt gives a certificate"
    );

    // the probes, bit for bit
    let table = rotordyn_io::Table::read_parquet(&out.join("probes.parquet")).expect("probes");
    let names = run.probe_names();
    assert_eq!(names.len() + 1, table.columns.len(), "time + probes");
    for name in names {
        let col = table
            .columns
            .iter()
            .find(|c| c.name.split(" [").next() == Some(name))
            .unwrap_or_else(|| panic!("no column {name}"));
        let rotordyn_io::ColumnData::F64(values) = &col.data else {
            panic!("{name} is not f64");
        };
        let ours = run.probe(name).expect("probe by name");
        assert!(
            values.len() == ours.len()
                && values
                    .iter()
                    .zip(ours)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{name} differs"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The model's `start = "linear-steady"` is honoured. Without faults
/// (rubs left out, the looseness support on kf3: the linear system the
/// harmonic response solves) a run started on the steady state stays on
/// it: node4.y(t) = Re(q̂ e^{iΩt}) from t = 0, q̂ from
/// `rotordyn_linear::harmonic_response` (a complex solve, not the
/// integrator). Newmark's average-acceleration rule shifts a 1X steady
/// state by ≈ (ΩΔt)²/12 = (2π/1024)²/12 ≈ 3e-6 of its amplitude and the
/// start excites free motion of that size; tolerance 1e-4 of the
/// amplitude. From rest the same run misses the steady state by far more
/// than that over its first revolution (the start is not ignored).
#[test]
fn the_models_start_is_honoured() {
    let kept_first_rev = |start: &str| -> (f64, f64) {
        let text = paper_text(Some(("start = \"rest\"", start)));
        let case = Case::from_toml(&text, "steady")
            .expect("model")
            .without_faults()
            .expect("no faults")
            .with_overrides(RunOverrides {
                revs: Some(2),
                discard: Some(0),
                ..RunOverrides::default()
            })
            .expect("overrides");
        let omega = rotordyn_study::rpm_to_rad_s(case.speed_rpm());
        let lin = rotordyn_fe::linearization_of(case.model());
        let q = rotordyn_linear::harmonic_response(case.system(), omega, lin).expect("harmonic");
        let i = case
            .system()
            .dofs
            .index_by_name("node4.y")
            .expect("node4.y");
        let run = case.run(&VerdictChecks::default()).expect("the case runs");
        let y = run.probe("node4.y").expect("probe");
        let t = run.time();
        let steps = case.settings().steps_per_period;
        let amp = q[i].norm();
        let worst = t
            .iter()
            .zip(y)
            .take(steps)
            .map(|(&t, &y)| (y - (q[i] * num_complex_exp(omega * t)).re).abs())
            .fold(0.0f64, f64::max);
        (worst, amp)
    };
    let (err, amp) = kept_first_rev("start = \"linear-steady\"");
    assert!(amp > 1e-7, "a steady amplitude to compare with: {amp}");
    assert!(
        err < 1e-4 * amp,
        "steady start: {err:e} vs amplitude {amp:e}"
    );
    let (err_rest, _) = kept_first_rev("start = \"rest\"");
    assert!(err_rest > 1e-2 * amp, "rest start: {err_rest:e}");
}

/// e^{iφ}.
fn num_complex_exp(phi: f64) -> faer::c64 {
    faer::c64::new(phi.cos(), phi.sin())
}
