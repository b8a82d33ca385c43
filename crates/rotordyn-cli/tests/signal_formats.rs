//! Signal input formats of `analyze` and `bands` (issue 20): the same record
//! saved as CSV, Parquet and `.npy` must give byte-identical outputs (the CSV
//! is written with round-trip digits, so all three hold the same f64 bits),
//! and a malformed Parquet or `.npy` file is a one-line error naming the
//! file (exit code 2), not a panic.

mod common;
use common::{rotordyn, scratch};
use rotordyn_io::{ColumnData, Table};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

const FS: f64 = 2048.0;
const REV_HZ: f64 = 75.0;

/// 4096 samples of a period-1 orbit with a 2X and 3X content and a small
/// incommensurate tone: t, x, y.
fn record() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = 4096;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / FS).collect();
    let x = t
        .iter()
        .map(|&t| {
            1e-4 * (TAU * REV_HZ * t).cos()
                + 2e-5 * (2.0 * TAU * REV_HZ * t + 0.4).cos()
                + 1e-6 * (TAU * 311.7 * t).sin()
        })
        .collect();
    let y = t
        .iter()
        .map(|&t| 1e-4 * (TAU * REV_HZ * t).sin() + 1e-5 * (3.0 * TAU * REV_HZ * t).sin())
        .collect();
    (t, x, y)
}

/// Writes the record as `sig.csv`, `sig.parquet` and `sig.npy` (columns
/// t, x, y) with the headers `names` for CSV and Parquet.
fn write_all(dir: &Path, names: [&str; 3]) -> [PathBuf; 3] {
    std::fs::create_dir_all(dir).unwrap();
    let (t, x, y) = record();
    let mut csv = names.join(",") + "\n";
    for i in 0..t.len() {
        csv += &format!("{},{},{}\n", t[i], x[i], y[i]);
    }
    let p_csv = dir.join("sig.csv");
    std::fs::write(&p_csv, csv).unwrap();
    let p_pq = dir.join("sig.parquet");
    Table::new("sig")
        .with(names[0], ColumnData::F64(t.clone()))
        .with(names[1], ColumnData::F64(x.clone()))
        .with(names[2], ColumnData::F64(y.clone()))
        .write_parquet(&p_pq)
        .unwrap();
    let p_npy = dir.join("sig.npy");
    let rows: Vec<f64> = (0..t.len()).flat_map(|i| [t[i], x[i], y[i]]).collect();
    rotordyn_io::write_npy(&p_npy, &rows, t.len(), Some(3)).unwrap();
    [p_csv, p_pq, p_npy]
}

