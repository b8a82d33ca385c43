//! Shared pieces of the commands: loading a model (file or preset),
//! assembling it, and small output helpers.

use crate::error::{CliError, CliResult};
use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use std::path::Path;

pub use rotordyn_study::load::{
    check_finite_matrices, free_free_warning, LoadedModel, MAX_MODEL_FILE_BYTES,
};
pub use rotordyn_study::rpm_to_rad_s;

/// Loads `arg` as a model file, or as a preset: `preset:NAME`, or a bare
/// `NAME` when no file of that name exists ([`LoadedModel::load`]); a
/// model error keeps its source line for the report.
pub fn load_model(arg: &str) -> CliResult<LoadedModel> {
    Ok(LoadedModel::load(arg)?)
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

/// Assembles the FE system of a model ([`rotordyn_study::load::assemble`]);
/// warns on stderr when the model has no bearing (see [`free_free_warning`]).
pub fn assemble(model: &Model, name: &str) -> CliResult<RotorSystem> {
    let sys = rotordyn_study::load::assemble(model, name)?;
    if let Some(w) = free_free_warning(model, name) {
        eprintln!("{w}");
    }
    Ok(sys)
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
