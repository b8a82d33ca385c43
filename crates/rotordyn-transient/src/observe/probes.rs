//! Probe recording: the probed DOFs' displacements or velocities and,
//! optionally, every element's outputs and state code, at the kept grid
//! steps.
//!
//! Recording: grid steps `k ∈ [D·N, P·N)` with `(k − D·N) mod decimation = 0`
//! (exactly P − D periods, no duplicated end point, ready for an FFT), N
//! steps per period, D discarded and P in all. On a lean stepper the rows
//! recorded are reconstructed before each record.

use super::{Control, Observer, Phase, Stepper};
use crate::elements::NonlinearElement;
use crate::response::ProbeSeries;
use crate::settings::{ProbeQuantity, TransientSettings};
use rotordyn_fe::DofMap;

/// The probe recorder (see the module docs).
pub struct ProbeRecorder<'e> {
    probes: Vec<(usize, ProbeQuantity)>,
    elements: Option<&'e [Box<dyn NonlinearElement>]>,
    discard: u64,
    total: u64,
    dec: Phase,
    /// Rows of [q; q̇] the records read.
    rows: Vec<usize>,
    times: Vec<f64>,
    series: Vec<ProbeSeries>,
    eq: Vec<f64>,
    ev: Vec<f64>,
    out: Vec<f64>,
}

impl<'e> ProbeRecorder<'e> {
    /// The recorder for `settings`' probes (and element outputs when
    /// `settings.record_elements`) of a model with the DOFs `dofs`.
    pub fn new(
        settings: &TransientSettings,
        elements: &'e [Box<dyn NonlinearElement>],
        dofs: &DofMap,
    ) -> Self {
        let n = dofs.len();
        let spp = settings.steps_per_period as u64;
        let total = settings.periods as u64 * spp;
        let discard = settings.discard_periods as u64 * spp;
        let dec = settings.decimation as u64;
        let cap = (total - discard).div_ceil(dec) as usize;
        // series layout: DOF probes, then element outputs and states
        let mut series: Vec<ProbeSeries> = Vec::new();
        for p in &settings.probes {
            let base = dofs.name(p.dof);
            let is_rot = matches!(
                dofs.get(p.dof).map(|d| d.dir),
                Some(rotordyn_fe::Direction::Rx | rotordyn_fe::Direction::Ry)
            );
            let (name, unit) = match (p.quantity, is_rot) {
                (ProbeQuantity::Displacement, false) => (base, "m"),
                (ProbeQuantity::Displacement, true) => (base, "rad"),
                (ProbeQuantity::Velocity, false) => (format!("{base}.vel"), "m/s"),
                (ProbeQuantity::Velocity, true) => (format!("{base}.vel"), "rad/s"),
            };
            series.push(ProbeSeries {
                name,
                unit: unit.into(),
                values: Vec::with_capacity(cap),
            });
        }
        let mut rows: Vec<usize> = settings
            .probes
            .iter()
            .map(|p| match p.quantity {
                ProbeQuantity::Displacement => p.dof,
                ProbeQuantity::Velocity => n + p.dof,
            })
            .collect();
        if settings.record_elements {
            for e in elements {
                for o in e.output_specs() {
                    series.push(ProbeSeries {
                        name: format!("{}.{}", e.name(), o.name),
                        unit: o.unit.into(),
                        values: Vec::with_capacity(cap),
                    });
                }
                series.push(ProbeSeries {
                    name: format!("{}.state", e.name()),
                    unit: "-".into(),
                    values: Vec::with_capacity(cap),
                });
                rows.extend(e.dofs().iter().flat_map(|&d| [d, n + d]));
            }
        }
        rows.sort_unstable();
        rows.dedup();
        let kmax = elements.iter().map(|e| e.dofs().len()).max().unwrap_or(0);
        let omax = elements
            .iter()
            .map(|e| e.output_specs().len())
            .max()
            .unwrap_or(0);
        Self {
            probes: settings
                .probes
                .iter()
                .map(|p| (p.dof, p.quantity))
                .collect(),
            elements: settings.record_elements.then_some(elements),
            discard,
            total,
            dec: Phase::new(dec),
            rows,
            times: Vec::with_capacity(cap),
            series,
            eq: vec![0.0; kmax],
            ev: vec![0.0; kmax],
            out: vec![0.0; omax],
        }
    }

    /// The recorded times (s) and series.
    pub fn into_parts(self) -> (Vec<f64>, Vec<ProbeSeries>) {
        (self.times, self.series)
    }
}

impl<S: Stepper + ?Sized> Observer<S> for ProbeRecorder<'_> {
    fn observe(&mut self, s: &mut S, k: u64) -> Control {
        if k < self.discard {
            return Control::Continue;
        }
        let record = self.dec.tick();
        if k >= self.total || !record {
            return Control::Continue;
        }
        s.sync_rows(&self.rows);
        let t = s.time();
        self.times.push(t);
        let (q, v) = (s.q(), s.v());
        let mut si = 0;
        for &(dof, quantity) in &self.probes {
            let val = match quantity {
                ProbeQuantity::Displacement => q[dof],
                ProbeQuantity::Velocity => v[dof],
            };
            self.series[si].values.push(val);
            si += 1;
        }
        if let Some(elements) = self.elements {
            let omega = s.omega();
            for e in elements {
                let kk = e.dofs().len();
                for (a, &d) in e.dofs().iter().enumerate() {
                    self.eq[a] = q[d];
                    self.ev[a] = v[d];
                }
                let no = e.output_specs().len();
                e.outputs(
                    t,
                    omega,
                    &self.eq[..kk],
                    &self.ev[..kk],
                    &mut self.out[..no],
                );
                for &val in &self.out[..no] {
                    self.series[si].values.push(val);
                    si += 1;
                }
                self.series[si]
                    .values
                    .push(e.state_code(&self.eq[..kk], &self.ev[..kk]) as f64);
                si += 1;
            }
        }
        Control::Continue
    }
}
