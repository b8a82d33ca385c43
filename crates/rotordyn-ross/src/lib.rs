//! ROSS 2.x rotors (the TOML files `Rotor.save(path)` writes) as rotordyn
//! model files.
//!
//! ROSS (Rotordynamic Open-Source Software, Python) and rotordyn share the
//! element formulation (Friswell et al. 2010, Ch. 5: Timoshenko beam with
//! Cowper's shear coefficient, rotary inertia, gyroscopic terms), the DOF
//! order `[x, y, α, β]` per node with α = −dy/dz, β = +dx/dz, the spin from
//! x to y, and the bearing law f = −K q − C q̇ with K = [[kxx, kxy], [kyx,
//! kyy]]. So a ROSS rotor that uses only what rotordyn's model has converts
//! with every number copied, and the two programs' linear analyses agree to
//! rounding; everything else is refused with an error naming the element
//! and field ([`RossError`]), or converted with a [`Warning`] that says what
//! was approximated. The rules are in [`import`]; the file format in
//! [`read`]; the way back (for the subset that maps exactly) in [`export`].
//!
//! Units: both are SI. ROSS's bearing `frequency` is in rad/s; rotordyn's
//! `speeds_rpm` in rpm (60·ω/2π). ROSS numbers stations from 0, rotordyn
//! nodes from 1 (node = n + 1).
//!
//! # Usage
//!
//! ```
//! let ross = r#"
//! ross_version = "2.3.0"
//! ["ShaftElement_s0"]
//! L = 0.5
//! idl = 0.0
//! odl = 0.05
//! n = 0
//! shear_effects = true
//! rotary_inertia = true
//! gyroscopic = true
//! ["ShaftElement_s0".material]
//! name = "Steel"
//! rho = 7810.0
//! E = 211e9
//! G_s = 81.2e9
//! ["BearingElement_b0"]
//! n = 0
//! kxx = [1e6]
//! kyy = [1e6]
//! ["BearingElement_b1"]
//! n = 1
//! kxx = [1e6]
//! kyy = [1e6]
//! "#;
//! let imported = rotordyn_ross::import_str(ross, "rotor.toml", &Default::default()).unwrap();
//! assert_eq!(imported.model.shaft.sections.len(), 1);
//! assert_eq!(imported.model.bearings[1].node, Some(2));
//! assert!(imported.warnings.is_empty());
//! ```

pub mod error;
pub mod export;
pub mod import;
pub mod read;

pub use error::RossError;
pub use export::{export_model, Exported};
pub use import::{import_rotor, ImportOptions, Imported, Warning};
pub use read::{read_str, RossRotor};

/// Parses and converts the text of a saved ROSS rotor (`path` names it in
/// messages).
pub fn import_str(text: &str, path: &str, options: &ImportOptions) -> Result<Imported, RossError> {
    import_rotor(&read_str(text, path)?, path, options)
}

/// Reads and converts a saved ROSS rotor file.
pub fn import_file(
    path: impl AsRef<std::path::Path>,
    options: &ImportOptions,
) -> Result<Imported, RossError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| RossError::Io {
        path: name.clone(),
        message: e.to_string(),
    })?;
    import_str(&text, &name, options)
}

/// The model file text of a conversion: a comment header naming the source
/// and listing the warnings, then the model's canonical TOML (which
/// [`rotordyn_model::Model::from_toml_str`] reads back to an equal model).
pub fn model_file_text(imported: &Imported, source: &str) -> Result<String, RossError> {
    let body = imported
        .model
        .to_toml_string()
        .map_err(|source_err| RossError::Model {
            path: source.to_string(),
            source: Box::new(source_err),
        })?;
    let mut text = format!(
        "# Converted from the ROSS rotor {source} by `rotordyn import-ross`.\n\
         # ROSS station n is node n + 1; ROSS's axial and torsional DOFs are not converted.\n\
         # No unbalance: add [[unbalance]] or disk `unbalance` entries.\n"
    );
    if imported.warnings.is_empty() {
        text.push_str("# Converted exactly (no approximation).\n");
    } else {
        text.push_str("# Approximations:\n");
        for w in &imported.warnings {
            text.push_str(&format!("#   {w}\n"));
        }
    }
    text.push('\n');
    text.push_str(&body);
    Ok(text)
}
