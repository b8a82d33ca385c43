//! Set-up shared by the binary's integration tests (each test file that
//! declares `mod common;` uses part of it).
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// A fresh scratch folder `rotordyn-{group}-{name}-{pid}` in the temporary
/// directory (removed first if a crashed run left it).
pub fn scratch(group: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-{group}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs the `rotordyn` binary built by cargo with `args` (no backtraces).
pub fn rotordyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("the rotordyn binary built by cargo runs")
}
