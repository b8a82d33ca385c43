//! The case API's set-up against the model it reads (no runs: the runs are
//! compared with `rotordyn run` in the CLI's `study_equivalence` test).
//! Sources: the paper preset's text (node 6 is the middle bearing's
//! pedestal, the bearing sits on shaft node 3; the `[output] probes`), and
//! the error messages' contract (file, field, allowed range).

use rotordyn_study::{Case, Error, ErrorKind, LoadedModel, RunOverrides};

#[test]
fn the_default_observation_is_the_first_y_probe() {
    let case = Case::preset("paper").expect("paper");
    let text = case.loaded().text.clone();
    assert!(text.contains("probes = [\"node4.x\", \"node4.y\", \"node3.x\", \"node6.y\"]"));
    assert_eq!(case.observation().dof, "node4.y");
    assert_eq!(case.observation().orbit_x, "node4.x");
    assert_eq!(case.speed_rpm(), case.model().operating.speed_rpm);
}

#[test]
fn a_pedestal_is_observed_with_the_x_of_its_bearing_node() {
    let case = Case::preset("paper")
        .expect("paper")
        .observe("node6")
        .expect("node 6");
    assert_eq!(case.observation().dof, "node6.y");
    assert_eq!(case.observation().orbit_x, "node3.x");
}

#[test]
fn bad_input_names_what_and_where() {
    let e = Case::from_file("/nonexistent/rotor.toml").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Input);
    assert!(
        e.to_string()
            .starts_with("/nonexistent/rotor.toml: cannot read model file"),
        "{e}"
    );
    let e = Case::preset("paper")
        .expect("paper")
        .observe("node9")
        .unwrap_err();
    assert!(e.to_string().contains("node 9"), "{e}");
    let e = Case::preset("paper")
        .expect("paper")
        .with_overrides(RunOverrides {
            revs: Some(10),
            discard: Some(10),
            ..RunOverrides::default()
        })
        .unwrap_err();
    assert_eq!(e.to_string(), "--discard 10: must be < revs = 10");
}

#[test]
fn a_bad_override_is_a_model_error_in_the_models_text() {
    let paper = LoadedModel::preset("paper").expect("paper");
    let e = paper
        .with_values(&[("faults.rub[0].k_r", -1.0)])
        .unwrap_err();
    let Error::Model { text, .. } = &e else {
        panic!("{e:?}");
    };
    assert_eq!(text, &paper.text);
    assert!(e.to_string().contains("k_r"), "{e}");
    // a valid override is the same model as the edited text
    // the value's line (a comment above it quotes the value too)
    assert!(paper.text.contains("\nk_r = 5e6\n"));
    let edited = paper.text.replacen("\nk_r = 5e6\n", "\nk_r = 8e7\n", 1);
    let a = paper
        .with_values(&[("faults.rub[0].k_r", 8e7)])
        .expect("valid");
    let b = LoadedModel::from_toml(&edited, "edited").expect("valid");
    assert_eq!(a.model.model_hash().ok(), b.model.model_hash().ok());
}
