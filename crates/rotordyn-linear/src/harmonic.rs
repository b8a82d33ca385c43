//! Steady harmonic response: unbalance response and general forced response.
//!
//! A force F(t) = Re(F̂ e^{iωt}) on the rotor spinning at Ω gives the steady
//! response q(t) = Re(q̂ e^{iωt}) with
//!
//! ```text
//! [K(Ω) − ω² M + iω (C(Ω) + Ω G)] q̂ = F̂ .
//! ```
//!
//! The unbalance U at phase φ (F_x = UΩ² cos(Ωt+φ), F_y = UΩ² sin(Ωt+φ)) is the
//! synchronous case ω = Ω with F̂_x = UΩ² e^{iφ}, F̂_y = −i UΩ² e^{iφ}.
//!
//! **Phase convention.** Each direction is reported as x(t) = A_x cos(Ωt − lag_x),
//! y(t) = A_y sin(Ωt − lag_y): the lag (deg, in [0, 360)) of the response behind
//! the force of a unit unbalance at phase 0 (the rotor's reference mark), i.e.
//! lag_x = −arg X̂, lag_y = −arg(i Ŷ). For a single unbalance at phase φ the lag
//! behind that unbalance's own force is lag − φ. A Jeffcott rotor has
//! lag = atan2(2ζr, 1 − r²) in both directions.
//!
//! **Orbit.** x + iy = a_f e^{iΩt} + a_b e^{−iΩt} with a_f = (X̂ + iŶ)/2,
//! a_b = conj(X̂ − iŶ)/2: an ellipse with semi-axes |a_f| + |a_b| and
//! ||a_f| − |a_b||, whirling forward when |a_f| > |a_b|.

use crate::complex::ComplexValue;
use crate::error::LinearError;
use crate::operators;
use crate::whirl::Whirl;
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use rotordyn_fe::{Direction, Linearization, RotorSystem};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Reusable data for repeated harmonic solves of one system.
struct Harmonic<'a> {
    sys: &'a RotorSystem,
    lin: Linearization,
    n: usize,
    k: Mat<f64>,
    c: Mat<f64>,
    d: Mat<c64>,
}

impl<'a> Harmonic<'a> {
    fn new(sys: &'a RotorSystem, lin: Linearization) -> Result<Self, LinearError> {
        let n = operators::validate(sys)?;
        Ok(Harmonic {
            sys,
            lin,
            n,
            k: operators::stiffness(sys, 0.0, lin),
            c: operators::damping(sys, 0.0),
            d: Mat::zeros(n, n),
        })
    }

    /// Solves the dynamic-stiffness system for F̂ at spin Ω and frequency ω.
    fn solve(&mut self, spin: f64, freq: f64, force: &[c64]) -> Result<Vec<c64>, LinearError> {
        operators::check_speed("speed", spin)?;
        operators::check_speed("frequency", freq)?;
        let n = self.n;
        if force.len() != n {
            return Err(LinearError::DimensionMismatch {
                what: "force".to_string(),
                expected: n,
                found: force.len().to_string(),
            });
        }
        if !self.sys.tabulated.is_empty() {
            self.k = operators::stiffness(self.sys, spin, self.lin);
            self.c = operators::damping(self.sys, spin);
        }
        let sys = self.sys;
        for j in 0..n {
            for i in 0..n {
                let re = self.k[(i, j)] - freq * freq * sys.m[(i, j)];
                let im = freq * (self.c[(i, j)] + spin * sys.g[(i, j)]);
                self.d[(i, j)] = c64::new(re, im);
            }
        }
        let lu = self.d.partial_piv_lu();
        let u = lu.U();
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for i in 0..n {
            let a = u[(i, i)].norm();
            lo = lo.min(a);
            hi = hi.max(a);
        }
        let rcond = if hi > 0.0 { lo / hi } else { 0.0 };
        if rcond.is_nan() || rcond <= (n as f64) * f64::EPSILON {
            return Err(LinearError::SingularDynamicStiffness {
                omega_rad_s: spin,
                rcond,
            });
        }
        let mut rhs = Mat::<c64>::zeros(n, 1);
        for (i, f) in force.iter().enumerate() {
            rhs[(i, 0)] = *f;
        }
        let x = lu.solve(&rhs);
        let out: Vec<c64> = (0..n).map(|i| x[(i, 0)]).collect();
        if out.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(LinearError::SingularDynamicStiffness {
                omega_rad_s: spin,
                rcond,
            });
        }
        Ok(out)
    }
}

