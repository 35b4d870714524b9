//! The state of a plant and of a rig as data (serde), for a session's
//! checkpoint in a recording: everything that changes as the simulation runs,
//! and nothing of the scene that does not (the model, the dynamics, the
//! parameters), which the restoring session loads from the same files. The
//! sea, the one part of the scene that an action replaces, travels as the
//! config that builds it again. Restored onto a session of the same
//! recording, stepping it gives what the recorded session gave, bit for bit.
//!
//! Both captures destructure their struct whole, so a field added to
//! [`Simulation`] or [`Rig`] does not compile until it is checkpointed too.

use super::mechanics::PoseNow;
use super::monitor::Monitor;
use super::rig::Rig;
use super::sensors::Sensors;
use super::{PlantFaults, SeaFade, SeaScale, SimOptions, Simulation};
use crate::physics::integrator::MechState;
use crate::plant::contact::ContactFace;
use crate::plant::control::Controller;
use crate::plant::hydraulics::Network;
use crate::plant::safety::{Faults, SafetySystem};
use crate::plant::vessel::{HeldMotion, IrregularConfig, RegularConfig, VesselConfig, VesselMotion, VesselState};
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum CheckpointError {
    #[error("the vessel's motion cannot name the config that builds it, so the session cannot be checkpointed")]
    UnnamedSea,
    #[error("the checkpoint's sea cannot be built again: {0}")]
    Sea(#[from] crate::plant::vessel::RaoError),
}

/// A [`Simulation`]'s state without its scene.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PlantState {
    net: Network,
    mech: MechState,
    t_s: f64,
    options: SimOptions,
    u: [f64; 3],
    luff_len_min_m: f64,
    tele_len_min_m: f64,
    world_from_face: Option<Isometry3<f64>>,
    vessel_now: VesselState,
    /// The geometry kept for the joints now (carried, not exact: computed
    /// again it would change the next step's bits).
    pose_now: PoseNow,
    last_step_unconverged: bool,
    faults: PlantFaults,
    sea: SeaScale,
    /// The scene's sea.
    vessel: SeaConfig,
    /// A fade's new sea and its ramp (t0, t1), s.
    fade: Option<(SeaConfig, f64, f64)>,
}

/// A [`VesselConfig`] as a checkpoint holds it: tagged from the outside, as
/// a binary encoding needs (the file's `kind = "…"` tag is read by peeking).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SeaConfig {
    Still,
    Regular(RegularConfig),
    Irregular(IrregularConfig),
    /// Last, so that the checkpoints written before it decode as they were.
    Held(HeldMotion),
}

impl From<VesselConfig> for SeaConfig {
    fn from(c: VesselConfig) -> Self {
        match c {
            VesselConfig::Still => SeaConfig::Still,
            VesselConfig::Regular(r) => SeaConfig::Regular(r),
            VesselConfig::Irregular(i) => SeaConfig::Irregular(i),
            VesselConfig::Held(m) => SeaConfig::Held(m),
        }
    }
}

impl From<SeaConfig> for VesselConfig {
    fn from(c: SeaConfig) -> Self {
        match c {
            SeaConfig::Still => VesselConfig::Still,
            SeaConfig::Regular(r) => VesselConfig::Regular(r),
            SeaConfig::Irregular(i) => VesselConfig::Irregular(i),
            SeaConfig::Held(m) => VesselConfig::Held(m),
        }
    }
}

fn config_of(motion: &dyn VesselMotion) -> Result<SeaConfig, CheckpointError> {
    motion.config().map(SeaConfig::from).ok_or(CheckpointError::UnnamedSea)
}

/// `current` if it is the sea of `config` (no rebuild), else a new one.
fn sea_of(config: &SeaConfig, current: &Arc<dyn VesselMotion>) -> Result<Arc<dyn VesselMotion>, CheckpointError> {
    let config = VesselConfig::from(config.clone());
    if current.config().as_ref() == Some(&config) {
        Ok(current.clone())
    } else {
        Ok(Arc::from(config.build()?))
    }
}

