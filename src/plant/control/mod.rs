//! The gangway's control system (model equations §7): joint mode, active motion
//! compensation (AMC) and bumper mode, the mode interlocks, the alarms, and the
//! motion reference unit between the vessel and the controller.
//!
//! The controller sees only what the machine's sensors give: joint encoders,
//! each actuator's port pressure transmitters, the bumper's load cell and the
//! MRU. It returns the three valve signals.

pub mod alarms;
pub mod amc;
pub mod bumper;
pub mod joint;
pub mod liftoff;
pub mod mru;

pub use crate::config::params::control::{ActuatorGains, AlarmParams, ControlParams, PresetParams};
pub use alarms::{Alarm, Alarms};
pub use mru::{Mru, MruConfig};

use crate::model::kinematics::{ActuatorMap, JointGeometry, JointVector};
use crate::model::Model;
use crate::plant::vessel::VesselState;
use amc::{AmcLoop, LoopInput};
use bumper::ForceLoop;
use nalgebra::{Point3, Vector3};
use thiserror::Error;

/// One of the gangway's three axes (a joystick axis, a valve, a joint).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    Slew = 0,
    Luff = 1,
    Telescope = 2,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::Slew, Axis::Luff, Axis::Telescope];
    pub fn name(self) -> &'static str {
        match self {
            Axis::Slew => "slew",
            Axis::Luff => "luff",
            Axis::Telescope => "telescope",
        }
    }
    pub fn parse(s: &str) -> Option<Axis> {
        Axis::ALL.into_iter().find(|a| a.name() == s)
    }
}

/// Operating mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Each joystick axis drives one valve.
    #[default]
    Joint,
    /// The tip is held still in the world; the joystick moves the target.
    Amc,
    /// AMC with a constant contact force on the platform.
    Bumper,
}

impl Mode {
    pub const ALL: [Mode; 3] = [Mode::Joint, Mode::Amc, Mode::Bumper];
    pub fn name(self) -> &'static str {
        match self {
            Mode::Joint => "joint",
            Mode::Amc => "amc",
            Mode::Bumper => "bumper",
        }
    }
    pub fn parse(s: &str) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.name() == s)
    }
}

/// Why a mode request was refused (a refusal changes nothing).
#[derive(Debug, Error, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ModeRefusal {
    #[error("bumper mode refused: there is no platform in this scene")]
    NoPlatform,
    #[error(
        "bumper mode refused: the tip is {gap_m:.2} m from the platform face (at most {limit_m:.2} m, or in contact)"
    )]
    TooFar { gap_m: f64, limit_m: f64 },
    #[error("mode change refused: the safety system holds the valves (lift-off or E-stop); reset first")]
    SafetyHold,
}

#[derive(Debug, Error, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ControlError {
    #[error("unknown controller preset '{0}': the presets are {1}")]
    UnknownPreset(String, String),
}

/// The sensors' readings at one controller cycle.
#[derive(Debug, Clone, Copy)]
pub struct Measurements {
    pub t_s: f64,
    /// Joint encoders (rad, rad, m) and their rates.
    pub q: JointVector,
    pub qd: JointVector,
    /// The encoders' forward kinematics (the tip in the vessel frame, its
    /// Jacobian, the actuators' positions and transmissions), computed once
    /// a cycle for every function that reads them.
    pub geometry: JointGeometry,
    /// The vessel's motion as the MRU reports it.
    pub vessel: VesselState,
    /// Bumper force, N (≥ 0): the load cell, or the bumper's deflection once
    /// the safety system has found the load cell implausible.
    pub contact_force_n: f64,
    /// The landed switch at the tip.
    pub landed: bool,
    /// World x of the platform face, m (`None`: no platform to touch).
    pub face_x_m: Option<f64>,
    /// Each actuator's load pressure from its two port transmitters, Pa:
    /// p_A − p_B at the slew motor, p_A − (A_r/A_p) p_B at each cylinder
    /// (the force over the piston area, positive pushing out).
    pub load_pressure_pa: [f64; 3],
}

/// The controller's state.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Controller {
    params: ControlParams,
    preset_name: String,
    /// Gains in use (editable live; `set_preset` reloads them).
    pub gains: PresetParams,
    mode: Mode,
    /// Operator joystick axes in [−1, 1]: valves in joint mode, tip velocity
    /// (world x, y, z, scaled by the speed limit) in AMC and bumper mode.
    pub joystick: [f64; 3],
    /// Contact force target F_d, N.
    pub force_target_n: f64,
    bumper_stiffness_n_m: f64,
    u: [f64; 3],
    amc: Option<AmcLoop>,
    force: Option<ForceLoop>,
    alarms: Alarms,
    /// The safety system's hold on the valves, above every mode.
    hold: Hold,
}

/// What the safety system makes of the valves.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum Hold {
    /// The modes drive the valves.
    #[default]
    None,
    /// The lift-off sequence drives them.
    LiftOff(liftoff::LiftOff),
    /// E-stop: every valve centred.
    Estop,
}

