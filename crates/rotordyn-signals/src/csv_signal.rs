//! Measured signals from CSV files.
//!
//! Format: a header line with column names, then one row per sample, numeric cells
//! (comma separated by default; blank lines and lines starting with `#` are
//! skipped). Column choice:
//!
//! - time: the column named by [`CsvOptions::time_column`], else the first column
//!   whose header names a time axis ([`time_header`]): `time` (any case) or `t`,
//!   alone or with a unit as `time_s`, `t [s]`, `Time (s)`, `time [ms]` — s, ms,
//!   µs (`us`), ns or min, converted to seconds; `time` with any other unit in
//!   brackets is an error naming it. The time must increase strictly and
//!   uniformly (each step within 1 % of the mean step), and gives
//!   f_s = (N − 1)/(t_{N−1} − t_0). Without a time column, [`CsvOptions::fs_hz`]
//!   is required; when both exist `fs_hz` wins.
//! - signals: the named x/y columns, else columns named `x` and `y`, else the first
//!   numeric column (numeric in the first data row) and its partner (`node4.y [m]`
//!   for `node4.x [m]`, as in a run's `probes.csv`) or the next numeric column,
//!   leaving out the tachometer column and every column with a time header. y is
//!   optional (a single-channel record). A time column is never a signal: naming
//!   it as x or y is an error.
//! - tachometer / key-phasor (optional, named): a pulse train with one rising edge
//!   per revolution; the edges ([`crate::poincare::tach_instants`]) give the
//!   once-per-revolution instants and the mean running speed. Otherwise the running
//!   speed comes from [`CsvOptions::rev_hz`] (may be absent: then no revolution check).
//!
//! Errors carry the 1-based line (header = line 1) and 1-based column: ragged rows,
//! non-numeric cells in a used column, empty input, missing named column, bad time
//! axis, f_s ≤ 0, and a record shorter than `min_revolutions` (default 2).

use crate::error::{Result, SignalError};
use crate::poincare::{phased_instants, tach_instants, uniform_instants};
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::Path;

/// Options of [`read_signal_csv`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CsvOptions {
    /// Name of the x column (None: `x` or the first numeric signal column).
    pub x_column: Option<String>,
    /// Name of the y column (None: `y` or the second numeric signal column).
    pub y_column: Option<String>,
    /// Name of the time column (None: the first time header, see [`time_header`]);
    /// in seconds unless its header carries a unit (`time [ms]`).
    pub time_column: Option<String>,
    /// Name of the tachometer column (None: no tachometer).
    pub tach_column: Option<String>,
    /// Sampling frequency, Hz (required without a time column).
    pub fs_hz: Option<f64>,
    /// Running speed, Hz (used without a tachometer).
    pub rev_hz: Option<f64>,
    /// Tachometer threshold (None: midpoint of its range).
    pub tach_threshold: Option<f64>,
    /// Field delimiter (default b',').
    pub delimiter: u8,
    /// Minimum number of revolutions in the record (default 2).
    pub min_revolutions: usize,
}

impl Default for CsvOptions {
    fn default() -> Self {
        Self {
            x_column: None,
            y_column: None,
            time_column: None,
            tach_column: None,
            fs_hz: None,
            rev_hz: None,
            tach_threshold: None,
            delimiter: b',',
            min_revolutions: 2,
        }
    }
}

/// A measured record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalTable {
    /// Header names as read.
    pub headers: Vec<String>,
    /// Name of the x column.
    pub x_name: String,
    /// x samples, signal units.
    pub x: Vec<f64>,
    /// Name of the y column, if any.
    pub y_name: Option<String>,
    /// y samples, if any.
    pub y: Option<Vec<f64>>,
    /// Time column, s, if any.
    pub time_s: Option<Vec<f64>>,
    /// Sampling frequency, Hz.
    pub fs_hz: f64,
    /// Tachometer rising edges, s from the first sample, if a tachometer was read.
    pub tach_edges_s: Option<Vec<f64>>,
    /// Running speed, Hz (mean over the tachometer edges, or as given).
    pub rev_hz: Option<f64>,
    /// Number of revolutions covered (complete revolutions between edges with a
    /// tachometer, N f_rev / f_s otherwise).
    pub revolutions: Option<f64>,
}

