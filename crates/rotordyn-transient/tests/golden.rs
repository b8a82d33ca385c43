//! Bit-identity guard for the transient engine: every configuration the
//! engine branches on (modal and physical propagators, the event lattice and
//! the free walk, a force jump, a Craig–Bampton model, HHT-α, no event
//! location, the energy integrals off, a start state, the Lyapunov pair)
//! runs a short paper-model case and hashes every bit it returns (time grid,
//! probe and element series, Poincaré samples, final state, summary).
//!
//! The pinned hashes were taken from the engine before its restructuring
//! into plan, state and observers; a refactoring that changes any operation
//! order changes them. A change of results that is intended (an issue says
//! so) re-pins them, and the commit says which outputs changed and why.
//! Set `ROTORDYN_GOLDEN_PRINT=1` to print the current hashes.

use rotordyn_transient::{
    lyapunov_two_trajectory, simulate, LyapunovSettings, Propagator, Scheme, Start, TimeResponse,
    TransientSettings,
};

/// FNV-1a (64 bit) over a byte stream: a stable fingerprint, not security.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f64s(&mut self, v: &[f64]) {
        for x in v {
            self.bytes(&x.to_bits().to_le_bytes());
        }
    }
}

fn response_hash(r: &TimeResponse) -> u64 {
    let mut h = Fnv::new();
    h.f64s(&r.t);
    for p in &r.probes {
        h.bytes(p.name.as_bytes());
        h.f64s(&p.values);
    }
    h.f64s(&r.poincare.t);
    for (q, v) in r.poincare.q.iter().zip(&r.poincare.v) {
        h.f64s(q);
        h.f64s(v);
    }
    h.f64s(&[r.final_state.t_s]);
    h.f64s(&r.final_state.q);
    h.f64s(&r.final_state.v);
    h.bytes(
        serde_json::to_string(&r.summary)
            .expect("summary serialises")
            .as_bytes(),
    );
    h.bytes(format!("{:?}", r.diverged).as_bytes());
    h.0
}

/// The paper preset with `elements` shaft elements, the looseness law in
/// `form`; Ω = 4500 rpm.
fn paper(elements: usize, form: &str) -> (rotordyn_fe::RotorSystem, f64) {
    let text = rotordyn_model::presets::toml("paper")
        .expect("paper preset")
        .replace("elements = 4", &format!("elements = {elements}"))
        .replacen("form = \"continuous\"", &format!("form = \"{form}\""), 1);
    let model = rotordyn_model::Model::from_toml_str(&text, "paper").expect("parses");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    (sys, 4500.0 * std::f64::consts::PI / 30.0)
}

fn base() -> TransientSettings {
    TransientSettings {
        steps_per_period: 256,
        periods: 12,
        discard_periods: 6,
        ..Default::default()
    }
}

/// (name, elements, looseness form, settings, start from a mid-run state)
fn cases() -> Vec<(&'static str, usize, &'static str, TransientSettings, bool)> {
    vec![
        ("modal-default", 4, "continuous", base(), false),
        (
            "physical-lattice",
            4,
            "continuous",
            TransientSettings {
                propagator: Propagator::Physical,
                ..base()
            },
            false,
        ),
        (
            "physical-free-walk",
            4,
            "continuous",
            TransientSettings {
                propagator: Propagator::Physical,
                event_drift: false,
                ..base()
            },
            false,
        ),
        ("secant-jump", 4, "secant", base(), false),
        (
            "no-events",
            4,
            "continuous",
            TransientSettings {
                event_location: false,
                energy_check: false,
                ..base()
            },
            false,
        ),
        (
            "hht",
            4,
            "continuous",
            TransientSettings {
                scheme: Scheme::Hht { alpha: -0.05 },
                decimation: 3,
                ..base()
            },
            false,
        ),
        (
            "craig-bampton",
            16,
            "continuous",
            TransientSettings {
                reduction: Some(8),
                ..base()
            },
            false,
        ),
        (
            "modal-from-state",
            4,
            "continuous",
            TransientSettings {
                energy_check: false,
                ..base()
            },
            true,
        ),
    ]
}

/// Hashes of `cases()`: pinned before the engine restructuring, re-pinned
/// once when grazing excursions (two crossings of one surface inside one
/// step) began to be located — every event-located case changed then, and
/// only those (`no-events` kept its hash); with the grazing test disabled
/// all eight reproduced the earlier pins; `secant-jump` again when the
/// summary began to count the crossings of the secant law's jump surface
/// (`Summary::surfaces`; its data unchanged), and when Newmark began to
/// rest on a force jump where the bounces accumulate (`integrator::rest`;
/// with `rest_capture = 0` all eight reproduce the previous pins).
const PINNED: &[(&str, u64)] = &[
    ("modal-default", 0x9d60161e83f9ca28),
    ("physical-lattice", 0x44682ea5bc9ca581),
    ("physical-free-walk", 0xd4946be3c7393ae7),
    ("secant-jump", 0x284fc1a7a042c4a9),
    ("no-events", 0xe154e4bd7a6af00f),
    ("hht", 0xa1f9583651068185),
    ("craig-bampton", 0x148dec92b79aa877),
    ("modal-from-state", 0x5584a0ee824cd329),
    ("lyapunov", 0x2bd12236faa2344e),
];

fn pinned(name: &str) -> u64 {
    PINNED
        .iter()
        .find(|(n, _)| *n == name)
        .map(|&(_, h)| h)
        .expect("pinned case")
}

#[test]
fn engine_results_are_bit_identical_to_the_pinned_ones() {
    let print = std::env::var_os("ROTORDYN_GOLDEN_PRINT").is_some();
    let mut failures = Vec::new();
    for (name, elements, form, settings, from_state) in cases() {
        let (sys, omega) = paper(elements, form);
        let start = if from_state {
            let warm = simulate(&sys, omega, &base(), &Start::Rest).expect("warm-up runs");
            Start::State {
                t0_s: warm.final_state.t_s,
                q: warm.final_state.q,
                v: warm.final_state.v,
            }
        } else {
            Start::Rest
        };
        let r = simulate(&sys, omega, &settings, &start).expect("runs");
        assert!(r.diverged.is_none(), "{name}: diverged");
        let h = response_hash(&r);
        if print {
            println!("    (\"{name}\", {h:#018x}),");
        }
        if h != pinned(name) {
            failures.push(format!(
                "{name}: {h:#018x} != pinned {:#018x}",
                pinned(name)
            ));
        }
    }
    let (sys, omega) = paper(4, "continuous");
    let lyap = lyapunov_two_trajectory(
        &sys,
        omega,
        &base(),
        &Start::Rest,
        &LyapunovSettings {
            periods: 20,
            ..Default::default()
        },
    )
    .expect("lyapunov runs");
    let mut h = Fnv::new();
    h.bytes(format!("{lyap:?}").as_bytes());
    if print {
        println!("    (\"lyapunov\", {:#018x}),", h.0);
    }
    if h.0 != pinned("lyapunov") {
        failures.push(format!("lyapunov: {:#018x}", h.0));
    }
    assert!(
        failures.is_empty(),
        "changed results:\n{}",
        failures.join("\n")
    );
}
