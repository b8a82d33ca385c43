//! VALIDATION.md T2's bilinear oscillator (m = 1.1 kg, k = 8e5 N/m for y ≥ 0,
//! 1e9 N/m for y < 0), damped and driven harmonically, swept over the forcing
//! frequency: the period-1 → period-2 transition found by the sweep engine
//! (Newmark + event location, classified by the project's classifier) must sit
//! where an independent computation puts it: classical RK4 on the two linear
//! pieces with the switching instant y = 0 located by bisection on the step,
//! at 8× finer step, period read from the once-per-period samples.
//!
//! Built through the library: one shaft node (x, y), the y DOF on a looseness
//! element with a gap far beyond the motion (so only the switch at y = 0
//! acts: kf3 below, kf2 above), x linear; the drive is an unbalance
//! U·Ω²·sin Ωt on y. The law is homogeneous of degree 1 in y, so the
//! bifurcation frequencies do not depend on the drive amplitude.

use faer::Mat;
use rotordyn_cli::case::{run_case, Observe, VerdictChecks};
use rotordyn_cli::sweep::grid::{Direction, Grid, IcPolicy, Param, Shard};
use rotordyn_cli::sweep::journal::Journal;
use rotordyn_cli::sweep::point::record_from_case;
use rotordyn_cli::sweep::record::{PointRecord, PointStatus};
use rotordyn_cli::sweep::runner::{run, RunPlan};
use rotordyn_fe::{
    Direction as Dir, Dof, DofMap, FaultSpec, LoosenessForm, LoosenessPieces, LoosenessSpec,
    NodeKind, RotorSystem, UnbalanceLoad,
};
use rotordyn_transient::{Start, TransientSettings};

const M: f64 = 1.1;
const K_ABOVE: f64 = 8e5;
const K_BELOW: f64 = 1e9;
const ZETA: f64 = 0.2;
const U: f64 = 1e-6;

fn c() -> f64 {
    2.0 * ZETA * (K_ABOVE * M).sqrt()
}

/// Bilinear natural frequency 2π/T, T = π/ω₁ + π/ω₂ (VALIDATION.md T2a).
fn omega_b() -> f64 {
    let (w1, w2) = ((K_ABOVE / M).sqrt(), (K_BELOW / M).sqrt());
    2.0 * std::f64::consts::PI / (std::f64::consts::PI / w1 + std::f64::consts::PI / w2)
}

fn system() -> RotorSystem {
    let mut dofs = DofMap::new();
    for dir in [Dir::X, Dir::Y] {
        dofs.push(Dof {
            node: 1,
            dir,
            kind: NodeKind::Shaft,
        });
    }
    let diag = |a: f64, b: f64| {
        let mut m = Mat::<f64>::zeros(2, 2);
        m[(0, 0)] = a;
        m[(1, 1)] = b;
        m
    };
    RotorSystem {
        dofs,
        nodes: Vec::new(),
        bearings: Vec::new(),
        m: diag(M, M),
        c: diag(c(), c()),
        k: diag(K_ABOVE, 0.0),
        g: Mat::<f64>::zeros(2, 2),
        tabulated: Vec::new(),
        unbalance: vec![UnbalanceLoad {
            node: 1,
            dof_x: 0,
            dof_y: 1,
            magnitude_kg_m: U,
            phase_rad: 0.0,
        }],
        harmonic: Vec::new(),
        gravity: Vec::new(),
        faults: vec![FaultSpec::Looseness(LoosenessSpec {
            dof: 1,
            pieces: LoosenessPieces::TwoPiece,
            form: LoosenessForm::Continuous,
            gap_m: 1.0,
            kf1: 0.0,
            kf2: K_ABOVE,
            kf3: K_BELOW,
        })],
    }
}

/// Reference integrator: classical RK4 on m ÿ + c ẏ + k(y) y = U Ω² sin Ωt,
/// k = K_BELOW for y < 0 and K_ABOVE otherwise, with each switch y = 0
/// located by bisection on the RK4 step length (60 halvings) so no step
/// straddles a kink. `on_step(t, y, v)` is called at every grid time t = k·h.
struct Reference {
    c: f64,
    u: f64,
    omega: f64,
}

impl Reference {
    fn accel(&self, t: f64, y: f64, v: f64, below: bool) -> f64 {
        let k = if below { K_BELOW } else { K_ABOVE };
        (self.u * self.omega * self.omega * (self.omega * t).sin() - self.c * v - k * y) / M
    }