impl SignalTable {
    /// Once-per-revolution instants (s from the first sample) at shaft phase `phase` ∈
    /// [0, 1) revolutions: between tachometer edges when available, else uniform at the
    /// given running speed from t = 0. Empty when the running speed is unknown.
    pub fn revolution_instants(&self, phase: f64) -> Vec<f64> {
        if let Some(e) = &self.tach_edges_s {
            return phased_instants(e, phase);
        }
        match self.rev_hz {
            Some(r) => {
                uniform_instants(self.x.len(), self.fs_hz, r, 0.0, phase).unwrap_or_default()
            }
            None => Vec::new(),
        }
    }
}

/// What a column header says about time: `None` when it does not name a time axis;
/// `Some(Ok(scale))` when it does, `scale` being seconds per unit of its values;
/// `Some(Err(unit))` when it is `time` with a unit in brackets or parentheses that is
/// not a time unit (`time [h]`: an error to report, not a signal to analyse).
///
/// Time axes are `time` (case-insensitive) and `t` (lower case: `T` is often a
/// temperature or a torque), alone (seconds) or with a unit: `t [s]`, `Time (s)`,
/// `time [ms]`, `t (us)`, or `time_s`, `t_ms` (after an underscore known units only:
/// `t_1` is not time). Units: `s`, `sec`, `seconds`; `ms`; `us`, `µs`, `μs`; `ns`;
/// `min`. `t [°C]` is not a time axis.
///
/// ```
/// use rotordyn_signals::csv_signal::time_header;
/// assert_eq!(time_header("t [s]"), Some(Ok(1.0)));
/// assert_eq!(time_header("Time (ms)"), Some(Ok(1e-3)));
/// assert_eq!(time_header("time_s"), Some(Ok(1.0)));
/// assert_eq!(time_header("time [h]"), Some(Err("h".to_string())));
/// assert_eq!(time_header("node4.x [m]"), None);
/// assert_eq!(time_header("T [°C]"), None);
/// assert_eq!(time_header("t_1"), None);
/// ```
pub fn time_header(header: &str) -> Option<std::result::Result<f64, String>> {
    let h = header.trim();
    let is_time = |b: &str| b.trim().eq_ignore_ascii_case("time");
    let is_base = |b: &str| is_time(b) || b.trim() == "t";
    let scale = |u: &str| -> Option<f64> {
        match u.trim() {
            "s" | "sec" | "secs" | "second" | "seconds" => Some(1.0),
            "ms" | "msec" => Some(1e-3),
            "us" | "µs" | "μs" | "usec" => Some(1e-6),
            "ns" => Some(1e-9),
            "min" => Some(60.0),
            _ => None,
        }
    };
    if is_base(h) {
        return Some(Ok(1.0));
    }
    // `base [unit]`, `base (unit)`: an explicit unit
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let (Some(i), true) = (h.find(open), h.ends_with(close)) {
            let base = &h[..i];
            let unit = &h[i + open.len_utf8()..h.len() - close.len_utf8()];
            return match scale(unit) {
                Some(k) if is_base(base) => Some(Ok(k)),
                None if is_time(base) => Some(Err(unit.trim().to_string())),
                _ => None,
            };
        }
    }
    // `base_unit`: known units only
    let (b, u) = h.split_once('_')?;
    scale(u).filter(|_| is_base(b)).map(Ok)
}

/// `node4.y [m]` for `node4.x [m]` (the `.x` that ends the name before an optional
/// unit); `None` for any other header.
fn partner_y(x: &str) -> Option<String> {
    let name_end = x.find([' ', '[', '(']).unwrap_or(x.len());
    let name = &x[..name_end];
    let stem = name.strip_suffix(".x")?;
    Some(format!("{stem}.y{}", &x[name_end..]))
}

fn find_column(headers: &[String], name: &str) -> Result<usize> {
    headers
        .iter()
        .position(|h| h == name)
        .or_else(|| headers.iter().position(|h| h.eq_ignore_ascii_case(name)))
        .ok_or_else(|| SignalError::CsvMissingColumn {
            name: name.to_string(),
            available: headers.join(", "),
        })
}

fn parse_cell(cell: &str, line: u64, col: usize, headers: &[String]) -> Result<f64> {
    match cell.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(SignalError::CsvNotNumeric {
            line,
            column: col + 1,
            name: headers.get(col).cloned().unwrap_or_default(),
            value: cell.to_string(),
        }),
    }
}

/// Reads a measured record from a CSV file at `path`. See [`read_signal_csv`].
pub fn read_signal_csv_path(path: impl AsRef<Path>, opts: &CsvOptions) -> Result<SignalTable> {
    let f = std::fs::File::open(path.as_ref()).map_err(|e| SignalError::CsvIo {
        line: None,
        message: format!("{}: {e}", path.as_ref().display()),
    })?;
    read_signal_csv(f, opts)
}

