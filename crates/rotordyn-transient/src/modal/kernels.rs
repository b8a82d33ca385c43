//! Elementwise and dot-product kernels over split complex vectors (four
//! coordinates at a time, no fused multiply–add: the same bits on every CPU).

use super::{CVec, LANES};
use crate::dense::dispatch;

/// `Re Σⱼ cⱼ zⱼ` with four partial sums in a fixed order.
#[inline(always)]
pub(super) fn dot_re(cr: &[f64], ci: &[f64], zr: &[f64], zi: &[f64]) -> f64 {
    let mut acc = [0.0; LANES];
    for (((cr, ci), zr), zi) in cr
        .chunks_exact(LANES)
        .zip(ci.chunks_exact(LANES))
        .zip(zr.chunks_exact(LANES))
        .zip(zi.chunks_exact(LANES))
    {
        for l in 0..LANES {
            acc[l] += cr[l] * zr[l] - ci[l] * zi[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// `z += k·x` for a complex vector `k` and a real `x`.
#[inline(always)]
pub(super) fn axpy_c(kr: &[f64], ki: &[f64], x: f64, z: &mut CVec) {
    let np = kr.len();
    axpy(&mut z.re[..np], kr, x);
    axpy(&mut z.im[..np], &ki[..np], x);
}

/// `o = s·a·b` elementwise for complex `a`, `b` and a real `s`.
#[inline(always)]
pub(super) fn cmul_into(
    (or, oi): (&mut [f64], &mut [f64]),
    (ar, ai): (&[f64], &[f64]),
    (br, bi): (&[f64], &[f64]),
    s: f64,
) {
    let np = or.len();
    let (oi, ar, ai, br, bi) = (&mut oi[..np], &ar[..np], &ai[..np], &br[..np], &bi[..np]);
    for c in 0..np {
        or[c] = s * (ar[c] * br[c] - ai[c] * bi[c]);
        oi[c] = s * (ar[c] * bi[c] + ai[c] * br[c]);
    }
}

/// `o = w_c cc + w_s ss + 2 w_g` elementwise.
#[inline(always)]
pub(super) fn forcing_into(
    (or, oi): (&mut [f64], &mut [f64]),
    [(cr, ci), (sr, si), (gr, gi)]: [(&[f64], &[f64]); 3],
    (cc, ss): (f64, f64),
) {
    let np = or.len();
    let (cr, sr, gr) = (&cr[..np], &sr[..np], &gr[..np]);
    for c in 0..np {
        or[c] = cr[c] * cc + sr[c] * ss + 2.0 * gr[c];
    }
    let (oi, ci, si, gi) = (&mut oi[..np], &ci[..np], &si[..np], &gi[..np]);
    for c in 0..np {
        oi[c] = ci[c] * cc + si[c] * ss + 2.0 * gi[c];
    }
}

/// `o = μ z + κ o` elementwise (complex).
#[inline(always)]
pub(super) fn rotate_add_scaled(
    (or, oi): (&mut [f64], &mut [f64]),
    (zr, zi): (&[f64], &[f64]),
    (mr, mi): (&[f64], &[f64]),
    (kr, ki): (&[f64], &[f64]),
) {
    let np = or.len();
    let (oi, zr, zi, mr, mi, kr, ki) = (
        &mut oi[..np],
        &zr[..np],
        &zi[..np],
        &mr[..np],
        &mi[..np],
        &kr[..np],
        &ki[..np],
    );
    for c in 0..np {
        let (ar, ai) = (or[c], oi[c]);
        or[c] = (mr[c] * zr[c] - mi[c] * zi[c]) + (kr[c] * ar - ki[c] * ai);
        oi[c] = (mr[c] * zi[c] + mi[c] * zr[c]) + (kr[c] * ai + ki[c] * ar);
    }
}

/// `y += k·x` (separate slices, so the loop vectorises without alias checks).
#[inline(always)]
pub(super) fn axpy(y: &mut [f64], k: &[f64], x: f64) {
    for (yi, &ki) in y.iter_mut().zip(k) {
        *yi += ki * x;
    }
}

/// `o = μ z + k_c cc + k_s ss + k_g` elementwise (complex μ, z, k).
#[inline(always)]
pub(super) fn rotate_and_force(
    (or, oi): (&mut [f64], &mut [f64]),
    (zr, zi): (&[f64], &[f64]),
    (mr, mi): (&[f64], &[f64]),
    [(kcr, kci), (ksr, ksi), (kgr, kgi)]: [(&[f64], &[f64]); 3],
    (cc, ss): (f64, f64),
) {
    let np = or.len();
    let (zr, zi, mr, mi) = (&zr[..np], &zi[..np], &mr[..np], &mi[..np]);
    let (kcr, ksr, kgr) = (&kcr[..np], &ksr[..np], &kgr[..np]);
    for c in 0..np {
        or[c] = (mr[c] * zr[c] - mi[c] * zi[c]) + kcr[c] * cc + ksr[c] * ss + kgr[c];
    }
    let (oi, kci, ksi, kgi) = (&mut oi[..np], &kci[..np], &ksi[..np], &kgi[..np]);
    for c in 0..np {
        oi[c] = (mr[c] * zi[c] + mi[c] * zr[c]) + kci[c] * cc + ksi[c] * ss + kgi[c];
    }
}

/// Doubles per coordinate chunk in [`ModalOp::pack`] for m nonlinear DOFs.
pub(super) const fn pack_stride(m: usize) -> usize {
    (8 + 6 * m) * LANES
}

/// Entries `off … off + LANES` of `v` (the arrays are padded to LANES).
#[inline(always)]
pub(super) fn lanes(v: &[f64], off: usize) -> &[f64; LANES] {
    v[off..off + LANES]
        .try_into()
        .expect("modal arrays are padded to whole lanes")
}

/// `out = z + Σ_b k_b f_b` for the m complex vectors `k` (at `b·np`).
pub(super) fn add_inputs(k: &CVec, f: &[f64], z: &CVec, out: &mut CVec) {
    dispatch(
        #[inline(always)]
        || {
            let np = z.re.len();
            out.re.copy_from_slice(&z.re);
            out.im.copy_from_slice(&z.im);
            for (b, &fb) in f.iter().enumerate() {
                if fb != 0.0 {
                    axpy_c(&k.re[b * np..][..np], &k.im[b * np..][..np], fb, out);
                }
            }
        },
    )
}
