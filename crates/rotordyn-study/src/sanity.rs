//! Physical sanity checks run before a transient run: each returns a warning
//! with the numbers behind it (never an error: the user may know better).
//!
//! With Ω = 2π·n/60 (n in rpm) and N steps per revolution the time step is
//! Δt = 2π/(Ω N). The checks and their rules:
//!
//! - **`dt-too-coarse`** (stiffest linear mode): the modes of the linearised
//!   system at Ω ([`rotordyn_linear::modal`], looseness supports at the
//!   model's `linearization`); the stiffest is the one with the largest
//!   |λ| = 2π·f_n. Newmark's average-acceleration rule is unconditionally
//!   stable but lengthens a period by ΔT/T ≈ (ω_n Δt)²/12; with fewer than
//!   [`MIN_STEPS_PER_PERIOD`] = 8 steps per period (ω_n Δt > 2π/8) that
//!   error exceeds 5 %. Every computed oscillatory mode counts as one that
//!   matters (overdamped roots do not oscillate and are left out): the FE
//!   mesh is the user's statement of which modes to resolve.
//! - **`dt-too-coarse-contact`**: the same rule for each contact frequency
//!   f_c = √(k/m)/2π: a linear rub uses k = k_r and m = M[x, x] of its node
//!   (the node's translational mass from the assembled `M`, disk included);
//!   a looseness support uses its stiffest piece, k = max(kf2, kf3, kf1 + kf2
//!   for the three-piece law), on m = M[d, d] of the pedestal DOF. A Hertz
//!   rub has no constant stiffness and is not checked.
//! - **`near-singular-stiffness`**: the reciprocal condition number
//!   r = σ_min/σ_max of K_lin(Ω) (singular values). A linear solve with K
//!   loses about log₁₀(1/r) of the 16 decimal digits of `f64`; below
//!   [`RCOND_WARN`] = 1e-12 fewer than four digits are left
//!   (ε/r > 2.2e-4), typically a bearing that is almost zero (a rigid-body
//!   mode) or many decades stiffer than the shaft.
//! - **`sag-exceeds-clearance`** (gravity on): the static deflection
//!   K_lin(0) u = F_g ([`rotordyn_linear::static_deflection`]); a rub whose
//!   radial sag √(u_x² + u_y²) at its node is ≥ its clearance is in contact
//!   at rest.
//! - **`speed-past-last-mode`**: the running frequency f_rev = n/60 exceeds
//!   the highest computed mode f_max at Ω, so the 1X excitation lies beyond
//!   everything the mesh represents (beam shafts only: a lumped rotor has no
//!   mesh, and running past its modes is a supercritical rotor).
//! - **`modal-failed`**: the modal analysis itself failed (reported, and the
//!   mode-based checks skipped).
//! - **`stale-probe`** (no numbers): a `nodeN.dir` probe of a built-in preset whose item
//!   (disk, bearing, pedestal, rub) sits on another node in this mesh
//!   ([`Model::stale_probe_warnings`]); value and limit NaN.

use rotordyn_fe::{FaultSpec, LoosenessPieces, NormalLaw, RotorSystem};
use rotordyn_model::Model;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Fewer steps than this per period of a mode or contact frequency draws a
/// `dt-too-coarse*` warning (Newmark period error ≈ (2π/8)²/12 = 5.1 %).
pub const MIN_STEPS_PER_PERIOD: f64 = 8.0;

/// Reciprocal condition number of K_lin(Ω) below which
/// `near-singular-stiffness` is raised (fewer than ~4 significant digits).
pub const RCOND_WARN: f64 = 1e-12;

/// One warning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// Short machine-readable code, e.g. `dt-too-coarse`.
    pub code: String,
    /// Human-readable message with the numbers.
    pub message: String,
    /// The checked quantity (steps per period, reciprocal condition number,
    /// sag in m, running frequency in Hz; see the module doc per code; NaN
    /// for `modal-failed`).
    pub value: f64,
    /// The limit it was compared with, in the same unit.
    pub limit: f64,
}

