//! `[integrator] rest_capture` (issue 23): the model-file key is the
//! library's `TransientSettings::rest_capture`. References: a run with the
//! library setting made by hand (the same bytes), the default run (which
//! rests on the secant looseness jump, so the key is seen to act), and the
//! model's canonical text and hash without the key.

use rotordyn_study::{Case, CaseConfig, LoadedModel, RunOverrides, VerdictChecks};

/// The paper rotor with the paper-literal secant looseness (a force jump
/// at y = δ the pedestal can rest on), `extra` added to `[integrator]`.
fn secant_paper(extra: &str) -> String {
    let text = LoadedModel::preset("paper").unwrap().text;
    assert!(text.contains("\nform = \"continuous\"\n") && text.contains("\nstart = \"rest\"\n"));
    text.replacen("\nform = \"continuous\"\n", "\nform = \"secant\"\n", 1)
        .replacen(
            "\nstart = \"rest\"\n",
            &format!("\nstart = \"rest\"\n{extra}"),
            1,
        )
}

fn case(text: &str) -> Case {
    let lm = LoadedModel::from_toml(text, "secant.toml").unwrap();
    let config = CaseConfig {
        overrides: RunOverrides {
            revs: Some(30),
            discard: Some(10),
            steps_per_rev: Some(256),
            propagator: Some(rotordyn_transient::Propagator::Physical),
            ..RunOverrides::default()
        },
        ..CaseConfig::default()
    };
    Case::configure(lm, &config).unwrap()
}

#[test]
fn rest_capture_in_the_file_is_the_library_setting() {
    let file0 = case(&secant_paper("rest_capture = 0\n"));
    assert_eq!(file0.settings().rest_capture, 0.0);
    // the library's setting 0 on the model without the key
    let base = case(&secant_paper(""));
    let mut lib0 = base.settings().clone();
    lib0.rest_capture = 0.0;
    assert_eq!(file0.settings(), &lib0);
    let checks = VerdictChecks::default();
    let a = file0.run(&checks).unwrap();
    let sys = base.system();
    let omega = base.speed_rpm() * std::f64::consts::PI / 30.0;
    let mut s = lib0.clone();
    s.probes = a.settings.probes.clone();
    let b = rotordyn_transient::simulate(sys, omega, &s, &rotordyn_transient::Start::Rest).unwrap();
    for (pa, pb) in a.outcome.response.probes.iter().zip(&b.probes) {
        assert_eq!(pa.name, pb.name);
        assert_eq!(pa.values, pb.values, "{}", pa.name);
    }
    let rests = |r: &rotordyn_transient::TimeResponse| -> u64 {
        r.summary.surfaces.iter().map(|s| s.rests).sum()
    };
    assert_eq!(rests(&a.outcome.response), 0);
    // the default (key absent) rests: the key changed the run
    let d = base.run(&checks).unwrap();
    eprintln!(
        "rests: default {}, rest_capture = 0: 0",
        rests(&d.outcome.response)
    );
    assert!(rests(&d.outcome.response) > 0);
}

#[test]
fn rest_capture_absent_or_at_its_default_keeps_the_hash() {
    let without = LoadedModel::from_toml(&secant_paper(""), "a.toml").unwrap();
    assert!(!without
        .model
        .to_toml_string()
        .unwrap()
        .contains("rest_capture"));
    let set = LoadedModel::from_toml(&secant_paper("rest_capture = 0\n"), "b.toml").unwrap();
    assert_ne!(
        without.model.model_hash().unwrap(),
        set.model.model_hash().unwrap()
    );
    // the paper preset's hash is the one its text always had: it has no key
    let paper = LoadedModel::preset("paper").unwrap();
    let reparsed =
        LoadedModel::from_toml(&paper.model.to_toml_string().unwrap(), "canon.toml").unwrap();
    assert_eq!(
        paper.model.model_hash().unwrap(),
        reparsed.model.model_hash().unwrap()
    );
}

#[test]
fn rest_capture_out_of_range_names_line_field_and_range() {
    for bad in ["-1", "2e6", "nan"] {
        let e = LoadedModel::from_toml(&secant_paper(&format!("rest_capture = {bad}\n")), "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("r.toml:"), "{e}");
        assert!(
            e.contains("integrator.rest_capture") && e.contains("0 <= rest_capture <= 1e6"),
            "{e}"
        );
    }
}
