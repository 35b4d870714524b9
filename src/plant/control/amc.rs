//! Active motion compensation (model equations §7): a task-space position loop that holds
//! the tip at a world target while the vessel moves, mapped to the actuators.
//!
//!   P_tip,d = R_shipᵀ (P_target,w − p_ship),   V_tip,d = R_shipᵀ (v_op − v_ship − ω × (P_target,w − p_ship))
//!   q_d = IK(P_tip,d),  q̇_d = J⁻¹ V_tip,d,  S_d, Ṡ_d from the actuator maps
//!   u = K_ff Ṡ_d + K_p (S_d − S) + K_d (Ṡ_d − Ṡ) − K_pf HP(p_L)   per actuator
//!
//! The last term is dynamic pressure feedback: the actuator's load pressure
//! p_L, high-passed (τs / (1 + τs)), damps its oil column; the source's gains
//! alone leave the telescope's unstable when sampled at 500 Hz. The enhanced
//! preset adds a lead on the feedforward (K_ff · lead · S̈_d, for the
//! hydraulics' lag), an integral term, and dead-band compensation.

use crate::config::params::control::PresetParams;
use crate::model::kinematics::{
    inverse_kinematics_with_near, tip_jacobian_in_base, ActuatorMap, JointGeometry, JointVector,
};
use crate::model::{Model, NDOF};
use crate::plant::vessel::VesselState;
use nalgebra::{Point3, Vector3};

/// How far ahead (in time, at the operator's speed) the target's reach is checked, s.
pub(crate) const LOOK_AHEAD_S: f64 = 0.5;

/// What the loop needs to know at one controller cycle.
#[derive(Debug, Clone, Copy)]
pub struct LoopInput<'a> {
    pub model: &'a Model,
    pub actuators: &'a ActuatorMap,
    pub gains: &'a PresetParams,
    pub vessel: &'a VesselState,
    pub q: &'a JointVector,
    pub qd: &'a JointVector,
    /// The geometry at `q`.
    pub geometry: &'a JointGeometry,
    /// Each actuator's measured load pressure, Pa.
    pub load_pressure_pa: [f64; 3],
    /// Margin kept from each joint limit when the target is out of reach (rad or m).
    pub limit_margin: f64,
    pub t_s: f64,
    pub dt_s: f64,
}

/// The actuators' positions S and the diagonal of T = ∂S/∂q at one pose.
type ActuatorsAt = (Vector3<f64>, Vector3<f64>);

/// The desired joint state for a world tip target.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Desired {
    pub q: JointVector,
    pub qd: JointVector,
    /// Whether the target was out of reach (the desired state is saturated).
    pub saturated: bool,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AmcLoop {
    /// P_target,w: where the tip is held in the world, m.
    pub target_in_world: Point3<f64>,
    /// The last desired joint state (held when the IK has no solution).
    pub desired: Desired,
    integral: [f64; 3],
    /// Each actuator's load pressure low-passed (the dynamic pressure
    /// feedback acts on what is left: the load pressure high-passed), Pa.
    #[serde(default)]
    pressure_low_pa: [f64; 3],
    prev_sd_d: Option<Vector3<f64>>,
    sdd_d: Vector3<f64>,
    /// Soft start: the tip in the base frame at engagement, and the blend's
    /// start and length (the compensation fades in, so engaging never kicks).
    hold_in_base: Point3<f64>,
    engaged_t_s: f64,
    soft_start_s: f64,
}

impl AmcLoop {
    /// Whether the compensation has fully faded in at `t_s`, `settle_s` after
    /// its soft start (before that the tip still moves with the vessel).
    pub fn settled(&self, t_s: f64, settle_s: f64) -> bool {
        t_s - self.engaged_t_s >= self.soft_start_s + settle_s
    }

    /// Engages at `t_s` with the tip held where it is now (no jump); the
    /// compensation fades in over `soft_start_s`.
    /// The pressure feedback starts from the load pressures measured now (no kick).
    pub fn engage(
        tip_in_world: Point3<f64>,
        tip_in_base: Point3<f64>,
        m: &super::Measurements,
        soft_start_s: f64,
    ) -> Self {
        Self {
            hold_in_base: tip_in_base,
            engaged_t_s: m.t_s,
            soft_start_s,
            target_in_world: tip_in_world,
            desired: Desired {
                q: m.q,
                qd: JointVector::zeros(),
                saturated: false,
            },
            integral: [0.0; 3],
            pressure_low_pa: m.load_pressure_pa,
            prev_sd_d: None,
            sdd_d: Vector3::zeros(),
        }
    }

