//! `rotordyn bands SIGNAL --fs HZ`: wavelet-packet band energies (paper §3.4).
//!
//! The signal is resampled to the analysis rate (default 1024 Hz, scipy
//! `resample_poly` / MATLAB `resample` equivalent), decomposed by a wavelet
//! packet tree (default db44, 4 levels, symmetric extension) and the energy
//! share of each terminal band is reported in frequency order (or natural
//! order), with the band holding 2X flagged when `--rpm` is given. SIGNAL is
//! a CSV file with a header, or a `rotordyn run` output folder (its observed
//! probe, or `--column` naming another, e.g. `node6.y`); a `.parquet` or `.npy` file is read by
//! column as a CSV one (see `signal_file`).

use super::common::print_json;
use crate::error::{CliError, CliResult};
use rotordyn_io::Table;
use rotordyn_wavelet::{analyse_bands, two_x_band, BandConfig, BandOrder, ExtensionMode};
use serde::Serialize;
use std::path::Path;

/// Options of `bands`.
#[derive(Clone, Debug)]
pub struct BandsOptions {
    /// Sampling rate of the input (Hz); required for CSV without a time column.
    pub fs_hz: Option<f64>,
    /// Analysis rate after resampling (Hz); 0 = no resampling.
    pub resample_hz: f64,
    /// Wavelet name (db1..db45, haar).
    pub wavelet: String,
    /// Decomposition level.
    pub level: usize,
    /// Extension mode name (symmetric, periodization, zero).
    pub mode: String,
    /// Band order name (freq, natural).
    pub order: String,
    /// Column (CSV) or probe (run folder) to analyse.
    pub column: Option<String>,
    /// Running speed (rpm) to flag the 2X band.
    pub rpm: Option<f64>,
    /// Output folder for the table and bar chart.
    pub out: Option<std::path::PathBuf>,
    /// Print JSON.
    pub json: bool,
}

/// Reads the samples and their rate from a CSV file or a run folder.
pub fn read_input(
    path: &Path,
    column: Option<&str>,
    fs_hz: Option<f64>,
) -> CliResult<(String, Vec<f64>, f64)> {
    if path.is_dir() {
        let pq = path.join("probes.parquet");
        let t = Table::read_parquet(&pq).map_err(|e| CliError::input(e.to_string()))?;
        let observed;
        let probe = match column {
            Some(c) => c,
            None => {
                observed = observed_probe(path)?;
                observed.as_str()
            }
        };
        let names: Vec<&str> = t.columns.iter().map(|c| c.name.as_str()).collect();
        let col = t
            .columns
            .iter()
            .find(|c| c.name == probe || c.name.split(" [").next() == Some(probe))
            .ok_or_else(|| {
                CliError::input(format!(
                    "{}: no probe `{probe}` (columns: {})",
                    pq.display(),
                    names.join(", ")
                ))
            })?;
        let time = t
            .column("t [s]")
            .ok_or_else(|| CliError::input(format!("{}: no time column", pq.display())))?;
        let (rotordyn_io::ColumnData::F64(x), rotordyn_io::ColumnData::F64(tv)) = (&col.data, time)
        else {
            return Err(CliError::input(format!(
                "{}: probe `{probe}` is not numeric",
                pq.display()
            )));
        };
        if tv.len() < 2 {
            return Err(CliError::input(format!(
                "{}: fewer than 2 samples",
                pq.display()
            )));
        }
        let fs = (tv.len() - 1) as f64 / (tv[tv.len() - 1] - tv[0]);
        return Ok((col.name.clone(), x.clone(), fs_hz.unwrap_or(fs)));
    }
    let opts = rotordyn_signals::csv_signal::CsvOptions {
        x_column: column.map(str::to_string),
        fs_hz,
        min_revolutions: 0,
        ..Default::default()
    };
    let table = super::signal_file::read_signal(path, &opts)?;
    Ok((table.x_name, table.x, table.fs_hz))
}

/// The DOF the run observed (`summary.json`'s `observe.dof`, e.g. `node4.y`):
/// the probe `bands` takes from a run folder without `--column`.
fn observed_probe(run: &Path) -> CliResult<String> {
    let path = run.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        CliError::input(format!(
            "{}: {e}; name the probe with --column PROBE (e.g. node4.y)",
            path.display()
        ))
    })?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
    v["observe"]["dof"]
        .as_str()
        .map(str::to_string)
        .ok_or_else(|| {
            CliError::input(format!(
                "{}: no `observe.dof`; name the probe with --column PROBE (e.g. node4.y)",
                path.display()
            ))
        })
}

