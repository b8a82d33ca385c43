//! Sweep manifest, result tables and the merge of shards.
//!
//! The tables are a pure function of the manifest and the records sorted by
//! index, so the same points give the same bytes whichever way they were
//! computed (threads, shards, resumed runs). NaN is written as the canonical
//! quiet NaN: a NaN computed by the FPU (sign bit set on x86 for 0/0) and one
//! read back from the journal must not differ in bits.

use super::grid::{Direction, Grid, IcPolicy};
use super::journal::Journal;
use super::record::PointRecord;
use crate::error::{Error, Result};
use rotordyn_io::{ColumnData, Table};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

/// Everything that defines a sweep's results (not how it is run: shard and
/// thread count are not part of it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepManifest {
    /// Program name and version.
    pub program: String,
    /// Model name.
    pub model_name: String,
    /// Hash of the model text.
    pub model_hash: String,
    /// The model file as run.
    pub model_toml: String,
    /// Swept parameters.
    pub grid: Grid,
    /// Initial-condition policy.
    pub ic: IcPolicy,
    /// Direction along the first parameter.
    pub direction: Direction,
    /// Observed DOF name.
    pub observe: String,
    /// Run settings (integrator, revolutions, verify-dt…), as JSON.
    pub settings: serde_json::Value,
}

impl SweepManifest {
    /// Stable identity of the sweep (hex SHA-256 of the manifest JSON).
    pub fn id(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        hex(&Sha256::digest(text.as_bytes()))
    }
}

/// Lowercase hex of bytes.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// `x`, with every NaN replaced by the canonical `f64::NAN`.
pub fn canonical(x: f64) -> f64 {
    if x.is_nan() {
        f64::NAN
    } else {
        x
    }
}

fn canonical_list(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| canonical(x)).collect()
}

/// Builds the per-point table and the long-form Poincaré table.
pub fn tables(manifest: &SweepManifest, records: &[PointRecord]) -> (Table, Table) {
    let f = |g: &dyn Fn(&PointRecord) -> f64| {
        ColumnData::F64(records.iter().map(|r| canonical(g(r))).collect())
    };
    let list = |g: &dyn Fn(&PointRecord) -> &[f64]| {
        ColumnData::ListF64(records.iter().map(|r| canonical_list(g(r))).collect())
    };
    let mut main = Table::new("sweep").with(
        "index",
        ColumnData::I64(records.iter().map(|r| r.index as i64).collect()),
    );
    for (i, p) in manifest.grid.params.iter().enumerate() {
        main = main.with(
            p.path.clone(),
            f(&|r| r.values.get(i).copied().unwrap_or(f64::NAN)),
        );
    }
    let s = |g: &dyn Fn(&PointRecord) -> String| ColumnData::Str(records.iter().map(g).collect());
    main = main
        .with("status", s(&|r| r.status.as_str().to_string()))
        .with("verdict", s(&|r| r.verdict.clone()))
        .with(
            "period",
            ColumnData::I64(records.iter().map(|r| r.period).collect()),
        )
        .with("k_01", f(&|r| r.k_01))
        .with("lyapunov [1/s]", f(&|r| r.lyapunov));
    for (k, name) in ["1X", "2X", "3X", "1/2X", "1/3X", "1/4X"]
        .iter()
        .enumerate()
    {
        main = main.with(format!("amp_{name} [m]"), f(&|r| r.orders[k]));
    }
    main = main
        .with("max_penetration [m]", f(&|r| r.max_penetration_m))
        .with("contact_fraction", f(&|r| r.contact_fraction))
        .with("verdict_half_dt", s(&|r| r.verdict_half_dt.clone()))
        .with(
            "dt_sensitive",
            ColumnData::Bool(records.iter().map(|r| r.dt_sensitive).collect()),
        )
        .with("certificate", s(&|r| r.certificate.clone()))
        .with("validity", s(&|r| r.validity.clone()))
        .with("diagnosis", s(&|r| r.diagnosis.clone()))
        .with("poincare [m]", list(&|r| &r.poincare))
        .with("poincare_velocity [m/s]", list(&|r| &r.poincare_velocity))
        .with("spectrum_order", list(&|r| &r.spectrum_order))
        .with("spectrum_amp [m]", list(&|r| &r.spectrum_amp));
    let mut idx = Vec::new();
    let mut k = Vec::new();
    let mut vals: Vec<Vec<f64>> = vec![Vec::new(); manifest.grid.params.len()];
    let mut disp = Vec::new();
    let mut vel = Vec::new();
    for r in records {
        for (j, &p) in r.poincare.iter().enumerate() {
            idx.push(r.index as i64);
            k.push(j as i64);
            for (i, v) in vals.iter_mut().enumerate() {
                v.push(canonical(r.values.get(i).copied().unwrap_or(f64::NAN)));
            }
            disp.push(canonical(p));
            vel.push(canonical(
                r.poincare_velocity.get(j).copied().unwrap_or(f64::NAN),
            ));
        }
    }
    let mut pc = Table::new("poincare")
        .with("index", ColumnData::I64(idx))
        .with("revolution", ColumnData::I64(k));
    for (i, p) in manifest.grid.params.iter().enumerate() {
        pc = pc.with(
            p.path.clone(),
            ColumnData::F64(std::mem::take(&mut vals[i])),
        );
    }
    pc = pc
        .with("poincare [m]", ColumnData::F64(disp))
        .with("poincare_velocity [m/s]", ColumnData::F64(vel));
    let meta = |t: Table| {
        t.meta("program", manifest.program.clone())
            .meta("model_name", manifest.model_name.clone())
            .meta("model_hash", manifest.model_hash.clone())
            .meta("sweep_id", manifest.id())
            .meta(
                "manifest",
                serde_json::to_string(manifest).unwrap_or_default(),
            )
    };
    (meta(main), meta(pc))
}

