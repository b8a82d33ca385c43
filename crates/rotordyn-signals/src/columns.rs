//! Column choice and record checks shared by every signal file format (CSV,
//! Parquet, `.npy`): which columns are time, x, y and tachometer (see
//! [`crate::csv_signal`] for the rules), then the sampling rate from the time
//! axis and the revolutions from the tachometer or the running speed.
//!
//! Errors are the CSV variants of [`SignalError`]; the column formats turn
//! them into [`SignalError::ColumnInput`] with [`for_columns`] (rows instead
//! of lines).

use crate::csv_signal::{time_header, CsvOptions, SignalTable};
use crate::error::{Result, SignalError};
use crate::poincare::tach_instants;

/// The columns a record uses (0-based indices into the headers).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Choice {
    pub x: usize,
    pub y: Option<usize>,
    pub time: Option<usize>,
    /// Seconds per unit of the time column's values.
    pub time_scale: f64,
    pub tach: Option<usize>,
}

/// The used columns' samples, in the order of the rows (time already in s).
pub(crate) struct Samples {
    pub x: Vec<f64>,
    pub y: Option<Vec<f64>>,
    pub t: Option<Vec<f64>>,
    pub tach: Option<Vec<f64>>,
}

/// Empty header line and duplicate names (case-insensitive, trimmed).
pub(crate) fn check_headers(headers: &[String]) -> Result<()> {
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
    Ok(())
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

/// `node4.y [m]` for `node4.x [m]` (the `.x` that ends the name before an optional
/// unit); `None` for any other header.
fn partner_y(x: &str) -> Option<String> {
    let name_end = x.find([' ', '[', '(']).unwrap_or(x.len());
    let name = &x[..name_end];
    let stem = name.strip_suffix(".x")?;
    Some(format!("{stem}.y{}", &x[name_end..]))
}

/// Chooses the columns. `first_numeric(c)`: the first row's value of column
/// `c` is a finite number; `first_cell_error(c)`: the error naming that
/// cell when it is not (used when no signal column is numeric).
pub(crate) fn choose(
    headers: &[String],
    first_numeric: &dyn Fn(usize) -> bool,
    first_cell_error: &dyn Fn(usize) -> Result<()>,
    opts: &CsvOptions,
) -> Result<Choice> {
    let bad_unit = |c: usize, unit: String| SignalError::CsvTimeUnit {
        column: c + 1,
        name: headers[c].clone(),
        unit,
    };
    let time_like: Vec<bool> = headers.iter().map(|h| time_header(h).is_some()).collect();
    let (time_col, time_scale) = match &opts.time_column {
        Some(n) => {
            let c = find_column(headers, n)?;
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
        .map(|n| find_column(headers, n))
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
        .filter(|&c| first_numeric(c))
        .collect();
    let named = |n: &str| headers.iter().position(|h| h.eq_ignore_ascii_case(n));
    let x_col = match &opts.x_column {
        Some(n) => not_time(find_column(headers, n)?, "x")?,
        None => match named("x").or_else(|| numeric_signal_cols.first().copied()) {
            Some(c) => c,
            None => {
                // name the offending cell of the first row, if any
                if let Some(c) = (0..headers.len())
                    .find(|&c| Some(c) != time_col && !time_like[c] && Some(c) != tach_col)
                {
                    first_cell_error(c)?;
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
        Some(n) => Some(not_time(find_column(headers, n)?, "y")?),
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
    Ok(Choice {
        x: x_col,
        y: y_col,
        time: time_col,
        time_scale,
        tach: tach_col,
    })
}

/// The record from its samples: f_s from the time axis (strictly increasing,
/// each step within 1 % of the mean) unless given, the tachometer edges or the
/// given running speed, and the revolution count checked against
/// `opts.min_revolutions`. `line_of(i)`: the line (CSV) or row of sample `i`,
/// for errors.
pub(crate) fn finish(
    headers: Vec<String>,
    ch: &Choice,
    mut s: Samples,
    line_of: &dyn Fn(usize) -> u64,
    opts: &CsvOptions,
) -> Result<SignalTable> {
    let n = s.x.len();
    let mut filled = fill_gaps(&mut s.x, ch.x, &headers, line_of, opts.max_gap)?;
    if let (Some(y), Some(c)) = (s.y.as_mut(), ch.y) {
        let fy = fill_gaps(y, c, &headers, line_of, opts.max_gap)?;
        filled = (filled.0 + fy.0, filled.1 + fy.1);
    }
    let fs_hz = match (opts.fs_hz, &s.t, ch.time) {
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
                let detail = if dt <= 0.0 {
                    format!(
                        "time does not increase ({} after {}): f_s would be ≤ 0",
                        tv[i],
                        tv[i - 1]
                    )
                } else {
                    format!("non-uniform sampling: step {dt:e} s vs mean {mean_dt:e} s")
                };
                return Err(SignalError::CsvBadTime {
                    line: line_of(i),
                    column: tc + 1,
                    name: headers[tc].clone(),
                    detail,
                });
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
    let (tach_edges_s, rev_hz, revolutions) = match &s.tach {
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
        x_name: headers[ch.x].clone(),
        y_name: ch.y.map(|c| headers[c].clone()),
        headers,
        x: s.x,
        y: s.y,
        time_s: s.t,
        fs_hz,
        tach_edges_s,
        rev_hz,
        revolutions,
        filled,
    })
}

/// Fills each run of NaN samples of `v` (at most `max_gap` long, inside the
/// record) by linear interpolation between its neighbours; (samples, gaps)
/// filled. Errors name the line of the run's first sample.
fn fill_gaps(
    v: &mut [f64],
    column: usize,
    headers: &[String],
    line_of: &dyn Fn(usize) -> u64,
    max_gap: usize,
) -> Result<(usize, usize)> {
    let (mut samples, mut gaps, mut i) = (0, 0, 0);
    while i < v.len() {
        if !v[i].is_nan() {
            i += 1;
            continue;
        }
        let end = (i..v.len()).find(|&k| !v[k].is_nan()).unwrap_or(v.len());
        let len = end - i;
        let where_ = if i == 0 {
            Some("at the record's start")
        } else if end == v.len() {
            Some("at the record's end")
        } else {
            None
        };
        if len > max_gap || where_.is_some() {
            return Err(SignalError::CsvGap {
                line: line_of(i),
                column: column + 1,
                name: headers[column].clone(),
                detail: match where_ {
                    Some(w) => format!(
                        "{len} missing sample(s) {w} cannot be interpolated; cut them from the record"
                    ),
                    None => format!(
                        "{len} missing sample(s) in a row, more than --fill-gaps {max_gap} fills"
                    ),
                },
            });
        }
        let (a, b) = (v[i - 1], v[end]);
        for k in i..end {
            let s = (k + 1 - i) as f64 / (len + 1) as f64;
            v[k] = a + s * (b - a);
        }
        samples += len;
        gaps += 1;
        i = end;
    }
    Ok((samples, gaps))
}

/// A CSV-worded error of the shared checks, reworded for a column format
/// (`Parquet`, `.npy`): rows (0-based, as pandas and NumPy count them)
/// instead of lines; other errors pass unchanged.
pub(crate) fn for_columns(format: &'static str, e: SignalError) -> SignalError {
    let message = match e {
        SignalError::CsvEmpty { detail } => format!("input is empty: {detail}"),
        SignalError::CsvNotNumeric {
            line,
            column,
            name,
            value,
        } => format!("row {line}, column {column} ('{name}'): {value} is not a finite number"),
        SignalError::CsvMissingColumn { name, available } => {
            format!("no column named '{name}' (columns: {available})")
        }
        SignalError::CsvDuplicateColumn {
            name,
            first,
            second,
        } => format!("columns {first} and {second}: duplicate column name '{name}'"),
        SignalError::CsvNoSignal { detail } => detail.replace("line 1 has", "columns"),
        SignalError::CsvNoTime { columns } => format!(
            "no time column (a name such as `time`, `t [s]` or `time [ms]`) among: {columns}; \
             give the sampling rate (--fs HZ) or name the time column (--time COL)"
        ),
        SignalError::CsvTimeUnit { column, name, unit } => format!(
            "column {column} ('{name}'): unit `{unit}` is not a time unit \
             (allowed: s, ms, us or µs, ns, min)"
        ),
        SignalError::CsvTimeAsSignal { role, column, name } => format!(
            "column {column} ('{name}') is a time axis and cannot be the {role} signal; \
             choose another column"
        ),
        SignalError::CsvBadTime {
            line,
            column,
            name,
            detail,
        }
        | SignalError::CsvGap {
            line,
            column,
            name,
            detail,
        } => format!("row {line}, column {column} ('{name}'): {detail}"),
        other => return other,
    };
    SignalError::ColumnInput { format, message }
}
