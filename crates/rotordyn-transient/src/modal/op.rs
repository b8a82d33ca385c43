//! One step length's modal operator: μ, κ, S, the grid step's input
//! vectors and packed data, and the prediction kernels (portable and AVX2).

use super::kernels::{
    axpy_c, cmul_into, dot_re, forcing_into, lanes, pack_stride, rotate_add_scaled,
    rotate_and_force,
};
use super::{CVec, ModalBasis, LANES};
use crate::dense::dispatch;
use crate::operator::Coef;

/// One step length's modal operator.
pub(crate) struct ModalOp {
    pub coef: Coef,
    pub(super) mu: CVec,
    /// κ = (h/2)/(1 − hλ/2).
    pub(super) kap: CVec,
    /// κ·w of the nonlinear forces (`b·np`), of Fc, Fs and 2κ·w of F_g.
    pub(super) kf: CVec,
    /// (1 + μ) κ w of the nonlinear forces (the grid step from form y).
    pub(super) g: CVec,
    pub(super) kc: CVec,
    pub(super) ks: CVec,
    pub(super) kg2: CVec,
    /// S (m × m, column-major): the end displacement of the nonlinear DOFs
    /// per unit end force.
    pub s: Vec<f64>,
    /// The input vectors are built (see [`ModalOp::set_length`]).
    pub(super) full: bool,
    /// The grid step's data chunk by chunk for the AVX2 kernel: per four
    /// coordinates, 4-lane vectors of [Re μ, Im μ, κw_c, κw_s, 2κw_g (re, im
    /// each), κw(P_b) (re, im; b = 0…m−1), (1+μ)κw(P_b) (re, im), then per
    /// nonlinear DOF a: c_q,a (re, im)] — one pointer, fixed offsets.
    pub(super) pack: Vec<f64>,
    /// The extra rows' reconstruction coefficients chunk by chunk: per four
    /// coordinates, per row, 4-lane vectors of (re, im).
    rows_pack: Vec<f64>,
    /// Rows of [q; q̇] the grid prediction also returns (the energy
    /// integrals').
    pub(super) rows: Vec<usize>,
}

impl ModalOp {
    /// The operator of step length `h` (s) whose grid prediction also
    /// returns the state rows `rows`.
    pub fn new(basis: &ModalBasis, h: f64, rows: &[usize]) -> Self {
        let (np, m) = (basis.np, basis.m);
        let mut op = Self {
            coef: Coef::new(h, 0.5, 0.25, 0.0),
            mu: CVec::zeros(np),
            kap: CVec::zeros(np),
            kf: CVec::zeros(m * np),
            g: CVec::zeros(m * np),
            kc: CVec::zeros(np),
            ks: CVec::zeros(np),
            kg2: CVec::zeros(np),
            s: vec![0.0; m * m],
            full: true,
            pack: vec![0.0; np / LANES * pack_stride(m)],
            rows_pack: vec![0.0; np * 2 * rows.len()],
            rows: rows.to_vec(),
        };
        op.set_length(basis, h, true);
        op
    }