/// Complex unbalance force amplitudes F̂ (N) at spin Ω (rad/s), one per DOF.
pub fn unbalance_force(sys: &RotorSystem, omega_rad_s: f64) -> Result<Vec<c64>, LinearError> {
    let n = operators::validate(sys)?;
    let mut f = vec![c64::new(0.0, 0.0); n];
    let w2 = omega_rad_s * omega_rad_s;
    for u in &sys.unbalance {
        let a = c64::from_polar(u.magnitude_kg_m * w2, u.phase_rad);
        if let Some(fx) = f.get_mut(u.dof_x) {
            *fx += a;
        }
        if let Some(fy) = f.get_mut(u.dof_y) {
            *fy += c64::new(0.0, -1.0) * a;
        }
    }
    Ok(f)
}

/// Complex amplitudes F̂ (N) of all synchronous forcing at spin Ω (rad/s):
/// the unbalance's U Ω² e^{iφ} ([`unbalance_force`]) plus the harmonic
/// forces' A e^{iφ} (`[[harmonic_forces]]`, amplitude independent of Ω),
/// so that F(t) = Re(F̂ e^{iΩt}).
pub fn synchronous_force(sys: &RotorSystem, omega_rad_s: f64) -> Result<Vec<c64>, LinearError> {
    let mut f = unbalance_force(sys, omega_rad_s)?;
    for h in &sys.harmonic {
        if let Some(fd) = f.get_mut(h.dof) {
            *fd += c64::from_polar(h.amplitude_n, h.phase_rad);
        }
    }
    Ok(f)
}

/// Steady response phasors q̂ (m, rad per DOF) to the system's synchronous
/// forcing (unbalance and harmonic forces, [`synchronous_force`]) at spin
/// Ω (rad/s): q(t) = Re(q̂ e^{iΩt}). This is the linear steady state used as a
/// reference by the transient solver.
pub fn harmonic_response(
    sys: &RotorSystem,
    omega_rad_s: f64,
    lin: Linearization,
) -> Result<Vec<c64>, LinearError> {
    let f = synchronous_force(sys, omega_rad_s)?;
    Harmonic::new(sys, lin)?.solve(omega_rad_s, omega_rad_s, &f)
}

/// Steady response to a general harmonic force Re(F̂ e^{iωt}) at excitation
/// frequency ω (rad/s) while the rotor spins at Ω (rad/s).
pub fn forced_response(
    sys: &RotorSystem,
    spin_rad_s: f64,
    freq_rad_s: f64,
    lin: Linearization,
    force: &[c64],
) -> Result<Vec<c64>, LinearError> {
    Harmonic::new(sys, lin)?.solve(spin_rad_s, freq_rad_s, force)
}

/// Response of one node over the speed sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NodeResponse {
    /// Node number.
    pub node: usize,
    /// Name of the x DOF (`node4.x`), or `None` if the node has none.
    pub dof_x: Option<String>,
    /// Name of the y DOF, or `None`.
    pub dof_y: Option<String>,
    /// 0-peak amplitude |X̂| per speed (m); 0 without an x DOF.
    pub amplitude_x_m: Vec<f64>,
    /// 0-peak amplitude |Ŷ| per speed (m); 0 without a y DOF.
    pub amplitude_y_m: Vec<f64>,
    /// Lag of x behind the reference force (deg, [0, 360)), see module docs.
    pub phase_lag_x_deg: Vec<f64>,
    /// Lag of y behind the reference force (deg, [0, 360)).
    pub phase_lag_y_deg: Vec<f64>,
    /// Orbit major semi-axis (m).
    pub major_m: Vec<f64>,
    /// Orbit minor semi-axis (m), ≥ 0.
    pub minor_m: Vec<f64>,
    /// Orbit whirl sense (Mixed = straight-line orbit within 1 %).
    pub whirl: Vec<Whirl>,
    /// Complex phasor X̂ per speed.
    pub x: Vec<ComplexValue>,
    /// Complex phasor Ŷ per speed.
    pub y: Vec<ComplexValue>,
}

