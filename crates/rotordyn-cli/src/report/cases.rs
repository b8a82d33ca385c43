//! The paper's nine cases (MODEL.md §7, Figs. 6–8) and the model variants
//! that test the unstated choices.

use rotordyn_model::{Form, FrictionKind, Model, Support};

/// The study a case belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Study {
    /// §3.1: rub stiffness k_r (node 4).
    RubStiffness,
    /// §3.2: looseness stiffness kf2 (node 6).
    LoosenessStiffness,
    /// §3.3: rotational speed (node 6).
    Speed,
}

/// What the paper says a case shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PaperMotion {
    /// Period-n.
    Period(u32),
    /// "Many Poincaré points": period-n with large n, quasi-periodic or chaos.
    Many,
    /// Chaos.
    Chaos,
}

/// One case of Figs. 6–8.
#[derive(Clone, Debug)]
pub struct CaseDef {
    /// Identifier used in file names.
    pub id: &'static str,
    /// Study.
    pub study: Study,
    /// Label, e.g. `k_r = 5e6 N/m`.
    pub label: &'static str,
    /// Rub stiffness (N/m).
    pub k_r: f64,
    /// Looseness stiffness kf2 (N/m).
    pub kf2: f64,
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// Observation node.
    pub node: usize,
    /// The paper's finding, in words.
    pub paper: &'static str,
    /// The paper's motion type.
    pub motion: PaperMotion,
}

/// The nine cases.
pub fn paper_cases() -> Vec<CaseDef> {
    let c = |id, study, label, k_r, kf2, speed_rpm, node, paper, motion| CaseDef {
        id,
        study,
        label,
        k_r,
        kf2,
        speed_rpm,
        node,
        paper,
        motion,
    };
    vec![
        c(
            "rub-2e5",
            Study::RubStiffness,
            "k_r = 2e5 N/m",
            2e5,
            8e5,
            4500.0,
            4,
            "period-1; 1X with visible 2X; one Poincaré point",
            PaperMotion::Period(1),
        ),
        c(
            "rub-5e6",
            Study::RubStiffness,
            "k_r = 5e6 N/m",
            5e6,
            8e5,
            4500.0,
            4,
            "period-2; 1/2X; two nested loops; alternating peaks",
            PaperMotion::Period(2),
        ),
        c(
            "rub-8e7",
            Study::RubStiffness,
            "k_r = 8e7 N/m",
            8e7,
            8e5,
            4500.0,
            4,
            "chaos; \"8\"-shaped orbit; continuous spectrum",
            PaperMotion::Chaos,
        ),
        c(
            "loose-1e5",
            Study::LoosenessStiffness,
            "kf2 = 1e5 N/m",
            5e6,
            1e5,
            4500.0,
            6,
            "clipped peaks, trapezoidal orbit, 1/4X, period-4",
            PaperMotion::Period(4),
        ),
        c(
            "loose-5e5",
            Study::LoosenessStiffness,
            "kf2 = 5e5 N/m",
            5e6,
            5e5,
            4500.0,
            6,
            "alternating peaks, many Poincaré points (\"period-n\")",
            PaperMotion::Many,
        ),
        c(
            "loose-5e6",
            Study::LoosenessStiffness,
            "kf2 = 5e6 N/m",
            5e6,
            5e6,
            4500.0,
            6,
            "period-2, 1X dominant with 1/2X",
            PaperMotion::Period(2),
        ),
        c(
            "speed-3500",
            Study::Speed,
            "3500 rpm",
            5e6,
            8e5,
            3500.0,
            6,
            "period-2",
            PaperMotion::Period(2),
        ),
        c(
            "speed-4000",
            Study::Speed,
            "4000 rpm",
            5e6,
            8e5,
            4000.0,
            6,
            "period-2",
            PaperMotion::Period(2),
        ),
        c(
            "speed-6000",
            Study::Speed,
            "6000 rpm",
            5e6,
            8e5,
            6000.0,
            6,
            "period-3 (1/3X), on the way to chaos",
            PaperMotion::Period(3),
        ),
    ]
}

/// A model variant that tests one unstated choice or model slip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The paper preset as shipped (looseness `continuous`, friction `slip`).
    Base,
    /// Looseness force in the paper-literal `secant` form (force jump at δ).
    Secant,
    /// Gravity on (the paper's equations have none).
    Gravity,
    /// Friction by the paper's Eq. 8 (fixed sign) instead of the slip velocity.
    Eq8,
    /// Disk 2 unbalance at 180° to disk 1 (phases not stated).
    Phase180,
    /// Pedestal damping c_f = 200 N·s/m instead of 2000 (not stated).
    LowPedestalDamping,
}

impl Variant {
    /// The variants beside the base, for the comparison table.
    pub const TESTS: [Variant; 4] = [
        Variant::Gravity,
        Variant::Eq8,
        Variant::Phase180,
        Variant::LowPedestalDamping,
    ];

    /// Short label.
    pub fn label(self) -> &'static str {
        match self {
            Variant::Base => "continuous",
            Variant::Secant => "secant",
            Variant::Gravity => "gravity on",
            Variant::Eq8 => "Eq. 8 friction",
            Variant::Phase180 => "unbalance 0°/180°",
            Variant::LowPedestalDamping => "c_f = 200 N·s/m",
        }
    }

    /// File-name tag.
    pub fn tag(self) -> &'static str {
        match self {
            Variant::Base => "base",
            Variant::Secant => "secant",
            Variant::Gravity => "gravity",
            Variant::Eq8 => "eq8",
            Variant::Phase180 => "phase180",
            Variant::LowPedestalDamping => "cf200",
        }
    }
}

/// The paper model for a case and variant.
pub fn case_model(base: &Model, case: &CaseDef, variant: Variant) -> Model {
    let mut m = base.clone();
    m.operating.speed_rpm = case.speed_rpm;
    for r in &mut m.faults.rub {
        r.k_r = Some(case.k_r);
    }
    for p in &mut m.pedestals {
        if let Support::Looseness { kf2, form, .. } = &mut p.support {
            *kf2 = case.kf2;
            if variant == Variant::Secant {
                *form = Form::Secant;
            }
        }
        if variant == Variant::LowPedestalDamping {
            p.c_f = 200.0;
        }
    }
    match variant {
        Variant::Gravity => m.gravity.enabled = true,
        Variant::Eq8 => m
            .faults
            .rub
            .iter_mut()
            .for_each(|r| r.friction = FrictionKind::Eq8),
        Variant::Phase180 => {
            if let Some(d) = m.disks.get_mut(1) {
                d.unbalance_phase_deg = 180.0;
            }
        }
        _ => {}
    }
    m
}
