//! Parsing of value ranges given on the command line.
//!
//! Forms (values in the flag's unit, e.g. rpm):
//! - `a:b:step` — a, a+step, … up to b inclusive (step > 0; b within 1e-9·step
//!   counts as reached);
//! - `a:b:N:log` — N log-spaced values from a to b (a, b > 0, N ≥ 2);
//! - `a:b:N:lin` — N evenly spaced values from a to b inclusive;
//! - `v1,v2,…` — an explicit list; a single number is a one-value list.

use crate::error::{CliError, CliResult};

fn num(s: &str, what: &str, text: &str) -> CliResult<f64> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| CliError::input(format!("{what} `{text}`: `{s}` is not a number")))?;
    if !v.is_finite() {
        return Err(CliError::input(format!(
            "{what} `{text}`: `{s}` is not finite"
        )));
    }
    Ok(v)
}

/// Parses a range or list of spin speeds (rpm), each with |speed| <=
/// [`crate::flags::MAX_SPEED_RPM`]; `what` names the flag.
pub fn parse_speeds(text: &str, what: &str) -> CliResult<Vec<f64>> {
    let v = parse_range(text, what)?;
    let max = crate::flags::MAX_SPEED_RPM;
    if let Some(s) = v.iter().find(|s| s.abs() > max) {
        return Err(CliError::input(format!(
            "{what} `{text}`: speed {} rpm: must have |speed| <= {max:e} rpm",
            rotordyn_model::fmt_num(*s)
        )));
    }
    Ok(v)
}

/// Parses a range or list; `what` names the flag for error messages.
pub fn parse_range(text: &str, what: &str) -> CliResult<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    let bad = |msg: &str| {
        CliError::input(format!(
            "{what} `{text}`: {msg} (forms: a:b:step, a:b:N:log, a:b:N:lin, v1,v2,...)"
        ))
    };
    match parts.len() {
        1 => text.split(',').map(|s| num(s, what, text)).collect(),
        3 => {
            let (a, b, step) = (
                num(parts[0], what, text)?,
                num(parts[1], what, text)?,
                num(parts[2], what, text)?,
            );
            if step <= 0.0 {
                return Err(bad("step must be > 0"));
            }
            if b < a {
                return Err(bad("end must be ≥ start"));
            }
            // counted in f64: (b − a)/step can exceed usize (0:1e300:10) or be
            // infinite (b − a overflows); a, b, step are finite, so not NaN
            let intervals = ((b - a) / step + 1e-9).floor();
            if intervals >= 10_000_000.0 {
                return Err(bad("more than 10 million values"));
            }
            let n = intervals as usize + 1;
            Ok(stepped(parts[0], parts[2], a, step, n))
        }
        4 => {
            let (a, b) = (num(parts[0], what, text)?, num(parts[1], what, text)?);
            let n: usize = parts[2]
                .trim()
                .parse()
                .map_err(|_| bad("N must be a whole number ≥ 2"))?;
            if n < 2 {
                return Err(bad("N must be ≥ 2"));
            }
            match parts[3].trim() {
                "log" => {
                    if a <= 0.0 || b <= 0.0 {
                        return Err(bad("log ranges need start and end > 0"));
                    }
                    Ok(log_spaced(a, b, n))
                }
                "lin" => Ok((0..n)
                    .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
                    .collect()),
                other => Err(bad(&format!("unknown spacing `{other}`"))),
            }
        }
        _ => Err(bad("wrong number of `:` fields")),
    }
}

/// Decimal places of a number written in plain decimal form (`0.25` → 2,
/// `10` → 0); None for an exponent form or more than 15 places.
fn decimals(text: &str) -> Option<u32> {
    let t = text.trim();
    if t.contains(['e', 'E']) {
        return None;
    }
    let d = t.split_once('.').map_or(0, |(_, f)| f.len()) as u32;
    (d <= 15).then_some(d)
}

