//! The guard of the general (non-symmetric) eigen-solve (issue 17, item 1):
//! with the symmetric route switched off, the input on which faer 0.24's real
//! Schur loops forever (paper rotor, 32 Rayleigh elements, undamped, 0 rpm)
//! must still return, through the unblocked-QR retry after the time limit,
//! with the symmetric route's frequencies (a second, independent algorithm).
//!
//! Tolerance: the unblocked QR on the order-264 state matrix (eigenvalue
//! spread ~1e11 with exactly double roots) is accurate to about the splitting
//! δ it shows inside each repeated pair; bound 1e-8 + 2δ relative.
//!
//! Own test binary: the stalled worker thread keeps spinning until the
//! process exits.

mod common;
use common::*;
use rotordyn_linear::*;
use std::time::{Duration, Instant};

#[test]
fn stalled_schur_falls_back_to_unblocked_qr() {
    let t = rotordyn_model::presets::toml("paper-ross").unwrap();
    let t = t
        .replace("theory = \"timoshenko\"", "theory = \"rayleigh\"")
        .replace("elements = 4", "elements = 32")
        .replace("c = 2e3", "c = 0.0");
    let m = rotordyn_model::Model::from_toml_str(&t, "paper-ross variant").unwrap();
    let sys = rotordyn_fe::assemble(&m).unwrap();
    let reference = modal(&sys, 0.0, Linearization::Closed).unwrap();

    let limit = Duration::from_millis(1500);
    let opt = EigenOptions {
        symmetric_when_conservative: false,
        time_limit: Some(limit),
    };
    let mut solver = ModalSolver::with_options(&sys, Linearization::Closed, opt).unwrap();
    let t0 = Instant::now();
    let res = solver.modal(0.0).unwrap();
    let took = t0.elapsed();
    println!("guarded general solve: {took:?} (limit {limit:?})");
    assert_eq!(solver.last_method(), EigenMethod::GeneralUnblocked);
    assert_eq!(res.modes.len(), reference.modes.len());
    for k in (0..8).step_by(2) {
        let split = rel(res.modes[k].wd_hz, res.modes[k + 1].wd_hz);
        for j in [k, k + 1] {
            let (a, b) = (res.modes[j].wd_hz, reference.modes[j].wd_hz);
            println!("mode {j}: unblocked {a:.12} Hz, symmetric {b:.12} Hz");
            assert!(rel(a, b) < 1e-8 + 2.0 * split, "mode {j}: {a} vs {b}");
            assert!(res.modes[j].damping_ratio.abs() < 1e-8);
        }
    }
    // The same solver keeps working on a well-posed speed afterwards.
    solver.modal(100.0).unwrap();
    assert_eq!(solver.last_method(), EigenMethod::General);
}
