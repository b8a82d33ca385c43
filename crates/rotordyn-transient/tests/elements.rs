//! Force laws (MODEL.md §3, §4): forces and tangents against central finite
//! differences away from kinks, continuity where claimed, Eq. 8 = Slip when
//! the spin surface speed dominates, finiteness near r = 0.

mod common;

use common::*;
use proptest::prelude::*;
use rotordyn_fe::{FrictionLaw, LoosenessForm, LoosenessPieces, NormalLaw};
use rotordyn_transient::{elements_from_faults, NonlinearElement};

fn build(f: rotordyn_fe::FaultSpec, ndof: usize) -> Box<dyn NonlinearElement> {
    let dofs = if ndof == 1 { y_dof() } else { xy_dofs(1) };
    elements_from_faults(&[f], &dofs).unwrap().remove(0)
}

fn eval(
    e: &dyn NonlinearElement,
    omega: f64,
    q: &[f64],
    v: &[f64],
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let k = q.len();
    let (mut f, mut dq, mut dv) = (vec![0.0; k], vec![0.0; k * k], vec![0.0; k * k]);
    e.evaluate(0.0, omega, q, v, &mut f, &mut dq, &mut dv);
    (f, dq, dv)
}

/// Central differences with step h: truncation O(h²·f'''), rounding
/// O(ε|f|/h). Tolerance: rel 1e-6 of the tangent scale (h = 1e-6 × state).
fn check_tangent(
    e: &dyn NonlinearElement,
    omega: f64,
    q: &[f64],
    v: &[f64],
    scale_q: f64,
    scale_v: f64,
) {
    let k = q.len();
    let (_, dq, dv) = eval(e, omega, q, v);
    let tmax = dq
        .iter()
        .chain(dv.iter())
        .fold(0.0_f64, |a, &b| a.max(b.abs()))
        .max(1e-300);
    for j in 0..k {
        for (which, scale) in [(0, scale_q), (1, scale_v)] {
            let h = 1e-6 * scale;
            let (mut qp, mut qm, mut vp, mut vm) = (q.to_vec(), q.to_vec(), v.to_vec(), v.to_vec());
            if which == 0 {
                qp[j] += h;
                qm[j] -= h;
            } else {
                vp[j] += h;
                vm[j] -= h;
            }
            let (fp, _, _) = eval(e, omega, &qp, &vp);
            let (fm, _, _) = eval(e, omega, &qm, &vm);
            for i in 0..k {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                let an = if which == 0 {
                    dq[i * k + j]
                } else {
                    dv[i * k + j]
                };
                let tol = 1e-6 * tmax.max(fd.abs());
                assert!(
                    (fd - an).abs() <= tol,
                    "{} d f{i}/d{}{j}: analytic {an:e} vs FD {fd:e} at q={q:?} v={v:?}",
                    e.name(),
                    if which == 0 { "q" } else { "v" }
                );
            }
        }
    }
}

const GAP: f64 = 1e-5;

fn loose(pieces: LoosenessPieces, form: LoosenessForm) -> Box<dyn NonlinearElement> {
    build(looseness(0, pieces, form, GAP, 3e5, 8e5, 1e9), 1)
}

