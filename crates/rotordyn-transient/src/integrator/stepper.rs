//! The integrator as a [`Stepper`] for the driver's observers.

use super::*;
use crate::observe::Stepper;

impl Stepper for Integrator<'_> {
    fn advance(&mut self) -> Result<StepOutcome, TransientError> {
        Integrator::advance(self)
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn omega(&self) -> f64 {
        self.model.omega
    }

    fn q(&self) -> &[f64] {
        Integrator::q(self)
    }

    fn v(&self) -> &[f64] {
        Integrator::v(self)
    }

    fn sync(&mut self) {
        Integrator::sync(self)
    }

    fn sync_rows(&mut self, rows: &[usize]) {
        Integrator::sync_rows(self, rows)
    }

    fn is_lean(&self) -> bool {
        self.linear.is_modal()
    }

    fn nonlinear_rows_within(&self, bound: f64) -> bool {
        let n = self.model.n;
        self.model.nl_dofs.iter().fold(true, |ok, &d| {
            ok & (self.x[d].abs() <= bound) & self.x[n + d].is_finite()
        })
    }

    fn q_bound(&mut self) -> f64 {
        Integrator::q_bound(self)
    }

    fn energy(&self) -> f64 {
        // in the model's coordinates (invariant under q = Tη when reduced)
        let n = self.model.n;
        let (t, p) = self.model.energies(&self.x[..n], &self.x[n..2 * n]);
        t + p
    }

    fn nonlinear_dofs(&self) -> &[usize] {
        self.model.physical_nl_dofs()
    }
}
