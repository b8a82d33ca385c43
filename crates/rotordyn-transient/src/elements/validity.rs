//! Model validity of a force law: the range in which it is meaningful, and
//! the typed record of a run that left it.
//!
//! Every force law is an idealisation with a range: a linear contact spring
//! stands for a small local deformation of rotor and casing, a piecewise
//! linear pedestal support for a joint that opens within its bolt play. A
//! run that leaves the range still produces numbers, but they are not
//! results of the stated model's physics. An element judges its range by
//! [`super::NonlinearElement::validity`] from the extrema of its local state
//! and outputs over the kept window (the revolutions analysed, after the
//! discarded transient), recorded by
//! [`crate::observe::KeptWindowExtrema`].

use serde::{Deserialize, Serialize};

/// Extrema of one element over the kept window of a run, each `(min, max)`
/// over the kept grid points.
#[derive(Clone, Copy, Debug)]
pub struct ElementWindow<'a> {
    /// Per local DOF, the displacement range (m or rad).
    pub q: &'a [(f64, f64)],
    /// Per output of [`super::NonlinearElement::output_specs`], its range
    /// (in the output's unit).
    pub outputs: &'a [(f64, f64)],
}

/// A force law used outside its range: which quantity, its value over the
/// kept window, the limit, and how far beyond it (`ratio = value / limit`,
/// > 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidityBreach {
    /// Element name (e.g. `rub@node4`).
    pub element: String,
    /// The judged quantity, e.g. `max penetration / clearance`.
    pub quantity: String,
    /// Unit of `value` and `limit` (`m`, or `-` for a ratio).
    pub unit: String,
    /// Its value over the kept window.
    pub value: f64,
    /// The largest value at which the law is meaningful.
    pub limit: f64,
    /// `value / limit`: how far outside (> 1).
    pub ratio: f64,
    /// Why the limit, in words.
    pub why: String,
}

impl ValidityBreach {
    /// One line: `rub@node4: max penetration 9.8e-3 m > 1.05e-4 m (93× the limit)`.
    pub fn line(&self) -> String {
        format!(
            "{}: {} {:.3e} {} > {:.3e} {} ({:.1}× the limit)",
            self.element, self.quantity, self.value, self.unit, self.limit, self.unit, self.ratio
        )
    }
}
