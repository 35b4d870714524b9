//! The network's step: backward Euler solved by damped Newton iterations,
//! the settings of that solver, and the substeps a step that does not
//! converge is solved again in.

use super::*;

/// The settings of the hydraulic step's Newton solver, in one place.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverSettings {
    /// Newton iterations per step at most. The valve laws converge in 2–7
    /// where the state is smooth; near a valve's kink the slowest steps of the
    /// built-in runs need up to about 20 (measured: 24 leaves 4 of them
    /// unconverged, in `bumper`/reference, and 40 the same 4, which cycle).
    pub max_iterations: usize,
    /// Convergence: the last update below this, Pa (flows scaled by
    /// `flow_scale_pa_per_m3_s`); 100 Pa is 1e-4 of the working pressures.
    /// Only a full Newton step counts: one the line search cut short is
    /// small because it was cut. (Counting those accepted a cut step at a
    /// counterbalance valve's opening in `amc-irregular`/enhanced, whose
    /// 120 s luff rod-side peak came out 46.58 bar where the converged
    /// answer is 46.21.)
    pub tolerance_pa: f64,
    /// Or convergence on the residual: the scaled residual at the new point
    /// below this, Pa. It saves the second LU of most steps (the update test
    /// needs one more iteration to see the update small). 10 Pa, not 100: a
    /// 100 Pa residual moved the luff rod-side peak of 600 s of
    /// `amc-irregular`/enhanced by 0.33 %; at 10 Pa it is within 0.01 % of a
    /// 1 Pa-update solve (46.825 vs 46.830 bar), where the 100 Pa update test
    /// alone gave 46.578 bar (0.54 % off).
    pub residual_tolerance_pa: f64,
    /// Backtracking halvings of a Newton step at most (1/64 of the step).
    pub line_search_halvings: usize,
    /// Halvings of a step that does not converge, at most: 4 cuts it down to
    /// 1/16 (125 µs at the 2 ms step), where the valve laws are close to
    /// linear over the step.
    pub max_substep_depth: usize,
    /// Pa per m³/s when flows and pressures share one norm (1 Pa ~ 1e-9 m³/s).
    pub flow_scale_pa_per_m3_s: f64,
    /// A node above this pressure means the run diverged, Pa (2000 bar: ten
    /// times the pump setting, far beyond any relief).
    pub divergence_bound_pa: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            max_iterations: 24,
            tolerance_pa: 100.0,
            residual_tolerance_pa: 10.0,
            line_search_halvings: 6,
            max_substep_depth: 4,
            flow_scale_pa_per_m3_s: 1e9,
            divergence_bound_pa: 2.0e8,
        }
    }
}

/// Why a hydraulic step failed.
impl Network {
    /// Advances the network by `dt_s` with the actuator motion and spool commands
    /// held.
    pub fn step(&mut self, dt_s: f64, m: &ActuatorMotion, u: &[f64; 3]) -> Result<(), HydraulicError> {
        // pilot lines: exact first-order lag towards the opposite line's pressure
        let sources = Self::pilot_sources(&self.x);
        let taus = self.pilot_taus_s();
        for k in 0..3 {
            self.pilots[k] += (sources[k] - self.pilots[k]) * (1.0 - (-dt_s / taus[k]).exp());
        }
        // Backward Euler (L-stable), x⁺ = x + h f(x⁺), solved by Newton's method:
        // the orifice and check-valve laws are too curved for a single
        // linearised step (it chatters between two states). A step whose
        // Newton iteration does not converge is never accepted as it is: it
        // is cut into halves, down to 2^-max_substep_depth of the step, with
        // the actuator motion and spool commands held (as the whole step holds
        // them). Only a step still unconverged at the finest cut is counted.
        let x0 = self.x;
        let iterations_before = self.newton_iterations;
        let mut start = x0 + self.last_increment;
        floor_pressures(&mut start);
        let (x, converged) = match self.solve_backward_euler(&x0, &start, dt_s, m, u)? {
            (x, true) => (x, true),
            (_, false) => {
                self.substepped_steps += 1;
                self.substeps(&x0, dt_s, m, u, 1)?
            }
        };
        if !converged {
            self.unconverged_steps += 1;
        }
        // a step that took more than two iterations is a valve's kink or a
        // limit cycle, where the last change is no guide to the next one
        let smooth = converged && self.newton_iterations - iterations_before <= PREDICT_AFTER_ITERATIONS;
        self.last_increment = if smooth { x - x0 } else { State::zeros() };
        self.x = x;
        if self.x.iter().any(|v| !v.is_finite()) {
            return Err(HydraulicError::NonFinite);
        }
        Ok(())
    }

