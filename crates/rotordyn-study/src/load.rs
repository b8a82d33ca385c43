//! Models in: a model file, a preset or a TOML text, validated
//! ([`rotordyn_model::Model::from_toml_str`]), and their assembly into the
//! finite-element system with the checks an assembled system gets before
//! a run (finite matrices, supports).

use crate::error::{Error, Result};
use rotordyn_fe::RotorSystem;
use rotordyn_model::{presets, Model};
use std::path::Path;

/// A validated model with where it came from.
#[derive(Clone, Debug)]
pub struct LoadedModel {
    /// The validated model.
    pub model: Model,
    /// Display name: the file path or `preset:NAME`.
    pub name: String,
    /// The model's TOML text as given (file contents or preset text).
    pub text: String,
}

/// Largest model file read (bytes): a model of the largest accepted mesh
/// (1000 elements, a table line each) is below 1 MiB, so 16 MiB leaves room
/// for comments and tabulated bearings while `rotordyn run /dev/zero`
/// stops at once instead of reading until memory runs out.
pub const MAX_MODEL_FILE_BYTES: u64 = 16 << 20;

/// Reads a model file of at most [`MAX_MODEL_FILE_BYTES`].
fn read_model_file(arg: &str) -> Result<String> {
    use std::io::Read;
    let file = std::fs::File::open(arg)
        .map_err(|e| Error::input(format!("{arg}: cannot read model file: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_MODEL_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::input(format!("{arg}: cannot read model file: {e}")))?;
    if bytes.len() as u64 > MAX_MODEL_FILE_BYTES {
        return Err(Error::input(format!(
            "{arg}: model file larger than {} MiB: not a model file (a model of 1000 elements is below 1 MiB)",
            MAX_MODEL_FILE_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::input(format!(
            "{arg}: cannot read model file: not UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

impl LoadedModel {
    /// A model from TOML `text`; `name` is its display name in messages.
    pub fn from_toml(text: &str, name: &str) -> Result<LoadedModel> {
        let model = Model::from_toml_str(text, name).map_err(|error| Error::Model {
            error,
            text: text.to_string(),
        })?;
        Ok(LoadedModel {
            model,
            name: name.to_string(),
            text: text.to_string(),
        })
    }

    /// A model file (at most [`MAX_MODEL_FILE_BYTES`], UTF-8).
    pub fn from_file(path: &str) -> Result<LoadedModel> {
        if Path::new(path).is_dir() {
            return Err(Error::input(format!(
                "{path}: cannot read model file: it is a folder (presets: {})",
                presets::names().join(", ")
            )));
        }
        let text = read_model_file(path)?;
        let mut loaded = LoadedModel::from_toml(&text, path)?;
        if let Some(dir) = Path::new(path).parent() {
            loaded.model.set_base_dir(dir);
        }
        Ok(loaded)
    }

    /// A preset by name (`rotordyn preset --list`); named `preset:NAME`.
    pub fn preset(name: &str) -> Result<LoadedModel> {
        match presets::toml(name) {
            Some(text) => LoadedModel::from_toml(text, &format!("preset:{name}")),
            None => Err(Error::input(format!(
                "{name}: no such preset (presets: {})",
                presets::names().join(", ")
            ))),
        }
    }

    /// `arg` as the command line reads it: a model file, or a preset:
    /// `preset:NAME`, or a bare `NAME` when no file of that name exists (a
    /// folder of that name does not hide the preset).
    pub fn load(arg: &str) -> Result<LoadedModel> {
        let path = Path::new(arg);
        let preset_name = arg.strip_prefix("preset:");
        if preset_name.is_none()
            && path.exists()
            && !(path.is_dir() && presets::toml(arg).is_some())
        {
            return LoadedModel::from_file(arg);
        }
        let name = preset_name.unwrap_or(arg);
        match presets::toml(name) {
            Some(_) => LoadedModel::preset(name),
            None => Err(Error::input(format!(
                "{arg}: no such model file, and not a preset (presets: {})",
                presets::names().join(", ")
            ))),
        }
    }

    /// The model with numeric values set by dotted path
    /// (`faults.rub[0].k_r`, the sweep's `--param` paths; see
    /// [`rotordyn_model::apply_overrides`]), validated again.
    pub fn with_values<S: AsRef<str>>(&self, values: &[(S, f64)]) -> Result<LoadedModel> {
        let mut model =
            rotordyn_model::apply_overrides(&self.text, &self.name, values).map_err(|error| {
                Error::Model {
                    error,
                    text: self.text.clone(),
                }
            })?;
        // relative paths keep the folder of the model file
        if let Some(dir) = self
            .model
            .integrator
            .start_file
            .as_ref()
            .and_then(|f| f.base_dir.as_deref())
        {
            model.set_base_dir(dir);
        }
        // the text stays the original: the overrides' errors point into it
        Ok(LoadedModel {
            model,
            name: self.name.clone(),
            text: self.text.clone(),
        })
    }
}

/// Assembles the FE system of a model and refuses one with a non-finite
/// matrix entry ([`check_finite_matrices`]). A model without bearings
/// assembles ([`free_free_warning`] says why it is rarely meant).
pub fn assemble(model: &Model, name: &str) -> Result<RotorSystem> {
    let sys = rotordyn_fe::assemble(model).map_err(|error| Error::Assembly {
        source_name: name.to_string(),
        error,
    })?;
    check_finite_matrices(&sys, name)?;
    Ok(sys)
}

/// Refuses a system whose assembled M, K, C or G has a non-finite entry
/// (a combination of in-range inputs that still overflows), naming the
/// matrix and the DOFs of the entry.
pub fn check_finite_matrices(sys: &RotorSystem, name: &str) -> Result<()> {
    for (label, m) in [("M", &sys.m), ("K", &sys.k), ("C", &sys.c), ("G", &sys.g)] {
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                let v = m[(i, j)];
                if !v.is_finite() {
                    return Err(Error::input(format!(
                        "{name}: the assembled matrix {label} has the entry {v} at ({}, {}): the model's values overflow in combination; bring them closer to a real rotor's",
                        sys.dofs.name(i),
                        sys.dofs.name(j)
                    )));
                }
            }
        }
    }
    Ok(())
}

/// The warning for a model without supports: a rotor without bearings is
/// free-free (rigid-body modes at 0 Hz, no static solution), which is
/// rarely meant: most often the file was cut short.
pub fn free_free_warning(model: &Model, name: &str) -> Option<String> {
    model.bearings.is_empty().then(|| {
        format!(
            "warning [free-free]: {name}: the model has no [[bearings]]: the rotor is free-free (rigid-body modes at 0 Hz, no static deflection); is the file complete?"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_finite_matrix_entry_is_refused_naming_its_dofs() {
        let lm = LoadedModel::load("paper").unwrap();
        let mut sys = rotordyn_fe::assemble(&lm.model).unwrap();
        assert!(check_finite_matrices(&sys, &lm.name).is_ok());
        sys.c[(3, 0)] = f64::INFINITY;
        let e = check_finite_matrices(&sys, &lm.name).unwrap_err();
        assert_eq!(e.kind(), crate::ErrorKind::Input);
        let (a, b) = (sys.dofs.name(3), sys.dofs.name(0));
        let m = e.to_string();
        assert!(
            m.contains("matrix C") && m.contains(&format!("({a}, {b})")),
            "{m}"
        );
    }
}