impl Simulation {
    pub fn state(&self) -> Result<PlantState, CheckpointError> {
        let Simulation {
            scene,
            net,
            mech,
            t_s,
            options,
            u,
            luff_len_min_m,
            tele_len_min_m,
            face,
            vessel_now,
            last_step_unconverged,
            faults,
            sea,
            fade,
            // a constant of the scene, made again with it
            cylinder_mass_min_kg: _,
            pose_now,
            // the session's state carries it, last, so that the checkpoints
            // written before it decode as they were (`station_state`)
            station: _,
            // derived from the time, the pose and the station at each step's
            // start, before any use
            wind_on_tip_n: _,
        } = self;
        let fade = match fade {
            Some(f) => Some((config_of(f.next.as_ref())?, f.t0_s, f.t1_s)),
            None => None,
        };
        Ok(PlantState {
            net: net.clone(),
            mech: *mech,
            t_s: *t_s,
            options: options.clone(),
            u: *u,
            luff_len_min_m: *luff_len_min_m,
            tele_len_min_m: *tele_len_min_m,
            world_from_face: face.map(|f| f.world_from_face),
            vessel_now: *vessel_now,
            pose_now: *pose_now,
            last_step_unconverged: *last_step_unconverged,
            faults: *faults,
            sea: *sea,
            vessel: config_of(scene.vessel.as_ref())?,
            fade,
        })
    }

    /// Takes `state` (of a plant on the same scene files).
    pub fn restore(&mut self, state: PlantState) -> Result<(), CheckpointError> {
        let vessel = sea_of(&state.vessel, &self.scene.vessel)?;
        let fade = match &state.fade {
            Some((config, t0_s, t1_s)) => Some(SeaFade {
                next: sea_of(config, &vessel)?,
                t0_s: *t0_s,
                t1_s: *t1_s,
            }),
            None => None,
        };
        self.scene.vessel = vessel;
        self.fade = fade;
        self.net = state.net;
        self.mech = state.mech;
        self.pose_now = state.pose_now;
        self.t_s = state.t_s;
        self.options = state.options;
        self.u = state.u;
        self.luff_len_min_m = state.luff_len_min_m;
        self.tele_len_min_m = state.tele_len_min_m;
        self.face = state.world_from_face.map(ContactFace::new);
        self.vessel_now = state.vessel_now;
        self.last_step_unconverged = state.last_step_unconverged;
        self.faults = state.faults;
        self.sea = state.sea;
        Ok(())
    }
}

/// A [`Rig`]'s state without its scene.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RigState {
    plant: PlantState,
    controller: Controller,
    sensors: Sensors,
    safety: SafetySystem,
    faults: Faults,
    monitor: Monitor,
    control_every: u64,
    steps: u64,
    solver_alarm_until_s: f64,
    estop_failed: bool,
    sea: Option<IrregularConfig>,
}

impl Rig {
    pub fn state(&self) -> Result<RigState, CheckpointError> {
        let Rig {
            plant,
            controller,
            sensors,
            safety,
            faults,
            monitor,
            control_every,
            steps,
            solver_alarm_until_s,
            estop_failed,
            sea,
        } = self;
        Ok(RigState {
            plant: plant.state()?,
            controller: controller.clone(),
            sensors: sensors.clone(),
            safety: safety.clone(),
            faults: faults.clone(),
            monitor: monitor.clone(),
            control_every: *control_every,
            steps: *steps,
            solver_alarm_until_s: *solver_alarm_until_s,
            estop_failed: *estop_failed,
            sea: sea.clone(),
        })
    }

    /// Takes `state` (of a rig on the same scene files).
    pub fn restore(&mut self, state: RigState) -> Result<(), CheckpointError> {
        self.plant.restore(state.plant)?;
        self.controller = state.controller;
        self.sensors = state.sensors;
        self.safety = state.safety;
        self.faults = state.faults;
        self.monitor = state.monitor;
        self.control_every = state.control_every;
        self.steps = state.steps;
        self.solver_alarm_until_s = state.solver_alarm_until_s;
        self.estop_failed = state.estop_failed;
        self.sea = state.sea;
        Ok(())
    }
}
