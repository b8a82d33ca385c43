//! Banded LU for the event sub-step effective matrix.
//!
//! FE matrices of a shaft line are banded (a node couples to its neighbours)
//! apart from a few border entries (a pedestal DOF coupled to its bearing
//! node). A reverse Cuthill–McKee ordering `p` (new index → old index) of the
//! symmetric pattern of |M| + |C_Ω| + |K| turns them into a band with lower
//! and upper bandwidths `kl`, `ku`. Gaussian elimination with partial
//! pivoting then stays inside the band (LAPACK `gbtrf` scheme): at stage k
//! the pivot is searched in rows k … k+kl, the row interchange is applied to
//! columns k … k+kl+ku only (the multipliers of earlier columns keep their
//! rows), and the update touches rows k+1 … k+kl, columns k+1 … k+kl+ku. So
//! `A = P₀ L₀ P₁ L₁ ⋯ U`, with U of upper bandwidth kl+ku. The solve applies
//! `P_j` then `L_j⁻¹` column by column, then back-substitutes with U.
//! Cost ≈ n·kl·(kl+ku) for the factorisation and n·(2kl+ku) per solve,
//! instead of n³/3 and n². Storage stays dense column-major `a[i + j·n]`;
//! entries outside the extended band are zero and never written.

use pulp::{Arch, Simd, WithSimd};

/// A bandwidth-reducing symmetric permutation and the resulting bandwidths.
#[derive(Clone, Debug)]
pub(crate) struct BandOrder {
    /// New index → old index.
    pub perm: Vec<usize>,
    /// Old index → new index.
    pub inv: Vec<usize>,
    /// Lower bandwidth of the permuted pattern.
    pub kl: usize,
    /// Upper bandwidth of the permuted pattern.
    pub ku: usize,
}

/// Reverse Cuthill–McKee ordering of the symmetric pattern `nz(i, j) ||
/// nz(j, i)` of an `n × n` matrix (each connected component is started from
/// a vertex of minimum degree; ties by index, so the ordering is
/// deterministic).
pub(crate) fn rcm(n: usize, nz: impl Fn(usize, usize) -> bool) -> BandOrder {
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for j in 0..n {
        for i in 0..n {
            if i != j && (nz(i, j) || nz(j, i)) {
                adj[j].push(i);
            }
        }
    }
    let deg: Vec<usize> = adj.iter().map(|a| a.len()).collect();
    let mut visited = vec![false; n];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let Some(start) = (0..n).filter(|&v| !visited[v]).min_by_key(|&v| (deg[v], v)) else {
            break;
        };
        visited[start] = true;
        let mut head = order.len();
        order.push(start);
        while head < order.len() {
            let v = order[head];
            head += 1;
            let mut next: Vec<usize> = adj[v].iter().copied().filter(|&w| !visited[w]).collect();
            next.sort_by_key(|&w| (deg[w], w));
            for w in next {
                visited[w] = true;
                order.push(w);
            }
        }
    }
    order.reverse();
    let mut inv = vec![0; n];
    for (p, &old) in order.iter().enumerate() {
        inv[old] = p;
    }
    let (mut kl, mut ku) = (0, 0);
    for j in 0..n {
        for i in 0..n {
            if nz(i, j) {
                let (pi, pj) = (inv[i], inv[j]);
                if pi > pj {
                    kl = kl.max(pi - pj);
                } else {
                    ku = ku.max(pj - pi);
                }
            }
        }
    }
    BandOrder {
        perm: order,
        inv,
        kl,
        ku,
    }
}

struct Factor<'a> {
    a: &'a mut [f64],
    n: usize,
    kl: usize,
    ku: usize,
    piv: &'a mut [usize],
}

impl WithSimd for Factor<'_> {
    type Output = bool;
    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> bool {
        let Self { a, n, kl, ku, piv } = self;
        for k in 0..n {
            let rmax = (k + kl).min(n - 1);
            let mut p = k;
            let mut best = a[k + k * n].abs();
            for i in (k + 1)..=rmax {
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
            let cmax = (k + kl + ku).min(n - 1);
            if p != k {
                for j in k..=cmax {
                    a.swap(k + j * n, p + j * n);
                }
            }
            let inv = 1.0 / a[k + k * n];
            for x in &mut a[k * n + k + 1..k * n + rmax + 1] {
                *x *= inv;
            }
            for j in (k + 1)..=cmax {
                let akj = a[k + j * n];
                if akj != 0.0 {
                    let (left, right) = a.split_at_mut(j * n);
                    let lk = &left[k * n + k + 1..k * n + rmax + 1];
                    let cj = &mut right[k + 1..rmax + 1];
                    for (x, &l) in cj.iter_mut().zip(lk) {
                        *x -= l * akj;
                    }
                }
            }
        }
        true
    }
}

