//! Refusals with clear errors: massless DOF, free-free static problem, malformed input.

mod common;
use common::*;
use rotordyn_linear::*;

/// A DOF with no mass (zero row of M) cannot be put in state-space form: the error
/// names that DOF.
#[test]
fn massless_dof_is_named() {
    let mut sys = jeffcott(0.05);
    sys.m[(1, 1)] = 0.0;
    match modal(&sys, 0.0, Linearization::Closed) {
        Err(LinearError::SingularMass { dof, index }) => {
            assert_eq!(dof, "node1.y");
            assert_eq!(index, 1);
        }
        other => panic!("expected SingularMass, got {other:?}"),
    }
    assert!(matches!(
        campbell(&sys, &[0.0, 10.0], 1, Linearization::Closed),
        Err(LinearError::SingularMass { .. })
    ));
}

/// A mass matrix that is singular without a zero row (two DOFs with a rank-1 mass
/// block) is caught by the Cholesky factorisation.
#[test]
fn rank_deficient_mass() {
    let mut sys = jeffcott(0.05);
    for i in 0..2 {
        for j in 0..2 {
            sys.m[(i, j)] = 10.0;
        }
    }
    assert!(matches!(
        modal(&sys, 0.0, Linearization::Closed),
        Err(LinearError::SingularMass { index: 1, .. })
    ));
}

/// Free-free: no support, K = 0 on the translations: singular stiffness refused.
#[test]
fn free_free_static_is_refused() {
    let mut sys = jeffcott(0.05);
    sys.k = faer::Mat::zeros(2, 2);
    sys.gravity = vec![0.0, -98.1];
    assert!(matches!(
        static_deflection(&sys, Linearization::Closed),
        Err(LinearError::SingularStiffness { .. })
    ));
}

/// An undamped system driven exactly at resonance: dynamic stiffness is zero.
#[test]
fn undamped_resonance_is_refused() {
    // m = 1, k = 4: ωn = 2 exactly, so k − ω²m is exactly zero in floating point.
    let mut sys = jeffcott(0.0);
    for i in 0..2 {
        sys.m[(i, i)] = 1.0;
        sys.k[(i, i)] = 4.0;
    }
    assert!(matches!(
        harmonic_response(&sys, 2.0, Linearization::Closed),
        Err(LinearError::SingularDynamicStiffness { .. })
    ));
}

/// Malformed systems and parameters.
#[test]
fn malformed_input() {
    let mut sys = jeffcott(0.05);
    sys.gravity = vec![0.0];
    assert!(matches!(
        modal(&sys, 0.0, Linearization::Closed),
        Err(LinearError::DimensionMismatch { .. })
    ));
    let mut sys = jeffcott(0.05);
    sys.unbalance[0].dof_y = 7;
    assert!(matches!(
        unbalance_response(&sys, &[1.0], &[], Linearization::Closed),
        Err(LinearError::DofOutOfRange { index: 7, .. })
    ));
    let sys = jeffcott(0.05);
    assert!(matches!(
        modal(&sys, f64::NAN, Linearization::Closed),
        Err(LinearError::InvalidParameter { .. })
    ));
    assert!(matches!(
        unbalance_response(&sys, &[1.0], &[9], Linearization::Closed),
        Err(LinearError::UnknownNode { node: 9, .. })
    ));
    assert!(matches!(
        critical_speeds(&sys, (10.0, 1.0), Linearization::Closed, 1),
        Err(LinearError::InvalidParameter { .. })
    ));
    let mut sys = jeffcott(0.05);
    sys.k[(0, 0)] = f64::INFINITY;
    assert!(matches!(
        modal(&sys, 0.0, Linearization::Closed),
        Err(LinearError::NonFinite { .. })
    ));
    let mut sys = jeffcott(0.05);
    sys.unbalance[0].magnitude_kg_m = f64::NAN;
    assert!(matches!(
        harmonic_response(&sys, 100.0, Linearization::Closed),
        Err(LinearError::NonFinite { .. })
    ));
}
