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

#[cfg(test)]
mod tests {
    use super::*;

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
