//! Predictor–corrector steps along a branch, tangents, step control and
//! the switch onto a period-doubled branch (see the module docs).

use super::locate::crossed;
use super::*;
use crate::shooting::{dense_solve, eval_with_jacobian, wnorm, MapValue};
use faer::Mat;

/// Relative finite-difference step of ∂P/∂p (of the parameter range).
const FD_STEP: f64 = 1e-6;

/// What a continuation needs to evaluate the scaled equations.
pub(super) struct Context<'a, 'f> {
    pub family: &'a Family<'f>,
    pub settings: &'a ContinuationSettings,
    /// Scaling W of the state (fixed for the run).
    pub w: Vec<f64>,
    /// p_end − p_start.
    pub range: f64,
}

/// The scaled residual and Jacobian at one y.
pub(super) struct Eval {
    pub r: Vec<f64>,
    /// R_y (2n × 2n+1).
    pub jac: Mat<f64>,
    pub value: MapValue,
    pub monodromy: Mat<f64>,
}

/// A converged point with its Jacobian.
pub(super) struct Solved {
    pub y: Vec<f64>,
    pub eval: Eval,
    pub iterations: usize,
}

impl Context<'_, '_> {
    pub fn scale(&self, z: &[f64], p: f64) -> Vec<f64> {
        let mut y: Vec<f64> = z.iter().zip(&self.w).map(|(z, w)| z * w).collect();
        y.push((p - self.settings.p_start) / self.range);
        y
    }

    pub fn unscale(&self, y: &[f64]) -> (Vec<f64>, f64) {
        let d = self.w.len();
        let z = y[..d].iter().zip(&self.w).map(|(y, w)| y / w).collect();
        (z, self.settings.p_start + y[d] * self.range)
    }

