//! The coupled simulation: rigid-body dynamics of the gangway on the moving
//! vessel, the three hydraulic circuits, the bumper contact and the tip load,
//! advanced together at a fixed step.
//!
//! One step (h = dt): (1) the hydraulic network takes a backward-Euler step
//! with the actuator motion at the start of the step; (2) the mechanics take an
//! RK4 step with the new pressures held ([`mechanics`]): friction, end stops,
//! contact and load evaluated at every stage, the pose's geometry and the
//! bias forces held over the step at its midpoint. This staggering (pressures
//! from the new state, motion from the old) is the semi-implicit Euler pattern
//! for the oil-column springs: stable for ω·h < 2 and without artificial
//! damping.

mod checkpoint;
mod mechanics;
pub mod modes;
mod monitor;
pub use monitor::tip_excursion_m;
mod rig;
mod sample;
mod sea;
mod sensors;

pub use checkpoint::{CheckpointError, PlantState, RigState, SeaConfig};
pub use rig::{Rig, RigError, SOLVER_ALARM_HOLD_S};
pub use sample::{
    Actuators, ControlState, CylinderState, Joints, LinePair, Pressures, Reliefs, SafetySample, Sample, VesselPose,
};
use sea::blend;
pub use sea::{SeaFade, SeaScale};
pub use sensors::{Reading, Sensors};

use crate::math::units::pa_to_bar;
use crate::model::kinematics::{tip_jacobian_in_base, within_limits, Frames, JointGeometry, JointVector};
use crate::model::{LUFF, SLEW, TELESCOPE};
use crate::physics::dynamics::SingularMassMatrix;
use crate::physics::integrator::MechState;
use crate::plant::contact::{ContactFace, ContactForce};
use crate::plant::hydraulics::{ActuatorMotion, HydraulicError, Network, LUFF_NODES, P1, SLEW_NODES, TELE_NODES};
use crate::plant::scene::Scene;
use crate::plant::vessel::VesselState;
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Vector3};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SimError {
    #[error("initial joints {0:?} are outside the joint limits")]
    InitialOutsideLimits([f64; 3]),
    #[error(
        "the simulation diverged at t = {t_s:.4} s: {cause} (likely parameter: {})\nstate: q = {q:?}, q̇ = {qd:?}, pressures (bar) = {pressures_bar:?}",
        cause.likely_parameter()
    )]
    Diverged {
        t_s: f64,
        #[source]
        cause: Divergence,
        q: [f64; 3],
        qd: [f64; 3],
        pressures_bar: Vec<f64>,
    },
}

/// What made a step fail.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum Divergence {
    #[error(transparent)]
    Hydraulics(#[from] HydraulicError),
    #[error(transparent)]
    Dynamics(#[from] SingularMassMatrix),
    #[error("a joint state became non-finite")]
    NonFiniteJoints,
    #[error("hydraulic node {node} ({}) reached {bar:.0} bar", crate::plant::hydraulics::node_name(*node))]
    PressureBound { node: usize, bar: f64 },
}

impl Divergence {
    /// The parameters most likely behind a divergence of this kind.
    pub fn likely_parameter(&self) -> String {
        match self {
            Divergence::PressureBound { node, .. } => {
                let circuit = crate::plant::hydraulics::node_circuit(*node);
                format!(
                    "simulation.dt_s against the {circuit} circuit's stiffness (hydraulics.{circuit}.end_stop_stiffness_n_m, hydraulics.fluid.bulk_modulus_pa, its volumes)"
                )
            }
            Divergence::NonFiniteJoints => {
                "simulation.dt_s against the stiffest mechanical mode (contact.stiffness_n_m, the end stops' stiffness, the gains)".into()
            }
            Divergence::Dynamics(_) => "the URDF's inertias (a link with no mass or inertia)".into(),
            Divergence::Hydraulics(_) => {
                "hydraulics.fluid.bulk_modulus_pa or a volume or flow far from the others (the hydraulic step's matrix)".into()
            }
        }
    }
}

/// Options of a run that are not part of the model.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimOptions {
    /// Fixed step, s.
    pub dt_s: f64,
    /// Live load at the tip, kg (acts as a force m·g downward).
    pub tip_load_kg: f64,
    /// The platform face's world x (m), overriding the URDF's; `None` keeps it.
    pub platform_face_x_m: Option<f64>,
    /// Whether the bumper can touch the platform at all.
    pub contact_enabled: bool,
}

/// Mechanical and valve faults of the plant (the hydraulic ones are in
/// [`crate::plant::hydraulics::HydraulicFaults`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PlantFaults {
    /// A spool frozen at this position, per axis.
    pub spool_stuck: [Option<f64>; 3],
    /// The telescope's sliding section jammed: its joint is locked.
    pub telescope_locked: bool,
    /// The slew motor's drive lost: no torque on the slewing ring.
    pub slew_torque_lost: bool,
}

