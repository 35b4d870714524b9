//! The slow pose between the DP's cycles, and the waves' motion it carries.

use super::{Station, Turn};
use crate::plant::vessel::VesselState;

impl Station {
    /// The slow pose at `t_s` (x, y, heading), with its first and second
    /// rates: the cubic through the cycles on either side.
    pub fn pose_at(&self, t_s: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let k = &self.state.knots;
        let i = k
            .iter()
            .rposition(|n| n.t_s <= t_s)
            .unwrap_or(0)
            .min(k.len().saturating_sub(2));
        let (a, b) = match (k.get(i), k.get(i + 1)) {
            (Some(a), Some(b)) => (a, b),
            (Some(a), None) => return (a.eta, a.eta_dot, [0.0; 3]),
            _ => return ([0.0; 3], [0.0; 3], [0.0; 3]),
        };
        let h = b.t_s - a.t_s;
        let s = (t_s - a.t_s) / h;
        let (s2, s3) = (s * s, s * s * s);
        let w = [
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        ];
        let w1 = [
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        ];
        let w2 = [12.0 * s - 6.0, 6.0 * s - 4.0, -12.0 * s + 6.0, 6.0 * s - 2.0];
        let at = |w: [f64; 4], scale: f64| -> [f64; 3] {
            std::array::from_fn(|j| {
                (w[0] * a.eta[j] + w[1] * h * a.eta_dot[j] + w[2] * b.eta[j] + w[3] * h * b.eta_dot[j]) / scale
            })
        };
        (at(w, 1.0), at(w1, h), at(w2, h * h))
    }

    /// The wave-frequency motion `wave` carried by the slow pose at `t_s`:
    /// the base frame turned about the ship's origin by the slow heading and
    /// moved with it (exact in the heading, its rate and acceleration).
    pub fn carry(&self, t_s: f64, wave: &VesselState) -> VesselState {
        let (eta, eta_d, eta_dd) = self.pose_at(t_s);
        let turn = Turn::of(eta[2]);
        let (r, rdd) = (eta_d[2], eta_dd[2]);
        let o = self.pivot_m;
        // d: the base frame from the pivot, in the frame the slow heading turns
        let d = [wave.dof[0] - o[0], wave.dof[1] - o[1]];
        let dd = [wave.dof_rate[0], wave.dof_rate[1]];
        let ddd = [wave.dof_acc[0], wave.dof_acc[1]];
        let rot = |v: [f64; 2]| turn.to_world(v);
        // Rz'(ψ) v = Rz(ψ) (−v_y, v_x)
        let perp = |v: [f64; 2]| rot([-v[1], v[0]]);
        let (rd0, pd, pd_dot) = (rot(d), perp(d), perp(dd));
        let rdd_ = rot(dd);
        let rddd = rot(ddd);
        let mut dof = wave.dof;
        let mut rate = wave.dof_rate;
        let mut acc = wave.dof_acc;
        for j in 0..2 {
            dof[j] = o[j] + eta[j] + rd0[j];
            rate[j] = eta_d[j] + rdd_[j] + r * pd[j];
            acc[j] = eta_dd[j] + rddd[j] + 2.0 * r * pd_dot[j] + rdd * pd[j] - r * r * rd0[j];
        }
        dof[5] += eta[2];
        rate[5] += r;
        acc[5] += rdd;
        VesselState::from_dofs(dof, rate, acc)
    }
}
