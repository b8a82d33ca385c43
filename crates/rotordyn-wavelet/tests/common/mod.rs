//! Shared helpers for the integration tests: locating and parsing the reference
//! data in `shared/reference/wavelet/` (read in place, never copied).

#![allow(dead_code)]

use std::path::PathBuf;

use serde_json::Value;

/// `<crate>/../../../shared/reference/wavelet/<name>`.
pub fn reference_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/reference/wavelet")
        .join(name)
}

/// Parses a reference JSON file, or prints a skip message and returns `None`
/// when the shared folder is absent.
pub fn load(name: &str) -> Option<Value> {
    let path = reference_path(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Some(serde_json::from_str(&text).expect("reference JSON parses")),
        Err(e) => {
            assert!(
                std::env::var_os("ROTORDYN_REQUIRE_REFERENCE").is_none(),
                "reference data {} missing, and ROTORDYN_REQUIRE_REFERENCE is set (CI needs ../shared beside the clone)",
                path.display()
            );
            eprintln!("SKIP: reference file {} not readable ({e})", path.display());
            None
        }
    }
}

/// A JSON array of numbers as `Vec<f64>`.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// max |a − b| over two equal-length slices.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "length mismatch");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
