//! The Poincaré (stroboscopic) section: the state of chosen DOFs once per
//! forcing period, at `k = jN`, `j = D … P` (N steps per period, D
//! discarded periods, P in all: P − D + 1 samples).

use super::{Control, Observer, Phase, Stepper};
use crate::response::PoincareSection;
use rotordyn_fe::DofMap;

/// The Poincaré sampler (see the module docs).
pub struct PoincareSampler {
    dofs: Vec<usize>,
    discard: u64,
    phase: Phase,
    section: PoincareSection,
}

impl PoincareSampler {
    /// Samples of the physical DOFs `dofs` (named by `names`) every `spp`
    /// steps from grid step `discard` on, room for `capacity` samples.
    pub fn new(dofs: Vec<usize>, names: &DofMap, spp: u64, discard: u64, capacity: usize) -> Self {
        let section = PoincareSection {
            t: Vec::with_capacity(capacity),
            dofs: dofs.iter().map(|&d| names.name(d)).collect(),
            q: vec![Vec::with_capacity(capacity); dofs.len()],
            v: vec![Vec::with_capacity(capacity); dofs.len()],
        };
        Self {
            dofs,
            discard,
            phase: Phase::new(spp),
            section,
        }
    }

    /// The section sampled.
    pub fn into_section(self) -> PoincareSection {
        self.section
    }
}

impl<S: Stepper + ?Sized> Observer<S> for PoincareSampler {
    fn observe(&mut self, s: &mut S, k: u64) -> Control {
        let period_start = self.phase.tick();
        if k >= self.discard && period_start {
            self.section.t.push(s.time());
            let (q, v) = (s.q(), s.v());
            for (j, &d) in self.dofs.iter().enumerate() {
                self.section.q[j].push(q[d]);
                self.section.v[j].push(v[d]);
            }
        }
        Control::Continue
    }
}