    fn rk4(&self, t: f64, y: f64, v: f64, h: f64, below: bool) -> (f64, f64) {
        let f = |t, y, v| (v, self.accel(t, y, v, below));
        let (a1, b1) = f(t, y, v);
        let (a2, b2) = f(t + h / 2.0, y + h / 2.0 * a1, v + h / 2.0 * b1);
        let (a3, b3) = f(t + h / 2.0, y + h / 2.0 * a2, v + h / 2.0 * b2);
        let (a4, b4) = f(t + h, y + h * a3, v + h * b3);
        (
            y + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            v + h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
        )
    }

    /// Integrates from (y0, v0) at t = 0 for `steps` steps of `h`.
    fn run(&self, y0: f64, v0: f64, h: f64, steps: usize, mut on_step: impl FnMut(f64, f64, f64)) {
        let (mut y, mut v) = (y0, v0);
        for s in 0..steps {
            let mut t = s as f64 * h;
            let t_end = (s + 1) as f64 * h;
            // At most a few switches inside one step.
            for _ in 0..4 {
                let below = y < 0.0 || (y == 0.0 && v < 0.0);
                let (y1, v1) = self.rk4(t, y, v, t_end - t, below);
                if (y1 < 0.0) == below {
                    (y, v) = (y1, v1);
                    break;
                }
                let (mut lo, mut hi) = (0.0, t_end - t);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if (self.rk4(t, y, v, mid, below).0 < 0.0) == below {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                v = self.rk4(t, y, v, hi, below).1;
                y = 0.0;
                t += hi;
            }
            on_step(t_end, y, v);
        }
    }
}

/// y at t = kT (k = 1..=periods) of the damped, driven oscillator from rest.
fn reference_section(omega: f64, periods: usize, steps: usize) -> Vec<f64> {
    let r = Reference {
        c: c(),
        u: U,
        omega,
    };
    let h = 2.0 * std::f64::consts::PI / omega / steps as f64;
    let mut out = Vec::with_capacity(periods);
    let mut k = 0usize;
    r.run(0.0, 0.0, h, periods * steps, |_, y, _| {
        k += 1;
        if k % steps == 0 {
            out.push(y);
        }
    });
    out
}

/// Minimal period (≤ 8) of the last `n` section samples, to `tol` of their span.
fn period_of(section: &[f64], n: usize, tol: f64) -> Option<usize> {
    let tail = &section[section.len().saturating_sub(n)..];
    let span = tail.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - tail.iter().cloned().fold(f64::INFINITY, f64::min);
    let scale = tail.iter().map(|x| x.abs()).fold(0.0, f64::max);
    (1..=8).find(|&p| {
        tail.windows(p + 1)
            .all(|w| (w[p] - w[0]).abs() <= tol * scale.max(span))
    })
}

/// Project side: the sweep engine over Ω/ω_b = `ratios`, cold starts from rest.
fn project_sweep(ratios: &[f64]) -> Vec<PointRecord> {
    let wb = omega_b();
    let rpm: Vec<f64> = ratios
        .iter()
        .map(|r| r * wb * 30.0 / std::f64::consts::PI)
        .collect();
    let grid = Grid::new(vec![Param {
        path: "speed".into(),
        values: rpm,
    }])
    .unwrap();
    let sys = system();
    // `run_case` reads the model only for its start policy; the start is given.
    let model = rotordyn_model::Model::from_toml_str(
        rotordyn_model::presets::toml("paper").unwrap(),
        "preset:paper",
    )
    .unwrap();
    let settings = TransientSettings {
        steps_per_period: 256,
        periods: 300,
        discard_periods: 150,
        event_location: true,
        ..TransientSettings::default()
    };
    let observe = Observe {
        label: None,
        dof: "node1.y".into(),
        orbit_x: "node1.x".into(),
    };
    let eval = |index: usize, values: &[f64], _init: Option<&[f64]>| {
        let case = run_case(
            &model,
            &sys,
            values[0],
            &settings,
            &observe,
            Some(Start::Rest),
            VerdictChecks::default(),
        )
        .unwrap();
        record_from_case(index, values, &case)
    };
    let dir = std::env::temp_dir().join(format!("rotordyn-bilinear-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let journal = Journal::open(&dir.join("journal.jsonl"), "bilinear").unwrap();
    let plan = RunPlan {
        ic: IcPolicy::Cold,
        direction: Direction::Up,
        shard: Shard::all(),
        threads: 2,
    };
    let recs = run(&grid, &plan, &journal, "bilinear", &eval, &|| {}).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    recs
}

#[test]
fn reference_integrator_reproduces_t2a() {
    // VALIDATION.md T2(a): free bilinear oscillation, T = π/ω₁ + π/ω₂ =
    // 3.788038764e-3 s for any amplitude. Released at y = 0 with v = 1 m/s;
    // T from successive upward passages through y = 0 (the located switches
    // land on the grid only by chance, so take them from sign changes with
    // linear interpolation inside the step: error O(h²·ÿ) ≪ 1e-9 s here).
    let r = Reference {
        c: 0.0,
        u: 0.0,
        omega: 1.0,
    };
    let h = 3.788038764e-3 / 4096.0;
    let mut ups = Vec::new();
    let mut prev = (0.0, 0.0);
    r.run(0.0, 1.0, h, 4096 * 10, |t, y, _| {
        if prev.1 < 0.0 && y >= 0.0 {
            ups.push(prev.0 + (t - prev.0) * (-prev.1) / (y - prev.1));
        }
        prev = (t, y);
    });
    assert!(ups.len() >= 9);
    let t = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    // Tolerance 1e-8 relative: RK4 at h·ω₂ ≈ 0.03 has a phase error ~ (hω)⁴/120 ≈ 1e-8.
    assert!((t / 3.788038764e-3 - 1.0).abs() < 1e-8, "T = {t}");
}

#[test]
fn period_doubling_where_the_reference_puts_it() {
    // Sweep Ω/ω_b = 1.26 … 1.42 by 0.02 with the sweep engine.
    let ratios: Vec<f64> = (0..9).map(|i| 1.26 + 0.02 * i as f64).collect();
    let recs = project_sweep(&ratios);
    assert!(recs.iter().all(|r| r.status == PointStatus::Ok));
    let first_p2 = recs
        .iter()
        .position(|r| r.verdict == "period-2")
        .expect("no period-2 point in the sweep");
    assert!(first_p2 >= 1, "period-2 already at the first point");
    for r in &recs[..first_p2] {
        assert_eq!(
            r.verdict, "period-1",
            "at {:?} before the doubling",
            r.values
        );
        assert_eq!(r.period, 1);
    }
    assert_eq!(recs[first_p2].period, 2);
    // The two section points of the period-2 orbit must be distinct.
    let p = &recs[first_p2].poincare;
    let n = p.len();
    assert!((p[n - 1] - p[n - 2]).abs() > 1e-3 * p[n - 1].abs().max(p[n - 2].abs()));
    let (lo, hi) = (ratios[first_p2 - 1], ratios[first_p2]);
    // Reference: bisect the doubling ratio between the project's bracket,
    // widened by one grid step each side, on 800 periods at 2048 steps/period
    // (8× the project's 256). Period-1 ↔ "period-1 to 1e-4 of the section".
    let is_p1 =
        |r: f64| period_of(&reference_section(r * omega_b(), 800, 2048), 64, 1e-4) == Some(1);
    let (mut a, mut b) = (lo - 0.02, hi + 0.02);
    assert!(
        is_p1(a) && !is_p1(b),
        "reference does not bracket the doubling in [{a}, {b}]"
    );
    for _ in 0..8 {
        let m = 0.5 * (a + b);
        if is_p1(m) {
            a = m;
        } else {
            b = m;
        }
    }
    let pd = 0.5 * (a + b);
    println!(
        "doubling: reference Ω/ω_b = {pd:.4} (±{:.4}); sweep between {lo:.3} and {hi:.3}",
        0.5 * (b - a)
    );
    // The reference value must fall in the sweep's bracket. Slack: the
    // bisection half-width plus the project's frequency error (Newmark period
    // elongation (h/2)/atan(h/2) − 1 ≈ 0.9 % on the stiff half at h = ω₂Δt ≈ 0.33,
    // which is 2.7 % of the cycle: 2.5e-4 of Ω), rounded up to 1e-3.
    assert!(
        pd >= lo - 1e-3 && pd <= hi + 1e-3,
        "reference {pd} outside [{lo}, {hi}]"
    );
}