/// Writes `sweep.parquet` and `poincare.parquet` into `dir`.
pub fn write_tables(dir: &Path, manifest: &SweepManifest, records: &[PointRecord]) -> Result<()> {
    let (main, pc) = tables(manifest, records);
    main.write_parquet(&dir.join("sweep.parquet"))?;
    pc.write_parquet(&dir.join("poincare.parquet"))?;
    Ok(())
}

/// Makes `dir` ready to hold a sweep's files: refuses a file, or a
/// non-empty folder that is not a sweep folder (no `sweep.json` nor
/// `journal.jsonl`: a user's own data is never written over), and removes
/// the temporary files of ended writers (a killed sweep's half-written
/// table or figure). The journal and finished files stay: a sweep resumes.
pub fn prepare_dir(dir: &Path) -> Result<()> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(Error::input(format!(
                "{}: exists and is not a folder; choose another --out",
                dir.display()
            )));
        }
        let io = |e: std::io::Error| Error::runtime(format!("{}: {e}", dir.display()));
        // a killed sweep may leave only its lock file or temporaries
        let empty = std::fs::read_dir(dir).map_err(io)?.flatten().all(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name == rotordyn_io::lock::LOCK_FILE
                || rotordyn_io::stale::temporary_file_pid(&name).is_some()
        });
        let ours = dir.join("sweep.json").exists() || dir.join("journal.jsonl").exists();
        if !empty && !ours {
            return Err(Error::input(format!(
                "{}: is a folder that is not a sweep folder (no sweep.json nor journal.jsonl); choose another --out, or empty or delete it first",
                dir.display()
            )));
        }
    }
    rotordyn_io::stale::remove_stale_temporaries(dir)?;
    Ok(())
}

/// Reads a sweep folder's manifest.
pub fn read_manifest(dir: &Path) -> Result<SweepManifest> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Error::input(format!(
            "{}: {e} (is this a sweep output folder?)",
            path.display()
        ))
    })?;
    serde_json::from_str(&text).map_err(|e| Error::input(format!("{}: {e}", path.display())))
}

/// Merges shard folders into `out`: checks they are shards of one sweep,
/// that no point is missing or duplicated (a point in two folders is
/// refused, naming both journals and the point, even when the two results
/// are identical), and writes the same files an unsharded run writes.
/// Returns the manifest and all records by index. A shard journal's
/// skipped lines (see [`Journal::skipped_warning`]) go to `warn`.
pub fn merge(
    dirs: &[&Path],
    out: &Path,
    warn: &dyn Fn(&str),
) -> Result<(SweepManifest, Vec<PointRecord>)> {
    let first = dirs
        .first()
        .ok_or_else(|| Error::input("merge: give at least one shard folder"))?;
    let manifest = read_manifest(first)?;
    let id = manifest.id();
    // every point with the folder it came from
    let mut all: std::collections::BTreeMap<usize, (PointRecord, usize)> = Default::default();
    for (k, d) in dirs.iter().enumerate() {
        let m = read_manifest(d)?;
        if m.id() != id {
            return Err(Error::input(format!(
                "merge: {} is a different sweep from {} (model, parameters or settings differ)",
                d.display(),
                first.display()
            )));
        }
        let j = Journal::open(&d.join("journal.jsonl"), &id)?;
        if let Some(w) = j.skipped_warning() {
            warn(w);
        }
        for (i, r) in j.done() {
            if let Some((prev, from)) = all.get(i) {
                // a point is in exactly one shard: overlapping shards (a shard
                // given twice, a shard and the whole sweep, shards of two
                // different N) are refused, identical results or not
                let at = manifest
                    .grid
                    .params
                    .iter()
                    .zip(&r.values)
                    .map(|(p, v)| format!("{} = {v}", p.path))
                    .collect::<Vec<_>>()
                    .join(", ");
                let results = if super::journal::same_record(prev, r) {
                    "identical results"
                } else {
                    "different results"
                };
                return Err(Error::input(format!(
                    "merge: point {i} ({at}) is in both {} and {} ({results}); the shards overlap: give each shard of one --shard K/N split once",
                    dirs[*from].join("journal.jsonl").display(),
                    d.join("journal.jsonl").display(),
                )));
            }
            all.insert(*i, (r.clone(), k));
        }
    }
    let total = manifest.grid.len();
    let missing: Vec<usize> = (0..total).filter(|i| !all.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(Error::input(format!(
            "merge: {} of {total} points missing (first: {:?}); run the missing shards first",
            missing.len(),
            &missing[..missing.len().min(5)]
        )));
    }
    let records: Vec<PointRecord> = all.into_values().map(|(r, _)| r).collect();
    prepare_dir(out)?;
    rotordyn_io::write_json(&out.join("sweep.json"), &manifest)?;
    write_tables(out, &manifest, &records)?;
    Ok((manifest, records))
}