impl Controller {
    /// A controller in joint mode with the named preset.
    pub fn new(params: &ControlParams, preset: &str, bumper_stiffness_n_m: f64) -> Result<Self, ControlError> {
        let gains = Self::preset_of(params, preset)?;
        Ok(Self {
            params: params.clone(),
            preset_name: preset.to_string(),
            gains,
            mode: Mode::Joint,
            joystick: [0.0; 3],
            force_target_n: params.force_target_n,
            bumper_stiffness_n_m,
            u: [0.0; 3],
            amc: None,
            force: None,
            alarms: Alarms::none(),
            hold: Hold::None,
        })
    }

    fn preset_of(params: &ControlParams, name: &str) -> Result<PresetParams, ControlError> {
        params.presets.get(name).cloned().ok_or_else(|| {
            ControlError::UnknownPreset(
                name.to_string(),
                params.presets.keys().cloned().collect::<Vec<_>>().join(", "),
            )
        })
    }

    /// Switches gain preset (the loops keep their state: no jump).
    pub fn set_preset(&mut self, name: &str) -> Result<(), ControlError> {
        self.gains = Self::preset_of(&self.params, name)?;
        self.preset_name = name.to_string();
        Ok(())
    }

    pub fn preset_name(&self) -> &str {
        &self.preset_name
    }
    pub fn preset_names(&self) -> Vec<String> {
        self.params.presets.keys().cloned().collect()
    }
    pub fn params(&self) -> &ControlParams {
        &self.params
    }
    pub fn mode(&self) -> Mode {
        self.mode
    }
    /// The valve signals now on the valves, in [−1, 1].
    pub fn valve_signals(&self) -> [f64; 3] {
        self.u
    }
    /// The controller's alarms (target out of reach, contact lost, force out of band).
    pub fn alarms(&self) -> Alarms {
        self.alarms
    }
    /// The world tip target in AMC and bumper mode (bumper offset included), m.
    pub fn target_in_world(&self) -> Option<Point3<f64>> {
        let offset = self.force.as_ref().map_or(0.0, |f| f.offset_m);
        self.amc.as_ref().map(|a| a.target_in_world + Vector3::x() * offset)
    }
    /// Whether AMC runs and has settled `settle_s` after its soft start.
    pub fn compensation_settled(&self, t_s: f64, settle_s: f64) -> bool {
        self.amc.as_ref().is_some_and(|a| a.settled(t_s, settle_s))
    }

    /// The desired joint state of the last AMC cycle.
    pub fn desired(&self) -> Option<amc::Desired> {
        self.amc.as_ref().map(|a| a.desired)
    }

    /// The dynamic states of the running loops, in a fixed order (AMC's,
    /// then the force loop's), for a linearisation of the closed loop: with
    /// the measurements, they decide the next valve signals.
    pub fn loop_states(&self) -> Vec<f64> {
        let mut s = self.amc.as_ref().map_or_else(Vec::new, |a| a.loop_states());
        if let Some(f) = &self.force {
            s.extend(f.loop_states());
        }
        s
    }

    /// Sets what [`Self::loop_states`] gives (the same loops running).
    pub fn set_loop_states(&mut self, s: &[f64]) {
        let mut rest = s;
        if let Some(a) = self.amc.as_mut() {
            let n = a.loop_states().len();
            a.set_loop_states(&rest[..n]);
            rest = &rest[n..];
        }
        if let Some(f) = self.force.as_mut() {
            f.set_loop_states(rest);
        }
    }

    /// The safety system's hold on the valves.
    pub fn hold(&self) -> Hold {
        self.hold
    }

    /// The safety system takes the valves (`Hold::None` gives them back, in
    /// joint mode with the joystick centred).
    pub fn set_hold(&mut self, hold: Hold) {
        if hold != Hold::None {
            self.amc = None;
            self.force = None;
            self.mode = Mode::Joint;
        }
        self.joystick = [0.0; 3];
        if hold == Hold::Estop {
            self.u = [0.0; 3];
        }
        self.hold = hold;
    }