    /// The prediction of a scratch operator (κ applied here):
    /// `out = μ z + κ ⊙ (w_c cc + w_s ss + 2 w_g + Σ_b w(P_b) f_b)` and the
    /// nonlinear DOFs' displacements and velocities of `out`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn predict_scratch(
        &self,
        basis: &ModalBasis,
        z: &CVec,
        f: &[f64],
        (cc, ss): (f64, f64),
        out: &mut CVec,
        u_lin: &mut [f64],
        v_lin: &mut [f64],
    ) {
        dispatch(
            #[inline(always)]
            || {
                let (np, m) = (basis.np, basis.m);
                forcing_into(
                    (&mut out.re[..np], &mut out.im[..np]),
                    [
                        (&basis.wc.re[..np], &basis.wc.im[..np]),
                        (&basis.ws.re[..np], &basis.ws.im[..np]),
                        (&basis.wg.re[..np], &basis.wg.im[..np]),
                    ],
                    (cc, ss),
                );
                for (b, &fb) in f[..m].iter().enumerate() {
                    axpy_c(
                        &basis.wf.re[b * np..][..np],
                        &basis.wf.im[b * np..][..np],
                        fb,
                        out,
                    );
                }
                rotate_add_scaled(
                    (&mut out.re[..np], &mut out.im[..np]),
                    (&z.re[..np], &z.im[..np]),
                    (&self.mu.re[..np], &self.mu.im[..np]),
                    (&self.kap.re[..np], &self.kap.im[..np]),
                );
                basis.nl_displacements_velocities(out, u_lin, v_lin);
            },
        )
    }

    /// End state of a scratch sub-step: `zb = zt + κ ⊙ Σ_b w(P_b) f_b`.
    pub(super) fn finish_scratch(&self, basis: &ModalBasis, f: &[f64], zt: &CVec, zb: &mut CVec) {
        dispatch(
            #[inline(always)]
            || {
                let np = basis.np;
                zb.re.fill(0.0);
                zb.im.fill(0.0);
                for (b, &fb) in f.iter().enumerate() {
                    axpy_c(
                        &basis.wf.re[b * np..][..np],
                        &basis.wf.im[b * np..][..np],
                        fb,
                        zb,
                    );
                }
                let (zbr, zbi) = (&mut zb.re[..np], &mut zb.im[..np]);
                let (ztr, zti) = (&zt.re[..np], &zt.im[..np]);
                let (kr, ki) = (&self.kap.re[..np], &self.kap.im[..np]);
                for c in 0..np {
                    let (ar, ai) = (zbr[c], zbi[c]);
                    zbr[c] = ztr[c] + (kr[c] * ar - ki[c] * ai);
                    zbi[c] = zti[c] + (kr[c] * ai + ki[c] * ar);
                }
            },
        )
    }

    /// Rebuilds the operator for the step length `h` (no allocation).
    /// `full`: also the input vectors κ w (forces and forcing) and the
    /// form-y inputs (1 + μ) κ w(P), for the grid step, which runs every
    /// step; a scratch (event) operator keeps μ, κ and S only and applies κ
    /// in its prediction.
    pub fn set_length(&mut self, basis: &ModalBasis, h: f64, full: bool) {
        self.full = full;
        dispatch(
            #[inline(always)]
            || self.set_length_kernel(basis, h, full),
        )
    }

    #[inline(always)]
    fn set_length_kernel(&mut self, basis: &ModalBasis, h: f64, full: bool) {
        let (np, m) = (basis.np, basis.m);
        self.coef = Coef::new(h, 0.5, 0.25, 0.0);
        let hh = 0.5 * h;
        // elementwise over the coordinates (padding: λ = 0, inputs 0)
        {
            let (lr, li) = (&basis.lam.re[..np], &basis.lam.im[..np]);
            let (mr, mi) = (&mut self.mu.re[..np], &mut self.mu.im[..np]);
            let (kr, ki) = (&mut self.kap.re[..np], &mut self.kap.im[..np]);
            for c in 0..np {
                // 1/(1 − hλ/2), μ = (1 + hλ/2)/(1 − hλ/2), κ = (h/2)/(1 − hλ/2)
                let (dr, di) = (1.0 - hh * lr[c], -hh * li[c]);
                let den = dr * dr + di * di;
                let (ir, ii) = (dr / den, -di / den);
                let (nr, ni) = (1.0 + hh * lr[c], hh * li[c]);
                mr[c] = nr * ir - ni * ii;
                mi[c] = nr * ii + ni * ir;
                kr[c] = hh * ir;
                ki[c] = hh * ii;
            }
        }
        let kap = (&self.kap.re[..np], &self.kap.im[..np]);
        if !full {
            for b in 0..m {
                for a in 0..m {
                    let r = (a + b * m) * np..(a + b * m + 1) * np;
                    self.s[a + b * m] =
                        dot_re(&basis.cw.re[r.clone()], &basis.cw.im[r], kap.0, kap.1);
                }
            }
            return;
        }
        for b in 0..m {
            let r = b * np..(b + 1) * np;
            cmul_into(
                (&mut self.kf.re[r.clone()], &mut self.kf.im[r.clone()]),
                kap,
                (&basis.wf.re[r.clone()], &basis.wf.im[r.clone()]),
                1.0,
            );
            {
                let (gr, gi) = (&mut self.g.re[r.clone()], &mut self.g.im[r.clone()]);
                let (fr, fi) = (&self.kf.re[r.clone()], &self.kf.im[r]);
                let (mr, mi) = (&self.mu.re[..np], &self.mu.im[..np]);
                for c in 0..np {
                    gr[c] = (1.0 + mr[c]) * fr[c] - mi[c] * fi[c];
                    gi[c] = (1.0 + mr[c]) * fi[c] + mi[c] * fr[c];
                }
            }
        }
        for (out, w, scale) in [
            (&mut self.kc, &basis.wc, 1.0),
            (&mut self.ks, &basis.ws, 1.0),
            (&mut self.kg2, &basis.wg, 2.0),
        ] {
            cmul_into(
                (&mut out.re[..np], &mut out.im[..np]),
                kap,
                (&w.re[..np], &w.im[..np]),
                scale,
            );
        }
        for b in 0..m {
            let (kr, ki) = (&self.kf.re[b * np..][..np], &self.kf.im[b * np..][..np]);
            for a in 0..m {
                let (cr, ci) = (&basis.cq.re[a * np..][..np], &basis.cq.im[a * np..][..np]);
                self.s[a + b * m] = dot_re(cr, ci, kr, ki);
            }
        }
        let stride = pack_stride(m);
        for (ch, rec) in self.pack.chunks_exact_mut(stride).enumerate() {
            let mut put = |k: usize, v: &[f64], off: usize| {
                let c0 = off + ch * LANES;
                rec[k * LANES..(k + 1) * LANES].copy_from_slice(&v[c0..c0 + LANES]);
            };
            for (k, v) in [
                &self.mu.re,
                &self.mu.im,
                &self.kc.re,
                &self.kc.im,
                &self.ks.re,
                &self.ks.im,
                &self.kg2.re,
                &self.kg2.im,
            ]
            .into_iter()
            .enumerate()
            {
                put(k, v, 0);
            }
            for b in 0..m {
                put(8 + 2 * b, &self.kf.re, b * np);
                put(9 + 2 * b, &self.kf.im, b * np);
                put(8 + 2 * m + 2 * b, &self.g.re, b * np);
                put(9 + 2 * m + 2 * b, &self.g.im, b * np);
            }
            for a in 0..m {
                let o = 8 + 4 * m + 2 * a;
                put(o, &basis.cq.re, a * np);
                put(o + 1, &basis.cq.im, a * np);
            }
        }
        let ne = self.rows.len();
        if ne == 0 {
            return;
        }
        for (ch, rec) in self.rows_pack.chunks_exact_mut(2 * ne * LANES).enumerate() {
            for (k, &r) in self.rows.iter().enumerate() {
                let c0 = r * np + ch * LANES;
                rec[2 * k * LANES..][..LANES].copy_from_slice(&basis.rec.re[c0..c0 + LANES]);
                rec[(2 * k + 1) * LANES..][..LANES].copy_from_slice(&basis.rec.im[c0..c0 + LANES]);
            }
        }
    }

    /// Linear prediction `out = μ z + Σ_b inp_b f_b + κ(w_c (c₀ + c₁) +
    /// w_s (s₀ + s₁) + 2 w_g)` with the force input vectors `inp` (κ w(P) or
    /// (1 + μ) κ w(P), see [`ModalEngine`]); the nonlinear DOFs'
    /// displacements of `out` into `u_lin` (their velocities follow from
    /// the trapezoidal rule, see [`ModalEngine::predict`]), and its extra
    /// rows ([`Self::rows`]) into `extra`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn predict<const M: usize>(
        &self,
        basis: &ModalBasis,
        z: &CVec,
        inp: &CVec,
        f: &[f64],
        (cc, ss): (f64, f64),
        out: &mut CVec,
        (u_lin, extra): (&mut [f64], &mut [f64]),
    ) {
        #[cfg(target_arch = "x86_64")]
        if M > 0 && self.full {
            if let Some(simd) = pulp::x86::V3::try_new() {
                let use_g = std::ptr::eq(inp, &self.g);
                simd.vectorize(
                    #[inline(always)]
                    || {
                        self.predict_v3::<M>(
                            simd,
                            basis,
                            z,
                            use_g,
                            f,
                            (cc, ss),
                            out,
                            (u_lin, extra),
                        )
                    },
                );
                return;
            }
        }
        self.predict_portable::<M>(basis, z, inp, f, (cc, ss), out, (u_lin, extra))
    }

    /// [`Self::predict`] in elementwise passes and separate dot products
    /// (any instruction set; the reference for the AVX2 kernel's bits).
    #[allow(clippy::too_many_arguments)]
    fn predict_portable<const M: usize>(
        &self,
        basis: &ModalBasis,
        z: &CVec,
        inp: &CVec,
        f: &[f64],
        (cc, ss): (f64, f64),
        out: &mut CVec,
        (u_lin, extra): (&mut [f64], &mut [f64]),
    ) {
        dispatch(
            #[inline(always)]
            || {
                let m = if M > 0 { M } else { basis.m };
                let np = basis.np;
                // elementwise passes (separate slices: no aliasing, vectorised)
                rotate_and_force(
                    (&mut out.re[..np], &mut out.im[..np]),
                    (&z.re[..np], &z.im[..np]),
                    (&self.mu.re[..np], &self.mu.im[..np]),
                    [
                        (&self.kc.re[..np], &self.kc.im[..np]),
                        (&self.ks.re[..np], &self.ks.im[..np]),
                        (&self.kg2.re[..np], &self.kg2.im[..np]),
                    ],
                    (cc, ss),
                );
                for (b, &fb) in f[..m].iter().enumerate() {
                    axpy_c(&inp.re[b * np..][..np], &inp.im[b * np..][..np], fb, out);
                }
                basis.nl_displacements(out, u_lin);
                for (e, &r) in extra.iter_mut().zip(&self.rows) {
                    *e = basis.row(out, r);
                }
            },
        )
    }

    /// [`Self::predict`] for M > 0 on AVX2 in one pass, four coordinates
    /// per 256-bit vector: the same IEEE operations in the same order as
    /// the portable kernel (no fused multiply–add), so the same bits.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn predict_v3<const M: usize>(
        &self,
        simd: pulp::x86::V3,
        basis: &ModalBasis,
        z: &CVec,
        use_g: bool,
        f: &[f64],
        (cc, ss): (f64, f64),
        out: &mut CVec,
        (u_lin, extra): (&mut [f64], &mut [f64]),
    ) {
        use pulp::{f64x4, Simd};
        let np = basis.np;
        debug_assert_eq!(basis.m, M);
        let stride = pack_stride(M);
        // which force inputs: κ w(P) or (1 + μ) κ w(P) (see the pack layout)
        let inp0 = if use_g { 8 + 2 * M } else { 8 };
        let (add, sub, mul) = (
            |a, b| simd.add_f64s(a, b),
            |a, b| simd.sub_f64s(a, b),
            |a, b| simd.mul_f64s(a, b),
        );
        let (vcc, vss) = (simd.splat_f64s(cc), simd.splat_f64s(ss));
        let fv: [f64x4; M] = std::array::from_fn(|b| simd.splat_f64s(f[b]));
        let zero = simd.splat_f64s(0.0);
        let mut ua = [zero; M];
        let (zr_all, zi_all) = (&z.re[..np], &z.im[..np]);
        let (or_all, oi_all) = (&mut out.re[..np], &mut out.im[..np]);
        for (ch, rec) in self.pack.chunks_exact(stride).enumerate() {
            let c0 = ch * LANES;
            let ld = |k: usize| -> f64x4 { pulp::cast(*lanes(rec, k * LANES)) };
            let (mr, mi) = (ld(0), ld(1));
            let zr: f64x4 = pulp::cast(*lanes(zr_all, c0));
            let zi: f64x4 = pulp::cast(*lanes(zi_all, c0));
            let mut re = sub(mul(mr, zr), mul(mi, zi));
            re = add(re, mul(ld(2), vcc));
            re = add(re, mul(ld(4), vss));
            re = add(re, ld(6));
            let mut im = add(mul(mr, zi), mul(mi, zr));
            im = add(im, mul(ld(3), vcc));
            im = add(im, mul(ld(5), vss));
            im = add(im, ld(7));
            for (b, &fb) in fv.iter().enumerate() {
                re = add(re, mul(ld(inp0 + 2 * b), fb));
                im = add(im, mul(ld(inp0 + 2 * b + 1), fb));
            }
            let (rea, ima): ([f64; LANES], [f64; LANES]) = (pulp::cast(re), pulp::cast(im));
            or_all[c0..c0 + LANES].copy_from_slice(&rea);
            oi_all[c0..c0 + LANES].copy_from_slice(&ima);
            for a in 0..M {
                let o = 8 + 4 * M + 2 * a;
                ua[a] = add(ua[a], sub(mul(ld(o), re), mul(ld(o + 1), im)));
            }
        }
        let sum = |x: f64x4| {
            let x: [f64; LANES] = pulp::cast(x);
            (x[0] + x[1]) + (x[2] + x[3])
        };
        for a in 0..M {
            u_lin[a] = sum(ua[a]);
        }
        self.extra_rows_v3(simd, out, extra);
    }

    /// The extra rows ([`Self::rows`]) of the prediction `out` into
    /// `extra`: two rows at a time over [`Self::rows_pack`], in the lane
    /// order of [`dot_re`] (the same bits as [`ModalBasis::row`]).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn extra_rows_v3(&self, simd: pulp::x86::V3, out: &CVec, extra: &mut [f64]) {
        use pulp::{f64x4, Simd};
        let ne = self.rows.len();
        if ne == 0 {
            return;
        }
        let np = out.re.len();
        let (or_all, oi_all) = (&out.re[..np], &out.im[..np]);
        let sum = |x: f64x4| {
            let x: [f64; LANES] = pulp::cast(x);
            (x[0] + x[1]) + (x[2] + x[3])
        };
        let zero = simd.splat_f64s(0.0);
        let per_chunk = 2 * ne * LANES;
        let mut k = 0;
        while k < ne {
            let pair = k + 1 < ne;
            let (mut a0, mut a1) = (zero, zero);
            for (ch, rec) in self.rows_pack.chunks_exact(per_chunk).enumerate() {
                let c0 = ch * LANES;
                let re: f64x4 = pulp::cast(*lanes(or_all, c0));
                let im: f64x4 = pulp::cast(*lanes(oi_all, c0));
                let ld = |j: usize| -> f64x4 { pulp::cast(*lanes(rec, j * LANES)) };
                let t0 = simd.sub_f64s(
                    simd.mul_f64s(ld(2 * k), re),
                    simd.mul_f64s(ld(2 * k + 1), im),
                );
                a0 = simd.add_f64s(a0, t0);
                if pair {
                    let t1 = simd.sub_f64s(
                        simd.mul_f64s(ld(2 * k + 2), re),
                        simd.mul_f64s(ld(2 * k + 3), im),
                    );
                    a1 = simd.add_f64s(a1, t1);
                }
            }
            extra[k] = sum(a0);
            if pair {
                extra[k + 1] = sum(a1);
            }
            k += 2;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::LinearModel;

    fn paper_model() -> LinearModel {
        let model = rotordyn_model::presets::get("paper").expect("paper preset");
        let sys = rotordyn_fe::assemble(&model).expect("assembles");
        let elements =
            crate::elements::elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
        LinearModel::prepare(&sys, 4500.0 * std::f64::consts::PI / 30.0, &elements, None)
            .expect("model")
    }

    /// Deterministic pseudo-random numbers in [−1, 1).
    fn noise(seed: u64, len: usize) -> Vec<f64> {
        let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        (0..len)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// Reconstructing the physical state of a projected one returns it
    /// (to the eigenvector condition number × ε), and the eigenvalues come
    /// in the model's count: one coordinate per pair or real root, 2n real
    /// dimensions in all.
    #[test]
    fn projection_and_reconstruction_invert_each_other() {
        let model = paper_model();
        let basis = ModalBasis::new(&model).expect("diagonalisable");
        let nn = 2 * model.n;
        let pairs = (0..basis.nc).filter(|&c| basis.lam.im[c] != 0.0).count();
        assert_eq!(2 * pairs + (basis.nc - pairs), nn);
        let x = noise(7, nn);
        let mut z = basis.zero_state();
        basis.project(&x, &mut z);
        let err = (0..nn)
            .map(|r| (basis.row(&z, r) - x[r]).abs())
            .fold(0.0, f64::max);
        // rows mix m and m/s: compare with the largest entry
        assert!(
            err < 10.0 * basis.condition * f64::EPSILON,
            "{err:e} (condition {:.1e})",
            basis.condition
        );
    }

    /// The AVX2 prediction kernel performs the portable kernel's operations
    /// in the same order: identical bits, for both input forms.
    #[test]
    fn avx2_prediction_has_the_portable_bits() {
        let model = paper_model();
        let basis = ModalBasis::new(&model).expect("diagonalisable");
        assert_eq!(basis.m, 3);
        // extra rows: a displacement and a velocity row outside the nonlinear DOFs
        let rows = [0, model.n + 1];
        let op = ModalOp::new(&basis, 1e-4, &rows);
        let np = basis.np;
        let mut z = basis.zero_state();
        z.re[..basis.nc].copy_from_slice(&noise(1, basis.nc));
        z.im[..basis.nc].copy_from_slice(&noise(2, basis.nc));
        let f = noise(3, 3);
        let run = |portable: bool, inp: &CVec| {
            let mut out = CVec::zeros(np);
            let (mut u, mut e) = (vec![0.0; 3], vec![0.0; 2]);
            let rows = (&mut u[..], &mut e[..]);
            if portable {
                op.predict_portable::<3>(&basis, &z, inp, &f, (0.3, -0.7), &mut out, rows);
            } else {
                op.predict::<3>(&basis, &z, inp, &f, (0.3, -0.7), &mut out, rows);
            }
            let bits = |x: &[f64]| x.iter().map(|y| y.to_bits()).collect::<Vec<_>>();
            // the extra rows are the rows of the prediction
            for (k, &r) in op.rows.iter().enumerate() {
                assert_eq!(e[k].to_bits(), basis.row(&out, r).to_bits());
            }
            (bits(&out.re), bits(&out.im), bits(&u), bits(&e))
        };
        for inp in [&op.kf, &op.g] {
            assert_eq!(run(true, inp), run(false, inp));
        }
    }
}