/// `a, a + step, …` (n values). When `a` and `step` are plain decimals
/// with d places and a·10^d, step·10^d and the last value·10^d are
/// integers below 2^53, each value is the integer (A + S·i) divided by 10^d:
/// the nearest double to the decimal value, so `0:1:0.1` gives 0.3, not
/// 0.30000000000000004 (a + i·step accumulates the error of step). Else
/// a + step·i.
fn stepped(a_text: &str, step_text: &str, a: f64, step: f64, n: usize) -> Vec<f64> {
    let exact = decimals(a_text)
        .zip(decimals(step_text))
        .map(|(x, y)| x.max(y))
        .and_then(|d| {
            let scale = 10f64.powi(d as i32);
            let (big_a, big_s) = ((a * scale).round(), (step * scale).round());
            let last = big_a + big_s * (n.saturating_sub(1)) as f64;
            let limit = 2f64.powi(53);
            (big_a.abs() < limit && big_s < limit && last.abs() < limit)
                .then_some((big_a, big_s, scale))
        });
    match exact {
        Some((big_a, big_s, scale)) => (0..n).map(|i| (big_a + big_s * i as f64) / scale).collect(),
        None => (0..n).map(|i| a + step * i as f64).collect(),
    }
}

/// n log-spaced values from a to b: a and b exactly, whole powers of ten
/// exactly (`1e5:1e8:4:log` is 1e5, 1e6, 1e7, 1e8), the others
/// 10^(log10 a + (log10 b − log10 a)·i/(n − 1)).
fn log_spaced(a: f64, b: f64, n: usize) -> Vec<f64> {
    let (la, lb) = (a.log10(), b.log10());
    (0..n)
        .map(|i| {
            if i == 0 {
                return a;
            }
            if i == n - 1 {
                return b;
            }
            let e = la + (lb - la) * i as f64 / (n - 1) as f64;
            let k = e.round();
            if (e - k).abs() < 1e-12 && k.abs() < 300.0 {
                format!("1e{k}").parse().unwrap_or(10f64.powf(e))
            } else {
                10f64.powf(e)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_ranges_and_speeds_are_errors_not_overflows() {
        assert!(parse_range("0:1e300:10", "--speeds").is_err());
        assert!(parse_range("0:1e300:1e299", "--speeds").is_ok());
        let e = parse_speeds("0,1e300", "--speeds").unwrap_err();
        assert!(e.message.contains("speed 1e300 rpm"), "{}", e.message);
        assert_eq!(
            parse_speeds("-100,0", "--speeds").unwrap(),
            vec![-100.0, 0.0]
        );
    }

    #[test]
    fn forms() {
        assert_eq!(
            parse_range("0:10:5", "--speeds").unwrap(),
            vec![0.0, 5.0, 10.0]
        );
        assert_eq!(parse_range("0:0.3:0.1", "s").unwrap().len(), 4);
        assert_eq!(parse_range("1,2.5", "s").unwrap(), vec![1.0, 2.5]);
        assert_eq!(parse_range("0:1:3:lin", "s").unwrap(), vec![0.0, 0.5, 1.0]);
        // values are the decimals written, not accumulated steps
        let t = parse_range("0:1:0.1", "s").unwrap();
        let want: Vec<f64> = (0..=10)
            .map(|i| format!("0.{i}").parse().unwrap())
            .collect();
        assert_eq!(&t[..10], &want[..10]);
        assert_eq!(t[10], 1.0);
        assert_eq!(
            parse_range("1000:2000:250", "s").unwrap(),
            vec![1000.0, 1250.0, 1500.0, 1750.0, 2000.0]
        );
        assert_eq!(
            parse_range("1e5:1e8:4:log", "s").unwrap(),
            vec![1e5, 1e6, 1e7, 1e8]
        );
        assert_eq!(parse_range("2e5:8e7:3:log", "s").unwrap()[2], 8e7);
        for bad in [
            "0:10:-1",
            "10:0:1",
            "a:1:1",
            "1:2:1:cubic",
            "0:1:1:log",
            "nan",
            "1:2",
        ] {
            let e = parse_range(bad, "--speeds").unwrap_err();
            assert_eq!(e.exit_code(), 2, "{bad}");
            assert!(e.message.contains("--speeds"), "{}", e.message);
        }
    }
}
