//! The verdict certificate (issue 15 item 1) on motions whose answer is
//! known independently:
//!
//! - VALIDATION.md T2's bilinear oscillator driven past its period-doubling
//!   point (Ω/ω_b = 1.3440 by the RK4 reference of `sweep_bilinear.rs`): a
//!   genuine period-2, certified at Δt…Δt/4, persistent, and confirmed by
//!   the reference integrator; below the doubling a certified period-1;
//! - close below the doubling the Floquet multiplier of the period-1 orbit
//!   is near −1, so the alternation left by the start decays slowly: a slow
//!   transient, reported with its contraction rate, which must equal the
//!   decay of the ½X amplitude between the two parts of the run (a second,
//!   spectral, measurement of the same rate);
//! - the paper preset with k_r = 8e7 N/m (continuous law) at 512 steps/rev:
//!   a numerical period-2 whose ½X vanishes under Δt halving at the
//!   scheme's order (issue 15's example): an artefact.

use faer::Mat;
use rotordyn_cli::case::{run_case, CaseOutcome, Observe, VerdictChecks};
use rotordyn_cli::certify::Certify;
use rotordyn_fe::{
    Direction as Dir, Dof, DofMap, FaultSpec, LoosenessForm, LoosenessPieces, LoosenessSpec,
    NodeKind, RotorSystem, UnbalanceLoad,
};
use rotordyn_signals::certificate::Outcome;
use rotordyn_signals::classify::Motion;
use rotordyn_transient::{Start, TransientSettings};

mod common;

const M: f64 = 1.1;
const K_ABOVE: f64 = 8e5;
const K_BELOW: f64 = 1e9;
const ZETA: f64 = 0.2;
const U: f64 = 1e-6;

/// Bilinear natural frequency 2π/T, T = π/ω₁ + π/ω₂ (VALIDATION.md T2a).
fn omega_b() -> f64 {
    let (w1, w2) = ((K_ABOVE / M).sqrt(), (K_BELOW / M).sqrt());
    2.0 * std::f64::consts::PI / (std::f64::consts::PI / w1 + std::f64::consts::PI / w2)
}