    /// Asks for a mode. Bumper mode needs the tip in contact or within the set
    /// distance of the platform face; a refusal says why and changes nothing.
    pub fn request_mode(&mut self, mode: Mode, m: &Measurements) -> Result<(), ModeRefusal> {
        if mode == self.mode {
            return Ok(());
        }
        if self.hold != Hold::None {
            return Err(ModeRefusal::SafetyHold);
        }
        let tip = tip_in_world(m);
        let tip_base = m.geometry.tip_in_base;
        // the compensation fades in, unless the platform already holds the tip
        // (then the vessel would push the bumper meanwhile) or AMC already runs
        let soft = if self.amc.is_some() || m.contact_force_n > 0.0 {
            0.0
        } else {
            self.params.soft_start_s
        };
        match mode {
            Mode::Joint => {
                // the valves keep their signals and ease to the joystick's
                self.amc = None;
                self.force = None;
            }
            Mode::Amc => {
                // from bumper mode the offset is folded into the target: no jump
                let target = self.target_in_world().unwrap_or(tip);
                let mut amc = AmcLoop::engage(target, tip_base, m, soft);
                if let Some(prev) = &self.amc {
                    amc.desired = prev.desired;
                }
                self.amc = Some(amc);
                self.force = None;
            }
            Mode::Bumper => {
                let Some(face_x) = m.face_x_m else {
                    return Err(ModeRefusal::NoPlatform);
                };
                let gap = face_x - tip.x;
                let limit = self.params.bumper_engage_distance_m;
                if !m.landed && m.contact_force_n <= 0.0 && gap > limit {
                    return Err(ModeRefusal::TooFar {
                        gap_m: gap,
                        limit_m: limit,
                    });
                }
                if self.amc.is_none() {
                    self.amc = Some(AmcLoop::engage(tip, tip_base, m, soft));
                }
                self.force = Some(ForceLoop::engage(
                    m.t_s,
                    m.contact_force_n,
                    &self.gains,
                    self.force_target_n,
                    self.bumper_stiffness_n_m,
                ));
            }
        }
        self.mode = mode;
        Ok(())
    }

    /// One controller cycle of length `dt_s` (the rig's control period): the new valve signals.
    pub fn update_with_dt(&mut self, m: &Measurements, model: &Model, actuators: &ActuatorMap, dt_s: f64) -> [f64; 3] {
        let p = &self.params;
        let mut alarms = Alarms::none();
        alarms.set(Alarm::ContactForceOutOfBand, m.contact_force_n > p.alarms.force_max_n);
        match self.hold {
            Hold::Estop => {
                self.u = [0.0; 3];
                self.alarms = alarms;
                return self.u;
            }
            Hold::LiftOff(seq) => {
                self.u = seq.valve_signals(&m.q);
                self.alarms = alarms;
                return self.u;
            }
            Hold::None => {}
        }
        match (self.mode, self.amc.as_mut()) {
            (Mode::Joint, _) | (_, None) => {
                self.u = joint::valve_signals(&self.u, &self.joystick, p.joystick_tau_s, dt_s);
            }
            (mode, Some(amc)) => {
                let inp = LoopInput {
                    model,
                    actuators,
                    gains: &self.gains,
                    vessel: &m.vessel,
                    q: &m.q,
                    qd: &m.qd,
                    geometry: &m.geometry,
                    load_pressure_pa: m.load_pressure_pa,
                    limit_margin: 2.0 * p.alarms.end_stop_margin,
                    t_s: m.t_s,
                    dt_s,
                };
                let mut v_op = Vector3::from(self.joystick.map(|a| a.clamp(-1.0, 1.0))) * p.tip_speed_max_m_s;
                if v_op.norm() > p.tip_speed_max_m_s {
                    v_op *= p.tip_speed_max_m_s / v_op.norm();
                }
                let (mut offset, mut offset_rate) = (Vector3::zeros(), Vector3::zeros());
                if mode == Mode::Bumper {
                    v_op.x = 0.0; // along x the force loop has the say
                    if let Some(f) = self.force.as_mut() {
                        let tip_rate = tip_velocity_in_world(m);
                        f.update(
                            m.contact_force_n,
                            tip_rate.x,
                            &self.gains,
                            self.force_target_n,
                            self.bumper_stiffness_n_m,
                            dt_s,
                        );
                        offset.x = f.offset_m;
                        offset_rate.x = f.offset_rate_m_s;
                        let in_contact = m.contact_force_n > 0.0;
                        alarms.set(Alarm::ContactLost, f.had_contact && !in_contact);
                        let settled = m.t_s - f.engaged_t_s >= p.alarms.force_band_settle_s;
                        let off_band = (m.contact_force_n - self.force_target_n).abs()
                            > p.alarms.force_band_fraction * self.force_target_n;
                        if settled && off_band {
                            alarms.set(Alarm::ContactForceOutOfBand, true);
                        }
                    }
                }
                let v_allowed = amc.advance_target(&inp, &v_op);
                let held_back = v_allowed.norm() < v_op.norm();
                let raw = amc.valve_signals(&inp, &v_allowed, &offset, &offset_rate);
                alarms.set(Alarm::TargetOutOfReach, amc.desired.saturated || held_back);
                self.u = raw.map(|v| v.clamp(-1.0, 1.0));
            }
        }
        self.alarms = alarms;
        self.u
    }
}

/// The tip's world position as the controller estimates it (MRU pose, encoders), m.
pub fn tip_in_world(m: &Measurements) -> Point3<f64> {
    m.vessel.world_from_vessel * m.geometry.tip_in_base
}

/// The tip's world velocity as the controller estimates it, m/s.
pub fn tip_velocity_in_world(m: &Measurements) -> Vector3<f64> {
    let (tip, jac) = (m.geometry.tip_in_base, m.geometry.tip_jacobian);
    let pose = m.vessel.world_from_vessel;
    let r = pose.rotation * tip.coords;
    m.vessel.velocity_in_world + m.vessel.angular_velocity_in_world.cross(&r) + pose.rotation * (jac * m.qd)
}
