//! Whirl tracking for the divergence diagnosis: the last state of every
//! element with a lateral DOF pair and its orbit radius once per period.

use super::{Control, Observer, Phase, Stepper};
use crate::elements::NonlinearElement;

/// One lateral element's track.
#[derive(Clone, Debug)]
pub struct WhirlTrack {
    /// Element index.
    pub elem: usize,
    dx: usize,
    dy: usize,
    /// [x, y, ẋ, ẏ] after the last step (m, m/s).
    pub last: [f64; 4],
    /// Orbit radius (m) and time (s) at the last period end.
    pub r_period: f64,
    pub t_period: f64,
}

/// The whirl tracker (see the module docs).
pub struct WhirlTracker {
    tracks: Vec<WhirlTrack>,
    phase: Phase,
}

impl WhirlTracker {
    /// Tracks of `elements`' lateral pairs from the current state of `s`
    /// (`spp` steps per period).
    pub fn new<S: Stepper + ?Sized>(
        s: &S,
        elements: &[Box<dyn NonlinearElement>],
        spp: u64,
    ) -> Self {
        let mut tracks = Vec::new();
        for (ei, e) in elements.iter().enumerate() {
            if let Some((a, b)) = e.whirl_pair() {
                if let (Some(&dx), Some(&dy)) = (e.dofs().get(a), e.dofs().get(b)) {
                    let (x, y) = (s.q()[dx], s.q()[dy]);
                    tracks.push(WhirlTrack {
                        elem: ei,
                        dx,
                        dy,
                        last: [x, y, s.v()[dx], s.v()[dy]],
                        r_period: x.hypot(y),
                        t_period: s.time(),
                    });
                }
            }
        }
        Self {
            tracks,
            phase: Phase::new(spp),
        }
    }

    /// The tracks.
    pub fn tracks(&self) -> &[WhirlTrack] {
        &self.tracks
    }
}

impl<S: Stepper + ?Sized> Observer<S> for WhirlTracker {
    fn observe(&mut self, s: &mut S, k: u64) -> Control {
        let period_end = self.phase.tick();
        if k == 0 {
            return Control::Continue;
        }
        let (q, v) = (s.q(), s.v());
        for w in &mut self.tracks {
            w.last = [q[w.dx], q[w.dy], v[w.dx], v[w.dy]];
            if period_end {
                w.r_period = q[w.dx].hypot(q[w.dy]);
                w.t_period = s.time();
            }
        }
        Control::Continue
    }
}