proptest! {
    /// Looseness tangent = FD (both laws, both piece counts), away from the
    /// breakpoints 0 and δ (|y| and |y − δ| > 1e-3 δ so the FD stencil of
    /// 1e-6·δ never straddles a kink).
    #[test]
    fn looseness_tangent_matches_fd(y in -3.0 * GAP..4.0 * GAP, three in any::<bool>(), secant in any::<bool>()) {
        prop_assume!(y.abs() > 1e-3 * GAP && (y - GAP).abs() > 1e-3 * GAP);
        let e = loose(
            if three { LoosenessPieces::ThreePiece } else { LoosenessPieces::TwoPiece },
            if secant { LoosenessForm::Secant } else { LoosenessForm::Continuous },
        );
        check_tangent(e.as_ref(), 0.0, &[y], &[0.0], GAP, 1.0);
    }

    /// Rub tangent = FD for every normal and friction law, in contact
    /// (penetration 1e-3 c … 0.5 c), at any whirl velocity; for tanh slip the
    /// velocity terms ∂F/∂q̇ are exercised too.
    #[test]
    fn rub_tangent_matches_fd(
        pen in 1e-3..0.5_f64, ang in 0.0..std::f64::consts::TAU,
        vx in -0.5..0.5_f64, vy in -0.5..0.5_f64, law in 0usize..6, omega in -500.0..500.0_f64,
    ) {
        let c = 2e-4;
        let normal = if law % 2 == 0 { NormalLaw::Linear { k_r: 5e6 } } else { NormalLaw::Hertz { a_m: 1.41e-8 } };
        let friction = match law / 2 {
            0 => FrictionLaw::Eq8,
            1 => FrictionLaw::Slip { v_reg_m_s: 0.0 },
            _ => FrictionLaw::Slip { v_reg_m_s: 0.5 },
        };
        let e = build(rub(c, normal, 0.3, friction), 2);
        let r = c * (1.0 + pen);
        let q = [r * ang.cos(), r * ang.sin()];
        let v = [vx, vy];
        // un-regularised slip: stay away from v_s = 0 (the sign kink)
        let vs = omega * 0.04 + (q[0] * v[1] - q[1] * v[0]) / r;
        prop_assume!(law / 2 != 1 || vs.abs() > 1e-3);
        check_tangent(e.as_ref(), omega, &q, &v, c, 1.0);
    }

    /// Continuous looseness force is continuous at y = 0 and y = δ (jump
    /// below 1e-9 of the force scale kf3·δ for a 1e-15 δ offset: only the
    /// slope k ≤ 1e9 times the offset remains); the secant law jumps by
    /// (k_above − kf2)·δ at δ.
    #[test]
    fn looseness_continuity(three in any::<bool>()) {
        let pieces = if three { LoosenessPieces::ThreePiece } else { LoosenessPieces::TwoPiece };
        let c = loose(pieces, LoosenessForm::Continuous);
        let s = loose(pieces, LoosenessForm::Secant);
        let eps = 1e-15 * GAP;
        for y0 in [0.0, GAP] {
            let (fa, _, _) = eval(c.as_ref(), 0.0, &[y0 - eps], &[0.0]);
            let (fb, _, _) = eval(c.as_ref(), 0.0, &[y0 + eps], &[0.0]);
            prop_assert!((fa[0] - fb[0]).abs() <= 1e-9 * 1e9 * GAP);
        }
        let k_above = if three { 3e5 + 8e5 } else { 1e9 };
        let (fa, _, _) = eval(s.as_ref(), 0.0, &[GAP * (1.0 - 1e-12)], &[0.0]);
        let (fb, _, _) = eval(s.as_ref(), 0.0, &[GAP * (1.0 + 1e-12)], &[0.0]);
        let jump = fb[0] - fa[0];
        prop_assert!((jump + (k_above - 8e5) * GAP).abs() <= 1e-6 * k_above * GAP);
    }

    /// Rub force is continuous across r = c for the linear and Hertz laws
    /// (F_n → 0): |F| at r = c(1 + 1e-12) below k_r·1e-12·c·(1 + f) + rounding.
    #[test]
    fn rub_continuity(ang in 0.0..std::f64::consts::TAU) {
        let c = 2e-4;
        for normal in [NormalLaw::Linear { k_r: 5e6 }, NormalLaw::Hertz { a_m: 1.41e-8 }] {
            let e = build(rub(c, normal, 0.3, FrictionLaw::Eq8), 2);
            let r = c * (1.0 + 1e-12);
            let (f, _, _) = eval(e.as_ref(), 100.0, &[r * ang.cos(), r * ang.sin()], &[0.0, 0.0]);
            let (f0, _, _) = eval(e.as_ref(), 100.0, &[c * 0.999 * ang.cos(), c * 0.999 * ang.sin()], &[0.0, 0.0]);
            prop_assert_eq!(f0, vec![0.0, 0.0]);
            prop_assert!(f[0].hypot(f[1]) < 5e6 * 1e-12 * c * 1.3 * 10.0 + 1e-12);
        }
    }

    /// Eq. 8 literal form: F_x = −(F_n/r)(x − f y), F_y = −(F_n/r)(f x + y);
    /// Slip (sign and tanh with v_reg ≪ v_s) gives the same when Ω·R
    /// dominates the whirl velocity (v_s = 471·0.04 = 18.8 m/s vs 0.1 m/s;
    /// tanh(188) = 1 to rounding): rel 1e-12.
    #[test]
    fn eq8_equals_slip_when_spin_dominates(pen in 1e-3..0.5_f64, ang in 0.0..std::f64::consts::TAU, vx in -0.1..0.1_f64, vy in -0.1..0.1_f64) {
        let c = 2e-4;
        let omega = 471.0;
        let normal = NormalLaw::Linear { k_r: 5e6 };
        let r = c * (1.0 + pen);
        let q = [r * ang.cos(), r * ang.sin()];
        let v = [vx, vy];
        let fnn = 5e6 * (r - c);
        let lit = [-(fnn / r) * (q[0] - 0.3 * q[1]), -(fnn / r) * (0.3 * q[0] + q[1])];
        for friction in [FrictionLaw::Eq8, FrictionLaw::Slip { v_reg_m_s: 0.0 }, FrictionLaw::Slip { v_reg_m_s: 0.1 }] {
            let e = build(rub(c, normal, 0.3, friction), 2);
            let (f, _, _) = eval(e.as_ref(), omega, &q, &v);
            for i in 0..2 {
                prop_assert!((f[i] - lit[i]).abs() <= 1e-12 * fnn);
            }
        }
        // and slip reverses the friction when the contact slips backwards
        let e = build(rub(c, normal, 0.3, FrictionLaw::Slip { v_reg_m_s: 0.0 }), 2);
        let (f, _, _) = eval(e.as_ref(), -omega, &q, &v);
        let rev = [-(fnn / r) * (q[0] + 0.3 * q[1]), -(fnn / r) * (-0.3 * q[0] + q[1])];
        for i in 0..2 {
            prop_assert!((f[i] - rev[i]).abs() <= 1e-12 * fnn);
        }
    }
}