impl Warning {
    fn new(code: &str, message: String, value: f64, limit: f64) -> Self {
        Warning {
            code: code.to_string(),
            message,
            value,
            limit,
        }
    }
}

/// Checks a model about to be run at `speed_rpm` with `steps_per_rev` steps
/// per revolution (see the module doc for each rule). `sys` must be the
/// assembly of `model`. Never fails: a check that cannot be evaluated is
/// skipped (or reported as `modal-failed`).
pub fn check(
    model: &Model,
    sys: &RotorSystem,
    speed_rpm: f64,
    steps_per_rev: usize,
) -> Vec<Warning> {
    let mut out = Vec::new();
    let lin = rotordyn_fe::linearization_of(model);
    let omega = if speed_rpm.is_finite() {
        speed_rpm * PI / 30.0
    } else {
        0.0
    };
    let f_rev = omega / (2.0 * PI);
    // sampling rate of the transient run (Hz); None at standstill
    let fs = (f_rev > 0.0 && steps_per_rev > 0).then_some(f_rev * steps_per_rev as f64);

    match rotordyn_linear::modal(sys, omega, lin) {
        Err(e) => out.push(Warning::new(
            "modal-failed",
            format!("modal analysis at {speed_rpm} rpm failed ({e}); time-step and speed checks skipped"),
            f64::NAN,
            f64::NAN,
        )),
        Ok(r) => {
            let stiffest = r
                .modes
                .iter()
                .filter(|m| m.wn_hz.is_finite())
                .max_by(|a, b| a.wn_hz.total_cmp(&b.wn_hz));
            if let Some(m) = stiffest {
                if let Some(fs) = fs {
                    let steps = fs / m.wn_hz;
                    if steps < MIN_STEPS_PER_PERIOD {
                        out.push(Warning::new(
                            "dt-too-coarse",
                            format!(
                                "time step {:.3e} s gives {steps:.2} steps per period of the stiffest linear mode (mode {}, |λ|/2π = {:.1} Hz at {speed_rpm} rpm); at least {MIN_STEPS_PER_PERIOD} are needed (Newmark period error < 5 %): {}",
                                1.0 / fs,
                                m.index,
                                m.wn_hz,
                                steps_advice(m.wn_hz, f_rev)
                            ),
                            steps,
                            MIN_STEPS_PER_PERIOD,
                        ));
                    }
                }
                // a lumped rotor's modes are all it has, not a mesh's
                // truncation: running past them is supercritical, not an error
                if f_rev > m.wn_hz && !model.is_lumped() {
                    out.push(Warning::new(
                        "speed-past-last-mode",
                        format!(
                            "running frequency {f_rev:.1} Hz ({speed_rpm} rpm) is past the highest computed mode ({:.1} Hz): the mesh does not represent the response at 1X; refine the shaft (more elements)",
                            m.wn_hz
                        ),
                        f_rev,
                        m.wn_hz,
                    ));
                }
            }
        }
    }

    if let Some(fs) = fs {
        for (label, f_c) in contact_frequencies(sys) {
            let steps = fs / f_c;
            if steps < MIN_STEPS_PER_PERIOD {
                out.push(Warning::new(
                    "dt-too-coarse-contact",
                    format!(
                        "time step {:.3e} s gives {steps:.2} steps per period of the {label} contact frequency {f_c:.1} Hz; at least {MIN_STEPS_PER_PERIOD} are needed: {}",
                        1.0 / fs,
                        steps_advice(f_c, f_rev)
                    ),
                    steps,
                    MIN_STEPS_PER_PERIOD,
                ));
            }
        }
    }

    if let Some(w) = conditioning(sys, omega, lin) {
        out.push(w);
    }

    if model.gravity.enabled {
        if let Ok(st) = rotordyn_linear::static_deflection(sys, lin) {
            for f in &sys.faults {
                let FaultSpec::Rub(r) = f else { continue };
                let (Some(ux), Some(uy)) = (st.deflection.get(r.dof_x), st.deflection.get(r.dof_y))
                else {
                    continue;
                };
                let sag = ux.hypot(*uy);
                if sag >= r.clearance_m {
                    out.push(Warning::new(
                        "sag-exceeds-clearance",
                        format!(
                            "static sag under gravity at the rub at node {} is {:.3e} m, not less than its clearance {:.3e} m: the rotor rests on the stator",
                            r.node, sag, r.clearance_m
                        ),
                        sag,
                        r.clearance_m,
                    ));
                }
            }
        }
    }
    for message in model.stale_probe_warnings() {
        out.push(Warning::new("stale-probe", message, f64::NAN, f64::NAN));
    }
    out
}