/// The oscillator of `sweep_bilinear.rs`: one node, y on a looseness
/// element whose gap lies far beyond the motion (only the switch at y = 0
/// acts), driven by an unbalance U·Ω² on y.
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
    let c = 2.0 * ZETA * (K_ABOVE * M).sqrt();
    RotorSystem {
        dofs,
        nodes: Vec::new(),
        bearings: Vec::new(),
        m: diag(M, M),
        c: diag(c, c),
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

/// The certified case at Ω/ω_b = `ratio`.
fn bilinear(ratio: f64, periods: usize, discard: usize) -> CaseOutcome {
    let model = rotordyn_model::Model::from_toml_str(
        rotordyn_model::presets::toml("paper").expect("preset"),
        "preset:paper",
    )
    .expect("model");
    let settings = TransientSettings {
        steps_per_period: 256,
        periods,
        discard_periods: discard,
        event_location: true,
        ..TransientSettings::default()
    };
    let observe = Observe {
        label: None,
        dof: "node1.y".into(),
        orbit_x: "node1.x".into(),
    };
    let rpm = ratio * omega_b() * 30.0 / std::f64::consts::PI;
    run_case(
        &model,
        &system(),
        rpm,
        &settings,
        &observe,
        Some(Start::Rest),
        VerdictChecks {
            certify: Certify::Full,
            ..Default::default()
        },
    )
    .unwrap_or_else(|_| panic!("runs at Ω/ω_b = {ratio}"))
}

/// Past the doubling (Ω/ω_b = 1.35 > 1.3440) a period-2 whose ½X
/// converges to a non-zero limit under Δt halving, persists and is
/// confirmed by the reference integrator: certified. Below it (1.30) a
/// certified period-1.
#[test]
fn genuine_period_two_is_certified() {
    let c = bilinear(1.35, 300, 150);
    let cert = c.certificate.as_ref().expect("certificate");
    assert_eq!(cert.verdict, Motion::Period(2), "{}", cert.line());
    assert_eq!(cert.outcome, Outcome::Certified, "{}", cert.line());
    let conv = cert.convergence.as_ref().expect("convergence");
    assert_eq!(conv.levels.len(), 3);
    assert!(conv.verdicts.iter().all(|v| *v == Motion::Period(2)));
    let half = conv
        .trends
        .iter()
        .find(|t| t.feature == "1/2X")
        .expect("½X trend");
    let one = conv.trends.iter().find(|t| t.feature == "1X").expect("1X");
    // a real subharmonic: non-zero and settled against the 1X amplitude
    assert!(
        half.values.iter().all(|a| *a > 1e-3 * one.values[0]),
        "{half:?}"
    );
    assert!(half.last_change() < 0.1, "{half:?}");
    assert!(!half.vanishes());
    let p = cert.persistence.as_ref().expect("persistence");
    assert_eq!((p.first, p.last), (Motion::Period(2), Motion::Period(2)));
    let i = cert.independence.as_ref().expect("reference integrator");
    assert_eq!(i.reference, Motion::Period(2));
    let c = bilinear(1.30, 300, 150);
    let cert = c.certificate.as_ref().expect("certificate");
    assert_eq!(
        (cert.verdict, &cert.outcome),
        (Motion::Period(1), &Outcome::Certified),
        "{}",
        cert.line()
    );
}

/// Just below the doubling the alternation left by the start decays as
/// e^{μk} with |μ| small: with a short discard the first kept part is not
/// yet periodic and the continuation is period-1, a slow transient. Its
/// contraction rate, fitted to the section, must equal the decay of the ½X
/// amplitude between the two equal windows, ln(a₂/a₁)/L (spectral, an
/// independent measurement of the same rate), to 2 %.
#[test]
fn slow_transient_is_reported_with_its_rate() {
    let c = bilinear(1.34, 200, 40);
    let cert = c.certificate.as_ref().expect("certificate");
    assert!(
        matches!(cert.outcome, Outcome::Transient(_)),
        "{}",
        cert.line()
    );
    assert!(
        cert.outcome.to_string().contains("toward period-1"),
        "{}",
        cert.line()
    );
    let p = cert.persistence.as_ref().expect("persistence");
    let mu = p.contraction_per_rev.expect("rate");
    let oa = p.order_amplitudes.expect("orders of both parts");
    let mu_fft = (oa[1][3] / oa[0][3]).ln() / p.revolutions.0 as f64;
    assert!(
        mu < 0.0 && (mu / mu_fft - 1.0).abs() < 0.02,
        "μ {mu} vs ½X decay {mu_fft}"
    );
    let per_tol = p.revs_per_tolerance.expect("run length");
    assert!((per_tol - 1e6f64.ln() / mu.abs()).abs() < 1e-9 * per_tol);
}

/// The paper preset with k_r = 8e7 N/m (continuous law) at 512 steps/rev
/// (issue 15): period-2 at Δt, but its ½X shrinks toward zero under Δt
/// halving at (at least) the scheme's order: an artefact, named with its
/// rates. The ½X amplitude the certificate reads at Δt is checked against
/// a direct DFT of the recorded waveform (the last 96 revolutions, the
/// order table's coherent record).
#[test]
fn coarse_step_period_two_is_an_artefact() {
    let dir = common::scratch("certificate", "kr8e7");
    std::fs::create_dir_all(&dir).expect("scratch");
    let preset = common::rotordyn(&["preset", "paper"]);
    let text = String::from_utf8(preset.stdout).expect("utf-8");
    assert!(text.contains("\nk_r = 5e6\n"));
    std::fs::write(
        dir.join("kr.toml"),
        text.replacen("\nk_r = 5e6\n", "\nk_r = 8e7\n", 1),
    )
    .expect("model");
    let out = dir.join("out");
    let o = common::rotordyn(&[
        "run",
        dir.join("kr.toml").to_str().expect("utf-8"),
        "--speed",
        "4500",
        "--steps-per-rev",
        "512",
        "--revs",
        "200",
        "--discard",
        "100",
        "--figure",
        "node4",
        "--csv",
        "--certify",
        "full",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    let cert = &s["certificate"];
    assert_eq!(cert["verdict"]["period"], 2, "{cert}");
    assert_eq!(cert["outcome"], "artefact", "{cert}");
    let half = cert["convergence"]["trends"]
        .as_array()
        .expect("trends")
        .iter()
        .find(|t| t["feature"] == "1/2X")
        .expect("½X");
    let rates: Vec<f64> = half["rates"]
        .as_array()
        .expect("rates")
        .iter()
        .map(|r| r.as_f64().expect("rate"))
        .collect();
    assert_eq!(rates.len(), 2);
    assert!(rates.iter().all(|r| *r >= 1.5), "{rates:?}");
    // the ½X at Δt from the recorded waveform
    let csv = std::fs::read_to_string(out.join("probes.csv")).expect("csv");
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    let iy = head
        .iter()
        .position(|h| h.starts_with("node4.y ["))
        .expect("node4.y");
    let y: Vec<f64> = lines
        .map(|l| {
            l.split(',')
                .nth(iy)
                .expect("value")
                .parse()
                .expect("number")
        })
        .collect();
    let rec = &y[y.len() - 96 * 512..];
    let (mut re, mut im) = (0.0, 0.0);
    for (i, v) in rec.iter().enumerate() {
        // ½X: one cycle every 2 revolutions of 512 samples
        let ph = std::f64::consts::PI * i as f64 / 512.0;
        re += v * ph.cos();
        im += v * ph.sin();
    }
    let amp = 2.0 * re.hypot(im) / rec.len() as f64;
    let a0 = half["values"][0].as_f64().expect("value");
    assert!((amp / a0 - 1.0).abs() < 1e-6, "DFT {amp:e} vs {a0:e}");
    assert!(
        s["certificate"]["why"]
            .as_str()
            .expect("why")
            .contains("numerical artefact"),
        "{cert}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
