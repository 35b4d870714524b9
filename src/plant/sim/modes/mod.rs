//! The closed loop's linear modes at one instant of a run.
//!
//! The plant (joints, hydraulic network, CBV pilots) is linearised about its
//! state at that instant with the vessel frozen there, ż = A z + B u, by
//! central differences of its own right-hand side. The controller is
//! linearised at the period it runs at, by central differences of its own
//! update: u = D_y z + D_c c, c⁺ = G_y z + G_c c, with z the plant state as
//! the sensors read it (the encoders, the port transmitters, the load cell)
//! and c the loops' integrals and filters. From these come
//! three sets of eigenvalues:
//!
//! - **continuous**: the controller in continuous time, eig(A + B D_y, …);
//! - **sampled**: the controller at period T behind a zero-order hold, the
//!   plant integrated exactly over the period (Φ = e^{AT}, Γ = ∫₀ᵀ e^{As} ds B);
//! - **scheme**: the map of one control period as the fixed-step scheme
//!   advances the linearised plant (the pilots' exact lag, backward Euler on
//!   the network with the joints' motion held, RK4 on the joints with the
//!   pressures held), which adds the scheme's own damping to the sampled
//!   loop's.
//!
//! An axis is analysed with the power unit's supply and return held (ideal
//! sources), the usual analysis of a valve-controlled actuator. Discrete
//! eigenvalues z are shown as s = ln z / T, so all three compare in
//! one plane: a frequency in Hz and a damping ratio ζ = −Re s / |s|. A mode
//! above the sampled loop's Nyquist frequency shows aliased there.

mod linear;
mod loops;

pub use linear::{
    controller_jacobians, linearise, plant_jacobians, plant_state_name, plant_vector, set_plant_vector,
    ControllerJacobians, Linearisation, PLANT_STATES,
};
pub use loops::{continuous_matrix, sampled_matrix, scheme_matrix, Part};

use super::{Rig, SimError};
use linear::{plant_part, plant_scale};
use nalgebra::{Complex, DMatrix, DVector};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum ModesError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("a controller rate must be positive and finite, not {0} Hz")]
    Rate(f64),
    #[error(
        "the loop's eigenvalues did not converge: the {states}-state matrix took more than \
         {iterations} shifted-QR iterations, as did its transpose (a state far out of scale, or not finite?)"
    )]
    Eigenvalues { states: usize, iterations: usize },
}

/// One eigenvalue of a closed loop.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LoopMode {
    /// s = σ + iω, 1/s (for a discrete loop, ln z / T).
    pub s_re: f64,
    pub s_im: f64,
    /// The damped frequency ω / 2π, Hz.
    pub frequency_hz: f64,
    /// ζ = −σ / |s| (1: real and stable; negative: growing).
    pub damping_ratio: f64,
    /// The part of the machine the mode lives in most: `slew`, `luff`,
    /// `telescope` or `power unit` (the largest share of its eigenvector's
    /// plant states, each scaled by its typical size).
    pub part: &'static str,
}

/// The three sets of modes at one instant.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ModeReport {
    pub t_s: f64,
    pub continuous: Vec<LoopMode>,
    /// The controller sampled at each period asked for: (rate Hz, modes).
    pub sampled: Vec<(f64, Vec<LoopMode>)>,
    /// As the rig's own step integrates its own control period:
    /// (step s, control rate Hz, modes).
    pub scheme: (f64, f64, Vec<LoopMode>),
}

/// The eigenvector of `m` for eigenvalue `lambda` (a few steps of inverse
/// iteration), weighed into the part of the machine it lives in most.
fn part_of(m: &DMatrix<f64>, keep: &[usize], lambda: Complex<f64>) -> &'static str {
    let n = m.nrows();
    let shift = lambda + Complex::new(1e-9, 1e-9) * lambda.norm().max(1e-9);
    let a: DMatrix<Complex<f64>> = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(m[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) }
    });
    let lu = a.lu();
    let mut v = DVector::from_element(n, Complex::new(1.0, 0.0));
    for _ in 0..3 {
        match lu.solve(&v) {
            Some(x) => {
                let norm = x.norm();
                if !(norm > 0.0 && norm.is_finite()) {
                    return "?";
                }
                v = x / Complex::new(norm, 0.0);
            }
            None => return "?",
        }
    }
    let mut shares: Vec<(&'static str, f64)> = Vec::new();
    // (the controller's states, of mixed units, are left out of the weighing)
    for i in 0..keep.len() {
        let (part, scale) = (plant_part(keep[i]), plant_scale(keep[i]));
        let w = (v[i].norm() / scale).powi(2);
        match shares.iter_mut().find(|(p, _)| *p == part) {
            Some((_, s)) => *s += w,
            None => shares.push((part, w)),
        }
    }
    shares
        .into_iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or("?", |(p, _)| p)
}

