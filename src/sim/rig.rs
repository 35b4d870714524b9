//! The gangway as an operator meets it: the plant ([`Simulation`]) with its
//! control system (MRU → controller → valves) and the alarms. The runner, the
//! window and the screenshot command all drive a `Rig`.

use super::{ControlState, Sample, SimError, SimOptions, Simulation};
use crate::control::{Alarm, Alarms, ControlError, Controller, Measurements, Mode, ModeRefusal, Mru, MruConfig};
use crate::kinematics::JointVector;
use crate::model::{LUFF, SLEW, TELESCOPE};
use crate::scene::Scene;
use crate::units::{bar_to_pa, m3_s_to_l_min};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum RigError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Control(#[from] ControlError),
}

pub struct Rig {
    pub plant: Simulation,
    pub controller: Controller,
    pub mru: Mru,
    /// The controller runs every this many plant steps.
    control_every: u64,
    steps: u64,
    /// The solver's alarm shows until then, s (held so that an operator sees it).
    solver_alarm_until_s: f64,
}

/// How long the `solver_unconverged` alarm stays up after such a step, s: one
/// step is 2 ms, far shorter than a frame of the panel.
pub const SOLVER_ALARM_HOLD_S: f64 = 1.0;

impl Rig {
    /// A rig at rest in joint mode with the named controller preset.
    pub fn new(
        scene: Scene,
        q0: JointVector,
        options: SimOptions,
        preset: &str,
        mru: MruConfig,
    ) -> Result<Self, RigError> {
        let control = scene.params.control.clone();
        let k_b = scene.params.contact.stiffness_n_m;
        let control_every = (1.0 / (control.rate_hz * options.dt_s)).round().max(1.0) as u64;
        let plant = Simulation::new(scene, q0, options)?;
        let controller = Controller::new(&control, preset, k_b)?;
        Ok(Self {
            plant,
            controller,
            mru: Mru::new(mru),
            control_every,
            steps: 0,
            solver_alarm_until_s: f64::NEG_INFINITY,
        })
    }

    pub fn t_s(&self) -> f64 {
        self.plant.t_s
    }

    /// The controller's cycle, s.
    pub(crate) fn control_period_s(&self) -> f64 {
        self.control_every as f64 * self.plant.options.dt_s
    }

    /// Asks for a mode; a refusal says why and changes nothing. (The MRU is
    /// read on a copy: a mode switch must not advance the sensor's clock.)
    pub fn request_mode(&mut self, mode: Mode) -> Result<(), ModeRefusal> {
        let m = read_sensors(&self.plant, &mut self.mru.clone());
        self.controller.request_mode(mode, &m, &self.plant.scene.model)
    }

    /// Advances one plant step (the controller runs on its own cycle).
    pub fn step(&mut self) -> Result<(), SimError> {
        if self.steps.is_multiple_of(self.control_every) {
            let m = read_sensors(&self.plant, &mut self.mru);
            let dt = self.control_period_s();
            let scene = &self.plant.scene;
            let u = self.controller.update_with_dt(&m, &scene.model, &scene.actuators, dt);
            self.plant.u = u;
        }
        self.plant.step()?;
        self.steps += 1;
        if self.plant.last_step_unconverged {
            self.solver_alarm_until_s = self.plant.t_s + SOLVER_ALARM_HOLD_S;
        }
        Ok(())
    }

    /// The snapshot of now: the plant's state with the mode, the target and
    /// every active alarm (the plant's and the controller's).
    pub fn sample(&self) -> Sample {
        let c = &self.controller;
        let mut s = self.plant.sample(ControlState {
            mode: c.mode(),
            alarms: c.alarms(),
            target_in_world: c.target_in_world(),
        });
        s.control.alarms = self.plant_alarms(&s).union(s.control.alarms);
        s
    }

    /// End stops, open reliefs and high pressure.
    fn plant_alarms(&self, s: &Sample) -> Alarms {
        let a = &self.plant.scene.params.control.alarms;
        let lim = &self.plant.scene.model.limits;
        let q = &s.joints.position;
        let mut alarms = Alarms::none();
        let at_stop = |k: usize| {
            (lim.lower[k].is_finite() && q[k] <= lim.lower[k] + a.end_stop_margin)
                || (lim.upper[k].is_finite() && q[k] >= lim.upper[k] - a.end_stop_margin)
        };
        alarms.set(Alarm::EndStopSlew, at_stop(SLEW));
        alarms.set(Alarm::EndStopLuff, at_stop(LUFF));
        alarms.set(Alarm::EndStopTelescope, at_stop(TELESCOPE));
        let h = &self.plant.scene.params.hydraulics;
        let dcv_l_min = [
            h.slew.dcv_q_nom_l_min,
            h.luff.dcv_q_nom_l_min,
            h.telescope.dcv_q_nom_l_min,
        ];
        let dumping = |k: usize| m3_s_to_l_min(s.reliefs.flow_m3_s[k]) > a.relief_flow_fraction * dcv_l_min[k];
        alarms.set(Alarm::ReliefOpenSlew, dumping(0));
        alarms.set(Alarm::ReliefOpenLuff, dumping(1));
        alarms.set(Alarm::ReliefOpenTelescope, dumping(2));
        alarms.set(Alarm::SolverUnconverged, s.t_s <= self.solver_alarm_until_s);
        alarms.set(
            Alarm::PressureHigh,
            s.pressures.max_actuator_pa > bar_to_pa(a.pressure_high_bar),
        );
        alarms
    }
}

/// What the sensors read now: encoders, the bumper's load cell and the MRU.
fn read_sensors(p: &Simulation, mru: &mut Mru) -> Measurements {
    let truth = p.vessel_state();
    let (q, qd) = (p.mech.q, p.mech.qd);
    Measurements {
        t_s: p.t_s,
        q,
        qd,
        vessel: mru.measure(p.t_s, &truth),
        contact_force_n: p.contact(&truth, &q, &qd).force_n,
        face_x_m: p.platform_face_x_m(),
    }
}
