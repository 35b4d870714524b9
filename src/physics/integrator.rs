//! Fixed-step integration of the mechanical state in velocity form (q, q̇).
//!
//! Scheme: classical 4th-order Runge–Kutta at a fixed step. Why: the mechanical
//! subsystem is smooth and non-separable (D depends on q), where explicit
//! symplectic schemes do not apply and implicit midpoint would need a Newton solve
//! per step; RK4's energy error is O(h⁴) per unit time, about 1e-10 relative over
//! 600 s at 1 ms for this machine (tested), and its stability region covers
//! ω·h < 2.8, far above the stiffest mechanical mode the oil columns add (~75 Hz,
//! ω·h ≈ 0.5). The hydraulic states are stiff for another reason (tiny volumes
//! behind large orifices, eigenvalues of 10⁵–10⁶ s⁻¹); they are to be advanced
//! inside each step by an L-stable linearly-implicit step with the actuator motion
//! of the step, so the stiff part never limits the mechanical step. The step
//! takes the forces as a closure so that coupling stays in one place (the
//! simulation's closure holds the pose's geometry over the step:
//! `plant::sim::mechanics`).

use crate::model::kinematics::JointVector;

/// Joint positions and velocities.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MechState {
    /// [slew rad, luff rad, telescope m]
    pub q: JointVector,
    /// [rad/s, rad/s, m/s]
    pub qd: JointVector,
}

/// One RK4 step of q̈ = accel(t, q, q̇) from `t_s` over `dt_s`. The
/// acceleration can fail (a singular mass matrix): the first failing stage's
/// error ends the step.
pub fn rk4_step<E>(
    state: &MechState,
    t_s: f64,
    dt_s: f64,
    mut accel: impl FnMut(f64, &JointVector, &JointVector) -> Result<JointVector, E>,
) -> Result<MechState, E> {
    let h = dt_s;
    let (q, v) = (state.q, state.qd);
    let a1 = accel(t_s, &q, &v)?;
    let (q2, v2) = (q + v * (h / 2.0), v + a1 * (h / 2.0));
    let a2 = accel(t_s + h / 2.0, &q2, &v2)?;
    let (q3, v3) = (q + v2 * (h / 2.0), v + a2 * (h / 2.0));
    let a3 = accel(t_s + h / 2.0, &q3, &v3)?;
    let (q4, v4) = (q + v3 * h, v + a3 * h);
    let a4 = accel(t_s + h, &q4, &v4)?;
    Ok(MechState {
        q: q + (v + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0),
        qd: v + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0),
    })
}