fn ok(args: &[&str]) -> Vec<u8> {
    let o = rotordyn(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o.stdout
}

/// The JSON printed by `bands --json` without its `input` (the file path).
fn bands_json(stdout: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(stdout).unwrap();
    v.as_object_mut().unwrap().remove("input");
    v
}

/// Columns named `0`, `1`, `2` in all three formats (the names `.npy`
/// columns get): `analyze --json`, `bands --json` and `bands.csv` are the
/// same bytes for CSV, Parquet and `.npy`.
#[test]
fn csv_parquet_and_npy_give_the_same_bytes() {
    let dir = scratch("formats", "same");
    let files = write_all(&dir, ["0", "1", "2"]);
    let rpm = format!("{}", REV_HZ * 60.0);
    let mut analyze = Vec::new();
    let mut bands = Vec::new();
    let mut tables = Vec::new();
    for (k, f) in files.iter().enumerate() {
        let f = f.to_str().unwrap();
        analyze.push(ok(&[
            "analyze", f, "--time", "0", "--x", "1", "--y", "2", "--rpm", &rpm, "--json",
        ]));
        let out = dir.join(format!("bands{k}"));
        bands.push(bands_json(&ok(&[
            "bands",
            f,
            "--fs",
            "2048",
            "--resample",
            "0",
            "--column",
            "1",
            "--level",
            "3",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ])));
        tables.push(std::fs::read(out.join("bands.csv")).unwrap());
    }
    let text = String::from_utf8_lossy(&analyze[0]).to_string();
    assert!(text.contains("\"verdict\""), "{text}");
    for k in 1..3 {
        assert_eq!(analyze[k], analyze[0], "analyze, {:?}", files[k]);
        assert_eq!(bands[k], bands[0], "bands --json, {:?}", files[k]);
        assert_eq!(tables[k], tables[0], "bands.csv, {:?}", files[k]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// With a run's probe names, Parquet finds the time axis and the x/y
/// partner by name exactly as CSV does: the same `analyze` bytes.
#[test]
fn parquet_columns_are_chosen_by_name_as_in_csv() {
    let dir = scratch("formats", "names");
    let [csv, pq, _] = write_all(&dir, ["t [s]", "node4.x [m]", "node4.y [m]"]);
    let rpm = format!("{}", REV_HZ * 60.0);
    let a = ok(&["analyze", csv.to_str().unwrap(), "--rpm", &rpm, "--json"]);
    let b = ok(&["analyze", pq.to_str().unwrap(), "--rpm", &rpm, "--json"]);
    assert_eq!(a, b);
    // the human-readable lines name the chosen columns
    let o = ok(&["analyze", pq.to_str().unwrap(), "--rpm", &rpm]);
    let s = String::from_utf8_lossy(&o);
    assert!(
        s.contains("x = `node4.x [m]`, y = `node4.y [m]`") && s.contains("at 2048 Hz"),
        "{s}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn refused(args: &[&str], fragments: &[&str]) {
    let o = rotordyn(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for f in fragments {
        assert!(err.contains(f), "{args:?}: `{f}` not in {err}");
    }
}

/// Malformed binary inputs: exit code 2 and a message naming the file and
/// what is wrong.
#[test]
fn malformed_parquet_and_npy_are_clear_errors() {
    let dir = scratch("formats", "bad");
    let [_, pq, npy] = write_all(&dir, ["t [s]", "x", "y"]);
    let d = |n: &str| dir.join(n).to_str().unwrap().to_string();
    // text under a binary extension, and a cut file
    std::fs::write(d("text.parquet"), "t,x\n0,1\n").unwrap();
    std::fs::write(d("text.npy"), "t,x\n0,1\n").unwrap();
    let bytes = std::fs::read(&pq).unwrap();
    std::fs::write(d("cut.parquet"), &bytes[..bytes.len() / 2]).unwrap();
    let bytes = std::fs::read(&npy).unwrap();
    std::fs::write(d("cut.npy"), &bytes[..bytes.len() - 100]).unwrap();
    for f in ["text.parquet", "cut.parquet", "text.npy", "cut.npy"] {
        refused(&["bands", &d(f), "--fs", "2048"], &[f]);
        refused(&["analyze", &d(f), "--fs", "2048", "--rpm", "4500"], &[f]);
    }
    // an integer array, and a 3-D one
    let header = |descr: &str, shape: &str| {
        let mut h = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
        h.push_str(&" ".repeat((64 - (11 + h.len()) % 64) % 64));
        h.push('\n');
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend_from_slice(&(h.len() as u16).to_le_bytes());
        b.extend_from_slice(h.as_bytes());
        b
    };
    let mut b = header("<i8", "(4,)");
    b.extend(std::iter::repeat_n(0u8, 32));
    std::fs::write(d("int.npy"), b).unwrap();
    refused(
        &["bands", &d("int.npy"), "--fs", "2048"],
        &["int.npy", "<i8", "float64"],
    );
    let mut b = header("<f8", "(2, 2, 2)");
    b.extend(std::iter::repeat_n(0u8, 64));
    std::fs::write(d("cube.npy"), b).unwrap();
    refused(
        &["bands", &d("cube.npy"), "--fs", "2048"],
        &["cube.npy", "1-D", "2-D"],
    );
    // a NaN sample in Parquet names its row (0-based) and column; a missing column
    let (t, mut x, _) = record();
    x[17] = f64::NAN;
    Table::new("nan")
        .with("t [s]", ColumnData::F64(t))
        .with("x", ColumnData::F64(x))
        .write_parquet(&dir.join("nan.parquet"))
        .unwrap();
    refused(
        &["bands", &d("nan.parquet")],
        &[
            "nan.parquet",
            "Parquet: row 17, column 2 ('x')",
            "not a finite number",
        ],
    );
    refused(
        &["bands", pq.to_str().unwrap(), "--column", "z"],
        &["sig.parquet", "no column named 'z'"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}
