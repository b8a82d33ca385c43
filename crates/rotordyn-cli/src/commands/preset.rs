//! `rotordyn preset [NAME]`: list presets or print one as editable TOML.

use crate::error::{CliError, CliResult};
use rotordyn_model::presets;

/// Runs the command.
pub fn run(name: Option<&str>) -> CliResult<()> {
    match name {
        None => {
            for n in presets::names() {
                let title = presets::get(n).map(|m| m.title).unwrap_or_default();
                println!("{n:<12} {title}");
            }
            Ok(())
        }
        Some(n) => match presets::toml(n) {
            Some(text) => {
                print!("{text}");
                Ok(())
            }
            None => Err(CliError::input(format!(
                "unknown preset `{n}` (presets: {})",
                presets::names().join(", ")
            ))),
        },
    }
}