    fn map_at<'e>(
        &self,
        prob: &'e ForcedProblem,
        periods: usize,
    ) -> Result<PeriodMap<'e>, ShootingError> {
        let sh = &self.settings.shooting;
        PeriodMap::new(
            &prob.sys,
            prob.omega,
            &prob.elements,
            &sh.transient,
            periods,
            sh.t0_s,
        )
    }

    /// R(y), R_y and the map value at y (2 map evaluations: one with Φ, one
    /// at p + δp for ∂P/∂p).
    pub fn eval(&self, y: &[f64], periods: usize) -> Result<Eval, ShootingError> {
        let (z, p) = self.unscale(y);
        let d = z.len();
        if d != self.w.len() {
            return Err(ShootingError::Unsupported(format!(
                "the problem's state size changed with the parameter ({} → {d})",
                self.w.len()
            )));
        }
        let prob = (self.family)(p)?;
        let value = eval_with_jacobian(
            &self.map_at(&prob, periods)?,
            &z,
            self.settings.shooting.jacobian,
            &self.w,
        )?;
        let dp = FD_STEP * self.range;
        let prob2 = (self.family)(p + dp)?;
        let shifted = self.map_at(&prob2, periods)?.eval(&z, false)?;
        let phi = value.monodromy.clone().expect("asked for Φ");
        let w = &self.w;
        let r: Vec<f64> = (0..d).map(|i| w[i] * (value.z_end[i] - z[i])).collect();
        let jac = Mat::<f64>::from_fn(d, d + 1, |i, j| {
            if j < d {
                w[i] * (phi[(i, j)] - f64::from(u8::from(i == j))) / w[j]
            } else {
                w[i] * (shifted.z_end[i] - value.z_end[i]) / dp * self.range
            }
        });
        Ok(Eval {
            r,
            jac,
            value,
            monodromy: phi,
        })
    }

    /// Newton on [R(y); τᵀ(y − ỹ)] = 0 from the prediction ỹ.
    pub fn correct(
        &self,
        y_pred: &[f64],
        tau: &[f64],
        periods: usize,
    ) -> Result<Solved, ShootingError> {
        let tol = self.settings.shooting.tolerance;
        let ones = vec![1.0; self.w.len()];
        let mut y = y_pred.to_vec();
        let d1 = y.len();
        let mut last = f64::NAN;
        for it in 0..=self.settings.max_corrector_iterations {
            let ev = self.eval(&y, periods)?;
            let rn = wnorm(&ev.r, &ones);
            if rn <= tol {
                return Ok(Solved {
                    y,
                    eval: ev,
                    iterations: it,
                });
            }
            last = rn;
            if !rn.is_finite() {
                break;
            }
            let a = Mat::<f64>::from_fn(
                d1,
                d1,
                |i, j| {
                    if i < d1 - 1 {
                        ev.jac[(i, j)]
                    } else {
                        tau[j]
                    }
                },
            );
            let mut rhs: Vec<f64> = ev.r.iter().map(|r| -r).collect();
            rhs.push(-(0..d1).map(|j| tau[j] * (y[j] - y_pred[j])).sum::<f64>());
            let dy = dense_solve(&a, &rhs)
                .ok_or_else(|| ShootingError::Singular("bordered continuation matrix".into()))?;
            for (y, d) in y.iter_mut().zip(&dy) {
                *y += d;
            }
        }
        Err(ShootingError::NotConverged {
            residual: last,
            iterations: self.settings.max_corrector_iterations,
            tolerance: tol,
        })
    }

    /// The unit null vector of R_y oriented along `guess` (τᵀ guess > 0).
    pub fn tangent(&self, jac: &Mat<f64>, guess: &[f64]) -> Result<Vec<f64>, ShootingError> {
        let d1 = guess.len();
        let a = Mat::<f64>::from_fn(
            d1,
            d1,
            |i, j| {
                if i < d1 - 1 {
                    jac[(i, j)]
                } else {
                    guess[j]
                }
            },
        );
        let mut rhs = vec![0.0; d1];
        rhs[d1 - 1] = 1.0;
        let t = dense_solve(&a, &rhs)
            .ok_or_else(|| ShootingError::Singular("tangent of the branch".into()))?;
        let norm = t.iter().map(|x| x * x).sum::<f64>().sqrt();
        Ok(t.iter().map(|x| x / norm).collect())
    }

    /// The branch point of a solved y.
    pub fn point(&self, s: &Solved, ds: f64) -> Result<BranchPoint, ShootingError> {
        let (z, p) = self.unscale(&s.y);
        Ok(BranchPoint {
            p,
            z,
            q_range: s.eval.value.q_range.clone(),
            floquet: Floquet::of(&s.eval.monodromy).ok_or(ShootingError::Eigen)?,
            iterations: s.iterations,
            ds,
        })
    }

    /// Follows a branch from the solved `first` point (with initial
    /// tangent `tau0`, else the one towards `p_end`). `switched`: a branch
    /// switched onto at a bifurcation (a short first step, no detection on
    /// it: the branch starts on the bifurcation).
    pub fn follow(
        &self,
        first: BranchPoint,
        periods: usize,
        tau0: Option<Vec<f64>>,
        switched: bool,
    ) -> Result<Branch, ShootingError> {
        let st = self.settings;
        let mut evals: u64 = 0;
        let mut y = self.scale(&first.z, first.p);
        let d1 = y.len();
        let ev0 = self.eval(&y, periods)?;
        evals += 2;
        let mut tau = match tau0 {
            Some(t) => t,
            None => {
                let mut g = vec![0.0; d1];
                g[d1 - 1] = 1.0;
                self.tangent(&ev0.jac, &g)?
            }
        };
        let (lo, hi) = (
            st.p_start.min(st.p_end) - 1e-12 * self.range.abs(),
            st.p_start.max(st.p_end) + 1e-12 * self.range.abs(),
        );
        let mut points = vec![first];
        let mut bifs = Vec::new();
        // a switched branch starts at its bifurcation, where the new branch
        // is close to the old one: a short first step
        let mut ds = if switched {
            0.1 * st.ds_initial
        } else {
            st.ds_initial
        };
        let stop;
        let mut skip = switched;
        loop {
            if points.len() >= st.max_points {
                stop = format!("{} points (max_points)", st.max_points);
                break;
            }
            let pred: Vec<f64> = y.iter().zip(&tau).map(|(y, t)| y + ds * t).collect();
            let solved = match self.correct(&pred, &tau, periods) {
                Ok(s) => s,
                Err(e) => {
                    evals += 2 * (st.max_corrector_iterations as u64 + 1);
                    ds *= 0.5;
                    if ds < st.ds_min {
                        stop = format!("arclength step below ds_min = {:e} ({e})", st.ds_min);
                        break;
                    }
                    continue;
                }
            };
            evals += 2 * (solved.iterations as u64 + 1);
            let tau_new = self.tangent(&solved.eval.jac, &tau)?;
            let point = self.point(&solved, ds)?;
            let prev = points.last().expect("first point");
            if !skip {
                for kind in crossed(&prev.floquet, &point.floquet) {
                    let (loc, n_ev) =
                        super::locate::locate(self, kind, (&y, &tau), ds, (prev, &point), periods);
                    evals += n_ev;
                    if let Some(mut b) = loc {
                        b.after_index = points.len() - 1;
                        bifs.push(b);
                    }
                }
            }
            skip = false;
            let p = point.p;
            points.push(point);
            y = solved.y;
            tau = tau_new;
            if p < lo || p > hi {
                stop = "left the parameter range".into();
                break;
            }
            if solved.iterations <= 3 {
                ds = (ds * 1.5).min(st.ds_max);
            } else if solved.iterations >= 6 {
                ds = (ds * 0.5).max(st.ds_min);
            }
        }
        Ok(Branch {
            periods,
            points,
            bifurcations: bifs,
            stop,
            map_evaluations: evals,
            parent: None,
        })
    }

    /// The period-2n branch from a located period doubling of a period-n
    /// branch (see the module docs).
    pub fn switch_period_doubling(
        &self,
        bif: &BifurcationPoint,
        periods: usize,
    ) -> Result<Branch, ShootingError> {
        let y_star = self.scale(&bif.point.z, bif.p);
        let ev = self.eval(&y_star, periods)?;
        let e = flip_eigenvector(&ev.monodromy).ok_or(ShootingError::Eigen)?;
        // scaled direction (e, 0), made orthogonal to the old branch's
        // tangent so that the corrector's hyperplane does not cut the old
        // branch near the bifurcation
        let mut tau: Vec<f64> = e.iter().zip(&self.w).map(|(e, w)| e * w).collect();
        tau.push(0.0);
        let mut along_p = vec![0.0; tau.len()];
        along_p[tau.len() - 1] = 1.0;
        let old = self.tangent(&ev.jac, &along_p)?;
        let dot: f64 = tau.iter().zip(&old).map(|(a, b)| a * b).sum();
        tau.iter_mut().zip(&old).for_each(|(t, o)| *t -= dot * o);
        let norm = tau.iter().map(|x| x * x).sum::<f64>().sqrt();
        tau.iter_mut().for_each(|x| *x /= norm);
        // the bifurcation point as a solution of P²
        let ev2 = self.eval(&y_star, 2 * periods)?;
        let first = BranchPoint {
            p: bif.p,
            z: bif.point.z.clone(),
            q_range: ev2.value.q_range.clone(),
            floquet: Floquet::of(&ev2.monodromy).ok_or(ShootingError::Eigen)?,
            iterations: 0,
            ds: 0.0,
        };
        self.follow(first, 2 * periods, Some(tau), true)
    }
}

/// The real eigenvector of Φ for its multiplier nearest −1.
fn flip_eigenvector(phi: &Mat<f64>) -> Option<Vec<f64>> {
    let evd = phi.eigen().ok()?;
    let s = evd.S();
    let u = evd.U();
    let d = phi.nrows();
    let k = (0..d).min_by(|&a, &b| {
        let da = (s[a].re + 1.0).hypot(s[a].im);
        let db = (s[b].re + 1.0).hypot(s[b].im);
        da.total_cmp(&db)
    })?;
    // make the column real: rotate by the phase of its largest entry
    let (imax, _) = (0..d)
        .map(|i| (i, u[(i, k)].norm()))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let ph = u[(imax, k)] / u[(imax, k)].norm();
    Some((0..d).map(|i| (u[(i, k)] * ph.conj()).re).collect())
}
