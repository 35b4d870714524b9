//! The vessel's motion as another model gives it, one communication step at
//! a time: a co-simulation master sets the six DOFs, their rates and their
//! accelerations at a communication point, and they hold over the step.

use super::{Dof6, VesselMotion, VesselState};

/// Inputs held over a communication step from `t0_s`: the acceleration is
/// held, and the pose and rates follow it (their Taylor expansion about
/// `t0_s`), so the base the mechanics sees has no jump inside the step and
/// equals the inputs at `t0_s` exactly.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeldMotion {
    /// The communication point the inputs were set for, s.
    pub t0_s: f64,
    pub dof: Dof6,
    pub dof_rate: Dof6,
    pub dof_acc: Dof6,
}

impl HeldMotion {
    /// The vessel at rest from `t0_s`.
    pub fn at_rest(t0_s: f64) -> Self {
        Self {
            t0_s,
            dof: [0.0; 6],
            dof_rate: [0.0; 6],
            dof_acc: [0.0; 6],
        }
    }
}

impl VesselMotion for HeldMotion {
    fn config(&self) -> Option<super::VesselConfig> {
        Some(super::VesselConfig::Held(*self))
    }

    fn state(&self, t_s: f64) -> VesselState {
        let tau = t_s - self.t0_s;
        let dof = std::array::from_fn(|k| self.dof[k] + tau * self.dof_rate[k] + 0.5 * tau * tau * self.dof_acc[k]);
        let rate = std::array::from_fn(|k| self.dof_rate[k] + tau * self.dof_acc[k]);
        VesselState::from_dofs(dof, rate, self.dof_acc)
    }

    /// The sea is another model's: drawn flat.
    fn wave_elevation_m(&self, _t_s: f64, _x_m: f64, _y_m: f64) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inputs_hold_exactly_at_their_point_and_follow_their_acceleration() {
        let m = HeldMotion {
            t0_s: 2.0,
            dof: [1.0, 0.0, -0.5, 0.01, 0.0, 0.2],
            dof_rate: [0.1, 0.0, 0.3, 0.0, 0.02, 0.0],
            dof_acc: [0.0, 0.0, -0.2, 0.0, 0.0, 0.01],
        };
        let at = m.state(2.0);
        assert_eq!(at.dof, m.dof);
        assert_eq!(at.dof_rate, m.dof_rate);
        let later = m.state(2.01);
        // heave: −0.5 + 0.3 · 0.01 − 0.1 · 0.01²
        assert!((later.dof[2] - (-0.5 + 0.003 - 0.1e-4)).abs() < 1e-15);
        assert!((later.dof_rate[2] - (0.3 - 0.002)).abs() < 1e-15);
        // the rate is the pose's derivative (central difference)
        let h = 1e-6;
        let d = (m.state(2.01 + h).dof[2] - m.state(2.01 - h).dof[2]) / (2.0 * h);
        assert!((d - later.dof_rate[2]).abs() < 1e-9);
    }
}
