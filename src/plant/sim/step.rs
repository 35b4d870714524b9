//! The coupled step of the plant: the contact's, the tip load's and the
//! actuators' forces on the joints, the hydraulics and the mechanics stepped
//! together (with the mechanics' substeps), the divergence guard, and the
//! sample of the state now.

use super::*;

impl Simulation {
    /// Spool positions on the valves now: the commands, or where a stuck
    /// spool froze.
    pub fn spools(&self) -> [f64; 3] {
        let mut u = self.u.map(|v| v.clamp(-1.0, 1.0));
        for (k, stuck) in self.faults.spool_stuck.iter().enumerate() {
            if let Some(s) = stuck {
                u[k] = *s;
            }
        }
        u
    }

    /// Locks or frees the telescope (a jam stops it at once).
    pub fn lock_telescope(&mut self, locked: bool) {
        self.faults.telescope_locked = locked;
        if locked {
            self.mech.qd[TELESCOPE] = 0.0;
        }
    }

    /// World x of the platform face, m (`None` when contact is off or there is no face).
    pub fn platform_face_x_m(&self) -> Option<f64> {
        self.face.map(|f| f.world_from_face.translation.x)
    }

    /// Contact force at the tip for joint state (q, q̇) with the vessel at `v`.
    pub fn contact(&self, v: &VesselState, q: &JointVector, qd: &JointVector) -> ContactForce {
        self.contact_in(v, &self.geometry_at(q), qd)
    }

    /// [`Self::contact`] with the geometry `g` at the joints already read.
    pub fn contact_in(&self, v: &VesselState, g: &JointGeometry, qd: &JointVector) -> ContactForce {
        self.contact_with(v, &g.tip_in_base, &(g.tip_jacobian * qd))
    }

    pub(super) fn contact_with(
        &self,
        v: &VesselState,
        tip_in_base: &Point3<f64>,
        tip_rate_in_base: &Vector3<f64>,
    ) -> ContactForce {
        self.scene
            .contact
            .tip_force(self.face.as_ref(), v, tip_in_base, tip_rate_in_base)
    }

    /// The joint forces of the contact, the tip load and the wind on the
    /// gangway now: Jᵀ F (N·m on the slew and the luff, N on the telescope).
    pub fn external_joint_forces_now(&self) -> JointVector {
        self.external_joint_forces(&self.vessel_now, &self.mech.q, &self.mech.qd)
    }

    /// Joint forces of the contact, the tip load and the wind: Jᵀ F (base frame).
    pub(super) fn external_joint_forces(&self, v: &VesselState, q: &JointVector, qd: &JointVector) -> JointVector {
        self.external_joint_forces_with(v, tip_jacobian_in_base(&self.scene.model, q), qd)
    }

    /// [`Self::external_joint_forces`] with the tip and its Jacobian at the pose.
    pub(super) fn external_joint_forces_with(
        &self,
        v: &VesselState,
        (tip, jac): (Point3<f64>, Matrix3<f64>),
        qd: &JointVector,
    ) -> JointVector {
        let contact = self.contact_with(v, &tip, &(jac * qd));
        let [wx, wy] = self.wind_on_tip_n;
        let load = Vector3::new(wx, wy, -self.options.tip_load_kg * self.gravity());
        let f_base = v.world_from_vessel.rotation.inverse() * (contact.force_on_tip_in_world + load);
        jac.transpose() * f_base
    }

    /// Actuator forces on the joints at (q, q̇) with the current pressures,
    /// the luffing geometry from the pose's `frames`.
    pub(super) fn actuator_joint_forces(&self, frames: &Frames, q: &JointVector, qd: &JointVector) -> JointVector {
        let (s, t) = self.scene.actuators.positions_and_transmission_in(frames, q);
        self.actuator_joint_forces_at(&s, &t, qd)
    }

    /// Actuator forces on the joints with the actuators at positions `s`, the
    /// diagonal of T(q) `t`, the joints at rates `qd` and the current pressures.
    pub(super) fn actuator_joint_forces_at(&self, s: &Vector3<f64>, t: &Vector3<f64>, qd: &JointVector) -> JointVector {
        let m = self.actuator_motion_from(s, t, qd);
        let x = &self.net.x;
        let motor = if self.faults.slew_torque_lost {
            0.0
        } else {
            self.net
                .slew
                .motor
                .shaft_torque(x[SLEW_NODES[1]] - x[SLEW_NODES[2]], m.motor_speed_rad_s)
        };
        let luff = self
            .net
            .luff
            .cylinder
            .force(x[LUFF_NODES[2]], x[LUFF_NODES[4]], m.luff_stroke_m, m.luff_speed_m_s);
        let tele = self
            .net
            .tele
            .cylinder
            .force(x[TELE_NODES[2]], x[TELE_NODES[4]], m.tele_stroke_m, m.tele_speed_m_s);
        JointVector::new(t[SLEW] * motor, t[LUFF] * luff, t[TELESCOPE] * tele)
    }

