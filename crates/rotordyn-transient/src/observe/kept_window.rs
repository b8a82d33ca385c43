//! Extrema of every element's local displacements and outputs over the kept
//! window (grid steps `k ∈ [D·N, P·N]`, D discarded periods of N steps, P in
//! all): what model validity is judged on. [`crate::Summary::output_extrema`]
//! covers the whole run, the discarded start-up transient included, which is
//! not what the analysed motion does.
//!
//! Reads only the elements' own DOFs, whose rows every stepper keeps current
//! (lean steppers included), so it needs no sync.

use super::{Control, Observer, Stepper};
use crate::elements::{ElementWindow, NonlinearElement, ValidityBreach};
use serde::{Deserialize, Serialize};

/// One element's kept-window extrema, `(min, max)` each.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KeptExtrema {
    /// Element name.
    pub element: String,
    /// Per local DOF, its displacement range (m or rad).
    pub q: Vec<(f64, f64)>,
    /// Per element output, its range (in the output's unit).
    pub outputs: Vec<(f64, f64)>,
}

/// The kept-window observer (see the module docs).
pub struct KeptWindowExtrema<'e> {
    elements: &'e [Box<dyn NonlinearElement>],
    discard: u64,
    extrema: Vec<KeptExtrema>,
    eq: Vec<f64>,
    ev: Vec<f64>,
    out: Vec<f64>,
}

fn widen(r: &mut (f64, f64), x: f64) {
    r.0 = r.0.min(x);
    r.1 = r.1.max(x);
}

impl<'e> KeptWindowExtrema<'e> {
    /// The observer for `elements`, keeping grid points from `discard` on.
    pub fn new(elements: &'e [Box<dyn NonlinearElement>], discard: u64) -> Self {
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        let extrema = elements
            .iter()
            .map(|e| KeptExtrema {
                element: e.name().to_string(),
                q: vec![empty; e.dofs().len()],
                outputs: vec![empty; e.output_specs().len()],
            })
            .collect();
        let kmax = elements.iter().map(|e| e.dofs().len()).max().unwrap_or(0);
        let omax = elements
            .iter()
            .map(|e| e.output_specs().len())
            .max()
            .unwrap_or(0);
        Self {
            elements,
            discard,
            extrema,
            eq: vec![0.0; kmax],
            ev: vec![0.0; kmax],
            out: vec![0.0; omax],
        }
    }

    /// The extrema, one entry per element (empty ranges `(∞, −∞)` when no
    /// kept grid point was reached).
    pub fn into_extrema(self) -> Vec<KeptExtrema> {
        self.extrema
    }
}

impl<S: Stepper + ?Sized> Observer<S> for KeptWindowExtrema<'_> {
    fn observe(&mut self, s: &mut S, k: u64) -> Control {
        if k < self.discard {
            return Control::Continue;
        }
        let (t, omega) = (s.time(), s.omega());
        let (q, v) = (s.q(), s.v());
        for (e, ex) in self.elements.iter().zip(&mut self.extrema) {
            let kk = e.dofs().len();
            for (a, &d) in e.dofs().iter().enumerate() {
                self.eq[a] = q[d];
                self.ev[a] = v[d];
                widen(&mut ex.q[a], q[d]);
            }
            let no = e.output_specs().len();
            e.outputs(
                t,
                omega,
                &self.eq[..kk],
                &self.ev[..kk],
                &mut self.out[..no],
            );
            for (r, &x) in ex.outputs.iter_mut().zip(&self.out[..no]) {
                widen(r, x);
            }
        }
        Control::Continue
    }
}

/// Every element's verdict on its own validity over the kept window
/// ([`NonlinearElement::validity`]), in element order; elements within
/// their range give nothing.
pub fn validity_breaches(
    elements: &[Box<dyn NonlinearElement>],
    kept: &[KeptExtrema],
) -> Vec<ValidityBreach> {
    elements
        .iter()
        .zip(kept)
        .filter_map(|(e, ex)| {
            e.validity(&ElementWindow {
                q: &ex.q,
                outputs: &ex.outputs,
            })
        })
        .collect()
}
