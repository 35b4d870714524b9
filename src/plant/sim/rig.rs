//! The gangway as an operator meets it: the plant ([`Simulation`]) with its
//! sensors, its control system (MRU → controller → valves), its safety system
//! and the instructor's faults. The runner, the window and the screenshot
//! command all drive a `Rig` (through a session).

use super::monitor::Monitor;
use super::sensors::Sensors;
use super::{ControlState, SafetySample, Sample, SimError, SimOptions, Simulation};
use crate::math::units::{bar_to_pa, m3_s_to_l_min, BAR};
use crate::model::kinematics::JointVector;
use crate::model::{LUFF, SLEW, TELESCOPE};
use crate::plant::control::liftoff::LiftOff;
use crate::plant::control::{Alarm, Alarms, ControlError, Controller, Hold, Mode, ModeRefusal, MruConfig};
use crate::plant::safety::{Fault, FaultKind, Faults, LiftOffCause, SafetyRefusal, SafetyState, SafetySystem};
use crate::plant::scene::Scene;
use thiserror::Error;

/// The peak period a prescribed motion's first sea state takes unless the
/// instructor gives one, s: a typical North Sea wind sea.
pub const PRESCRIBED_TO_SEA_TP_S: f64 = 8.0;

#[derive(Debug, Error)]
pub enum RigError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Control(#[from] ControlError),
}

#[derive(Clone)]
pub struct Rig {
    pub plant: Simulation,
    pub controller: Controller,
    pub sensors: Sensors,
    pub safety: SafetySystem,
    pub(super) faults: Faults,
    pub(super) monitor: Monitor,
    /// The controller runs every this many plant steps.
    pub(super) control_every: u64,
    pub(super) steps: u64,
    /// The solver's alarm shows until then, s (held so that an operator sees it).
    pub(super) solver_alarm_until_s: f64,
    /// The E-stop was pressed with its circuit failed (until a reset).
    pub(super) estop_failed: bool,
    /// The sea as scenario and instructor set it (`None`: a prescribed
    /// motion, not a sea state); its Hs is the base of the plant's scale.
    pub(super) sea: Option<crate::plant::vessel::IrregularConfig>,
}

/// How long the `solver_unconverged` alarm stays up after such a step, s: one
/// step is 2 ms, far shorter than a frame of the panel.
pub const SOLVER_ALARM_HOLD_S: f64 = 1.0;

