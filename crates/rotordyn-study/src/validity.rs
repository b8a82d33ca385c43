//! Model validity as the studies report it: a case whose force laws left their
//! range over the kept window (`rotordyn_transient::NonlinearElement::
//! validity`) has no motion verdict; summaries, sweep records, figures and
//! the report say `outside model validity (what, how far)`.

use crate::run::CaseOutcome;
use rotordyn_transient::ValidityBreach;
use serde::{Deserialize, Serialize};

/// The words for a case outside model validity:
/// `outside model validity (rub@node4: max penetration … (46.6× the limit))`.
pub fn validity_label(breaches: &[ValidityBreach]) -> String {
    let parts: Vec<String> = breaches.iter().map(ValidityBreach::line).collect();
    format!("outside model validity ({})", parts.join("; "))
}

/// Model validity of a run, as written to summaries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "state", rename_all = "kebab-case")]
pub enum ModelValidity {
    /// Every force law stayed within its range over the kept window.
    Within,
    /// Some force law left its range: no motion verdict.
    Outside {
        /// `outside model validity (what, how far)`.
        label: String,
        /// The breaches, one per element.
        breaches: Vec<ValidityBreach>,
    },
}

impl ModelValidity {
    /// The validity of a finished case.
    pub fn of(case: &CaseOutcome) -> ModelValidity {
        match case.outside_validity() {
            None => ModelValidity::Within,
            Some(b) => ModelValidity::Outside {
                label: validity_label(b),
                breaches: b.to_vec(),
            },
        }
    }
}
