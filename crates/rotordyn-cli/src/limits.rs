//! Input limits of the commands: the record memory of a run (estimated
//! and checked in [`rotordyn_study::limits`], re-exported here) and the
//! largest magnitude of a measured signal.

use crate::error::{CliError, CliResult};
pub use rotordyn_study::limits::{
    check_record_memory, record_estimate, RecordEstimate, MAX_RECORD_BYTES,
};
use std::path::Path;

/// Largest magnitude of a measured signal value (`analyze`, `bands`), in
/// the file's own unit: 1e100. Spectra, band energies and the classifier's
/// statistics sum squares over the record; values near 1e154 and above
/// overflow them to infinity (`|x| = 1e302` printed "1/4X inf").
pub const MAX_SIGNAL_ABS: f64 = 1e100;

/// Refuses (bad input) a signal with a value above [`MAX_SIGNAL_ABS`] in
/// magnitude, naming the file, the column and the first such sample.
pub fn check_signal(file: &Path, column: &str, x: &[f64]) -> CliResult<()> {
    match x.iter().position(|v| v.abs() > MAX_SIGNAL_ABS) {
        None => Ok(()),
        Some(i) => Err(CliError::input(format!(
            "{}: column `{column}`, sample {i}: |value| = {} is above {MAX_SIGNAL_ABS:e}: its squares overflow the spectra; scale the signal (e.g. to m or µm)",
            file.display(),
            rotordyn_model::fmt_num(x[i].abs())
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signal_beyond_the_bound_is_refused_with_its_sample() {
        let p = Path::new("s.csv");
        assert!(check_signal(p, "x", &[0.0, -1e100, 1e100]).is_ok());
        let e = check_signal(p, "x", &[0.0, 1.0, -1e302]).unwrap_err();
        assert!(
            e.message.contains("sample 2") && e.message.contains("1e302"),
            "{}",
            e.message
        );
    }
}