/// The accumulator's isolating valve closes once it is within this of the
/// line again after a pump restart (recharged), Pa.
const RECHARGED_PA: f64 = 2.0 * BAR;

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
        let safety = scene.params.safety.clone();
        let k_b = scene.params.contact.stiffness_n_m;
        let control_every = (1.0 / (control.rate_hz * options.dt_s)).round().max(1.0) as u64;
        let plant = Simulation::new(scene, q0, options)?;
        let controller = Controller::new(&control, preset, k_b)?;
        Ok(Self {
            plant,
            controller,
            sensors: Sensors::new(mru),
            monitor: Monitor::new(&safety),
            safety: SafetySystem::new(safety),
            faults: Faults::default(),
            control_every,
            steps: 0,
            solver_alarm_until_s: f64::NEG_INFINITY,
            estop_failed: false,
            sea: None,
        })
    }

    /// The sea state the motion was made for (`vessel` an irregular sea):
    /// its Hs is monitored, and Hs, Tp and heading can change on the fly.
    pub fn set_sea_state(&mut self, sea: Option<crate::plant::vessel::IrregularConfig>) {
        self.sea = sea;
    }

    /// The vessel moves as another model says from now on (see
    /// [`Simulation::drive_vessel`]); there is no sea state of ours to change.
    pub fn drive_vessel(&mut self, motion: crate::plant::vessel::HeldMotion) {
        self.plant.drive_vessel(motion);
        self.sea = None;
    }

    pub fn t_s(&self) -> f64 {
        self.plant.t_s
    }

    /// The controller's cycle, s.
    pub fn control_period_s(&self) -> f64 {
        self.control_every as f64 * self.plant.options.dt_s
    }

    pub fn faults(&self) -> &Faults {
        &self.faults
    }

    /// The irregular sea in effect (`None` for a prescribed motion).
    pub fn sea_state(&self) -> Option<&crate::plant::vessel::IrregularConfig> {
        self.sea.as_ref()
    }

    /// The sea's significant wave height now, m (`None` for a prescribed
    /// motion; during a Tp or heading fade, the new sea's).
    pub fn hs_m(&self) -> Option<f64> {
        let k = if self.plant.fading() {
            1.0
        } else {
            self.plant.sea_scale()
        };
        self.sea.as_ref().map(|c| c.hs_m * k)
    }

    /// Asks for a mode; a refusal says why and changes nothing. (The sensors
    /// are read on a copy: a mode switch must not advance their clocks.)
    pub fn request_mode(&mut self, mode: Mode) -> Result<(), ModeRefusal> {
        let r = self
            .sensors
            .clone()
            .read(&self.plant, &self.faults, self.safety.params());
        self.controller.request_mode(mode, &r.measurements)
    }

    /// Injects a fault now.
    pub fn inject(&mut self, fault: Fault) {
        let t = self.t_s();
        self.faults.inject(fault, t);
        self.apply_plant_faults();
    }

    /// Clears a fault; whether it was active.
    pub fn clear_fault(&mut self, kind: FaultKind, axis: Option<crate::plant::control::Axis>) -> bool {
        let was = self.faults.clear(kind, axis);
        self.apply_plant_faults();
        was
    }

    /// The plant's side of the faults: pump, reliefs, spools, jams, drive.
    fn apply_plant_faults(&mut self) {
        let f = &self.faults;
        let p = &mut self.plant;
        p.net.faults.pump_tripped = f.has(FaultKind::PumpTrip);
        for axis in crate::plant::control::Axis::ALL {
            let k = axis as usize;
            p.net.faults.relief_stuck_open[k] = f.on_axis(FaultKind::ReliefStuckOpen, axis).is_some();
            let stuck = f.on_axis(FaultKind::DcvStuck, axis).is_some();
            p.faults.spool_stuck[k] = match (stuck, p.faults.spool_stuck[k]) {
                (true, Some(s)) => Some(s),
                (true, None) => Some(p.u[k].clamp(-1.0, 1.0)),
                (false, _) => None,
            };
        }
        let jam = f.has(FaultKind::TelescopeFreeze);
        if jam != p.faults.telescope_locked {
            p.lock_telescope(jam);
        }
        p.faults.slew_torque_lost = f.has(FaultKind::SlewMotorLoss);
        if let Some(s) = p.station_mut() {
            let jump = s.params().dp.reference_jump_m;
            s.set_faults(crate::plant::station::DpFaults {
                thrust_lost: f.has(FaultKind::DpDriftOff),
                drive_off: f.has(FaultKind::DpDriveOff),
                reference_offset_m: if f.has(FaultKind::PositionReferenceJump) {
                    [jump, 0.0]
                } else {
                    [0.0; 2]
                },
            });
        }
    }

    /// Changes the sea over `ramp_s`: Hs alone is a ramp of the same sea's
    /// scale; a new Tp or heading fades a new sea (same seed) in over the old.
    /// A prescribed motion (still water, a harmonic motion) fades into the
    /// irregular sea asked for, with Tp [`PRESCRIBED_TO_SEA_TP_S`] and head
    /// seas unless they are given. Refused for a sea the RAO table cannot make.
    pub fn change_sea(
        &mut self,
        hs_m: f64,
        tp_s: Option<f64>,
        heading_deg: Option<f64>,
        ramp_s: f64,
    ) -> Result<(), crate::plant::action::Refusal> {
        use crate::plant::action::Refusal;
        let (base, prescribed) = match self.sea.clone() {
            Some(b) => (b, false),
            None => (
                crate::plant::vessel::IrregularConfig::new(hs_m, PRESCRIBED_TO_SEA_TP_S),
                true,
            ),
        };
        let mut next = base.clone();
        next.hs_m = hs_m;
        next.tp_s = tp_s.unwrap_or(base.tp_s);
        next.heading_deg = heading_deg.unwrap_or(base.heading_deg);
        next.validate().map_err(Refusal::Sea)?;
        let same_spectrum =
            !prescribed && next.tp_s == base.tp_s && next.heading_deg == base.heading_deg && !self.plant.fading();
        if same_spectrum && base.hs_m > 0.0 {
            self.plant.ramp_sea(hs_m / base.hs_m, ramp_s);
        } else {
            let sea =
                crate::plant::vessel::IrregularSea::from_config(&next).map_err(|e| Refusal::SeaModel(e.to_string()))?;
            self.plant.fade_sea(Box::new(sea), ramp_s);
            self.sea = Some(next);
        }
        Ok(())
    }

    /// The operator acknowledges the alarms.
    pub fn acknowledge(&mut self) {
        self.safety.acknowledge(self.t_s());
    }

    pub fn extend_countdown(&mut self) -> Result<(), SafetyRefusal> {
        self.safety.extend(self.t_s())
    }

    /// The operator lifts off at once.
    pub fn lift_off_now(&mut self) {
        let d = self.safety.lift_off_now(self.t_s());
        if d.start_lift_off.is_some() {
            self.begin_lift_off();
        }
    }

    /// The E-stop button.
    pub fn press_estop(&mut self) {
        let works = !self.faults.has(FaultKind::EstopFail);
        self.safety.press_estop(self.t_s(), works);
        if works {
            self.controller.set_hold(Hold::Estop);
        } else {
            self.estop_failed = true;
        }
    }

    /// Whether the lift-off sequence has reached its pose with the bumper clear.
    pub fn lift_off_done(&self) -> bool {
        match self.controller.hold() {
            Hold::LiftOff(seq) => {
                let p = &self.plant;
                let force = p.contact(&p.vessel_state(), &p.mech.q, &p.mech.qd).force_n;
                seq.reached(&p.mech.q) && force == 0.0
            }
            _ => false,
        }
    }

    /// Back to normal (joint mode) from a finished lift-off or an E-stop.
    pub fn reset_safety(&mut self) -> Result<(), SafetyRefusal> {
        let done = self.lift_off_done();
        self.safety.reset(self.t_s(), done)?;
        self.estop_failed = false;
        self.controller.set_hold(Hold::None);
        Ok(())
    }

    fn begin_lift_off(&mut self) {
        let lim = &self.plant.scene.model.limits;
        let sp = self.safety.params();
        let seq = LiftOff::plan(
            &self.plant.mech.q,
            &JointVector::from(lim.lower),
            &JointVector::from(lim.upper),
            sp.lift_off_luff_deg.to_radians(),
            sp.lift_off_telescope_margin_m,
            sp.lift_off_valve_max,
        );
        self.controller.set_hold(Hold::LiftOff(seq));
    }

    /// Advances one plant step (the controller and the safety system run on
    /// their own cycle).
    pub fn step(&mut self) -> Result<(), SimError> {
        if self.steps.is_multiple_of(self.control_every) {
            self.control_cycle();
        }
        self.plant.step()?;
        self.steps += 1;
        if self.plant.last_step_unconverged {
            self.solver_alarm_until_s = self.plant.t_s + SOLVER_ALARM_HOLD_S;
        }
        Ok(())
    }

    fn control_cycle(&mut self) {
        let dt = self.control_period_s();
        let reading = self.sensors.read(&self.plant, &self.faults, self.safety.params());
        let mut m = reading.measurements;
        // a load cell found implausible is replaced by the bumper's deflection
        if self.safety.level(crate::plant::safety::Cond::LoadCell).is_some() {
            m.contact_force_n = reading.deflection_force_n.unwrap_or(0.0);
        }
        let scene = &self.plant.scene;
        let u = self.controller.update_with_dt(&m, &scene.model, &scene.actuators, dt);
        self.plant.u = u;
        let acc_pa = self.plant.net.x[crate::plant::hydraulics::ACC];
        let hs_m = self.hs_m();
        let (readings, raw) = self.monitor.assess(
            &self.plant,
            &self.controller,
            &reading,
            &m,
            self.safety.params(),
            hs_m,
            !self.faults.has(FaultKind::PumpTrip),
            acc_pa,
            self.estop_failed,
        );
        let force_limit = self.plant.scene.params.control.alarms.force_max_n;
        let demands = self.safety.update(&readings, &raw, force_limit);
        if demands.estop && self.controller.hold() != Hold::Estop {
            self.controller.set_hold(Hold::Estop);
        }
        if demands.start_lift_off.is_some() {
            self.begin_lift_off();
        }
        // the accumulator's isolating valve: open when the pump stops, closed
        // again once the pump has recharged it
        let net = &mut self.plant.net;
        let line_pa = net.x[crate::plant::hydraulics::P2];
        if readings.pump_running {
            if net.accumulator_valve_open && acc_pa >= line_pa - RECHARGED_PA {
                net.accumulator_valve_open = false;
            }
        } else {
            net.accumulator_valve_open = true;
        }
    }

    /// Why the current lift-off started, if one runs.
    pub fn lift_off_cause(&self) -> Option<LiftOffCause> {
        self.safety.lift_off_cause()
    }

    /// The snapshot of now: the plant's state with the mode, the target,
    /// every active alarm (the plant's and the controller's) and the safety state.
    pub fn sample(&self) -> Sample {
        let c = &self.controller;
        let mut s = self.plant.sample(ControlState {
            mode: c.mode(),
            alarms: c.alarms(),
            target_in_world: c.target_in_world(),
            safety: SafetySample {
                state: self.safety.state(),
                warning_remaining_s: self.safety.warning_remaining_s(),
                faults: self.faults.set(),
                horn: self.safety.horn(),
                conditions: self.safety.levels(),
                lift_off_held_back: self.safety.lift_off_held_back(),
            },
        });
        s.control.alarms = self.plant_alarms(&s).union(s.control.alarms);
        s
    }

    /// Whether the safety state lets people cross (green).
    pub fn safety_state(&self) -> SafetyState {
        self.safety.state()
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
