//! The DP controller: a PID on position and heading in the vessel's axes,
//! with the wind's force fed forward from the anemometer, the thrust limited
//! per axis, and the position reference's noise it sees.

use super::params::DpParams;
use serde::{Deserialize, Serialize};

/// What is wrong with the station keeping (the instructor's faults).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DpFaults {
    /// Drift-off: every thruster has stopped.
    pub thrust_lost: bool,
    /// Drive-off: the thrusters push at their full thrust astern, away from
    /// the platform, whatever the controller asks.
    pub drive_off: bool,
    /// The position reference's error, m (north/east as the world's x, y):
    /// a jump the DP takes for the vessel's own motion.
    pub reference_offset_m: [f64; 2],
}

/// The DP status a DP operator raises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum DpStatus {
    /// On station.
    Green,
    /// Degraded: off position past the first footprint; ready to stop.
    Yellow,
    /// Lost: past the second footprint, or the thrust is gone; disconnect.
    Red,
}

impl DpStatus {
    pub fn name(self) -> &'static str {
        match self {
            DpStatus::Green => "green",
            DpStatus::Yellow => "yellow",
            DpStatus::Red => "red",
        }
    }
}

/// The controller's gains per axis, from the closed-loop periods asked for
/// and the inertia: Kp = M ω², Kd = 2 ζ M ω, Ki = Kp / Ti.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    pub kp: [f64; 3],
    pub kd: [f64; 3],
    pub ki: [f64; 3],
}

impl Gains {
    pub fn new(p: &DpParams, inertia: [f64; 3], linear_damping: [f64; 3]) -> Self {
        let mut g = Gains {
            kp: [0.0; 3],
            kd: [0.0; 3],
            ki: [0.0; 3],
        };
        for i in 0..3 {
            let w = std::f64::consts::TAU / p.natural_period_s[i];
            g.kp[i] = inertia[i] * w * w;
            // the hull's own linear damping supplies part of the damping
            g.kd[i] = (2.0 * p.damping_ratio * inertia[i] * w - linear_damping[i]).max(0.0);
            g.ki[i] = g.kp[i] / p.integral_time_s;
        }
        g
    }
}

/// The thrust the DP commands in the vessel's axes for the position error
/// `error` (surge m, sway m, heading rad, in the vessel's axes), the
/// velocity `nu` and the integral `integral`; `feedforward` is added before
/// the limits. Returns the thrust and whether an axis is at its limit.
pub fn command(
    g: &Gains,
    p: &DpParams,
    error: [f64; 3],
    nu: [f64; 3],
    integral: [f64; 3],
    feedforward: [f64; 3],
) -> ([f64; 3], [bool; 3]) {
    let mut tau = [0.0; 3];
    let mut limited = [false; 3];
    for i in 0..3 {
        let t = -(g.kp[i] * error[i] + g.kd[i] * nu[i] + g.ki[i] * integral[i]) + feedforward[i];
        let m = p.thrust_max[i];
        tau[i] = t.clamp(-m, m);
        limited[i] = t.abs() > m;
    }
    (tau, limited)
}

/// The thrust a drive-off gives: full astern, nothing else.
pub fn drive_off(p: &DpParams) -> [f64; 3] {
    [-p.thrust_max[0], 0.0, 0.0]
}

/// The status from the offset the DP senses and its faults.
pub fn status(p: &DpParams, sensed_offset_m: f64, faults: &DpFaults) -> DpStatus {
    if faults.thrust_lost || sensed_offset_m > p.footprint_red_m {
        DpStatus::Red
    } else if sensed_offset_m > p.footprint_yellow_m {
        DpStatus::Yellow
    } else {
        DpStatus::Green
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gains_give_the_closed_loop_period_and_damping_asked_for() {
        // M ẍ + (d + Kd) ẋ + Kp x = 0: ω² = Kp/M, 2ζω = (d + Kd)/M
        let p = super::super::params::StationParams::builtin().dp;
        let m = [5.1e6, 8.0e6, 2.5e9];
        let d = [m[0] / 150.0, m[1] / 150.0, m[2] / 150.0];
        let g = Gains::new(&p, m, d);
        for i in 0..3 {
            let w = (g.kp[i] / m[i]).sqrt();
            let period = std::f64::consts::TAU / w;
            let zeta = (d[i] + g.kd[i]) / (2.0 * m[i] * w);
            assert!((period - p.natural_period_s[i]).abs() < 1e-9 * period, "{period}");
            assert!((zeta - p.damping_ratio).abs() < 1e-12, "{zeta}");
        }
        // a large error saturates at the axis's limit, and says so
        let (tau, lim) = command(&g, &p, [100.0, 0.0, 0.0], [0.0; 3], [0.0; 3], [0.0; 3]);
        assert_eq!(tau[0], -p.thrust_max[0]);
        assert_eq!(lim, [true, false, false]);
    }
}
