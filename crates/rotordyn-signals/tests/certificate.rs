//! The certificate's judgements on features with closed forms: a component
//! a(Δt) = C·Δt² is a pure discretisation error (artefact, observed rate 2
//! exactly), a(Δt) = a* + C·Δt² converges to a* (Richardson recovers a*
//! exactly); a section P_k = A + B e^{μk}(−1)^k is a slow transient whose
//! fitted rate is μ.

use rotordyn_signals::certificate::{
    contraction_rate, judge_convergence, judge_persistence, Certificate, Features, Outcome,
};
use rotordyn_signals::classify::{classify, ClassifyInput, ClassifyOptions, Motion};
use rotordyn_signals::poincare::PoincareSection;

fn features(spr: usize, verdict: Motion, half: f64) -> Features {
    Features {
        steps_per_rev: spr,
        verdict,
        orders: [1e-4, 1e-6, 1e-7, half, 0.0, 0.0],
        clusters: match verdict {
            Motion::Period(n) => Some(n),
            _ => None,
        },
        spread: Some(1e-9),
        section_extent: 1e-2,
        zero_one_k: None,
        lyapunov_per_rev: None,
        scale: 2e-4,
    }
}

const H: [f64; 3] = [1.0, 0.5, 0.25];

#[test]
fn component_vanishing_at_second_order_is_an_artefact() {
    let c = 3e-7;
    let levels: Vec<Features> = H
        .iter()
        .zip([512, 1024, 2048])
        .map(|(h, spr)| features(spr, Motion::Period(2), c * h * h))
        .collect();
    let (finding, conv) = judge_convergence(&levels);
    let half = conv.trends.iter().find(|t| t.feature == "1/2X").unwrap();
    for r in &half.rates {
        assert!((r - 2.0).abs() < 1e-12, "{r}");
    }
    assert!(half.limit.unwrap().abs() < 1e-20);
    match finding {
        Some(Outcome::Artefact(w)) => assert!(w.contains("1/2X"), "{w}"),
        other => panic!("{other:?}"),
    }
    // a first-order decay (rate 1) is not the scheme's order: not an artefact
    let slow: Vec<Features> = H
        .iter()
        .zip([512, 1024, 2048])
        .map(|(h, spr)| features(spr, Motion::Period(2), c * h))
        .collect();
    let (finding, _) = judge_convergence(&slow);
    assert!(
        matches!(finding, Some(Outcome::Unresolved(_))),
        "{finding:?}"
    );
}

#[test]
fn component_converging_to_a_nonzero_limit_is_certified() {
    let (a, c) = (2e-6, 1e-8);
    let levels: Vec<Features> = H
        .iter()
        .zip([512, 1024, 2048])
        .map(|(h, spr)| features(spr, Motion::Period(2), a + c * h * h))
        .collect();
    let (finding, conv) = judge_convergence(&levels);
    assert_eq!(finding, None);
    let half = conv.trends.iter().find(|t| t.feature == "1/2X").unwrap();
    assert!((half.limit.unwrap() / a - 1.0).abs() < 1e-12);
    let cert = Certificate::combine(Motion::Period(2), Some((finding, conv)), None, None);
    assert_eq!(cert.outcome, Outcome::Certified);
    // the same verdict at one step only is not certified
    let cert = Certificate::combine(Motion::Period(2), None, None, None);
    assert!(matches!(cert.outcome, Outcome::Unresolved(_)));
}

fn classified(x: &[f64]) -> rotordyn_signals::classify::Classification {
    classify(
        &ClassifyInput {
            section: &PoincareSection {
                x: x.to_vec(),
                v: None,
            },
            spectrum: None,
            lyapunov: None,
            rev_hz: 50.0,
            attractor_span: Some([2.0, 0.0]),
            extra: &[],
        },
        &ClassifyOptions::default(),
    )
}

#[test]
fn slow_transient_rate_is_recovered() {
    let mu = -0.05;
    let b = 1e-3;
    let p: Vec<f64> = (0..400)
        .map(|k| 1.0 + b * (mu * k as f64).exp() * if k % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let (first, last) = (classified(&p[..200]), classified(&p[200..]));
    assert_eq!(first.verdict, Motion::Undetermined, "{}", first.reason);
    assert_eq!(last.verdict, Motion::Period(1), "{}", last.reason);
    // d_k = B e^{μk}(1 + e^μ): ln-linear with slope μ; the differences fall
    // to ~4e-12 against A = 1, so each carries a rounding error up to
    // ε/4e-12 ≈ 5e-5 relative: the fitted slope to 1e-6
    let fitted = contraction_rate(&p, 1, 1e-15).unwrap();
    assert!((fitted / mu - 1.0).abs() < 1e-6, "{fitted}");
    let (finding, pers) = judge_persistence(&first, &last, (200, 200), &p, 2.0, 1e-6);
    assert!(
        matches!(finding, Some(Outcome::Transient(_))),
        "{finding:?}"
    );
    let got = pers.contraction_per_rev.unwrap();
    assert!((got / mu - 1.0).abs() < 1e-6, "{got}");
    assert!((pers.revs_per_tolerance.unwrap() / (1e6f64.ln() / 0.05) - 1.0).abs() < 1e-6);
}