/// Result of [`unbalance_response`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnbalanceResult {
    /// Linearisation of nonlinear supports.
    pub linearization: Linearization,
    /// Speeds (rad/s).
    pub speeds_rad_s: Vec<f64>,
    /// Speeds (rpm).
    pub speeds_rpm: Vec<f64>,
    /// One entry per requested node.
    pub nodes: Vec<NodeResponse>,
}

/// Orbit of phasors (X̂, Ŷ): (major, minor, whirl).
pub fn orbit(x: c64, y: c64) -> (f64, f64, Whirl) {
    let i = c64::new(0.0, 1.0);
    let af = 0.5 * (x + i * y).norm();
    let ab = 0.5 * (x - i * y).norm();
    let whirl = if af + ab > 0.0 {
        Whirl::from_share(af * af / (af * af + ab * ab))
    } else {
        Whirl::Mixed
    };
    (af + ab, (af - ab).abs(), whirl)
}

fn lag_deg(z: c64) -> f64 {
    if z.norm() == 0.0 {
        return 0.0;
    }
    let d = (-z.arg()).to_degrees();
    let d = d.rem_euclid(360.0);
    if d >= 360.0 {
        0.0
    } else {
        d
    }
}

/// Unbalance response of the given nodes (all nodes if `nodes` is empty) over the
/// speeds (rad/s), nonlinear supports linearised as `lin`.
pub fn unbalance_response(
    sys: &RotorSystem,
    speeds_rad_s: &[f64],
    nodes: &[usize],
    lin: Linearization,
) -> Result<UnbalanceResult, LinearError> {
    let mut h = Harmonic::new(sys, lin)?;
    let dofs = &sys.dofs;
    let list: Vec<usize> = if nodes.is_empty() {
        dofs.nodes()
    } else {
        nodes.to_vec()
    };
    let mut idx = Vec::with_capacity(list.len());
    for &node in &list {
        let ix = dofs.index(node, Direction::X);
        let iy = dofs.index(node, Direction::Y);
        if ix.is_none() && iy.is_none() {
            return Err(LinearError::UnknownNode {
                node,
                dir: "x or y".to_string(),
            });
        }
        idx.push((node, ix, iy));
    }
    let mut out: Vec<NodeResponse> = idx
        .iter()
        .map(|&(node, ix, iy)| NodeResponse {
            node,
            dof_x: ix.map(|i| dofs.name(i)),
            dof_y: iy.map(|i| dofs.name(i)),
            amplitude_x_m: Vec::with_capacity(speeds_rad_s.len()),
            amplitude_y_m: Vec::with_capacity(speeds_rad_s.len()),
            phase_lag_x_deg: Vec::with_capacity(speeds_rad_s.len()),
            phase_lag_y_deg: Vec::with_capacity(speeds_rad_s.len()),
            major_m: Vec::with_capacity(speeds_rad_s.len()),
            minor_m: Vec::with_capacity(speeds_rad_s.len()),
            whirl: Vec::with_capacity(speeds_rad_s.len()),
            x: Vec::with_capacity(speeds_rad_s.len()),
            y: Vec::with_capacity(speeds_rad_s.len()),
        })
        .collect();
    let zero = c64::new(0.0, 0.0);
    let i = c64::new(0.0, 1.0);
    for &w in speeds_rad_s {
        let f = synchronous_force(sys, w)?;
        let q = h.solve(w, w, &f)?;
        for (r, &(_, ix, iy)) in out.iter_mut().zip(&idx) {
            let x = ix.and_then(|k| q.get(k).copied()).unwrap_or(zero);
            let y = iy.and_then(|k| q.get(k).copied()).unwrap_or(zero);
            let (major, minor, whirl) = orbit(x, y);
            r.amplitude_x_m.push(x.norm());
            r.amplitude_y_m.push(y.norm());
            r.phase_lag_x_deg.push(lag_deg(x));
            r.phase_lag_y_deg.push(lag_deg(i * y));
            r.major_m.push(major);
            r.minor_m.push(minor);
            r.whirl.push(whirl);
            r.x.push(x.into());
            r.y.push(y.into());
        }
    }
    Ok(UnbalanceResult {
        linearization: lin,
        speeds_rad_s: speeds_rad_s.to_vec(),
        speeds_rpm: speeds_rad_s.iter().map(|w| w * 30.0 / PI).collect(),
        nodes: out,
    })
}
