//! Hand-built small `RotorSystem`s for the integration tests.
#![allow(dead_code)]

use faer::Mat;
use rotordyn_fe::{
    Direction, Dof, DofMap, FaultSpec, FrictionLaw, LoosenessForm, LoosenessPieces, LoosenessSpec,
    NodeKind, NormalLaw, RotorSystem, RubSpec, UnbalanceLoad,
};

/// DOF map of `nodes` shaft nodes with x and y only (node numbers from 1).
pub fn xy_dofs(nodes: usize) -> DofMap {
    let mut d = DofMap::new();
    for node in 1..=nodes {
        for dir in [Direction::X, Direction::Y] {
            d.push(Dof {
                node,
                dir,
                kind: NodeKind::Shaft,
            });
        }
    }
    d
}

/// One pedestal DOF (node 1, y).
pub fn y_dof() -> DofMap {
    let mut d = DofMap::new();
    d.push(Dof {
        node: 1,
        dir: Direction::Y,
        kind: NodeKind::Pedestal,
    });
    d
}

pub fn mat(n: usize, entries: &[(usize, usize, f64)]) -> Mat<f64> {
    let mut m = Mat::<f64>::zeros(n, n);
    for &(i, j, v) in entries {
        m[(i, j)] += v;
    }
    m
}

pub fn system(dofs: DofMap, m: Mat<f64>, c: Mat<f64>, k: Mat<f64>, g: Mat<f64>) -> RotorSystem {
    RotorSystem {
        dofs,
        nodes: Vec::new(),
        bearings: Vec::new(),
        m,
        c,
        k,
        g,
        tabulated: Vec::new(),
        unbalance: Vec::new(),
        harmonic: Vec::new(),
        gravity: Vec::new(),
        faults: Vec::new(),
    }
}

/// VALIDATION.md L1 Jeffcott rotor: m = 10 kg, k = 1e6 N/m, ζ = 0.05,
/// unbalance U = m·e = 1e-3 kg·m (e = 1e-4 m) on DOFs (x, y) = (0, 1).
pub const JM: f64 = 10.0;
pub const JK: f64 = 1e6;
pub const JZETA: f64 = 0.05;
pub const JE: f64 = 1e-4;

pub fn jeffcott() -> RotorSystem {
    let c = 2.0 * JZETA * (JK * JM).sqrt();
    let mut s = system(
        xy_dofs(1),
        mat(2, &[(0, 0, JM), (1, 1, JM)]),
        mat(2, &[(0, 0, c), (1, 1, c)]),
        mat(2, &[(0, 0, JK), (1, 1, JK)]),
        mat(2, &[]),
    );
    s.unbalance.push(UnbalanceLoad {
        node: 1,
        dof_x: 0,
        dof_y: 1,
        magnitude_kg_m: JM * JE,
        phase_rad: 0.0,
    });
    s
}

pub fn rub(clearance: f64, normal: NormalLaw, f: f64, friction: FrictionLaw) -> FaultSpec {
    FaultSpec::Rub(RubSpec {
        node: 1,
        dof_x: 0,
        dof_y: 1,
        clearance_m: clearance,
        normal,
        friction_coefficient: f,
        friction,
        contact_radius_m: 0.04,
    })
}

pub fn looseness(
    dof: usize,
    pieces: LoosenessPieces,
    form: LoosenessForm,
    gap: f64,
    kf1: f64,
    kf2: f64,
    kf3: f64,
) -> FaultSpec {
    FaultSpec::Looseness(LoosenessSpec {
        dof,
        pieces,
        form,
        gap_m: gap,
        kf1,
        kf2,
        kf3,
    })
}

/// Steady unbalance response by the complex solve
/// (K − Ω²M + iΩ(C + ΩG)) X = Fc − i Fs with faer; returns (Re X, Im X):
/// q(t) = Re(X e^{iΩt}) = Re X cos Ωt − Im X sin Ωt.
pub fn harmonic(sys: &RotorSystem, omega: f64) -> (Vec<f64>, Vec<f64>) {
    use faer::c64;
    let n = sys.dofs.len();
    let a = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(
            sys.k[(i, j)] - omega * omega * sys.m[(i, j)],
            omega * (sys.c[(i, j)] + omega * sys.g[(i, j)]),
        )
    });
    let mut f = Mat::<c64>::zeros(n, 1);
    for u in &sys.unbalance {
        let amp = u.magnitude_kg_m * omega * omega;
        // F_x = amp cos(Ωt + φ) = Re(amp e^{iφ} e^{iΩt}); F_y = amp sin(Ωt + φ) = Re(−i amp e^{iφ} e^{iΩt})
        let e = c64::new(u.phase_rad.cos(), u.phase_rad.sin());
        f[(u.dof_x, 0)] += e * amp;
        f[(u.dof_y, 0)] += e * c64::new(0.0, -amp);
    }
    use faer::linalg::solvers::Solve;
    let x = a.partial_piv_lu().solve(&f);
    (
        (0..n).map(|i| x[(i, 0)].re).collect(),
        (0..n).map(|i| x[(i, 0)].im).collect(),
    )
}

