//! Built-in models, each an editable, commented TOML text.
//!
//! - `paper`: the seed paper's rotor with pedestal looseness and rub
//!   (MODEL.md §1–§5; every unstated choice is named in the text);
//! - `paper-ross`: the same rotor as built in ROSS for the shared reference
//!   data (no pedestal, middle bearing to ground, no faults);
//!
//! There is no `jeffcott` preset (VALIDATION L1): a beam model approximates
//! the Jeffcott oscillator only with a quasi-rigid, quasi-massless shaft,
//! whose stiff, light end rotations push the stiffness-to-mass spread of the
//! eigenproblem past what a dense eigensolver resolves (the L1 tolerance of
//! 1e-9 would need a spread of ~1e18). L1 belongs in the analyses' own tests.

use crate::schema::Model;

const PRESETS: [(&str, &str); 2] = [
    ("paper", include_str!("presets/paper.toml")),
    ("paper-ross", include_str!("presets/paper-ross.toml")),
];

/// Names of the built-in presets.
pub fn names() -> Vec<&'static str> {
    PRESETS.iter().map(|p| p.0).collect()
}

/// The preset as commented TOML text (what `rotordyn preset <name>` prints).
pub fn toml(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|p| p.0 == name).map(|p| p.1)
}

/// The preset as a validated model (`None` for an unknown name; the
/// built-in texts are tested to parse).
pub fn get(name: &str) -> Option<Model> {
    let text = toml(name)?;
    Model::from_toml_str(text, &format!("preset {name}")).ok()
}
