//! Test helpers: undamped, non-rotating natural frequencies by Cholesky
//! reduction of K φ = ω² M φ to L⁻¹ K L⁻ᵀ (M = L Lᵀ) and faer's self-adjoint
//! eigensolver; DOF removal for pinned supports.

#![allow(dead_code)]

use faer::{Mat, Side};

/// Sub-matrix on the kept indices.
pub fn reduce(a: &Mat<f64>, keep: &[usize]) -> Mat<f64> {
    Mat::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])])
}

/// Lower Cholesky factor of a symmetric positive definite matrix.
pub fn cholesky(a: &Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    let mut l = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        assert!(d > 0.0, "matrix not positive definite at {j}: {d}");
        let djj = d.sqrt();
        l[(j, j)] = djj;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / djj;
        }
    }
    l
}

/// Generalized eigenvalues ω² of K φ = ω² M φ (ascending).
pub fn eigenvalues(k: &Mat<f64>, m: &Mat<f64>) -> Vec<f64> {
    let n = k.nrows();
    let l = cholesky(m);
    // X = L⁻¹ K (forward substitution column by column), then A = X L⁻ᵀ
    let mut x = k.clone();
    for col in 0..n {
        for i in 0..n {
            let mut s = x[(i, col)];
            for p in 0..i {
                s -= l[(i, p)] * x[(p, col)];
            }
            x[(i, col)] = s / l[(i, i)];
        }
    }
    // A = X L⁻ᵀ ⇔ Aᵀ = L⁻¹ Xᵀ
    let mut at = x.transpose().to_owned();
    for col in 0..n {
        for i in 0..n {
            let mut s = at[(i, col)];
            for p in 0..i {
                s -= l[(i, p)] * at[(p, col)];
            }
            at[(i, col)] = s / l[(i, i)];
        }
    }
    let a = Mat::from_fn(n, n, |i, j| 0.5 * (at[(i, j)] + at[(j, i)]));
    a.self_adjoint_eigenvalues(Side::Lower)
        .expect("eigenvalues")
}

/// Natural frequencies (Hz) of a planar-symmetric, non-rotating system:
/// eigenvalues come in equal x/y pairs; returns one of each pair, skipping
/// `skip` near-zero (rigid-body) pairs.
pub fn paired_frequencies_hz(k: &Mat<f64>, m: &Mat<f64>, skip: usize) -> Vec<f64> {
    let ev = eigenvalues(k, m);
    ev.chunks(2)
        .skip(skip)
        .map(|p| p[0].max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect()
}
