//! Brent's method for a bracketed scalar root (Brent 1973, "Algorithms for
//! Minimization without Derivatives", ch. 4): inverse quadratic interpolation and
//! secant steps, falling back to bisection, so the bracket always shrinks.

/// Finds x in [a, b] with f(x) = 0, given f(a)·f(b) ≤ 0, to |Δx| ≤ tol_rel·|x| +
/// tol_abs. `f` may fail; its error is passed through. Returns (x, evaluations).
pub(crate) fn brent<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    a0: f64,
    b0: f64,
    fa0: f64,
    fb0: f64,
    tol_rel: f64,
    tol_abs: f64,
    max_iter: usize,
) -> Result<(f64, usize), E> {
    let (mut a, mut b, mut fa, mut fb) = (a0, b0, fa0, fb0);
    if fa == 0.0 {
        return Ok((a, 0));
    }
    if fb == 0.0 {
        return Ok((b, 0));
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut evals = 0;
    for _ in 0..max_iter {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * (tol_rel * b.abs() + tol_abs);
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok((b, evals));
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
        evals += 1;
    }
    Ok((b, evals))
}

#[cfg(test)]
mod tests {
    use super::brent;

    /// Reference: cos x = x has the root 0.7390851332151607 (Dottie number, to 16
    /// digits); Brent must reach the requested 1e-12 relative tolerance.
    #[test]
    fn dottie_number() {
        let f = |x: f64| Ok::<f64, ()>(x.cos() - x);
        let (x, n) = brent(f, 0.0, 1.0, 1.0, 1f64.cos() - 1.0, 1e-12, 0.0, 100).unwrap();
        assert!((x - 0.739_085_133_215_160_7).abs() < 1e-12, "x = {x}");
        assert!(n < 20, "{n} evaluations");
    }

    /// A triple root, where interpolation is poor: the bisection fallback must still
    /// shrink the bracket to the tolerance (the sign of (x−1)³ is exact in floating
    /// point, so the root lies in every bracket).
    #[test]
    fn triple_root() {
        let f = |x: f64| Ok::<f64, ()>((x - 1.0).powi(3));
        let (x, _) = brent(f, 0.0, 3.0, -1.0, 8.0, 1e-10, 0.0, 500).unwrap();
        assert!((x - 1.0).abs() < 1e-9, "x = {x}");
    }
}