/// Steps per revolution giving [`MIN_STEPS_PER_PERIOD`] steps per period of
/// frequency `f_hz` at running frequency `f_rev_hz`.
/// The advice of a too-coarse warning: the steps per revolution needed, or,
/// above the largest accepted `steps_per_rev`, that none will do (a mode
/// that stiff is most likely a wrong stiffness or mass value).
fn steps_advice(f_hz: f64, f_rev_hz: f64) -> String {
    let max = rotordyn_model::validate::MAX_STEPS_PER_REV;
    let n = needed_steps(f_hz, f_rev_hz);
    if n > max as u64 {
        let exact = MIN_STEPS_PER_PERIOD * f_hz / f_rev_hz;
        format!(
            "that needs steps_per_rev >= {}, above the largest accepted ({max}): check the stiffness and mass values",
            rotordyn_model::fmt_num(exact.ceil())
        )
    } else {
        format!("use steps_per_rev >= {n}")
    }
}

fn needed_steps(f_hz: f64, f_rev_hz: f64) -> u64 {
    let n = (MIN_STEPS_PER_PERIOD * f_hz / f_rev_hz).ceil();
    if n.is_finite() && n >= 1.0 {
        n as u64
    } else {
        1
    }
}

/// Diagonal mass entry M[d, d] (kg), if in range and positive.
fn diag_mass(sys: &RotorSystem, d: usize) -> Option<f64> {
    (d < sys.m.nrows() && d < sys.m.ncols())
        .then(|| sys.m[(d, d)])
        .filter(|m| m.is_finite() && *m > 0.0)
}

/// Contact frequencies f_c = √(k/m)/2π (Hz) of the linear rubs and the
/// looseness supports, with a label naming each.
pub fn contact_frequencies(sys: &RotorSystem) -> Vec<(String, f64)> {
    let mut v = Vec::new();
    for f in &sys.faults {
        let (label, k, m) = match f {
            FaultSpec::Rub(r) => match r.normal {
                NormalLaw::Linear { k_r } => (
                    format!("rub at node {}", r.node),
                    k_r,
                    diag_mass(sys, r.dof_x),
                ),
                NormalLaw::Hertz { .. } => continue,
            },
            FaultSpec::Looseness(l) => {
                let above_gap = match l.pieces {
                    LoosenessPieces::ThreePiece => l.kf1 + l.kf2,
                    LoosenessPieces::TwoPiece => l.kf3,
                };
                let k = l.kf2.max(l.kf3).max(above_gap);
                (
                    format!("looseness support at {}", sys.dofs.name(l.dof)),
                    k,
                    diag_mass(sys, l.dof),
                )
            }
        };
        if let Some(m) = m {
            let f_c = (k / m).sqrt() / (2.0 * PI);
            if f_c.is_finite() && f_c > 0.0 {
                v.push((label, f_c));
            }
        }
    }
    v
}