#[derive(Serialize)]
struct Output<'a> {
    input: String,
    column: String,
    analysis: &'a rotordyn_wavelet::BandAnalysis,
    two_x: Option<rotordyn_wavelet::HarmonicBand>,
}

/// Runs the command.
pub fn run(signal: &Path, o: &BandsOptions) -> CliResult<()> {
    let (name, x, fs) = read_input(signal, o.column.as_deref(), o.fs_hz)?;
    crate::limits::check_signal(signal, &name, &x)?;
    let mode: ExtensionMode = o
        .mode
        .parse()
        .map_err(|e| CliError::input(format!("--mode: {e}")))?;
    let order: BandOrder = o
        .order
        .parse()
        .map_err(|e| CliError::input(format!("--order: {e}")))?;
    let cfg = BandConfig {
        wavelet: o.wavelet.clone(),
        level: o.level,
        mode,
        order,
        analysis_fs_hz: if o.resample_hz > 0.0 {
            Some(o.resample_hz)
        } else {
            None
        },
    };
    let a = analyse_bands(&x, fs, &cfg)
        .map_err(|e| CliError::input(format!("{}: {e}", signal.display())))?;
    let two_x = match o.rpm {
        Some(rpm) => {
            Some(two_x_band(&a.energies, rpm).map_err(|e| CliError::input(format!("--rpm: {e}")))?)
        }
        None => None,
    };
    if let Some(out) = &o.out {
        let e = &a.energies;
        let t = rotordyn_io::Table::new("bands")
            .with(
                "band",
                rotordyn_io::ColumnData::I64(e.bands.iter().map(|b| b.index as i64).collect()),
            )
            .with(
                "natural_index",
                rotordyn_io::ColumnData::I64(
                    e.bands.iter().map(|b| b.natural_index as i64).collect(),
                ),
            )
            .with(
                "f_lo [Hz]",
                rotordyn_io::ColumnData::F64(e.bands.iter().map(|b| b.f_lo_hz).collect()),
            )
            .with(
                "f_hi [Hz]",
                rotordyn_io::ColumnData::F64(e.bands.iter().map(|b| b.f_hi_hz).collect()),
            )
            .with(
                "energy",
                rotordyn_io::ColumnData::F64(e.bands.iter().map(|b| b.energy).collect()),
            )
            .with(
                "ratio",
                rotordyn_io::ColumnData::F64(e.bands.iter().map(|b| b.ratio).collect()),
            );
        t.write_csv(&out.join("bands.csv"))?;
        super::figures::band_bars(
            &format!("Wavelet packet band energy — {}", name),
            &[(
                name.clone(),
                e.bands.iter().map(|b| b.ratio).collect(),
                two_x.as_ref().map(|h| h.band.index),
            )],
            e.bands.first().map(|b| b.f_hi_hz - b.f_lo_hz),
            &out.join("bands"),
        )?;
    }
    if o.json {
        return print_json(&Output {
            input: signal.display().to_string(),
            column: name,
            analysis: &a,
            two_x,
        });
    }
    println!(
        "{} `{}`: {} samples at {} Hz → resampled {}/{} → {} Hz; {} level {}, {:?} extension",
        signal.display(),
        name,
        x.len(),
        fs,
        a.up,
        a.down,
        a.energies.fs_hz,
        cfg.wavelet,
        cfg.level,
        mode
    );
    println!("{:>5} {:>16} {:>14}", "band", "range [Hz]", "energy ratio");
    for b in &a.energies.bands {
        let flag = match &two_x {
            Some(h) if h.band.index == b.index => "  ← 2X",
            _ => "",
        };
        println!(
            "{:>5} {:>7.0} – {:<6.0} {:>14.4e}{flag}",
            b.index, b.f_lo_hz, b.f_hi_hz, b.ratio
        );
    }
    if let Some(h) = &two_x {
        println!(
            "2X = {:.2} Hz lies in band {} ({:.0}–{:.0} Hz), energy share {:.4}",
            h.frequency_hz, h.band.index, h.band.f_lo_hz, h.band.f_hi_hz, h.band.ratio
        );
    }
    Ok(())
}