    /// Advances the whole model by one step.
    pub fn step(&mut self) -> Result<(), SimError> {
        let dt = self.options.dt_s;
        let u = self.spools();
        let motion = self.actuator_motion(&self.mech.q, &self.mech.qd);
        let unconverged_before = self.net.unconverged_steps;
        if let Err(e) = self.net.step(dt, &motion, &u) {
            return Err(self.diverged(e.into()));
        }
        self.last_step_unconverged = self.net.unconverged_steps > unconverged_before;
        let t0 = self.t_s;
        // the RK4 stages' times, written as `rk4_step` computes them
        let (t_half, t_end) = (t0 + dt / 2.0, t0 + dt);
        if let Some(s) = self.station.as_mut() {
            // the slow motion known over the whole step
            s.advance(t0, t_end);
        }
        self.wind_on_tip_n = self.gangway_wind_now();
        let (v_half, v_end) = (self.vessel_at(t_half), self.vessel_at(t_end));
        let stages = [(t0, &self.vessel_now), (t_half, &v_half), (t_end, &v_end)];
        // the cylinders' friction and end-stop dampers are real modes whose
        // rate grows with the held pressures: the mechanics takes as many
        // equal substeps as keep them inside RK4's stability region (one in
        // normal work; more only with a cylinder pressed hard at a stop)
        let substeps = self.substeps_at(dt, &motion);
        let h = dt / substeps as f64;
        let mut mech = self.mech;
        // the geometry now: the last held geometry carried to the step's end,
        // as its last RK4 stage carried it (the next step computes its own)
        let mut kept = None;
        for i in 0..substeps {
            let (next, pose) = self.mech_step(&mech, t0 + i as f64 * h, h, &stages)?;
            mech = next;
            kept = Some(pose);
        }
        self.mech = mech;
        self.pose_now = kept.unwrap_or_else(|| mechanics::PoseNow::exact(&self.scene, &mech.q));
        self.t_s = t_end;
        self.vessel_now = v_end;
        self.finish_fade();
        if self.mech.q.iter().chain(self.mech.qd.iter()).any(|v| !v.is_finite()) {
            return Err(self.diverged(Divergence::NonFiniteJoints));
        }
        let bound = self.net.solver.divergence_bound_pa;
        if let Some((node, p)) = self
            .net
            .x
            .iter()
            .enumerate()
            .find(|(i, p)| *i != crate::plant::hydraulics::QP && *i != crate::plant::hydraulics::QR && **p > bound)
        {
            return Err(self.diverged(Divergence::PressureBound {
                node,
                bar: pa_to_bar(*p),
            }));
        }
        Ok(())
    }

    /// How many equal RK4 substeps the mechanics takes over a step of `dt`
    /// at the pressures just solved: the stiffest damping rate c/m of the two
    /// cylinders ([`crate::plant::hydraulics::Cylinder::damping_n_s_m`] on the
    /// smallest mass each drives), times the substep, within
    /// [`MECH_RATE_STEP_MAX`] (RK4's real-axis limit is 2.785).
    pub fn mech_substeps(&self, dt: f64) -> u32 {
        self.substeps_at(dt, &self.actuator_motion(&self.mech.q, &self.mech.qd))
    }

    /// [`Self::mech_substeps`] with the cylinders' strokes `m` already known
    /// (the step has them from its hydraulic solve).
    pub(super) fn substeps_at(&self, dt: f64, m: &ActuatorMotion) -> u32 {
        let x = &self.net.x;
        let luff = self
            .net
            .luff
            .cylinder
            .damping_n_s_m(x[LUFF_NODES[2]], x[LUFF_NODES[4]], m.luff_stroke_m);
        let tele = self
            .net
            .tele
            .cylinder
            .damping_n_s_m(x[TELE_NODES[2]], x[TELE_NODES[4]], m.tele_stroke_m);
        let rate = (luff / self.cylinder_mass_min_kg[0]).max(tele / self.cylinder_mass_min_kg[1]);
        ((rate * dt / MECH_RATE_STEP_MAX).ceil() as u32).clamp(1, MECH_SUBSTEPS_MAX)
    }