/// Near and at r = 0 the rub element returns finite zeros (contact needs r > c > 0).
#[test]
fn rub_finite_at_origin() {
    let e = build(
        rub(
            2e-4,
            NormalLaw::Hertz { a_m: 1.41e-8 },
            0.3,
            FrictionLaw::Slip { v_reg_m_s: 0.01 },
        ),
        2,
    );
    for q in [[0.0, 0.0], [1e-300, 0.0], [0.0, -1e-200]] {
        let (f, dq, dv) = eval(e.as_ref(), 300.0, &q, &[1.0, -2.0]);
        assert!(f.iter().chain(&dq).chain(&dv).all(|x| *x == 0.0));
        let mut s = [0.0; 2];
        e.switching(300.0, &q, &[1.0, -2.0], &mut s);
        assert!(s.iter().all(|x| x.is_finite()));
    }
}

/// Invalid specs are rejected with the field named (no panic on user input).
#[test]
fn invalid_specs_rejected() {
    let err = elements_from_faults(
        &[rub(
            -1.0,
            NormalLaw::Linear { k_r: 1.0 },
            0.3,
            FrictionLaw::Eq8,
        )],
        &xy_dofs(1),
    )
    .unwrap_err();
    assert!(err.to_string().contains("clearance_m"), "{err}");
    let err = elements_from_faults(
        &[looseness(
            5,
            LoosenessPieces::TwoPiece,
            LoosenessForm::Continuous,
            1e-5,
            0.0,
            1.0,
            1.0,
        )],
        &y_dof(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("out of range"), "{err}");
}
