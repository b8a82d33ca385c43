//! Numbers in messages: the shortest text that reads back as the same
//! `f64`, with an exponent for very large or very small magnitudes (`1e300`,
//! not a 301-digit integer; `2.5e-7`, not `0.00000025`).

/// Shortest round-trip text of `x`: plain below 1e16 and from 1e-5 in
/// magnitude (`4500`, `0.3`, `1e-5` as `0.00001`), exponent form outside
/// (`1e300`, `1.5e-7`); `NaN`, `inf`, `-inf` as Rust writes them.
pub fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() || a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `x` with `decimals` places (`{:.N}`), without a negative zero: a value
/// that rounds to zero prints `0.0000`, not `-0.0000` (a damping ratio of
/// −1e-17 is no negative damping).
pub fn fmt_fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_has_no_negative_zero() {
        assert_eq!(fmt_fixed(-1e-17, 4), "0.0000");
        assert_eq!(fmt_fixed(-0.0, 2), "0.00");
        assert_eq!(fmt_fixed(-0.00005, 4), "-0.0001");
        assert_eq!(fmt_fixed(-0.25, 1), "-0.2");
        assert_eq!(fmt_fixed(-3.0, 0), "-3");
        assert_eq!(fmt_fixed(0.123456, 3), "0.123");
    }

    #[test]
    fn short_and_round_trip() {
        assert_eq!(fmt_num(1e300), "1e300");
        assert_eq!(fmt_num(-1e300), "-1e300");
        assert_eq!(fmt_num(1.5e-7), "1.5e-7");
        assert_eq!(fmt_num(4500.0), "4500");
        assert_eq!(fmt_num(0.3), "0.3");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(f64::NAN), "NaN");
        assert_eq!(fmt_num(f64::INFINITY), "inf");
        for x in [
            1e300,
            5e-324,
            0.1 + 0.2,
            123456789012345680.0,
            1e-5,
            9.99e15,
        ] {
            assert_eq!(fmt_num(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
            assert!(fmt_num(x).len() <= 24, "{}", fmt_num(x));
        }
    }
}
