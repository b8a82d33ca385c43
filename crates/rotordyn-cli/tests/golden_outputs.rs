//! Bit-identity guard for whole commands: a `run` with its Δt/2 re-run and
//! Lyapunov pair, a `run` of the secant looseness law on the physical
//! lattice, and a three-point `sweep` with Δt/2 checks write files whose
//! SHA-256 (first 16 hex digits) is pinned here (the sweep journal's as a
//! sorted set of lines: it is appended in the order points finish).
//!
//! The pins were taken from the program before the transient engine's
//! restructuring into plan, state and observers, and re-taken when grazing
//! excursions (two crossings of one surface in one step) began to be
//! located: the data and summaries of the three commands changed then,
//! the figures' SVG and the sweep's JSON did not; g2/summary.json once
//! more when the summary began to count the secant law's jump-surface
//! crossings; the summaries, the sweep journal and sweep.parquet once
//! more when the verdict certificate and model validity joined them (issue
//! 15; no data file changed); g2's files once more when a Newton failure's
//! predicted crossing stopped looking for grazing dips (the secant run on
//! the lattice has such failures); g2's files once more when Newmark began
//! to rest on a force jump where the bounces accumulate (the secant run
//! rests there; with `rest_capture = 0` the engine reproduces its previous
//! results); the Parquet files once more when float columns began to be
//! written byte-stream split (issue 20: the same values bit for bit, read
//! back and compared, in 57 % of the bytes; no other file changed); the
//! summaries once more when they began to give the element extrema and
//! state times per window, whole run and kept window (issue 19; the
//! `windows` block is new, every other field is unchanged). A change of
//! results that
//! an issue asks for re-pins them, and its commit says which outputs
//! changed and why. Set `ROTORDYN_GOLDEN_PRINT=1` to print the current
//! digests.

use sha2::{Digest, Sha256};
use std::path::Path;
use std::process::Command;

mod common;

const PINNED: &[(&str, &str)] = &[
    ("g1/poincare.parquet", "76da82e06a287334"),
    ("g1/probes.parquet", "589f489d484e2911"),
    ("g1/summary.json", "16210dd8fd0f8fd5"),
    ("g2/poincare.parquet", "6f88d91827a992e8"),
    ("g2/probes.parquet", "a041a3d0a0b6e637"),
    ("g2/summary.json", "1a50f4b658da9821"),
    ("g3/bifurcation.png", "f669ea539d920e02"),
    ("g3/bifurcation.svg", "ee6c4a3cd479b168"),
    ("g3/journal.jsonl", "64abbb40903e5db1"),
    ("g3/poincare.parquet", "73ad64637b84d887"),
    ("g3/sweep.json", "a11c97a5ba990263"),
    ("g3/sweep.parquet", "43924f50bdaa3745"),
    ("g3/waterfall.png", "a34c0b7940500bff"),
    ("g3/waterfall.svg", "5349215cb7910936"),
];

/// Runs the binary in `dir` (relative paths keep the model name in the
/// outputs independent of the scratch folder).
fn run_in(dir: &Path, args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("the rotordyn binary runs");
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn whole_commands_write_the_pinned_bytes() {
    let dir = common::scratch("golden", "outputs");
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let preset = common::rotordyn(&["preset", "paper"]);
    assert!(preset.status.success());
    let secant = String::from_utf8(preset.stdout).expect("utf-8").replacen(
        "form = \"continuous\"",
        "form = \"secant\"",
        1,
    );
    std::fs::write(dir.join("secant.toml"), secant).expect("model file");
    let cheap = ["--discard", "10", "--steps-per-rev", "512", "--verify-dt"];
    run_in(
        &dir,
        &[
            &[
                "run",
                "paper",
                "--speed",
                "4500",
                "--revs",
                "80",
                "--lyapunov",
            ],
            &cheap[..],
            &["--out", "g1"],
        ]
        .concat(),
    );
    run_in(
        &dir,
        &[
            &["run", "secant.toml", "--speed", "4000", "--revs", "40"],
            &cheap[..],
            &["--out", "g2"],
        ]
        .concat(),
    );
    run_in(
        &dir,
        &[
            &[
                "sweep",
                "paper",
                "--param",
                "speed=3000:5000:3:lin",
                "--observe",
                "node4.y",
                "--revs",
                "40",
                "--quiet",
            ],
            &cheap[..],
            &["--out", "g3"],
        ]
        .concat(),
    );
    let print = std::env::var_os("ROTORDYN_GOLDEN_PRINT").is_some();
    let mut changed = Vec::new();
    for &(file, pin) in PINNED {
        let mut bytes = std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        if file.ends_with(".jsonl") {
            // the journal lists points in the order they finished (threads):
            // its lines as a sorted set are the deterministic part
            let mut lines: Vec<&[u8]> = bytes
                .split(|&b| b == b'\n')
                .filter(|l| !l.is_empty())
                .collect();
            lines.sort();
            bytes = lines.join(&b'\n');
        }
        let digest: String = Sha256::digest(&bytes)
            .iter()
            .take(8)
            .map(|b| format!("{b:02x}"))
            .collect();
        if print {
            println!("    (\"{file}\", \"{digest}\"),");
        }
        if digest != pin {
            changed.push(format!("{file}: {digest} (pinned {pin})"));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        changed.is_empty(),
        "changed outputs:\n{}",
        changed.join("\n")
    );
}