/// `near-singular-stiffness` when rcond(K_lin(Ω)) < [`RCOND_WARN`].
fn conditioning(sys: &RotorSystem, omega: f64, lin: rotordyn_fe::Linearization) -> Option<Warning> {
    let n = sys.dofs.len();
    if n == 0 || sys.k.nrows() != n || sys.k.ncols() != n {
        return None;
    }
    let k = sys.k_linearized(omega, lin);
    for j in 0..n {
        for i in 0..n {
            if !k[(i, j)].is_finite() {
                return None;
            }
        }
    }
    let sv = k.singular_values().ok()?;
    let smax = sv.iter().copied().fold(0.0f64, f64::max);
    let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
    let rcond = if smax > 0.0 { smin / smax } else { 0.0 };
    if rcond >= RCOND_WARN {
        return None;
    }
    let direct: Vec<(String, f64)> = sys
        .bearings
        .iter()
        .flat_map(|b| [(b.name.clone(), b.k[0]), (b.name.clone(), b.k[3])])
        .collect();
    let soft = direct.iter().min_by(|a, b| a.1.total_cmp(&b.1));
    let stiff = direct.iter().max_by(|a, b| a.1.total_cmp(&b.1));
    let bearings = match (soft, stiff) {
        (Some(s), Some(t)) => format!(
            "; softest bearing coefficient {:.3e} N/m ({}), stiffest {:.3e} N/m ({})",
            s.1, s.0, t.1, t.0
        ),
        _ => String::new(),
    };
    Some(Warning::new(
        "near-singular-stiffness",
        format!(
            "stiffness matrix is nearly singular: reciprocal condition {rcond:.2e} < {RCOND_WARN:e} (σ_min = {smin:.3e}, σ_max = {smax:.3e} N/m), a solve keeps fewer than 4 digits{bearings}"
        ),
        rcond,
        RCOND_WARN,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper preset's text with `edits` (old, new) applied, parsed and
    /// assembled.
    fn paper_with(edits: &[(&str, &str)]) -> (Model, RotorSystem) {
        let mut text = rotordyn_model::presets::toml("paper")
            .expect("paper preset exists")
            .to_string();
        for (old, new) in edits {
            assert!(text.contains(old), "preset lacks `{old}`");
            text = text.replacen(old, new, 1);
        }
        let model = Model::from_toml_str(&text, "test").expect("edited preset is valid");
        let sys = rotordyn_fe::assemble(&model).expect("assembles");
        (model, sys)
    }

    fn codes(w: &[Warning]) -> Vec<&str> {
        w.iter().map(|w| w.code.as_str()).collect()
    }

    fn rpm(n: f64) -> f64 {
        n * PI / 30.0
    }

    /// Highest |λ|/2π of the paper preset at 4500 rpm (Hz), from the modal
    /// analysis the check itself uses.
    fn paper_fmax(model: &Model, sys: &RotorSystem) -> f64 {
        rotordyn_linear::modal(sys, rpm(4500.0), rotordyn_fe::linearization_of(model))
            .expect("paper modal analysis")
            .modes
            .iter()
            .map(|m| m.wn_hz)
            .fold(0.0, f64::max)
    }

    /// |λ|/2π (Hz) of the root of det(λ²M + λ(C + ΩG) + K + kf3·e₆e₆ᵀ)
    /// near the pedestal's i√(kf3/m6), by Newton on log det:
    /// λ ← λ − 1/tr(D(λ)⁻¹ D′(λ)), D′ = 2λM + C + ΩG. The damping is
    /// switched on in 20 steps (C → s·C, s = 0 … 1), each Newton solve
    /// starting from the last root, so the root followed is the pedestal's;
    /// without `damped` only s = 0 is solved.
    fn pedestal_root_hz(sys: &RotorSystem, spin: f64, kf3: f64, m6: f64, damped: bool) -> f64 {
        use faer::linalg::solvers::Solve;
        use faer::{c64, Mat};
        let n = sys.dofs.len();
        let p = sys.dofs.index_by_name("node6.y").expect("pedestal DOF");
        let mut lam = c64::new(0.0, (kf3 / m6).sqrt());
        let steps = if damped { 20 } else { 0 };
        for s in 0..=steps {
            let cd = if damped { s as f64 / steps as f64 } else { 0.0 };
            let cg = |i: usize, j: usize| cd * sys.c[(i, j)] + spin * sys.g[(i, j)];
            for _ in 0..100 {
                let d = Mat::<c64>::from_fn(n, n, |i, j| {
                    let k = sys.k[(i, j)] + if i == p && j == p { kf3 } else { 0.0 };
                    lam * lam * sys.m[(i, j)] + lam * cg(i, j) + k
                });
                let dp = Mat::<c64>::from_fn(n, n, |i, j| {
                    lam * (2.0 * sys.m[(i, j)]) + c64::new(cg(i, j), 0.0)
                });
                let x = d.partial_piv_lu().solve(&dp);
                let tr = (0..n).fold(c64::new(0.0, 0.0), |a, i| a + x[(i, i)]);
                let step = c64::new(1.0, 0.0) / tr;
                lam -= step;
                if step.norm() < 1e-14 * lam.norm() {
                    break;
                }
            }
        }
        lam.norm() / (2.0 * PI)
    }

    /// Looseness contact frequency = √(kf3/m6)/2π with the lumped pedestal
    /// mass m6 = 1.1 kg and kf3 = 1e9 N/m (paper §3): 4798.70 Hz. The
    /// pedestal DOF carries only its lumped mass, so the match is to
    /// rounding (1e-12).
    #[test]
    fn advice_beyond_the_accepted_steps_says_so() {
        // 1e12 Hz against 75 Hz: 1.1e11 steps, far above 2^20
        let a = steps_advice(1e12, 75.0);
        assert!(a.contains("above the largest accepted (1048576)"), "{a}");
        assert!(a.len() < 160, "{a}");
        assert_eq!(
            steps_advice(1000.0, 75.0),
            format!("use steps_per_rev >= {}", needed_steps(1000.0, 75.0))
        );
    }

    #[test]
    fn looseness_contact_frequency_is_closed_form() {
        let (_, sys) = paper_with(&[]);
        let f = contact_frequencies(&sys);
        let (_, fl) = f
            .iter()
            .find(|(l, _)| l.contains("looseness"))
            .expect("looseness listed");
        let expect = (1e9f64 / 1.1).sqrt() / (2.0 * PI);
        assert!(((fl - expect) / expect).abs() < 1e-12, "{fl} vs {expect}");
    }

    /// Rub contact frequency √(k_r/m)/2π at node 4: m = disk mass
    /// 0.579659 kg (model-file.md) + the two adjacent elements' consistent
    /// translational mass 2·(13/35)ρAL (Euler–Bernoulli consistent mass,
    /// Friswell et al. 2010 Ch. 5; the Timoshenko shear and rotary-inertia
    /// corrections are O(φ) ≈ 1e-2 of the shaft share, i.e. < 0.2 % of m).
    /// Tolerance 0.5 %.
    #[test]
    fn rub_contact_frequency_uses_node_mass() {
        let (_, sys) = paper_with(&[]);
        let f = contact_frequencies(&sys);
        let (_, fr) = f
            .iter()
            .find(|(l, _)| l.contains("rub at node 4"))
            .expect("rub listed");
        let area = PI * 0.010f64.powi(2) / 4.0;
        let m = 0.579659 + 2.0 * 13.0 / 35.0 * 7810.0 * area * 0.16;
        let expect = (5e6 / m).sqrt() / (2.0 * PI);
        assert!(((fr - expect) / expect).abs() < 5e-3, "{fr} vs {expect}");
    }

    /// A Hertz rub has no constant stiffness: only the looseness support is
    /// listed.
    #[test]
    fn hertz_rub_has_no_contact_frequency() {
        let (_, sys) = paper_with(&[(
            "normal = \"linear\"\nk_r = 5e6",
            "normal = \"hertz\"\na = 1.41e-8",
        )]);
        let f = contact_frequencies(&sys);
        assert_eq!(f.len(), 1, "{f:?}");
        assert!(f[0].0.contains("looseness"));
    }

    /// Time-step rule at its boundary. The paper's stiffest mode is f_max ≈
    /// 4.72 kHz and its looseness contact 4798.7 Hz; at 75 Hz running
    /// frequency 8 steps per period need N ≥ 8·f/75: 504 for the mode, 512
    /// for the contact. So N = 16 draws both warnings, N = 504 only the
    /// contact one (7.88 steps), N = 512 and the preset's 1024 none.
    #[test]
    fn time_step_rule_for_modes_and_contacts() {
        let (model, sys) = paper_with(&[]);
        let fmax = paper_fmax(&model, &sys);
        let n_mode = (8.0 * fmax / 75.0).ceil() as usize;
        // f_max independently: the top mode is the pedestal (m6 = 1.1 kg on
        // kf3 = 1e9 N/m plus the bearing's 2e5 N/m: √((kf3 + k_b)/m6)/2π =
        // 4799.2 Hz alone), pulled down to ≈ 4.72 kHz because the bearing
        // damper c = 2e3 N·s/m (impedance cω ≈ 6e7 N/m there) drags shaft
        // mass along. A second algorithm finds that root: Newton on
        // det(λ²M + λ(C + ΩG) + K + kf3·e₆e₆ᵀ) from the pedestal guess
        // (the looseness support linearised closed adds kf3 on node6.y),
        // not the state-space eigen-solver the check uses.
        let f_newton = pedestal_root_hz(&sys, rpm(4500.0), 1e9, 1.1, true);
        let f_alone = pedestal_root_hz(&sys, rpm(4500.0), 1e9, 1.1, false);
        let sdof = ((1e9f64 + 2e5) / 1.1).sqrt() / (2.0 * PI);
        assert!(
            ((f_alone - sdof) / sdof).abs() < 1e-4,
            "{f_alone} vs {sdof}"
        );
        assert!(
            ((f_newton - fmax) / fmax).abs() < 1e-9,
            "{f_newton} vs {fmax}"
        );
        assert_eq!(n_mode, (8.0 * f_newton / 75.0).ceil() as usize);
        assert_eq!(n_mode, 504, "f_max = {fmax}");

        let w = check(&model, &sys, 4500.0, 16);
        let coarse = w
            .iter()
            .find(|w| w.code == "dt-too-coarse")
            .expect("mode warning");
        let steps = 75.0 * 16.0 / fmax;
        assert!((coarse.value - steps).abs() < 1e-9 * steps, "{coarse:?}");
        assert_eq!(coarse.limit, MIN_STEPS_PER_PERIOD);
        assert!(
            coarse.message.contains("steps_per_rev >= 504"),
            "{}",
            coarse.message
        );
        assert_eq!(
            w.iter()
                .filter(|w| w.code == "dt-too-coarse-contact")
                .count(),
            2,
            "both contacts too coarse at 16 steps: {w:?}"
        );

        let w = check(&model, &sys, 4500.0, n_mode);
        assert_eq!(codes(&w), vec!["dt-too-coarse-contact"], "{w:?}");
        assert!(w[0].message.contains("looseness"), "{}", w[0].message);
        assert!(
            w[0].message.contains("steps_per_rev >= 512"),
            "{}",
            w[0].message
        );

        assert!(check(&model, &sys, 4500.0, 512).is_empty());
        assert!(check(&model, &sys, 4500.0, 1024).is_empty());
    }

    /// At standstill there is no revolution period: no time-step warning.
    #[test]
    fn standstill_has_no_time_step_warning() {
        let (model, sys) = paper_with(&[]);
        let w = check(&model, &sys, 0.0, 1);
        assert!(!codes(&w).iter().any(|c| c.starts_with("dt-")), "{w:?}");
    }

    /// Bearings of 1e-4 N/m leave the shaft almost free-free: σ_min ~ 1e-4
    /// against σ_max ~ kf3 = 1e9 gives rcond ~ 1e-13 < 1e-12. The preset's
    /// rcond is σ_min/σ_max ≈ 805/1.0e9 ≈ 8e-7 (no warning).
    #[test]
    fn near_singular_stiffness() {
        let soft = "k = 1e-4\nc = 2e3";
        let (model, sys) = paper_with(&[
            ("k = 2e5\nc = 2e3", soft),
            ("k = 2e5\nc = 2e3", soft),
            ("k = 2e5\nc = 2e3", soft),
        ]);
        let w = check(&model, &sys, 4500.0, 1024);
        let s = w
            .iter()
            .find(|w| w.code == "near-singular-stiffness")
            .expect("warning");
        assert!(s.value < RCOND_WARN && s.value > 0.0, "{s:?}");
        assert!(s.message.contains("1.000e-4 N/m"), "{}", s.message);

        let (model, sys) = paper_with(&[]);
        let w = check(&model, &sys, 4500.0, 1024);
        assert!(!codes(&w).contains(&"near-singular-stiffness"), "{w:?}");
    }

    /// With gravity on, the paper rotor sags ≈ 48 µm at disk 2 (static
    /// deflection): a 40 µm clearance is closed at rest, the paper's 210 µm
    /// is not.
    #[test]
    fn sag_against_clearance() {
        let (model, sys) = paper_with(&[
            ("enabled = false", "enabled = true"),
            ("clearance = 210e-6", "clearance = 40e-6"),
        ]);
        let w = check(&model, &sys, 4500.0, 1024);
        let s = w
            .iter()
            .find(|w| w.code == "sag-exceeds-clearance")
            .expect("warning");
        assert!(s.value >= 40e-6 && s.value < 210e-6, "{s:?}");
        assert_eq!(s.limit, 40e-6);

        let (model, sys) = paper_with(&[("enabled = false", "enabled = true")]);
        let w = check(&model, &sys, 4500.0, 1024);
        assert!(!codes(&w).contains(&"sag-exceeds-clearance"), "{w:?}");

        // gravity off: no sag check even with the small clearance
        let (model, sys) = paper_with(&[("clearance = 210e-6", "clearance = 40e-6")]);
        assert!(check(&model, &sys, 4500.0, 1024).is_empty());
    }

    /// Without gyroscopic terms (shaft `gyroscopic = false`, point-inertia
    /// disks with Ip = Id = 0) the modes do not move with speed, f_max ≈
    /// 4.7 kHz: 1e6 rpm (16.7 kHz) is past it, 4500 rpm is not.
    #[test]
    fn speed_past_last_mode() {
        let disk = "material = \"steel\"\nwidth = 0.015\nbore = 0.010\n";
        let point = "m = 0.579659\nId = 0.0\nIp = 0.0\n";
        let edits = [
            ("gyroscopic = true", "gyroscopic = false"),
            (disk, point),
            (disk, point),
        ];
        let (model, sys) = paper_with(&edits);
        let w = check(&model, &sys, 1e6, 1024);
        let s = w
            .iter()
            .find(|w| w.code == "speed-past-last-mode")
            .expect("warning");
        assert!((s.value - 1e6 / 60.0).abs() < 1e-6, "{s:?}");
        assert!(s.limit < s.value, "{s:?}");
        let w = check(&model, &sys, 4500.0, 1024);
        assert!(!codes(&w).contains(&"speed-past-last-mode"), "{w:?}");
    }

    /// A lumped Jeffcott rotor (m = 10 kg, k = 1e6 N/m: f_n = 50.3 Hz) run
    /// at 3× its critical speed is supercritical, not under-meshed: no
    /// `speed-past-last-mode`, although f_rev = 151 Hz is past its only mode.
    #[test]
    fn a_supercritical_lumped_rotor_is_not_past_its_mesh() {
        let text = "title = \"lumped Jeffcott\"\n[operating]\nspeed_rpm = 0.0\n\n[[disks]]\nz = 0.0\nm = 10.0\n\n[[bearings]]\nz = 0.0\nk = 1e6\nc = 300.0\n";
        let model = Model::from_toml_str(text, "jeffcott.toml").expect("valid");
        assert!(model.is_lumped());
        let sys = rotordyn_fe::assemble(&model).expect("assembles");
        let f_n = (1e6f64 / 10.0).sqrt() / (2.0 * PI);
        let rpm = 3.0 * f_n * 60.0;
        let w = check(&model, &sys, rpm, 1024);
        assert!(!codes(&w).contains(&"speed-past-last-mode"), "{w:?}");
    }
}
