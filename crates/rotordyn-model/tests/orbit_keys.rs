//! The keys of issue 16 item 5 and issue 23 (`start = "state"` with
//! `start_values` or `start_file`, `rest_capture`, `[[harmonic_forces]]`)
//! round-trip through the canonical TOML, and leave it (so the hash)
//! unchanged when absent: the reference is the text without them.

use rotordyn_model::{presets, Model};

const EXTRA: &str = r#"
[[harmonic_forces]]
node = 2
direction = "y"
amplitude = 12.5
phase_deg = -90.0

[integrator.start_values]
"node2.x" = [1e-6, 0.0]
"node4.ry" = [0.0, 2.5e-3]
"#;

#[test]
fn the_new_keys_round_trip_and_their_absence_changes_nothing() {
    let base = presets::toml("paper").unwrap();
    let text = base.replacen(
        "\nstart = \"rest\"\n",
        "\nstart = \"state\"\nrest_capture = 0.5\n",
        1,
    ) + EXTRA;
    let m = Model::from_toml_str(&text, "keys.toml").unwrap();
    assert_eq!(m.integrator.rest_capture, Some(0.5));
    assert_eq!(m.harmonic_forces.len(), 1);
    let canon = m.to_toml_string().unwrap();
    let back = Model::from_toml_str(&canon, "canon.toml").unwrap();
    assert_eq!(back, m);
    assert_eq!(back.model_hash().unwrap(), m.model_hash().unwrap());
    // without the keys: the canonical text has none of them
    let plain = Model::from_toml_str(base, "paper.toml").unwrap();
    let canon = plain.to_toml_string().unwrap();
    for key in [
        "harmonic_forces",
        "start_values",
        "start_file",
        "rest_capture",
    ] {
        assert!(!canon.contains(key), "{key}");
    }
    // the system hash ignores [integrator] (and the speed), not the forces
    assert_ne!(m.system_hash().unwrap(), plain.system_hash().unwrap());
    let mut same = m.clone();
    same.harmonic_forces.clear();
    assert_eq!(same.system_hash().unwrap(), plain.system_hash().unwrap());
    assert_ne!(same.model_hash().unwrap(), plain.model_hash().unwrap());
}