    /// The loop's dynamic states that feed back on the plant (the integral
    /// terms, valve fraction; the low-passed load pressures, Pa), for a
    /// linearisation of the closed loop.
    pub(crate) fn loop_states(&self) -> Vec<f64> {
        self.integral.iter().chain(&self.pressure_low_pa).copied().collect()
    }

    /// Sets what [`Self::loop_states`] gives, in its order.
    pub(crate) fn set_loop_states(&mut self, s: &[f64]) {
        self.integral.copy_from_slice(&s[..3]);
        self.pressure_low_pa.copy_from_slice(&s[3..6]);
    }

    /// The desired joint state that puts the tip at `target_in_world` moving at
    /// `target_rate_in_world`, with the vessel at `vessel`.
    pub fn desired(
        &self,
        inp: &LoopInput,
        target_in_world: &Point3<f64>,
        target_rate_in_world: &Vector3<f64>,
    ) -> Desired {
        self.desired_blended(inp, target_in_world, target_rate_in_world, true).0
    }

    /// As [`desired`](Self::desired); `soft_start = false` ignores the fade-in
    /// (where the target itself lies, for the reach check). With it, the
    /// actuators' positions and transmission at the desired joints, from the
    /// inverse kinematics' frames, where it solved for them (not where a
    /// limit or a miss set them).
    fn desired_blended(
        &self,
        inp: &LoopInput,
        target_in_world: &Point3<f64>,
        target_rate_in_world: &Vector3<f64>,
        soft_start: bool,
    ) -> (Desired, Option<ActuatorsAt>) {
        let pose = inp.vessel.world_from_vessel;
        let rel = target_in_world - Point3::from(pose.translation.vector);
        let comp = Point3::from(pose.rotation.inverse() * rel);
        let rate_rel =
            target_rate_in_world - inp.vessel.velocity_in_world - inp.vessel.angular_velocity_in_world.cross(&rel);
        let comp_rate = pose.rotation.inverse() * rate_rel;
        // soft start: blend from holding the engagement pose on the vessel to
        // full compensation with a smoothstep w(τ) = 3τ² − 2τ³
        let (w, w_rate) = if soft_start && self.soft_start_s > 0.0 {
            let tau = ((inp.t_s - self.engaged_t_s) / self.soft_start_s).clamp(0.0, 1.0);
            (
                tau * tau * (3.0 - 2.0 * tau),
                6.0 * tau * (1.0 - tau) / self.soft_start_s,
            )
        } else {
            (1.0, 0.0)
        };
        let tip_d = self.hold_in_base + (comp - self.hold_in_base) * w;
        let v_d = comp_rate * w + (comp - self.hold_in_base) * w_rate;
        let at_solution = |frames: &_, q: &_, jac| (jac, inp.actuators.positions_and_transmission_in(frames, q));
        let (mut q_d, jac, mut actuators, mut saturated) =
            match inverse_kinematics_with_near(inp.model, &tip_d, inp.q[0], at_solution) {
                Ok((q, (jac, actuators))) => (q, jac, Some(actuators), false),
                Err(_) => (
                    self.desired.q,
                    tip_jacobian_in_base(inp.model, &self.desired.q).1,
                    None,
                    true,
                ),
            };
        // the 3 × 3 inverse in closed form (a singular Jacobian: no rate)
        let mut qd_d = jac.try_inverse().map_or_else(JointVector::zeros, |inv| inv * v_d);
        let lim = &inp.model.limits;
        for k in 0..NDOF {
            if !(lim.lower[k].is_finite() && lim.upper[k].is_finite()) {
                continue;
            }
            let (lo, hi) = (lim.lower[k] + inp.limit_margin, lim.upper[k] - inp.limit_margin);
            if q_d[k] < lo || q_d[k] > hi {
                q_d[k] = q_d[k].clamp(lo, hi);
                qd_d[k] = 0.0;
                saturated = true;
                actuators = None;
            }
        }
        if !qd_d.iter().all(|v| v.is_finite()) {
            qd_d = JointVector::zeros();
        }
        let desired = Desired {
            q: q_d,
            qd: qd_d,
            saturated,
        };
        (desired, actuators)
    }

