//! The lift-off sequence: the safety system's own motion, in joint space, so
//! that it needs neither the MRU nor the compensation loops. The luff rises
//! by a set angle (the bumper lifts off the landing zone) while the telescope
//! retracts to just above its lower limit and the slew holds; each axis is a
//! proportional loop on its valve, bounded so that the motion is controlled.

use crate::model::kinematics::JointVector;
use crate::model::{LUFF, SLEW, TELESCOPE};

/// Joint error at which each valve reaches its bound: rad (slew, luff), m (telescope).
const FULL_SIGNAL_ERROR: [f64; 3] = [0.01, 0.02, 0.2];
/// Done within these of the targets: rad, rad, m.
const DONE_TOLERANCE: [f64; 3] = [f64::INFINITY, 0.006, 0.05];

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LiftOff {
    /// Joint targets: the slew where it was, the luff raised, the telescope in.
    pub target: JointVector,
    /// Largest valve signal.
    pub valve_max: f64,
}

impl LiftOff {
    /// Plans the lift-off from joints `q`, within the joint limits less `margin`.
    pub fn plan(
        q: &JointVector,
        lower: &JointVector,
        upper: &JointVector,
        luff_raise_rad: f64,
        telescope_margin_m: f64,
        valve_max: f64,
    ) -> Self {
        let mut target = *q;
        let luff_top = upper[LUFF] - 0.05 * (upper[LUFF] - lower[LUFF]);
        target[LUFF] = (q[LUFF] + luff_raise_rad).min(luff_top).max(q[LUFF]);
        target[TELESCOPE] = lower[TELESCOPE] + telescope_margin_m;
        Self { target, valve_max }
    }

    /// The valve signals at joints `q`.
    pub fn valve_signals(&self, q: &JointVector) -> [f64; 3] {
        let mut u = [0.0; 3];
        for k in [SLEW, LUFF, TELESCOPE] {
            let e = self.target[k] - q[k];
            u[k] = (e / FULL_SIGNAL_ERROR[k] * self.valve_max).clamp(-self.valve_max, self.valve_max);
        }
        u
    }

    /// Whether the luff and the telescope have reached their targets.
    pub fn reached(&self, q: &JointVector) -> bool {
        (0..3).all(|k| (self.target[k] - q[k]).abs() <= DONE_TOLERANCE[k])
    }
}
