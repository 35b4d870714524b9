//! The network's step: backward Euler solved by damped Newton iterations,
//! the settings of that solver, and the substeps a step that does not
//! converge is solved again in.

use super::*;

/// The settings of the hydraulic step's Newton solver, in one place.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverSettings {
    /// Newton iterations per step at most, in the line-searched solve (which
    /// a solve by full steps that did not converge falls back to). The valve
    /// laws converge in 2–7 where the state is smooth; near a valve's kink the slowest steps of the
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

impl SolverSettings {
    /// The largest entry of a residual or an update with its flows scaled by
    /// `flow_scale_pa_per_m3_s`, so that flows and pressures share one norm, Pa.
    pub fn scaled_norm(&self, mut g: State) -> f64 {
        g[QP] *= self.flow_scale_pa_per_m3_s;
        g[QR] *= self.flow_scale_pa_per_m3_s;
        g.amax()
    }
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

/// Chord iterations a step at most before a fresh Jacobian is formed: a kept
/// W close to the step's converges in one, and where it takes more than
/// three the state has moved far enough for a fresh one to pay (measured:
/// three save 1.2–1.8 % of a bumper-mode sweep case's instructions against
/// two, and are the same in the built-in runs).
const CHORD_ITERATIONS: u64 = 3;

impl Network {
    /// Advances the network by `dt_s` with the actuator motion and spool commands
    /// held.
    pub fn step(&mut self, dt_s: f64, m: &ActuatorMotion, u: &[f64; 3]) -> Result<(), HydraulicError> {
        // pilot lines: exact first-order lag towards the opposite line's pressure
        let sources = Self::pilot_sources(&self.x);
        let taus = self.pilot_taus_s();
        let lag = match self.pilot_lag {
            Some(l) if l.h == dt_s && l.taus == taus => l,
            _ => PilotLag {
                h: dt_s,
                taus,
                factors: taus.map(|tau| 1.0 - libm::exp(-dt_s / tau)),
            },
        };
        self.pilot_lag = Some(lag);
        for k in 0..3 {
            self.pilots[k] += (sources[k] - self.pilots[k]) * lag.factors[k];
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
        let start = self.predicted();
        let d = self.displacement(m);
        let (x, converged) = match self.chord_iterations(&x0, &start, dt_s, &d, u) {
            (x, true) => (x, true),
            (best, false) => match self.solve_backward_euler(&x0, &best, dt_s, &d, u, true)? {
                (x, true) => (x, true),
                (_, false) => {
                    self.substepped_steps += 1;
                    self.substeps(&x0, dt_s, &d, u, 1)?
                }
            },
        };
        if !converged {
            self.unconverged_steps += 1;
        }
        // a step that took more than two iterations is a valve's kink or a
        // limit cycle, where the last change is no guide to the next one
        let smooth = converged && self.newton_iterations - iterations_before <= PREDICT_AFTER_ITERATIONS;
        if smooth {
            // (a zero last change is a step that was not smooth, or no step yet)
            self.prev_increment = (self.last_increment != State::zeros()).then_some(self.last_increment);
            self.last_increment = x - x0;
        } else {
            self.prev_increment = None;
            self.last_increment = State::zeros();
        }
        self.x = x;
        if self.x.iter().any(|v| !v.is_finite()) {
            return Err(HydraulicError::NonFinite);
        }
        Ok(())
    }

    /// The Newton iteration's start for the next step: the state now carried
    /// on by the last steps' changes (a quadratic through the last three
    /// states where the last two steps were smooth, a line through two
    /// after one, the state itself after a kink), with no pressure below the
    /// floor.
    pub(super) fn predicted(&self) -> State {
        let mut start = match self.prev_increment {
            Some(prev) => self.x + self.last_increment * 2.0 - prev,
            None => self.x + self.last_increment,
        };
        floor_pressures(&mut start);
        start
    }

    /// Two backward-Euler half steps from `x0`, each cut again where it does
    /// not converge, `depth` halvings deep; whether every piece converged.
    fn substeps(
        &mut self,
        x0: &State,
        dt_s: f64,
        d: &Displacement,
        u: &[f64; 3],
        depth: usize,
    ) -> Result<(State, bool), HydraulicError> {
        let h = 0.5 * dt_s;
        let mut x = *x0;
        let mut all = true;
        for _ in 0..2 {
            let (next, ok) = match self.solve_backward_euler(&x, &x, h, d, u, false)? {
                (next, true) => (next, true),
                (next, false) if depth >= self.solver.max_substep_depth => (next, false),
                (_, false) => self.substeps(&x, h, d, u, depth + 1)?,
            };
            x = next;
            all &= ok;
        }
        Ok((x, all))
    }

    /// The backward-Euler step of `h` seconds from `x0` by chord iterations:
    /// Newton's with the matrix W an earlier step formed (kept while the
    /// state moves smoothly, it is close to this step's), so no Jacobian is
    /// stamped and nothing is factorised; an iterate and whether it is the
    /// step's end state. It is where the scaled residual falls below
    /// `residual_tolerance_pa` within [`CHORD_ITERATIONS`]. Otherwise (no kept W for this `h`, or a
    /// residual that does not fall each iteration or not far enough: a
    /// valve's kink, a fault) the iterate with the smallest residual, which
    /// a Newton solve with a fresh Jacobian starts from: at a kink the
    /// chord's first iterations still bring the state most of the way.
    fn chord_iterations(&mut self, x0: &State, start: &State, h: f64, d: &Displacement, u: &[f64; 3]) -> (State, bool) {
        let Some(chord) = self.chord.as_ref().filter(|c| c.h == h) else {
            return (*start, false);
        };
        let scaled_norm = |g: State| self.solver.scaled_norm(g);
        let mut x = *start;
        let mut g = x - x0 - self.evaluate(&x, d, u, None) * h;
        let mut norm = scaled_norm(g);
        let mut iterations = 0;
        let mut found = None;
        while iterations < CHORD_ITERATIONS {
            let dx = chord.factors.solve(&(-g));
            let mut trial = x + dx;
            floor_pressures(&mut trial);
            let g_trial = trial - x0 - self.evaluate(&trial, d, u, None) * h;
            let n_trial = scaled_norm(g_trial);
            iterations += 1;
            if n_trial < self.solver.residual_tolerance_pa {
                found = Some(trial);
                break;
            }
            // (a NaN residual is not smaller either)
            if n_trial.partial_cmp(&norm) != Some(std::cmp::Ordering::Less) {
                break;
            }
            (x, g, norm) = (trial, g_trial, n_trial);
        }
        self.newton_iterations += iterations;
        found.map_or((x, false), |end| (end, true))
    }

    /// One backward-Euler step of `h` seconds from `x0` by Newton's method;
    /// the end state and whether it converged (the last update below
    /// `tolerance_pa`, or the residual at the new point below
    /// `residual_tolerance_pa`). With `keep`, the last W it factorised is
    /// kept for the next steps' chord iterations.
    ///
    /// Newton's full steps first, up to [`FULL_STEP_ITERATIONS`]; where they
    /// do not converge (steps that do not settle about a valve's kink, or a
    /// singular or non-finite one), the step is solved again
    /// from `start` with the backtracking line search. At a kink the first
    /// full step often makes the residual's largest entry grow, and the
    /// next, from a Jacobian on the kink's far side, lands: the line search
    /// would refuse that first step, halve it six times and take a step of
    /// a sixty-fourth. (Measured over the 7043 fresh solves of a bumper-mode
    /// sweep case in an oblique sea: full steps converge in 7036 of them,
    /// in five iterations at most, with 23 % fewer iterations and 54 %
    /// fewer evaluations than the line search alone; the other 7 did not
    /// converge in 24 full steps either.)
    fn solve_backward_euler(
        &mut self,
        x0: &State,
        start: &State,
        h: f64,
        d: &Displacement,
        u: &[f64; 3],
        keep: bool,
    ) -> Result<(State, bool), HydraulicError> {
        let step = Step { x0: *x0, h, d, u };
        match self.newton(&step, start, keep, Damping::FullSteps) {
            Ok((x, true)) => Ok((x, true)),
            Ok((_, false)) | Err(_) => self.newton(&step, start, keep, Damping::LineSearch),
        }
    }

    /// Newton's method on the backward-Euler equations of `step` from
    /// `start`, with the steps `damping` allows; see
    /// [`Self::solve_backward_euler`].
    fn newton(
        &mut self,
        step: &Step,
        start: &State,
        keep: bool,
        damping: Damping,
    ) -> Result<(State, bool), HydraulicError> {
        let Step { x0, h, d, u } = *step;
        let mut x = *start;
        // the residual, and its norm with flows scaled to compare with pascals
        let residual = |x: &State, f: &State| x - x0 - f * h;
        let cfg = self.solver;
        let scale = cfg.flow_scale_pa_per_m3_s;
        let scaled_norm = |g: State| cfg.scaled_norm(g);
        let (max_iterations, halvings) = match damping {
            Damping::FullSteps => (FULL_STEP_ITERATIONS, 1),
            Damping::LineSearch => (cfg.max_iterations, cfg.line_search_halvings),
        };
        let mut jac = Jac::zeros();
        let mut f = self.evaluate(&x, d, u, Some(&mut jac));
        for _ in 0..max_iterations {
            let g = residual(&x, &f);
            // W = 1 − h J, in place
            jac.as_mut_slice().iter_mut().for_each(|v| *v *= -h);
            for i in 0..N {
                jac[(i, i)] += 1.0;
            }
            let factors = super::super::solve::factor(&jac);
            let mut dx =
                super::super::solve::solve_step(&jac, factors.as_ref(), &(-g)).ok_or(HydraulicError::Singular)?;
            if keep {
                self.chord = factors.map(|factors| Box::new(Chord { h, factors }));
            }
            // Backtracking line search on the scaled residual: the PCV and check
            // valves are piecewise laws, where a full Newton step can cycle.
            let g_norm = scaled_norm(g);
            let mut trial = x;
            let mut alpha = 1.0;
            let mut trial_norm = f64::INFINITY;
            for _ in 0..halvings {
                trial = x + dx * alpha;
                floor_pressures(&mut trial);
                f = self.evaluate(&trial, d, u, None);
                trial_norm = scaled_norm(residual(&trial, &f));
                if trial_norm < g_norm || g_norm < cfg.tolerance_pa || damping == Damping::FullSteps {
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
            f = self.evaluate(&x, d, u, Some(&mut jac));
        }
        Ok((x, false))
    }
}

/// The backward-Euler equations of one step: from `x0` over `h` seconds,
/// with the actuators' displacement `d` and the spool commands `u` held.
#[derive(Clone, Copy)]
struct Step<'a> {
    x0: State,
    h: f64,
    d: &'a Displacement,
    u: &'a [f64; 3],
}

/// How far a Newton iteration goes along its step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Damping {
    /// The whole step, always.
    FullSteps,
    /// The step halved until the scaled residual falls (at most
    /// `line_search_halvings` tries).
    LineSearch,
}

/// Newton's full steps a solve takes at most before it falls back to the
/// line search: the full steps of the sweep case above converge in five at
/// most, and those that had not in six did not in 24 either.
const FULL_STEP_ITERATIONS: usize = 6;

#[cfg(test)]
#[path = "newton_tests.rs"]
mod tests;
