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
mod step;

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
    /// The vessel's station keeping (`None`: the waves' motion about a fixed
    /// point, as before there was any).
    station: Option<crate::plant::station::Station>,
    /// The wind's drag on the gangway as the equivalent force at its tip in
    /// the world (x, y, N), held over a step (taken at its start: the gusts
    /// are below 0.5 Hz); zero without station keeping.
    wind_on_tip_n: [f64; 2],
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
            station: None,
            wind_on_tip_n: [0.0; 2],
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

    /// The vessel's station keeping, if it has one.
    pub fn station(&self) -> Option<&crate::plant::station::Station> {
        self.station.as_ref()
    }

    pub fn station_mut(&mut self) -> Option<&mut crate::plant::station::Station> {
        self.station.as_mut()
    }

    /// Puts the vessel on station keeping (at the plant's time: a session
    /// does it at t = 0) or takes it off.
    pub fn set_station(&mut self, station: Option<crate::plant::station::Station>) {
        self.station = station;
        if let Some(s) = self.station.as_mut() {
            s.advance(self.t_s, self.t_s);
        }
        self.vessel_now = self.vessel_at(self.t_s);
        self.wind_on_tip_n = self.gangway_wind_now();
    }

    /// The wind's drag on the gangway at the plant's time, at its tip (x, y, N).
    pub(super) fn gangway_wind_now(&self) -> [f64; 2] {
        match &self.station {
            None => [0.0; 2],
            Some(s) => {
                let boom = self.vessel_now.dof[5] + self.mech.q[crate::model::SLEW];
                s.gangway_wind_on_tip_n(self.t_s, boom)
            }
        }
    }

    /// The wind's drag on the gangway now, at its tip in the world (x, y, N).
    pub fn gangway_wind_on_tip_n(&self) -> [f64; 2] {
        self.wind_on_tip_n
    }

    /// The vessel's state at `t_s`: the waves' motion, carried by the slow
    /// motion of its station keeping where it has one.
    fn vessel_at(&self, t_s: f64) -> VesselState {
        let wave = self.wave_motion_at(t_s);
        match &self.station {
            None => wave,
            Some(s) => s.carry(t_s, &wave),
        }
    }

    /// The waves' motion at `t_s` with the sea's scale and any fade applied.
    fn wave_motion_at(&self, t_s: f64) -> VesselState {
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
