//! Small dense kernels used inside the step loop: column-major matrix–vector
//! products and an in-place LU factorisation with partial pivoting.
//!
//! LU: for a square `A` (column-major, `a[i + j·n]`) find a permutation `P`,
//! unit lower-triangular `L` and upper-triangular `U` with `P A = L U`,
//! stored over `A` (Doolittle, row interchanges chosen by the largest
//! magnitude in the pivot column). Solving `A x = b` is then `L y = P b`,
//! `U x = y`. Cost ≈ n³/3 multiply–adds; nothing allocates, so event
//! sub-steps with a different Δt can refactorise inside the step loop.
//!
//! Every kernel is plain scalar code run through `pulp`'s runtime CPU
//! dispatch, so the compiler may vectorise it with the widest instruction set
//! present (AVX2 on x86-64) without `unsafe`. The kernels never use fused
//! multiply–add and vectorise only across independent rows, so every path
//! performs the same IEEE operations in the same order: same bits on every
//! CPU.

use pulp::{Arch, Simd, WithSimd};

/// Runs `f` under the best instruction set found at run time. `f` must be
/// an `#[inline(always)]` closure so its body is compiled inside the
/// dispatched, feature-enabled function.
#[inline(always)]
pub(crate) fn dispatch<R>(f: impl FnOnce() -> R) -> R {
    struct Op<F>(F);
    impl<R, F: FnOnce() -> R> WithSimd for Op<F> {
        type Output = R;
        #[inline(always)]
        fn with_simd<S: Simd>(self, _simd: S) -> R {
            (self.0)()
        }
    }
    Arch::new().dispatch(Op(f))
}

/// Below this size the LU kernels run without the SIMD dispatch (the Newton
/// systems on a few nonlinear DOFs: the call costs more than the work). The
/// kernels use no fused multiply–add, so both paths give the same bits.
const SMALL: usize = 8;

/// `y = A x` for a column-major `rows × cols` matrix `a`.
#[inline]
pub(crate) fn matvec(a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    y[..rows].fill(0.0);
    matvec_acc(a, rows, x, y);
}

/// `y += A x` for a column-major `rows × cols` matrix `a` (cols = x.len()).
/// Four columns per pass, so `y` is loaded and stored once per four columns.
#[inline]
pub(crate) fn matvec_acc(a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    dispatch(
        #[inline(always)]
        || matvec_acc_kernel(a, rows, x, y),
    )
}

#[inline(always)]
fn matvec_acc_kernel(a: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    let y = &mut y[..rows];
    let cols = x.len().min(a.len() / rows.max(1));
    let blocks = cols / 4;
    for b in 0..blocks {
        let j = 4 * b;
        let (x0, x1, x2, x3) = (x[j], x[j + 1], x[j + 2], x[j + 3]);
        let c0 = &a[j * rows..(j + 1) * rows];
        let c1 = &a[(j + 1) * rows..(j + 2) * rows];
        let c2 = &a[(j + 2) * rows..(j + 3) * rows];
        let c3 = &a[(j + 3) * rows..(j + 4) * rows];
        for i in 0..rows {
            y[i] += c0[i] * x0 + c1[i] * x1 + c2[i] * x2 + c3[i] * x3;
        }
    }
    for j in 4 * blocks..cols {
        let xj = x[j];
        if xj != 0.0 {
            for (yi, &aij) in y.iter_mut().zip(&a[j * rows..(j + 1) * rows]) {
                *yi += aij * xj;
            }
        }
    }
}

/// In-place LU with partial pivoting of the column-major `n × n` matrix `a`.
/// `piv[k]` receives the row swapped with row `k` at stage `k`.
/// Returns `false` when a pivot is exactly zero or not finite (singular).
pub(crate) fn lu_in_place(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    // the Newton systems on 2–4 nonlinear DOFs: a copy of the kernel with n
    // known at compile time (unrolled; the same operations, so the same bits)
    match n {
        2 => lu_in_place_kernel(a, 2, piv),
        3 => lu_in_place_kernel(a, 3, piv),
        4 => lu_in_place_kernel(a, 4, piv),
        _ if n <= SMALL => lu_in_place_kernel(a, n, piv),
        _ => dispatch(
            #[inline(always)]
            || lu_in_place_kernel(a, n, piv),
        ),
    }
}