#[derive(Clone)]
pub struct Simulation {
    pub scene: Scene,
    pub net: Network,
    pub mech: MechState,
    pub t_s: f64,
    pub options: SimOptions,
    /// Spool commands in [−1, 1]: slew, luff, telescope.
    pub u: [f64; 3],
    luff_len_min_m: f64,
    tele_len_min_m: f64,
    /// The platform face the tip can touch (`None`: contact off, or no face).
    face: Option<ContactFace>,
    /// The vessel's state at `t_s`: a step's last RK4 stage is the next
    /// step's first, the sensors' and the sample's, so it is evaluated once (an
    /// irregular sea costs 120 components × 6 DOF an evaluation).
    vessel_now: VesselState,
    /// Whether the last step's hydraulic Newton iteration ran out of iterations.
    pub last_step_unconverged: bool,
    pub faults: PlantFaults,
    sea: SeaScale,
    fade: Option<SeaFade>,
    /// The smallest mass each cylinder (luff, telescope) drives over the
    /// joint range, kg ([`Scene::cylinder_masses_min_kg`]): a constant of the scene.
    cylinder_mass_min_kg: [f64; 2],
    /// The geometry at `mech.q` ([`Self::geometry_at`] checks that it is): the
    /// last step's held geometry carried to its end, or exact where the
    /// joints were set.
    pose_now: mechanics::PoseNow,
}

/// The largest damping rate × substep the mechanics takes (RK4 is stable to
/// 2.785 on the real axis; the margin covers the end stop's spring beside it).
pub const MECH_RATE_STEP_MAX: f64 = 2.0;

/// The most substeps a step's mechanics takes.
pub const MECH_SUBSTEPS_MAX: u32 = 64;

impl Simulation {
    /// A simulation at rest in joint pose `q0`, pressures preloaded so the
    /// cylinders hold the static load.
    pub fn new(mut scene: Scene, q0: JointVector, options: SimOptions) -> Result<Self, SimError> {
        if !within_limits(&scene.model, &q0) {
            return Err(SimError::InitialOutsideLimits([q0[0], q0[1], q0[2]]));
        }
        let lim = scene.model.limits;
        let act = &scene.actuators;
        let luff_len_min_m = act.luff_cylinder(lim.lower[LUFF]).0;
        let luff_stroke = act.luff_cylinder(lim.upper[LUFF]).0 - luff_len_min_m;
        let tele_len_min_m = act.tele_shortest_m + lim.lower[TELESCOPE];
        let tele_stroke = lim.upper[TELESCOPE] - lim.lower[TELESCOPE];
        let net = Network::new(&scene.params.hydraulics, luff_stroke, tele_stroke);
        let r = act.gear_ratio;
        scene.dynamics.armature[SLEW] = net.slew.motor.inertia_kg_m2 * r * r;
        let face = if options.contact_enabled {
            scene.world_from_face(&Isometry3::identity(), &q0).map(|mut f| {
                if let Some(x) = options.platform_face_x_m {
                    f.translation = Translation3::new(x, f.translation.y, f.translation.z);
                }
                ContactFace::new(f)
            })
        } else {
            None
        };
        let vessel_now = scene.vessel.state(0.0);
        let cylinder_mass_min_kg = scene.cylinder_masses_min_kg();
        let pose_now = mechanics::PoseNow::exact(&scene, &q0);
        let mut sim = Self {
            scene,
            net,
            mech: MechState {
                q: q0,
                qd: JointVector::zeros(),
            },
            t_s: 0.0,
            options,
            u: [0.0; 3],
            luff_len_min_m,
            tele_len_min_m,
            face,
            vessel_now,
            last_step_unconverged: false,
            faults: PlantFaults::default(),
            sea: SeaScale::ONE,
            fade: None,
            cylinder_mass_min_kg,
            pose_now,
        };
        // static preload: the joint forces that hold the pose, as cylinder forces
        let vessel = sim.vessel_now;
        let zero = JointVector::zeros();
        let hold = sim
            .scene
            .dynamics
            .inverse_dynamics(&q0, &zero, &zero, &vessel.base_motion(sim.gravity()))
            - sim.external_joint_forces(&vessel, &q0, &zero);
        let t = sim.scene.actuators.transmission(&q0);
        sim.net.preload(hold[LUFF] / t[(1, 1)], hold[TELESCOPE] / t[(2, 2)]);
        Ok(sim)
    }

    fn gravity(&self) -> f64 {
        self.scene.params.environment.gravity_m_s2
    }

    /// Actuator motion (for the hydraulics) at joint state (q, q̇).
    pub fn actuator_motion(&self, q: &JointVector, qd: &JointVector) -> ActuatorMotion {
        self.actuator_motion_and_transmission(q, qd).0
    }

