//! Shared pieces of the commands: loading a model (file or preset),
//! assembling it, and small output helpers.

use crate::error::{CliError, CliResult};
use rotordyn_fe::RotorSystem;
use rotordyn_model::{presets, Model};
use std::path::Path;

/// A model as loaded from the command line.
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
fn read_model_file(arg: &str) -> CliResult<String> {
    use std::io::Read;
    let file = std::fs::File::open(arg)
        .map_err(|e| CliError::input(format!("{arg}: cannot read model file: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_MODEL_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| CliError::input(format!("{arg}: cannot read model file: {e}")))?;
    if bytes.len() as u64 > MAX_MODEL_FILE_BYTES {
        return Err(CliError::input(format!(
            "{arg}: model file larger than {} MiB: not a model file (a model of 1000 elements is below 1 MiB)",
            MAX_MODEL_FILE_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        CliError::input(format!(
            "{arg}: cannot read model file: not UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Loads `arg` as a model file, or as a preset: `preset:NAME`, or a bare
/// `NAME` when no file of that name exists (a folder of that name does not
/// hide the preset).
pub fn load_model(arg: &str) -> CliResult<LoadedModel> {
    let path = Path::new(arg);
    let preset_name = arg.strip_prefix("preset:");
    if preset_name.is_none() && path.exists() && !(path.is_dir() && presets::toml(arg).is_some()) {
        if path.is_dir() {
            return Err(CliError::input(format!(
                "{arg}: cannot read model file: it is a folder (presets: {})",
                presets::names().join(", ")
            )));
        }
        let text = read_model_file(arg)?;
        let model = Model::from_toml_str(&text, arg).map_err(|e| CliError::model(&e, &text))?;
        return Ok(LoadedModel {
            model,
            name: arg.to_string(),
            text,
        });
    }
    let name = preset_name.unwrap_or(arg);
    match presets::toml(name) {
        Some(text) => {
            let model = Model::from_toml_str(text, &format!("preset:{name}"))
                .map_err(|e| CliError::model(&e, text))?;
            Ok(LoadedModel {
                model,
                name: format!("preset:{name}"),
                text: text.to_string(),
            })
        }
        None => Err(CliError::input(format!(
            "{arg}: no such model file, and not a preset (presets: {})",
            presets::names().join(", ")
        ))),
    }
}

/// Starts the output folder `out` of `command`, written as one unit: files
/// go to [`rotordyn_io::StagedDir::path`] and replace `out` whole on commit.
/// Refuses (exit code 2) an `out` that is a file, a folder rotordyn did not
/// write, or the output of another command.
pub fn staged_output(out: &Path, command: &str) -> CliResult<rotordyn_io::StagedDir> {
    let marker = rotordyn_io::Marker {
        program: concat!("rotordyn ", env!("CARGO_PKG_VERSION")).into(),
        command: command.into(),
    };
    Ok(rotordyn_io::StagedDir::begin(out, marker)?)
}

/// Assembles the FE system of a model; warns on stderr when the model has
/// no bearing (see [`free_free_warning`]).
pub fn assemble(model: &Model, name: &str) -> CliResult<RotorSystem> {
    let sys = rotordyn_fe::assemble(model).map_err(|e| CliError::input(format!("{name}: {e}")))?;
    check_finite_matrices(&sys, name)?;
    if let Some(w) = free_free_warning(model, name) {
        eprintln!("{w}");
    }
    Ok(sys)
}

/// Refuses a system whose assembled M, K, C or G has a non-finite entry
/// (a combination of in-range inputs that still overflows), naming the
/// matrix and the DOFs of the entry.
pub fn check_finite_matrices(sys: &RotorSystem, name: &str) -> CliResult<()> {
    for (label, m) in [("M", &sys.m), ("K", &sys.k), ("C", &sys.c), ("G", &sys.g)] {
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                let v = m[(i, j)];
                if !v.is_finite() {
                    return Err(CliError::input(format!(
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

/// rpm → rad/s.
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// Prints `value` as pretty JSON on stdout (a failed write is an error,
/// see [`crate::stdout`]).
pub fn print_json<T: serde::Serialize>(value: &T) -> CliResult<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::runtime(format!("cannot encode JSON: {e}")))?;
    crate::stdout::print_text(&text)
}

/// Label of a linearisation choice, printed with every linear result.
pub fn linearization_label(lin: rotordyn_fe::Linearization) -> &'static str {
    match lin {
        rotordyn_fe::Linearization::Closed => {
            "closed (looseness supports at kf3: pedestal on its foundation)"
        }
        rotordyn_fe::Linearization::Open => {
            "open (looseness supports at kf2: pedestal lifted in the gap)"
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_finite_matrix_entry_is_refused_naming_its_dofs() {
        let lm = load_model("paper").unwrap();
        let mut sys = rotordyn_fe::assemble(&lm.model).unwrap();
        assert!(check_finite_matrices(&sys, &lm.name).is_ok());
        sys.c[(3, 0)] = f64::INFINITY;
        let e = check_finite_matrices(&sys, &lm.name).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let (a, b) = (sys.dofs.name(3), sys.dofs.name(0));
        assert!(
            e.message.contains("matrix C") && e.message.contains(&format!("({a}, {b})")),
            "{}",
            e.message
        );
    }
}
