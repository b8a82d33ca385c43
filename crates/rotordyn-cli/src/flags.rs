//! Value parsers of the command-line flags: a value outside its range is
//! refused by the argument parser (exit code 2, the flag named, the range
//! stated in the flag's own unit), before any work starts.

/// Largest spin speed accepted anywhere (rpm): the same bound as the model
/// file's `operating.speed_rpm` (see `docs/model-file.md`).
pub const MAX_SPEED_RPM: f64 = rotordyn_model::validate::MAX_SPEED_RPM;

fn number(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("`{s}` is not a finite number"))
    }
}

/// A spin speed (rpm), either sign (negative: spin from y to x), with
/// |speed| <= [`MAX_SPEED_RPM`].
pub fn speed_rpm(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x.abs() <= MAX_SPEED_RPM {
        Ok(x)
    } else {
        Err(format!(
            "must be a speed in rpm with |speed| <= {MAX_SPEED_RPM:e}"
        ))
    }
}

/// The upper end of a speed search (rpm): 0 < value <= [`MAX_SPEED_RPM`].
pub fn max_rpm(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x > 0.0 && x <= MAX_SPEED_RPM {
        Ok(x)
    } else {
        Err(format!(
            "must be a speed in rpm with 0 < speed <= {MAX_SPEED_RPM:e}"
        ))
    }
}

/// A count of at least 1 (e.g. `campbell --modes`).
pub fn count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err("must be an integer >= 1".into()),
    }
}

/// A finite number >= 0 (e.g. `bands --resample`, 0 meaning "keep").
pub fn nonneg(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err("must be a finite number >= 0".into())
    }
}

/// A finite number > 0 (rates in Hz, tolerances).
pub fn positive(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err("must be a finite number > 0".into())
    }
}

/// The certificate level of `--verify-dt` and `--certify LEVEL`:
/// `--verify-dt` alone is `dt`; both together must agree on at least `dt`
/// (`--verify-dt --certify none` is a contradiction).
pub fn certify_level(
    verify_dt: bool,
    certify: Option<crate::certify::CertifyArg>,
) -> crate::error::CliResult<crate::certify::Certify> {
    use crate::certify::Certify;
    match (verify_dt, certify.map(Certify::from)) {
        (true, Some(Certify::None)) => Err(crate::error::CliError::input(
            "--verify-dt with --certify none: drop one of the two (--verify-dt is --certify dt)",
        )),
        (true, None) => Ok(Certify::Dt),
        (_, Some(c)) => Ok(c),
        (false, None) => Ok(Certify::None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_hold_at_their_ends() {
        assert_eq!(speed_rpm("-100"), Ok(-100.0));
        assert_eq!(speed_rpm("1e6"), Ok(1e6));
        for bad in ["nan", "inf", "-inf", "1.0000001e6", "x", ""] {
            assert!(speed_rpm(bad).is_err(), "{bad}");
        }
        assert_eq!(max_rpm("20000"), Ok(20000.0));
        for bad in ["0", "-5", "nan", "2e6"] {
            assert!(max_rpm(bad).is_err(), "{bad}");
        }
        assert_eq!(count("1"), Ok(1));
        assert!(count("0").is_err() && count("-1").is_err());
        assert_eq!(nonneg("0"), Ok(0.0));
        assert!(nonneg("nan").is_err() && nonneg("-1").is_err());
        assert!(positive("0").is_err() && positive("1e-300").is_ok());
        // the message gives the bound in shortest form, not 1000000
        assert!(
            max_rpm("0").unwrap_err().contains("1e6"),
            "{:?}",
            max_rpm("0")
        );
    }

    #[test]
    fn certify_levels() {
        use crate::certify::{Certify, CertifyArg};
        assert_eq!(certify_level(false, None).unwrap(), Certify::None);
        assert_eq!(certify_level(true, None).unwrap(), Certify::Dt);
        assert_eq!(
            certify_level(true, Some(CertifyArg::Full)).unwrap(),
            Certify::Full
        );
        let e = certify_level(true, Some(CertifyArg::None)).unwrap_err();
        assert!(
            e.message.contains("--verify-dt with --certify none"),
            "{}",
            e.message
        );
    }
}
