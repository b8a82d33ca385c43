//! `rotordyn import-ross FILE --out MODEL` and `rotordyn export-ross MODEL
//! --out FILE`: ROSS 2.x rotor files in and out (the mapping lives in the
//! `rotordyn-ross` crate; see `docs/ross.md`).

use super::common::load_model;
use crate::error::{CliError, CliResult};
use std::path::Path;

/// Converts a saved ROSS rotor into a model file; the approximations made
/// are printed on stderr as `warning: …` and listed in the file's header.
pub fn import(file: &Path, out: &Path, speed_rpm: Option<f64>) -> CliResult<()> {
    let options = rotordyn_ross::ImportOptions {
        speed_rpm: speed_rpm.unwrap_or(0.0),
    };
    let imported =
        rotordyn_ross::import_file(file, &options).map_err(|e| CliError::input(e.to_string()))?;
    let text = rotordyn_ross::model_file_text(&imported, &file.display().to_string())
        .map_err(|e| CliError::runtime(e.to_string()))?;
    rotordyn_io::write_atomic(out, text.as_bytes())?;
    for w in &imported.warnings {
        eprintln!("warning: {}: {w}", file.display());
    }
    let m = &imported.model;
    println!(
        "{} → {}: {} shaft elements, {} disks, {} bearings, {} point masses; {} warnings",
        file.display(),
        out.display(),
        m.shaft.sections.len(),
        m.disks.len(),
        m.bearings.len(),
        m.point_masses.len(),
        imported.warnings.len()
    );
    Ok(())
}

/// Writes a model (file or preset) as a ROSS rotor file for `Rotor.load`.
pub fn export(model_arg: &str, out: &Path) -> CliResult<()> {
    let lm = load_model(model_arg)?;
    let exported = rotordyn_ross::export_model(&lm.model)
        .map_err(|e| CliError::input(format!("{}: {e}", lm.name)))?;
    rotordyn_io::write_atomic(out, exported.text.as_bytes())?;
    for w in &exported.warnings {
        eprintln!("warning: {}: {w}", lm.name);
    }
    println!("{} → {} (ROSS rotor file)", lm.name, out.display());
    Ok(())
}