/// Reads a measured record from any reader (see module doc for format, column choice
/// and errors).
pub fn read_signal_csv<R: Read>(reader: R, opts: &CsvOptions) -> Result<SignalTable> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .delimiter(opts.delimiter)
        .from_reader(reader);
    let io_err = |e: csv::Error| SignalError::CsvIo {
        line: e.position().map(|p| p.line()),
        message: e.to_string(),
    };
    let headers: Vec<String> = rdr
        .headers()
        .map_err(io_err)?
        .iter()
        .map(str::to_string)
        .collect();
    if headers.is_empty() || headers.iter().all(|h| h.is_empty()) {
        return Err(SignalError::CsvEmpty {
            detail: "no header line",
        });
    }
    for (j, h) in headers.iter().enumerate() {
        if let Some(i) = headers[..j]
            .iter()
            .position(|g| !h.is_empty() && g.trim().eq_ignore_ascii_case(h.trim()))
        {
            return Err(SignalError::CsvDuplicateColumn {
                name: h.clone(),
                first: i + 1,
                second: j + 1,
            });
        }
    }
    let mut rows: Vec<(u64, csv::StringRecord)> = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(io_err)?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        if rec.len() != headers.len() {
            return Err(SignalError::CsvRagged {
                line,
                expected: headers.len(),
                found: rec.len(),
            });
        }
        rows.push((line, rec));
    }
    let Some((first_line, first)) = rows.first() else {
        return Err(SignalError::CsvEmpty {
            detail: "header but no data rows",
        });
    };
    let bad_unit = |c: usize, unit: String| SignalError::CsvTimeUnit {
        column: c + 1,
        name: headers[c].clone(),
        unit,
    };
    let time_like: Vec<bool> = headers.iter().map(|h| time_header(h).is_some()).collect();
    let (time_col, time_scale) = match &opts.time_column {
        Some(n) => {
            let c = find_column(&headers, n)?;
            match time_header(&headers[c]) {
                Some(Err(u)) => return Err(bad_unit(c, u)),
                Some(Ok(scale)) => (Some(c), scale),
                None => (Some(c), 1.0), // named as time: seconds
            }
        }
        None => match headers
            .iter()
            .enumerate()
            .find_map(|(c, h)| time_header(h).map(|r| (c, r)))
        {
            Some((c, Ok(scale))) => (Some(c), scale),
            Some((c, Err(u))) => return Err(bad_unit(c, u)),
            None => (None, 1.0),
        },
    };
    let tach_col = opts
        .tach_column
        .as_deref()
        .map(|n| find_column(&headers, n))
        .transpose()?;
    // a time axis is never a signal
    let not_time = |c: usize, role: &'static str| -> Result<usize> {
        if Some(c) == time_col || time_like[c] {
            return Err(SignalError::CsvTimeAsSignal {
                role,
                column: c + 1,
                name: headers[c].clone(),
            });
        }
        Ok(c)
    };
    let numeric_signal_cols: Vec<usize> = (0..headers.len())
        .filter(|&c| Some(c) != time_col && !time_like[c] && Some(c) != tach_col)
        .filter(|&c| {
            first
                .get(c)
                .is_some_and(|s| s.trim().parse::<f64>().is_ok_and(f64::is_finite))
        })
        .collect();
    let named = |n: &str| headers.iter().position(|h| h.eq_ignore_ascii_case(n));
    let x_col = match &opts.x_column {
        Some(n) => not_time(find_column(&headers, n)?, "x")?,
        None => match named("x").or_else(|| numeric_signal_cols.first().copied()) {
            Some(c) => c,
            None => {
                // name the offending cell of the first row, if any
                if let Some(c) = (0..headers.len())
                    .find(|&c| Some(c) != time_col && !time_like[c] && Some(c) != tach_col)
                {
                    parse_cell(first.get(c).unwrap_or(""), *first_line, c, &headers)?;
                }
                return Err(SignalError::CsvNoSignal {
                    detail: format!(
                        "no numeric signal column besides time/tachometer (line 1 has: {})",
                        headers.join(", ")
                    ),
                });
            }
        },
    };
    let y_col = match &opts.y_column {
        Some(n) => Some(not_time(find_column(&headers, n)?, "y")?),
        None => named("y")
            .filter(|&c| c != x_col)
            .or_else(|| {
                // the partner of `probe.x [unit]` is `probe.y [unit]` (a run's probes)
                let partner = partner_y(&headers[x_col])?;
                headers
                    .iter()
                    .position(|h| *h == partner)
                    .filter(|c| numeric_signal_cols.contains(c))
            })
            .or_else(|| numeric_signal_cols.iter().copied().find(|&c| c != x_col)),
    };
    let n = rows.len();
    let mut x = Vec::with_capacity(n);
    let mut y = y_col.map(|_| Vec::with_capacity(n));
    let mut t = time_col.map(|_| Vec::with_capacity(n));
    let mut tach = tach_col.map(|_| Vec::with_capacity(n));
    for (line, rec) in &rows {
        let cell = |c: usize| parse_cell(rec.get(c).unwrap_or(""), *line, c, &headers);
        x.push(cell(x_col)?);
        if let (Some(c), Some(v)) = (y_col, y.as_mut()) {
            v.push(cell(c)?);
        }
        if let (Some(c), Some(v)) = (time_col, t.as_mut()) {
            v.push(cell(c)? * time_scale);
        }
        if let (Some(c), Some(v)) = (tach_col, tach.as_mut()) {
            v.push(cell(c)?);
        }
    }
    // sampling frequency
    let fs_hz = match (opts.fs_hz, &t, time_col) {
        (Some(fs), _, _) => fs,
        (None, Some(tv), Some(tc)) => {
            if tv.len() < 2 {
                return Err(SignalError::TooShort {
                    what: "CSV record (time axis)",
                    found: tv.len(),
                    needed: 2,
                });
            }
            let mean_dt = (tv[tv.len() - 1] - tv[0]) / (tv.len() - 1) as f64;
            let not_increasing = (1..tv.len()).find(|&i| tv[i] <= tv[i - 1]);
            let non_uniform =
                (1..tv.len()).find(|&i| ((tv[i] - tv[i - 1]) - mean_dt).abs() > 0.01 * mean_dt);
            if let Some(i) = not_increasing.or(non_uniform) {
                let dt = tv[i] - tv[i - 1];
                let bad = if dt <= 0.0 {
                    Some(format!(
                        "time does not increase ({} after {}): f_s would be ≤ 0",
                        tv[i],
                        tv[i - 1]
                    ))
                } else {
                    Some(format!(
                        "non-uniform sampling: step {dt:e} s vs mean {mean_dt:e} s"
                    ))
                };
                if let Some(detail) = bad {
                    return Err(SignalError::CsvBadTime {
                        line: rows[i].0,
                        column: tc + 1,
                        name: headers[tc].clone(),
                        detail,
                    });
                }
            }
            1.0 / mean_dt
        }
        _ => {
            return Err(SignalError::CsvNoTime {
                columns: headers.join(", "),
            })
        }
    };
    if !(fs_hz.is_finite() && fs_hz > 0.0) {
        return Err(SignalError::InvalidArgument {
            name: "fs_hz",
            value: fs_hz,
            allowed: "finite and > 0",
        });
    }
    let min_revs = opts.min_revolutions;
    let (tach_edges_s, rev_hz, revolutions) = match &tach {
        Some(tv) => {
            let edges = tach_instants(tv, fs_hz, opts.tach_threshold)?;
            let revs = edges.len().saturating_sub(1);
            if revs < min_revs.max(1) {
                return Err(SignalError::TooFewRevolutions {
                    revolutions: revs as f64,
                    needed: min_revs,
                });
            }
            let r = revs as f64 / (edges[revs] - edges[0]);
            (Some(edges), Some(r), Some(revs as f64))
        }
        None => match opts.rev_hz {
            Some(r) => {
                if !(r.is_finite() && r > 0.0) {
                    return Err(SignalError::InvalidArgument {
                        name: "rev_hz",
                        value: r,
                        allowed: "finite and > 0",
                    });
                }
                let revs = n as f64 * r / fs_hz;
                if revs < min_revs as f64 {
                    return Err(SignalError::TooFewRevolutions {
                        revolutions: revs,
                        needed: min_revs,
                    });
                }
                (None, Some(r), Some(revs))
            }
            None => (None, None, None),
        },
    };
    Ok(SignalTable {
        x_name: headers[x_col].clone(),
        y_name: y_col.map(|c| headers[c].clone()),
        headers,
        x,
        y,
        time_s: t,
        fs_hz,
        tach_edges_s,
        rev_hz,
        revolutions,
    })
}
