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
            Ok((0..n).map(|i| a + step * i as f64).collect())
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
                    let (la, lb) = (a.ln(), b.ln());
                    Ok((0..n)
                        .map(|i| (la + (lb - la) * i as f64 / (n - 1) as f64).exp())
                        .collect())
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
        let l = parse_range("1e5:1e8:4:log", "s").unwrap();
        assert!((l[1] - 1e6).abs() < 1e-6 && (l[3] - 1e8).abs() < 1e-4);
        assert_eq!(parse_range("0:1:3:lin", "s").unwrap(), vec![0.0, 0.5, 1.0]);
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
