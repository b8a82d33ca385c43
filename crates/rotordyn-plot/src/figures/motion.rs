//! Motion classes and their fixed colours, shared by the motion map and the bifurcation
//! diagram, so that "period-2" is the same colour in every figure of a report.

use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};

/// Kind of steady motion found at one parameter point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum MotionClass {
    /// Periodic with period `n` revolutions (`n ≥ 1`; n Poincaré points).
    Period(u32),
    /// Quasi-periodic (Poincaré points on a closed curve, incommensurate frequencies).
    QuasiPeriodic,
    /// Chaotic (e.g. positive 0–1 test statistic, scattered Poincaré points).
    Chaos,
    /// The classifier could not decide.
    Undetermined,
    /// A force law left the range in which it is meaningful: no verdict
    /// (drawn greyed).
    OutsideValidity,
    /// The time integration diverged or failed.
    Diverged,
}

impl MotionClass {
    /// Legend text: `period-1`, `period-2`, …, `quasi-periodic`, `chaos`, `undetermined`,
    /// `diverged`.
    pub fn label(&self) -> String {
        match self {
            MotionClass::Period(n) => format!("period-{n}"),
            MotionClass::QuasiPeriodic => "quasi-periodic".to_string(),
            MotionClass::Chaos => "chaos".to_string(),
            MotionClass::Undetermined => "undetermined".to_string(),
            MotionClass::OutsideValidity => "outside model validity".to_string(),
            MotionClass::Diverged => "diverged".to_string(),
        }
    }

    /// Fixed colour (sRGB bytes). Periods 1–6 get distinct colours, longer periods share one;
    /// chaos is vermillion, quasi-periodic yellow, undetermined light grey, diverged dark grey.
    pub fn rgb(&self) -> [u8; 3] {
        match self {
            MotionClass::Period(1) => [0, 114, 178],
            MotionClass::Period(2) => [0, 158, 115],
            MotionClass::Period(3) => [86, 180, 233],
            MotionClass::Period(4) => [204, 121, 167],
            MotionClass::Period(5) => [120, 80, 160],
            MotionClass::Period(6) => [150, 200, 120],
            MotionClass::Period(_) => [100, 140, 190],
            MotionClass::QuasiPeriodic => [240, 200, 60],
            MotionClass::Chaos => [213, 94, 0],
            MotionClass::Undetermined => [200, 200, 200],
            MotionClass::OutsideValidity => [150, 150, 150],
            MotionClass::Diverged => [70, 70, 70],
        }
    }

    pub(crate) fn color(&self) -> RGBColor {
        let [r, g, b] = self.rgb();
        RGBColor(r, g, b)
    }

    /// Periods above 6 share a colour and a legend entry.
    pub(crate) fn legend_key(&self) -> MotionClass {
        match self {
            MotionClass::Period(n) if *n > 6 => MotionClass::Period(7),
            other => *other,
        }
    }

    pub(crate) fn legend_label(&self) -> String {
        match self {
            MotionClass::Period(n) if *n > 6 => "period > 6".to_string(),
            other => other.label(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The legend order is the enum order: periods ascending, then QP, chaos, undetermined,
    // diverged.
    #[test]
    fn ordering_and_labels() {
        let mut v = [
            MotionClass::Chaos,
            MotionClass::Period(2),
            MotionClass::Diverged,
            MotionClass::Period(1),
            MotionClass::QuasiPeriodic,
        ];
        v.sort();
        let labels: Vec<String> = v.iter().map(|c| c.label()).collect();
        assert_eq!(
            labels,
            [
                "period-1",
                "period-2",
                "quasi-periodic",
                "chaos",
                "diverged"
            ]
        );
        assert_eq!(
            MotionClass::Period(9).legend_key(),
            MotionClass::Period(12).legend_key()
        );
    }

    // Classes that share no legend key must have distinct colours.
    #[test]
    fn colours_are_distinct() {
        let all = [
            MotionClass::Period(1),
            MotionClass::Period(2),
            MotionClass::Period(3),
            MotionClass::Period(4),
            MotionClass::Period(5),
            MotionClass::Period(6),
            MotionClass::Period(7),
            MotionClass::QuasiPeriodic,
            MotionClass::Chaos,
            MotionClass::Undetermined,
            MotionClass::Diverged,
        ];
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                assert_ne!(a.rgb(), b.rgb(), "{a:?} and {b:?}");
            }
        }
    }
}