    /// Actuator motion and the diagonal of T(q), from one evaluation of the maps.
    fn actuator_motion_and_transmission(&self, q: &JointVector, qd: &JointVector) -> (ActuatorMotion, Vector3<f64>) {
        let g = self.geometry_at(q);
        (
            self.actuator_motion_from(&g.actuator_positions, &g.transmission, qd),
            g.transmission,
        )
    }

    /// Actuator motion from the actuator positions `s` and the diagonal of T.
    fn actuator_motion_from(&self, s: &Vector3<f64>, t: &Vector3<f64>, qd: &JointVector) -> ActuatorMotion {
        ActuatorMotion {
            motor_speed_rad_s: t[SLEW] * qd[SLEW],
            luff_stroke_m: s[LUFF] - self.luff_len_min_m,
            luff_speed_m_s: t[LUFF] * qd[LUFF],
            tele_stroke_m: s[TELESCOPE] - self.tele_len_min_m,
            tele_speed_m_s: t[TELESCOPE] * qd[TELESCOPE],
        }
    }

    /// Each actuator's load pressure, Pa: p_A − p_B at the slew motor,
    /// p_A − (A_r/A_p) p_B at each cylinder (what its two port transmitters
    /// give the controller).
    pub fn load_pressures_pa(&self) -> [f64; 3] {
        let x = &self.net.x;
        let cyl = |c: &crate::plant::hydraulics::Cylinder, a: usize, b: usize| {
            x[a] - c.annulus_area_m2 / c.piston_area_m2 * x[b]
        };
        [
            x[SLEW_NODES[1]] - x[SLEW_NODES[2]],
            cyl(&self.net.luff.cylinder, LUFF_NODES[2], LUFF_NODES[4]),
            cyl(&self.net.tele.cylinder, TELE_NODES[2], TELE_NODES[4]),
        ]
    }

    /// The vessel's true state now.
    pub fn vessel_state(&self) -> VesselState {
        self.vessel_now
    }

    /// The vessel's state at `t_s` with the sea's scale and any fade applied.
    fn vessel_at(&self, t_s: f64) -> VesselState {
        if self.sea == SeaScale::ONE && self.fade.is_none() {
            // the plain sea, returned in place
            return self.scene.vessel.state(t_s);
        }
        let v = self.scene.vessel.state(t_s);
        let v = if self.sea == SeaScale::ONE {
            v
        } else {
            // k(t) x₀ is the blend from rest towards x₀ with weight k
            let (k, kd, kdd) = self.sea.at(t_s);
            blend(&VesselState::at_rest(), &v, k, kd, kdd)
        };
        match &self.fade {
            None => v,
            Some(f) => {
                let (w, wd, wdd) = f.weight(t_s);
                blend(&v, &f.next.state(t_s), w, wd, wdd)
            }
        }
    }
}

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

    fn contact_with(
        &self,
        v: &VesselState,
        tip_in_base: &Point3<f64>,
        tip_rate_in_base: &Vector3<f64>,
    ) -> ContactForce {
        self.scene
            .contact
            .tip_force(self.face.as_ref(), v, tip_in_base, tip_rate_in_base)
    }

    /// Joint forces of the contact and the tip load: Jᵀ F (base frame).
    fn external_joint_forces(&self, v: &VesselState, q: &JointVector, qd: &JointVector) -> JointVector {
        self.external_joint_forces_with(v, tip_jacobian_in_base(&self.scene.model, q), qd)
    }

    /// [`Self::external_joint_forces`] with the tip and its Jacobian at the pose.
    fn external_joint_forces_with(
        &self,
        v: &VesselState,
        (tip, jac): (Point3<f64>, Matrix3<f64>),
        qd: &JointVector,
    ) -> JointVector {
        let contact = self.contact_with(v, &tip, &(jac * qd));
        let load = Vector3::new(0.0, 0.0, -self.options.tip_load_kg * self.gravity());
        let f_base = v.world_from_vessel.rotation.inverse() * (contact.force_on_tip_in_world + load);
        jac.transpose() * f_base
    }

    /// Actuator forces on the joints at (q, q̇) with the current pressures,
    /// the luffing geometry from the pose's `frames`.
    fn actuator_joint_forces(&self, frames: &Frames, q: &JointVector, qd: &JointVector) -> JointVector {
        let (s, t) = self.scene.actuators.positions_and_transmission_in(frames, q);
        self.actuator_joint_forces_at(&s, &t, qd)
    }

    /// Actuator forces on the joints with the actuators at positions `s`, the
    /// diagonal of T(q) `t`, the joints at rates `qd` and the current pressures.
    fn actuator_joint_forces_at(&self, s: &Vector3<f64>, t: &Vector3<f64>, qd: &JointVector) -> JointVector {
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
    fn substeps_at(&self, dt: f64, m: &ActuatorMotion) -> u32 {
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

    fn diverged(&self, cause: Divergence) -> SimError {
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
        }
    }
}