/// The linear steady state at time t (q, v) from `harmonic`.
pub fn harmonic_state(sys: &RotorSystem, omega: f64, t: f64) -> (Vec<f64>, Vec<f64>) {
    let (re, im) = harmonic(sys, omega);
    let (s, c) = (omega * t).sin_cos();
    let q = re.iter().zip(&im).map(|(r, i)| r * c - i * s).collect();
    let v = re
        .iter()
        .zip(&im)
        .map(|(r, i)| omega * (-r * s - i * c))
        .collect();
    (q, v)
}

/// One DOF of mass `m` (kg) on a three-piece looseness element and nothing
/// else (VALIDATION.md T2): gap `gap` (m), stiffness `kgap` on [0, δ],
/// `kbelow` below 0 and `kabove` above δ (N/m), force law `form`.
pub fn looseness_oscillator(
    m: f64,
    form: LoosenessForm,
    gap: f64,
    kgap: f64,
    kbelow: f64,
    kabove: f64,
) -> RotorSystem {
    let mut sys = system(
        y_dof(),
        mat(1, &[(0, 0, m)]),
        mat(1, &[]),
        mat(1, &[]),
        mat(1, &[]),
    );
    sys.faults.push(looseness(
        0,
        LoosenessPieces::ThreePiece,
        form,
        gap,
        kabove - kgap,
        kgap,
        kbelow,
    ));
    sys
}

/// Forcing frequency of [`pressed`] (rad/s).
pub const PRESSED_OMEGA: f64 = 0.2;

/// The pressed mass of the resting tests (`rest.rs`, `rest_newmark.rs`):
/// DOF y (m = 1 kg, c = 4 N·s/m, no spring) pressed by
/// P(t) = p0 + amplitude·sin(Ωt + phase) onto a stop at δ = 0.1 m whose
/// secant law jumps from −0.1 N to −10 N there; x is a dummy linear
/// oscillator (m = 1 kg, c = 0.5 N·s/m, k = 1 N/m) carrying the
/// forcing's other component.
pub fn pressed(p0: f64, amplitude: f64, phase: f64) -> RotorSystem {
    let mut sys = system(
        xy_dofs(1),
        mat(2, &[(0, 0, 1.0), (1, 1, 1.0)]),
        mat(2, &[(0, 0, 0.5), (1, 1, 4.0)]),
        mat(2, &[(0, 0, 1.0)]),
        mat(2, &[]),
    );
    sys.gravity = vec![0.0, p0];
    sys.unbalance.push(UnbalanceLoad {
        node: 1,
        dof_x: 0,
        dof_y: 1,
        magnitude_kg_m: amplitude / (PRESSED_OMEGA * PRESSED_OMEGA),
        phase_rad: phase,
    });
    sys.faults.push(looseness(
        1,
        rotordyn_fe::LoosenessPieces::ThreePiece,
        LoosenessForm::Secant,
        0.1,
        99.0,
        1.0,
        1.0,
    ));
    sys
}

/// The first rest's first grid step and the first one after it, in a run
/// of (grid time, resting force).
pub fn rest_span(run: &[(f64, Option<f64>)]) -> (usize, usize) {
    let start = run
        .iter()
        .position(|(_, f)| f.is_some())
        .expect("comes to rest");
    let end = start
        + run[start..]
            .iter()
            .position(|(_, f)| f.is_none())
            .expect("leaves");
    (start, end)
}

/// Shooting with `n` steps per period and no event location: the exact
/// trapezoidal map and its exact tangent, Newton to 1e-11.
pub fn exact_shooting(n: usize) -> rotordyn_transient::ShootingSettings {
    rotordyn_transient::ShootingSettings {
        transient: rotordyn_transient::TransientSettings {
            steps_per_period: n,
            event_location: false,
            ..Default::default()
        },
        tolerance: 1e-11,
        ..Default::default()
    }
}
