//! Append-only journal of finished points: the resume mechanism.
//!
//! One JSON line per finished point, flushed and synced after each line. A
//! process killed mid-write leaves at most one incomplete last line, which
//! [`Journal::open`] drops (and truncates away), so a restarted sweep skips
//! exactly the points that finished. f64 values round-trip exactly through
//! serde_json (`float_roundtrip`); non-finite values are stored as the strings
//! `NaN`, `inf`, `-inf`.

use super::record::PointRecord;
use crate::error::{Error, Result};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The journal file and the points it already holds.
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
    done: BTreeMap<usize, PointRecord>,
    skipped: Option<String>,
}

/// One journal line.
#[derive(serde::Serialize, serde::Deserialize)]
struct Line {
    /// Sweep identity (hash of model + settings): a journal from another sweep is refused.
    sweep: String,
    record: serde_json::Value,
}

fn encode(record: &PointRecord) -> Result<serde_json::Value> {
    serde_json::to_value(Shadow::from(record)).map_err(|e| {
        Error::runtime(format!(
            "journal: cannot encode point {}: {e}",
            record.index
        ))
    })
}

/// True when two records are equal field by field, NaN equal to NaN (as the
/// journal stores them).
pub fn same_record(a: &PointRecord, b: &PointRecord) -> bool {
    match (encode(a), encode(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Field-by-field copy of [`PointRecord`] with floats as `F` (finite number or text).
#[derive(serde::Serialize, serde::Deserialize)]
struct Shadow {
    index: usize,
    values: Vec<F>,
    status: super::record::PointStatus,
    verdict: String,
    period: i64,
    k_01: F,
    lyapunov: F,
    orders: Vec<F>,
    max_penetration_m: F,
    contact_fraction: F,
    poincare: Vec<F>,
    poincare_velocity: Vec<F>,
    verdict_half_dt: String,
    dt_sensitive: bool,
    #[serde(default)]
    certificate: String,
    #[serde(default)]
    validity: String,
    diagnosis: String,
    #[serde(default)]
    spectrum_order: Vec<F>,
    #[serde(default)]
    spectrum_amp: Vec<F>,
    final_state: Vec<F>,
}

#[derive(serde::Serialize, serde::Deserialize, Clone, Copy)]
#[serde(untagged)]
enum F {
    Num(f64),
    Text(NonFinite),
}

#[derive(serde::Serialize, serde::Deserialize, Clone, Copy)]
enum NonFinite {
    NaN,
    #[serde(rename = "inf")]
    Inf,
    #[serde(rename = "-inf")]
    NegInf,
}

impl From<f64> for F {
    fn from(x: f64) -> F {
        if x.is_nan() {
            F::Text(NonFinite::NaN)
        } else if x == f64::INFINITY {
            F::Text(NonFinite::Inf)
        } else if x == f64::NEG_INFINITY {
            F::Text(NonFinite::NegInf)
        } else {
            F::Num(x)
        }
    }
}

impl From<F> for f64 {
    fn from(f: F) -> f64 {
        match f {
            F::Num(x) => x,
            F::Text(NonFinite::NaN) => f64::NAN,
            F::Text(NonFinite::Inf) => f64::INFINITY,
            F::Text(NonFinite::NegInf) => f64::NEG_INFINITY,
        }
    }
}

fn fv(v: &[f64]) -> Vec<F> {
    v.iter().map(|&x| F::from(x)).collect()
}

fn vf(v: Vec<F>) -> Vec<f64> {
    v.into_iter().map(f64::from).collect()
}

impl From<&PointRecord> for Shadow {
    fn from(r: &PointRecord) -> Shadow {
        Shadow {
            index: r.index,
            values: fv(&r.values),
            status: r.status,
            verdict: r.verdict.clone(),
            period: r.period,
            k_01: r.k_01.into(),
            lyapunov: r.lyapunov.into(),
            orders: fv(&r.orders),
            max_penetration_m: r.max_penetration_m.into(),
            contact_fraction: r.contact_fraction.into(),
            poincare: fv(&r.poincare),
            poincare_velocity: fv(&r.poincare_velocity),
            verdict_half_dt: r.verdict_half_dt.clone(),
            dt_sensitive: r.dt_sensitive,
            certificate: r.certificate.clone(),
            validity: r.validity.clone(),
            diagnosis: r.diagnosis.clone(),
            spectrum_order: fv(&r.spectrum_order),
            spectrum_amp: fv(&r.spectrum_amp),
            final_state: fv(&r.final_state),
        }
    }
}

impl TryFrom<Shadow> for PointRecord {
    type Error = String;
    fn try_from(s: Shadow) -> std::result::Result<PointRecord, String> {
        let orders = vf(s.orders);
        let orders: [f64; 6] = orders
            .try_into()
            .map_err(|_| "orders must have 6 values".to_string())?;
        Ok(PointRecord {
            index: s.index,
            values: vf(s.values),
            status: s.status,
            verdict: s.verdict,
            period: s.period,
            k_01: s.k_01.into(),
            lyapunov: s.lyapunov.into(),
            orders,
            max_penetration_m: s.max_penetration_m.into(),
            contact_fraction: s.contact_fraction.into(),
            poincare: vf(s.poincare),
            poincare_velocity: vf(s.poincare_velocity),
            verdict_half_dt: s.verdict_half_dt,
            dt_sensitive: s.dt_sensitive,
            certificate: s.certificate,
            validity: s.validity,
            diagnosis: s.diagnosis,
            spectrum_order: vf(s.spectrum_order),
            spectrum_amp: vf(s.spectrum_amp),
            final_state: vf(s.final_state),
        })
    }
}

impl Journal {
    /// Opens (or creates) the journal at `path` for the sweep identified by
    /// `sweep_id`, loading the finished points. Fails if the journal belongs to
    /// a different sweep (other model or settings).
    pub fn open(path: &Path, sweep_id: &str) -> Result<Journal> {
        let io = |e: std::io::Error| Error::runtime(format!("{}: {e}", path.display()));
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let mut done = BTreeMap::new();
        // end of the last complete (newline-terminated) line: a killed
        // process leaves at most one cut line after it, which is dropped
        let mut good_len: u64 = 0;
        let mut bad_lines: Vec<usize> = Vec::new();
        if path.exists() {
            let mut reader = BufReader::new(File::open(path).map_err(io)?);
            let mut line = Vec::new();
            let mut number = 0;
            loop {
                line.clear();
                let n = reader.read_until(b'\n', &mut line).map_err(io)?;
                if n == 0 || line.last() != Some(&b'\n') {
                    break;
                }
                number += 1;
                good_len += n as u64;
                // a complete line that does not parse (two writers spliced
                // into one line) is skipped and reported; the lines after
                // it are kept
                let Ok(parsed) = serde_json::from_slice::<Line>(&line[..n - 1]) else {
                    bad_lines.push(number);
                    continue;
                };
                if parsed.sweep != sweep_id {
                    return Err(Error::input(format!(
                        "{}: this output folder holds a different sweep (other model, parameters or settings); use a new --out folder or delete it",
                        path.display()
                    )));
                }
                let shadow: Shadow = serde_json::from_value(parsed.record)
                    .map_err(|e| Error::runtime(format!("{}: bad record: {e}", path.display())))?;
                let rec = PointRecord::try_from(shadow)
                    .map_err(|e| Error::runtime(format!("{}: {e}", path.display())))?;
                done.insert(rec.index, rec);
            }
        }
        let skipped = (!bad_lines.is_empty()).then(|| {
            format!(
                "warning [journal]: {}: {} line(s) do not parse and were skipped (line {}); the {} points of the other lines are kept, the skipped ones will be run again",
                path.display(),
                bad_lines.len(),
                bad_lines
                    .iter()
                    .take(5)
                    .map(|n| n.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                done.len()
            )
        });
        let file = OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(path)
            .map_err(io)?;
        // Drop a partial last line left by a killed process.
        file.set_len(good_len).map_err(io)?;
        let mut file = file;
        use std::io::Seek;
        file.seek(std::io::SeekFrom::End(0)).map_err(io)?;
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            done,
            skipped,
        })
    }

    /// The warning for complete lines that did not parse and were skipped
    /// at open time (their points run again), if any: for the caller to
    /// show (`warning [journal]: …`).
    pub fn skipped_warning(&self) -> Option<&str> {
        self.skipped.as_deref()
    }

    /// Finished points read at open time.
    pub fn done(&self) -> &BTreeMap<usize, PointRecord> {
        &self.done
    }

    /// Appends one finished point (whole line, then fsync).
    pub fn append(&self, sweep_id: &str, record: &PointRecord) -> Result<()> {
        let line = Line {
            sweep: sweep_id.to_string(),
            record: encode(record)?,
        };
        let mut text =
            serde_json::to_string(&line).map_err(|e| Error::runtime(format!("journal: {e}")))?;
        text.push('\n');
        let io = |e: std::io::Error| Error::runtime(format!("{}: {e}", self.path.display()));
        let mut f = self
            .file
            .lock()
            .map_err(|_| Error::runtime("journal lock poisoned"))?;
        f.write_all(text.as_bytes()).map_err(io)?;
        f.sync_data().map_err(io)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::record::PointStatus;

    #[test]
    fn survives_a_cut_last_line_and_keeps_floats_exact() {
        let dir = std::env::temp_dir().join(format!("rotordyn-journal-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let path = dir.join("journal.jsonl");
        let mut r = PointRecord::failed(3, vec![0.1 + 0.2, 1e-300], PointStatus::Ok, String::new());
        r.poincare = vec![std::f64::consts::PI, -0.0, 5e-324];
        {
            let j = Journal::open(&path, "id").unwrap();
            j.append("id", &r).unwrap();
            let mut r2 = r.clone();
            r2.index = 4;
            j.append("id", &r2).unwrap();
        }
        // Simulate a kill in the middle of the second line.
        let bytes = std::fs::read(&path).unwrap();
        let first_end = bytes.iter().position(|&b| b == b'\n').unwrap() + 1;
        std::fs::write(&path, &bytes[..first_end + 10]).unwrap();
        let j = Journal::open(&path, "id").unwrap();
        assert_eq!(j.done().len(), 1);
        // a cut last line is a killed writer's, not a skipped line
        assert!(j.skipped_warning().is_none());
        let back = &j.done()[&3];
        assert_eq!(back.values[0].to_bits(), (0.1f64 + 0.2).to_bits());
        assert_eq!(back.poincare[2].to_bits(), 5e-324f64.to_bits());
        assert!(back.k_01.is_nan());
        assert_eq!(std::fs::metadata(&path).unwrap().len() as usize, first_end);
        assert!(Journal::open(&path, "other").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_spliced_line_is_skipped_and_the_lines_after_it_are_kept() {
        let dir =
            std::env::temp_dir().join(format!("rotordyn-journal-splice-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let path = dir.join("journal.jsonl");
        {
            let j = Journal::open(&path, "id").unwrap();
            for i in 0..4 {
                let r = PointRecord::failed(i, vec![i as f64], PointStatus::Ok, String::new());
                j.append("id", &r).unwrap();
            }
        }
        // two writers: line 2 spliced into the middle of line 1
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let spliced = format!("{}{}", &lines[1][..20], lines[2]);
        let broken = format!("{}\n{spliced}\n{}\n{}", lines[0], lines[3], &lines[3][..10]);
        std::fs::write(&path, &broken).unwrap();
        let j = Journal::open(&path, "id").unwrap();
        let warning = j.skipped_warning().unwrap();
        assert!(
            warning.contains("1 line(s)") && warning.contains("line 2"),
            "{warning}"
        );
        let kept: Vec<usize> = j.done().keys().copied().collect();
        assert_eq!(kept, vec![0, 3], "the point after the spliced line is lost");
        // only the cut last line is dropped
        let len = std::fs::metadata(&path).unwrap().len() as usize;
        assert_eq!(len, broken.len() - 10);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