    /// Two backward-Euler half steps from `x0`, each cut again where it does
    /// not converge, `depth` halvings deep; whether every piece converged.
    fn substeps(
        &mut self,
        x0: &State,
        dt_s: f64,
        m: &ActuatorMotion,
        u: &[f64; 3],
        depth: usize,
    ) -> Result<(State, bool), HydraulicError> {
        let h = 0.5 * dt_s;
        let mut x = *x0;
        let mut all = true;
        for _ in 0..2 {
            let (next, ok) = match self.solve_backward_euler(&x, &x, h, m, u)? {
                (next, true) => (next, true),
                (next, false) if depth >= self.solver.max_substep_depth => (next, false),
                (_, false) => self.substeps(&x, h, m, u, depth + 1)?,
            };
            x = next;
            all &= ok;
        }
        Ok((x, all))
    }

    /// One backward-Euler step of `h` seconds from `x0` by Newton's method
    /// with a backtracking line search; the end state and whether it
    /// converged (the last update below `tolerance_pa`, or the residual at
    /// the new point below `residual_tolerance_pa`).
    fn solve_backward_euler(
        &mut self,
        x0: &State,
        start: &State,
        h: f64,
        m: &ActuatorMotion,
        u: &[f64; 3],
    ) -> Result<(State, bool), HydraulicError> {
        let x0 = *x0;
        let mut x = *start;
        // the residual, and its norm with flows scaled to compare with pascals
        let residual = |x: &State, f: &State| x - x0 - f * h;
        let cfg = self.solver;
        let scale = cfg.flow_scale_pa_per_m3_s;
        let scaled_norm = |mut g: State| {
            g[QP] *= scale;
            g[QR] *= scale;
            g.amax()
        };
        let mut jac = Jac::zeros();
        let mut f = self.evaluate(&x, m, u, Some(&mut jac));
        for _ in 0..cfg.max_iterations {
            let g = residual(&x, &f);
            // W = 1 − h J, in place
            jac.as_mut_slice().iter_mut().for_each(|v| *v *= -h);
            for i in 0..N {
                jac[(i, i)] += 1.0;
            }
            let mut dx = super::super::solve::solve_step(&jac, &(-g)).ok_or(HydraulicError::Singular)?;
            // Backtracking line search on the scaled residual: the PCV and check
            // valves are piecewise laws, where a full Newton step can cycle.
            let g_norm = scaled_norm(g);
            let mut trial = x;
            let mut alpha = 1.0;
            let mut trial_norm = f64::INFINITY;
            for _ in 0..cfg.line_search_halvings {
                trial = x + dx * alpha;
                floor_pressures(&mut trial);
                f = self.evaluate(&trial, m, u, None);
                trial_norm = scaled_norm(residual(&trial, &f));
                if trial_norm < g_norm || g_norm < cfg.tolerance_pa {
                    break;
                }
                alpha *= 0.5;
            }
            dx = trial - x;
            x = trial;
            self.newton_iterations += 1;
            let mut worst: f64 = 0.0;
            for i in 0..N {
                worst = worst.max(if i == QP || i == QR {
                    dx[i].abs() * scale
                } else {
                    dx[i].abs()
                });
            }
            // a small update is convergence only when it was Newton's full
            // step: one the line search cut short is small because it was cut
            // (near a valve's kink), not because the answer is near
            let full_step = alpha == 1.0;
            if (full_step && worst < cfg.tolerance_pa) || trial_norm < cfg.residual_tolerance_pa {
                return Ok((x, true));
            }
            if !worst.is_finite() {
                return Err(HydraulicError::NonFinite);
            }
            // (a plain slice fill: nalgebra's `fill` walks the matrix
            // element by element with stride checks)
            jac.as_mut_slice().fill(0.0);
            f = self.evaluate(&x, m, u, Some(&mut jac));
        }
        Ok((x, false))
    }
}