/// In-place banded LU with partial pivoting (module docs) of the
/// column-major `n × n` matrix `a` with bandwidths `kl`, `ku`. Returns
/// `false` on an exactly zero or non-finite pivot.
pub(crate) fn band_lu_in_place(
    a: &mut [f64],
    n: usize,
    kl: usize,
    ku: usize,
    piv: &mut [usize],
) -> bool {
    if n == 0 {
        return true;
    }
    Arch::new().dispatch(Factor { a, n, kl, ku, piv })
}

struct Solve<'a> {
    lu: &'a [f64],
    n: usize,
    kl: usize,
    ku: usize,
    piv: &'a [usize],
    b: &'a mut [f64],
}

impl WithSimd for Solve<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) {
        let Self {
            lu,
            n,
            kl,
            ku,
            piv,
            b,
        } = self;
        for j in 0..n {
            let p = piv[j];
            if p != j {
                b.swap(j, p);
            }
            let bj = b[j];
            if bj != 0.0 {
                let rmax = (j + kl).min(n - 1);
                let col = &lu[j * n + j + 1..j * n + rmax + 1];
                for (x, &l) in b[j + 1..rmax + 1].iter_mut().zip(col) {
                    *x -= l * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] /= lu[j + j * n];
            let bj = b[j];
            if bj != 0.0 {
                let r0 = j.saturating_sub(kl + ku);
                let col = &lu[j * n + r0..j * n + j];
                for (x, &u) in b[r0..j].iter_mut().zip(col) {
                    *x -= u * bj;
                }
            }
        }
    }
}

/// Solves `A x = b` in place from [`band_lu_in_place`]'s factors.
pub(crate) fn band_lu_solve(
    lu: &[f64],
    n: usize,
    kl: usize,
    ku: usize,
    piv: &[usize],
    b: &mut [f64],
) {
    Arch::new().dispatch(Solve {
        lu,
        n,
        kl,
        ku,
        piv,
        b,
    })
}

struct BandMatVec<'a> {
    a: &'a [f64],
    n: usize,
    kl: usize,
    ku: usize,
    x: &'a [f64],
    y: &'a mut [f64],
}

impl WithSimd for BandMatVec<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) {
        let Self { a, n, kl, ku, x, y } = self;
        for (j, &xj) in x.iter().enumerate().take(n) {
            if xj != 0.0 {
                let r0 = j.saturating_sub(ku);
                let r1 = (j + kl + 1).min(n);
                for (yi, &aij) in y[r0..r1].iter_mut().zip(&a[j * n + r0..j * n + r1]) {
                    *yi += aij * xj;
                }
            }
        }
    }
}

/// `y += A x` for a column-major `n × n` matrix with bandwidths `kl`, `ku`.
pub(crate) fn band_matvec_acc(a: &[f64], n: usize, kl: usize, ku: usize, x: &[f64], y: &mut [f64]) {
    Arch::new().dispatch(BandMatVec { a, n, kl, ku, x, y })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::matvec;

    /// A tridiagonal-plus-border matrix (the shape of a shaft line with a
    /// pedestal DOF coupled to a middle node): RCM must reduce the bandwidth
    /// (the border at distance n−1 − 3 disappears) and the banded LU must
    /// solve it; reference: the residual of the solution, tolerance 1e-12
    /// relative (condition number below 1e2 for this diagonally dominant
    /// matrix, so rounding gives ~1e-14). Zero diagonal at 0 forces a pivot
    /// swap inside the band.
    #[test]
    fn rcm_band_lu_solves_bordered_band() {
        let n = 12;
        let mut a = vec![0.0; n * n];
        for i in 0..n - 1 {
            a[i + i * n] = 4.0 + i as f64 * 0.1;
            if i + 1 < n - 1 {
                a[i + (i + 1) * n] = -1.3;
                a[i + 1 + i * n] = -0.7;
            }
        }
        a[n - 1 + (n - 1) * n] = 5.0;
        a[3 + (n - 1) * n] = 0.9;
        a[n - 1 + 3 * n] = 1.1;
        a[0] = 0.0;
        let ord = rcm(n, |i, j| a[i + j * n] != 0.0);
        assert!(
            ord.kl + ord.ku < 2 * (n - 1 - 3),
            "kl {} ku {}",
            ord.kl,
            ord.ku
        );
        let mut ap = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                ap[i + j * n] = a[ord.perm[i] + ord.perm[j] * n];
            }
        }
        let x_true: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * i as f64).collect();
        let mut b = vec![0.0; n];
        matvec(&a, n, &x_true, &mut b);
        let mut bp: Vec<f64> = (0..n).map(|p| b[ord.perm[p]]).collect();
        let mut piv = vec![0; n];
        assert!(band_lu_in_place(&mut ap, n, ord.kl, ord.ku, &mut piv));
        band_lu_solve(&ap, n, ord.kl, ord.ku, &piv, &mut bp);
        for i in 0..n {
            let xi = bp[ord.inv[i]];
            assert!(
                (xi - x_true[i]).abs() < 1e-12 * (1.0 + x_true[i].abs()),
                "i={i}"
            );
        }
    }
}