#[inline(always)]
fn lu_in_place_kernel(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    let (a, piv) = (&mut a[..n * n], &mut piv[..n]);
    for k in 0..n {
        // pivot search in column k
        let mut p = k;
        let mut best = a[k + k * n].abs();
        for i in (k + 1)..n {
            let v = a[i + k * n].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        piv[k] = p;
        if p != k {
            for j in 0..n {
                a.swap(k + j * n, p + j * n);
            }
        }
        let inv = 1.0 / a[k + k * n];
        for i in (k + 1)..n {
            a[i + k * n] *= inv;
        }
        for j in (k + 1)..n {
            let akj = a[k + j * n];
            if akj != 0.0 {
                for i in (k + 1)..n {
                    a[i + j * n] -= a[i + k * n] * akj;
                }
            }
        }
    }
    true
}

/// Solves `A x = b` in place (`b` becomes `x`) with the factors from
/// [`lu_in_place`].
pub(crate) fn lu_solve(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    match n {
        2 => lu_solve_kernel(lu, 2, piv, b),
        3 => lu_solve_kernel(lu, 3, piv, b),
        4 => lu_solve_kernel(lu, 4, piv, b),
        _ if n <= SMALL => lu_solve_kernel(lu, n, piv, b),
        _ => dispatch(
            #[inline(always)]
            || lu_solve_kernel(lu, n, piv, b),
        ),
    }
}

#[inline(always)]
fn lu_solve_kernel(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    let (lu, piv, b) = (&lu[..n * n], &piv[..n], &mut b[..n]);
    for k in 0..n {
        let p = piv[k];
        if p != k {
            b.swap(k, p);
        }
    }
    lu_substitute(lu, n, b);
}

/// `L y = b` (unit diagonal), then `U x = y`, in place, column oriented, for
/// factors stored over one column-major `n × n` array (already permuted `b`).
#[inline(always)]
fn lu_substitute(lu: &[f64], n: usize, b: &mut [f64]) {
    let (lu, b) = (&lu[..n * n], &mut b[..n]);
    for j in 0..n {
        let bj = b[j];
        if bj != 0.0 {
            for i in (j + 1)..n {
                b[i] -= lu[i + j * n] * bj;
            }
        }
    }
    for j in (0..n).rev() {
        b[j] /= lu[j + j * n];
        let bj = b[j];
        if bj != 0.0 {
            for i in 0..j {
                b[i] -= lu[i + j * n] * bj;
            }
        }
    }
}

/// Solves `A x = b` in place from faer's in-place LU `P A = L U` stored in
/// the column-major `lu` (unit L below, U on and above the diagonal) with
/// the forward row permutation `fwd` ((P b)ᵢ = b[fwd[i]]); `tmp` has length n.
pub(crate) fn perm_lu_solve(lu: &[f64], n: usize, fwd: &[usize], b: &mut [f64], tmp: &mut [f64]) {
    dispatch(
        #[inline(always)]
        || perm_lu_solve_kernel(lu, n, fwd, b, tmp),
    )
}

#[inline(always)]
fn perm_lu_solve_kernel(lu: &[f64], n: usize, fwd: &[usize], b: &mut [f64], tmp: &mut [f64]) {
    for i in 0..n {
        tmp[i] = b[fwd[i]];
    }
    b[..n].copy_from_slice(&tmp[..n]);
    lu_substitute(lu, n, b);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Residual check of LU solve on sizes 1..=9 with a non-symmetric,
    /// pivoting-requiring matrix; tolerance 1e-12 (condition number of these
    /// matrices is below 1e3, so rounding gives < 1e-13).
    #[test]
    fn lu_solves_nonsymmetric_systems() {
        for n in 1..=9 {
            let mut a = vec![0.0; n * n];
            for j in 0..n {
                for i in 0..n {
                    a[i + j * n] =
                        ((i * 7 + j * 3) % 5) as f64 - 2.0 + if i == j { 0.5 } else { 0.0 };
                }
                a[j * n] += 0.1 * j as f64; // break structure
            }
            if n > 1 {
                a[0] = 0.0; // force a pivot swap at stage 0
                a[1] += 1.0; // onto a non-zero pivot below
            }
            let x_true: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
            let mut b = vec![0.0; n];
            matvec(&a, n, &x_true, &mut b);
            let mut lu = a.clone();
            let mut piv = vec![0; n];
            assert!(lu_in_place(&mut lu, n, &mut piv), "n={n}: regular sample");
            lu_solve(&lu, n, &piv, &mut b);
            let mut r = vec![0.0; n];
            matvec(&a, n, &b, &mut r);
            let mut bb = vec![0.0; n];
            matvec(&a, n, &x_true, &mut bb);
            for i in 0..n {
                assert!((r[i] - bb[i]).abs() < 1e-12 * (1.0 + bb[i].abs()), "n={n}");
            }
        }
        // a singular matrix is reported as such, 1×1 and larger
        for n in 1..=4 {
            let mut a = vec![1.0; n * n];
            if n == 1 {
                a[0] = 0.0;
            }
            let mut piv = vec![0; n];
            assert!(!lu_in_place(&mut a, n, &mut piv), "n={n}: singular");
        }
    }
}
