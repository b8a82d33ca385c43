//! Standard output that fails loudly: a write error (a full disk, a closed
//! device) is exit code 1 with a message; only a reader that went away (a
//! closed pipe, `rotordyn preset paper | head`) ends the program quietly
//! with exit code 0, like other Unix tools.
//!
//! `println!` panics on a failed write; [`install_panic_hook`] turns that
//! panic into the exit code above, and [`finish`] checks the last flush.
//! [`print_text`] writes without panicking, for the large outputs (`--json`).

use crate::error::{CliError, CliResult};
use std::io::{ErrorKind, Write};

/// What a failed write to standard output means for the exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WriteFailure {
    /// The reader closed the pipe: end quietly, exit code 0.
    ReaderGone,
    /// Any other error: exit code 1 with a message.
    Error,
}

/// Classifies an error of a write to standard output.
pub fn classify(e: &std::io::Error) -> WriteFailure {
    if e.kind() == ErrorKind::BrokenPipe {
        WriteFailure::ReaderGone
    } else {
        WriteFailure::Error
    }
}

/// Classifies the panic message of `println!` (`failed printing to stdout:
/// <error>`); None for any other panic.
pub fn classify_panic(text: &str) -> Option<WriteFailure> {
    let detail = text.strip_prefix("failed printing to stdout")?;
    // the message embeds the io::Error's Display: "Broken pipe (os error 32)"
    let detail = detail.to_ascii_lowercase();
    if detail.contains("broken pipe") || detail.contains("os error 32") {
        Some(WriteFailure::ReaderGone)
    } else {
        Some(WriteFailure::Error)
    }
}

fn exit_for(f: WriteFailure, detail: &str) -> ! {
    match f {
        WriteFailure::ReaderGone => std::process::exit(0),
        WriteFailure::Error => {
            eprintln!("error: cannot write to standard output: {detail}");
            std::process::exit(1)
        }
    }
}

/// Makes a `println!` that fails end the program as [`WriteFailure`] says,
/// instead of a panic report.
pub fn install_panic_hook() {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if let Some(f) = classify_panic(text) {
            let detail = text
                .strip_prefix("failed printing to stdout: ")
                .unwrap_or(text);
            exit_for(f, detail);
        }
        default_hook(info);
    }));
}

/// Writes `text` and a newline to standard output and flushes; a closed
/// pipe is not an error (the rest of the output is dropped), any other
/// failure is a runtime error.
pub fn print_text(text: &str) -> CliResult<()> {
    let mut out = std::io::stdout().lock();
    let r = out
        .write_all(text.as_bytes())
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush());
    match r {
        Ok(()) => Ok(()),
        Err(e) if classify(&e) == WriteFailure::ReaderGone => Ok(()),
        Err(e) => Err(CliError::runtime(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}

/// Flushes standard output at the end of the program; exits as
/// [`WriteFailure`] says when that fails.
pub fn finish() {
    if let Err(e) = std::io::stdout().flush() {
        exit_for(classify(&e), &e.to_string());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_closed_pipe_is_quiet() {
        let pipe = std::io::Error::from(ErrorKind::BrokenPipe);
        let full = std::io::Error::from_raw_os_error(28);
        assert_eq!(classify(&pipe), WriteFailure::ReaderGone);
        assert_eq!(classify(&full), WriteFailure::Error);
        assert_eq!(
            classify_panic(&format!("failed printing to stdout: {pipe}")),
            Some(WriteFailure::ReaderGone)
        );
        assert_eq!(
            classify_panic("failed printing to stdout: Broken pipe (os error 32)"),
            Some(WriteFailure::ReaderGone)
        );
        assert_eq!(
            classify_panic(&format!("failed printing to stdout: {full}")),
            Some(WriteFailure::Error)
        );
        assert_eq!(classify_panic("index out of bounds"), None);
    }
}