/// The eigenvalues of `m` after balancing it (a diagonal similarity by
/// powers of two, as LAPACK's gebal: rows and columns of each state brought
/// to comparable norms). The loop's states span pascals, metres and newtons,
/// twelve decades; unbalanced, the eigenvalue solver's error on the slow
/// modes grows with the largest entry. An error where neither the matrix's
/// Schur decomposition nor its transpose's converges.
fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, ModesError> {
    let mut b = m.clone();
    let n = b.nrows();
    let mut changed = true;
    let mut sweeps = 0;
    while changed && sweeps < 100 {
        changed = false;
        sweeps += 1;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| b[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| b[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if (cc + rr) < 0.95 * (c + r) {
                changed = true;
                for k in 0..n {
                    b[(i, k)] /= f;
                    b[(k, i)] *= f;
                }
            }
        }
    }
    // nalgebra's own `complex_eigenvalues` iterates without a bound, and its
    // shifted QR can cycle on a matrix of this kind without converging (seen
    // on a sampled telescope loop): a bounded Schur decomposition, then the
    // transpose's (the same eigenvalues by another path) where it does not
    // converge
    let max_iterations = SCHUR_ITERATIONS_PER_STATE * n.max(1);
    let schur = nalgebra::Schur::try_new(b.clone(), f64::EPSILON, max_iterations)
        .or_else(|| nalgebra::Schur::try_new(b.transpose(), f64::EPSILON, max_iterations));
    // (neither converging: an error that says so, rather than a hang)
    schur
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
        .ok_or(ModesError::Eigenvalues {
            states: n,
            iterations: max_iterations,
        })
}

/// Shifted-QR iterations a state at most (a converging decomposition takes
/// two or three a state).
const SCHUR_ITERATIONS_PER_STATE: usize = 100;

fn mode(s: Complex<f64>, part: &'static str) -> LoopMode {
    LoopMode {
        s_re: s.re,
        s_im: s.im,
        frequency_hz: s.im.abs() / std::f64::consts::TAU,
        damping_ratio: if s.norm() > 0.0 { -s.re / s.norm() } else { 0.0 },
        part,
    }
}

/// The oscillatory modes (one of each conjugate pair) of a continuous
/// closed-loop matrix, lowest frequency first.
pub fn continuous_modes(m: &DMatrix<f64>, part: Part) -> Result<Vec<LoopMode>, ModesError> {
    let keep = part.plant_states();
    let mut out: Vec<LoopMode> = eigenvalues(m)?
        .iter()
        .filter(|s| s.im > 1e-9 * s.norm())
        .map(|s| mode(*s, part_of(m, &keep, *s)))
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(out)
}

/// The oscillatory modes of a discrete map over `dt`, as s = ln z / dt
/// (z on the negative real axis is a mode at the Nyquist frequency; z ≈ 0,
/// a mode far faster than the period, is left out).
pub fn discrete_modes(m: &DMatrix<f64>, part: Part, dt: f64) -> Result<Vec<LoopMode>, ModesError> {
    let keep = part.plant_states();
    let mut out: Vec<LoopMode> = eigenvalues(m)?
        .iter()
        .filter(|z| z.norm() > 1e-9 && (z.im > 1e-9 * z.norm() || (z.im == 0.0 && z.re < 0.0)))
        .map(|z| mode(z.ln() / dt, part_of(m, &keep, *z)))
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(out)
}

/// All three sets for `part` at the rig's instant: continuous, sampled at
/// each of `rates_hz` with the plant exact, and as the rig's own step and
/// control period advance the linearised plant.
pub fn report(rig: &Rig, part: Part, rates_hz: &[f64]) -> Result<ModeReport, ModesError> {
    if let Some(r) = rates_hz.iter().find(|r| !(**r > 0.0 && r.is_finite())) {
        return Err(ModesError::Rate(*r));
    }
    let lin = linearise(rig)?;
    let continuous = continuous_modes(&continuous_matrix(&lin, part), part)?;
    // the controller at the rig's own period serves the scheme and, when it
    // is one of the rates asked for (500 Hz by default), that rate too
    let period = rig.control_period_s();
    let h = rig.plant.options.dt_s;
    let c = controller_jacobians(rig, period);
    let mut sampled = Vec::new();
    for &r in rates_hz {
        let dt = 1.0 / r;
        let own;
        let c_dt = if dt == period {
            &c
        } else {
            own = controller_jacobians(rig, dt);
            &own
        };
        sampled.push((r, discrete_modes(&sampled_matrix(&lin, c_dt, part, dt), part, dt)?));
    }
    let scheme = discrete_modes(&scheme_matrix(&lin, &c, part, h, rig.control_every), part, period)?;
    Ok(ModeReport {
        // the instant as steps × step (the plant's own clock sums its steps)
        t_s: rig.steps as f64 * h,
        continuous,
        sampled,
        scheme: (h, 1.0 / period, scheme),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A matrix whose decomposition cannot converge (not finite) is an error
    /// that says so, not an empty list of modes.
    #[test]
    fn eigenvalues_that_do_not_converge_are_an_error() {
        let m = DMatrix::from_element(4, 4, f64::NAN);
        let err = continuous_modes(&m, Part::Whole).expect_err("no eigenvalues of NaN");
        assert!(
            matches!(
                err,
                ModesError::Eigenvalues {
                    states: 4,
                    iterations: 400
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("did not converge"), "{err}");
        assert!(discrete_modes(&m, Part::Whole, 2e-3).is_err());
    }
}