    /// Moves the target at `v_op`, slowing down as it nears the workspace limit:
    /// the speed is halved until a look-ahead of [`LOOK_AHEAD_S`] at that speed
    /// stays in reach, so the target approaches the limit with a time constant
    /// of about `LOOK_AHEAD_S` and the booms do not overshoot into a stop.
    /// Returns the speed actually used.
    pub fn advance_target(&mut self, inp: &LoopInput, v_op: &Vector3<f64>) -> Vector3<f64> {
        if v_op.norm() == 0.0 {
            return Vector3::zeros();
        }
        let mut v = *v_op;
        for _ in 0..8 {
            let ahead = self.target_in_world + v * LOOK_AHEAD_S;
            if !self.desired_blended(inp, &ahead, &v, false).0.saturated {
                self.target_in_world += v * inp.dt_s;
                return v;
            }
            v *= 0.5;
        }
        Vector3::zeros()
    }

    /// Valve signals (before smoothing) that drive the actuators to hold the
    /// target shifted by `offset` (moving at `offset_rate`), world frame.
    pub fn valve_signals(
        &mut self,
        inp: &LoopInput,
        v_op: &Vector3<f64>,
        offset: &Vector3<f64>,
        offset_rate: &Vector3<f64>,
    ) -> [f64; 3] {
        let target = self.target_in_world + offset;
        let (desired, actuators) = self.desired_blended(inp, &target, &(v_op + offset_rate), true);
        self.desired = desired;
        // the cylinder's length at the desired joints from the inverse
        // kinematics' frames there, where it has them
        let (s_d, t_d) = actuators.unwrap_or_else(|| inp.actuators.positions_and_transmission(&desired.q));
        let sd_d = t_d.component_mul(&desired.qd);
        let (s, t) = (inp.geometry.actuator_positions, inp.geometry.transmission);
        let sd = t.component_mul(inp.qd);
        // desired actuator acceleration by differencing (for the feedforward lead)
        if let Some(prev) = self.prev_sd_d {
            self.sdd_d = (sd_d - prev) / inp.dt_s;
        }
        self.prev_sd_d = Some(sd_d);
        let g = inp.gains;
        let db = g.dead_band_compensation;
        let pressure_lag = super::joint::lag_factor(g.pressure_feedback_tau_s, inp.dt_s);
        std::array::from_fn(|k| {
            let a = g.actuator(k);
            let k_ff = if sd_d[k] >= 0.0 { a.k_ff_out } else { a.k_ff_in };
            let e = s_d[k] - s[k];
            let lim = g.integral_limit;
            self.integral[k] = (self.integral[k] + a.k_i * e * inp.dt_s).clamp(-lim, lim);
            let p_l = inp.load_pressure_pa[k];
            self.pressure_low_pa[k] = super::joint::low_pass_by(self.pressure_low_pa[k], p_l, pressure_lag);
            let p_high_bar = (p_l - self.pressure_low_pa[k]) / crate::math::units::BAR;
            let u = k_ff * (sd_d[k] + g.feedforward_lead_s * self.sdd_d[k])
                + a.k_p * e
                + a.k_d * (sd_d[k] - sd[k])
                + self.integral[k]
                - a.k_pf * p_high_bar;
            dead_band_compensated(u, db).clamp(-1.0, 1.0)
        })
    }
}

/// Maps a demanded opening `u` through the inverse of the DCV dead band `db`:
/// |u| > ε becomes sign(u)(db + (1 − db)|u|); inside ±ε a straight line through 0
/// joins the two branches, so the map is continuous and does not chatter.
pub fn dead_band_compensated(u: f64, db: f64) -> f64 {
    if db <= 0.0 {
        return u;
    }
    const EPS: f64 = 0.01;
    let a = u.abs();
    if a >= EPS {
        u.signum() * (db + (1.0 - db) * a)
    } else {
        u * (db + (1.0 - db) * EPS) / EPS
    }
}