    /// The joints' accelerations at (q, q̇) with the vessel at `v` and the
    /// pressures now held (rad/s², m/s²): the mechanics' right-hand side.
    pub(crate) fn joint_accel(
        &self,
        v: &VesselState,
        q: &JointVector,
        qd: &JointVector,
    ) -> Result<JointVector, SingularMassMatrix> {
        let g = self.gravity();
        // one set of frames (one sin/cos per joint) for the luffing
        // geometry, the tip Jacobian and the dynamics
        let dynamics = &self.scene.dynamics;
        let frames = dynamics.chain().frames(q);
        let tip = dynamics.chain().tip_jacobian(&frames);
        let tau = self.actuator_joint_forces(&frames, q, qd) + self.external_joint_forces_with(v, tip, qd);
        let base = v.base_motion(g);
        let fd = |tau: &JointVector| -> Result<JointVector, SingularMassMatrix> {
            dynamics.forward_dynamics_in(&frames, q, qd, tau, &base)
        };
        let free = fd(&tau)?;
        if !self.faults.telescope_locked {
            return Ok(free);
        }
        // a locked joint: the constraint force λ along it that makes its
        // acceleration zero, from the response to a unit force there
        // (q̈ is affine in τ: q̈(τ + e) − q̈(τ) = D⁻¹ e)
        let mut unit = tau;
        unit[TELESCOPE] += 1.0;
        let col = fd(&unit)? - free;
        Ok(free - col * (free[TELESCOPE] / col[TELESCOPE]))
    }

    pub(super) fn diverged(&self, cause: Divergence) -> SimError {
        SimError::Diverged {
            t_s: self.t_s,
            cause,
            q: [self.mech.q[0], self.mech.q[1], self.mech.q[2]],
            qd: [self.mech.qd[0], self.mech.qd[1], self.mech.qd[2]],
            pressures_bar: self.net.x.iter().map(|p| pa_to_bar(*p)).collect(),
        }
    }

    /// The plant's state now, with the control system's `control` state.
    pub fn sample(&self, control: ControlState) -> Sample {
        let (q, qd) = (self.mech.q, self.mech.qd);
        let v = &self.vessel_now;
        let g = self.geometry_at(&q);
        let (s, tip) = (g.actuator_positions, g.tip_in_base);
        let sd = g.transmission.component_mul(&qd);
        let contact = self.contact_with(v, &tip, &(g.tip_jacobian * qd));
        let x = &self.net.x;
        let pressures = || {
            (0..crate::plant::hydraulics::N)
                .filter(|i| *i != crate::plant::hydraulics::QP && *i != crate::plant::hydraulics::QR)
                .map(|i| x[i])
        };
        let min_pa = pressures().fold(f64::INFINITY, f64::min);
        let actuator_side = SLEW_NODES[1..].iter().chain(&LUFF_NODES[1..]).chain(&TELE_NODES[1..]);
        let max_actuator_pa = actuator_side.map(|i| x[*i]).fold(f64::NEG_INFINITY, f64::max);
        let pair = |a: usize, b: usize| LinePair { a_pa: x[a], b_pa: x[b] };
        let relief_flows = self.net.relief_flows();
        Sample {
            t_s: self.t_s,
            joints: Joints { position: q, rate: qd },
            actuators: Actuators {
                motor_speed_rad_s: sd[SLEW],
                luff_cylinder: CylinderState {
                    length_m: s[LUFF],
                    velocity_m_s: sd[LUFF],
                },
                tele_cylinder: CylinderState {
                    length_m: s[TELESCOPE],
                    velocity_m_s: sd[TELESCOPE],
                },
            },
            valve_signals: self.spools(),
            pressures: Pressures {
                pump_pa: x[P1],
                slew: pair(SLEW_NODES[1], SLEW_NODES[2]),
                luff: pair(LUFF_NODES[2], LUFF_NODES[4]),
                tele: pair(TELE_NODES[2], TELE_NODES[4]),
                min_pa,
                max_actuator_pa,
            },
            reliefs: Reliefs {
                open: relief_flows.map(|q| q > 0.0),
                flow_m3_s: relief_flows,
            },
            vessel: VesselPose::from_dofs(v.dof),
            tip_in_world: v.world_from_vessel * tip,
            contact_force_n: contact.force_n,
            gap_to_face_m: self.face.map(|_| -contact.penetration_m),
            solver_unconverged: self.last_step_unconverged,
            control,
            wind: self.station.as_ref().map(|s| s.wind_at(self.t_s)),
        }
    }
}
