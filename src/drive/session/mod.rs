//! [`Session`]: one run of the simulator. It holds the loaded scene (inside its
//! rig), the scenario, the event cursor and the refusals; it advances with one
//! driver, [`Session::run`], and takes every input through one
//! [`Session::apply`].
//! The runner, `compare`, `screenshot` and the window's simulation thread only
//! drive a session, so each input is seen, in order, in one place.

mod drive;
mod state;

pub use crate::output::run_status::RunStatus;
pub use crate::plant::action::{Action, AppliedAction, Axis, Refusal, TimedRefusal, FORCE_TARGET_RANGE_N};
pub use drive::{ActionLog, Before, Each, Ended, Flow, Sink, SinkChain};
pub use state::StateError;

use crate::drive::scenario::Scenario;
use crate::model::kinematics::JointVector;
use crate::plant::control::ControlError;
use crate::plant::scene::{Scene, SceneError, SceneSource};
use crate::plant::sim::{Rig, RigError, Sample, SimError, SimOptions};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SessionError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("{file}: {source}")]
    Initial {
        file: String,
        #[source]
        source: crate::config::validate::Invalid,
    },
    #[error(transparent)]
    Step(#[from] crate::plant::scene::StepError),
    #[error("scenario '{scenario}': control.preset: {source}")]
    Preset {
        scenario: String,
        #[source]
        source: ControlError,
    },
}

/// How a session is set up beyond its scenario.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SessionOptions {
    /// Fixed step, s (default: the parameter file's).
    pub dt_s: Option<f64>,
    /// Controller preset, overriding the scenario's (which overrides the
    /// parameter file's default).
    pub controller: Option<String>,
}

pub struct Session {
    scenario: Scenario,
    rig: Rig,
    /// The scenario's timeline (events and faults) in time order, and the
    /// first entry not yet applied.
    timeline: Vec<(f64, Action)>,
    next_event: usize,
    refusals: Vec<TimedRefusal>,
    steps: u64,
    /// The operator's input device that went and has not come back.
    input_lost: Option<String>,
    /// The actions applied since the driver last handed them to its sinks
    /// ([`Sink::action`]), in order.
    unseen: Vec<AppliedAction>,
}

impl Session {
    /// Loads the scene for `scenario` from `source` and starts a session.
    pub fn load(scenario: Scenario, source: &SceneSource, opts: &SessionOptions) -> Result<Self, SessionError> {
        let scene = source.load(&scenario.vessel)?;
        Self::new(scenario, scene, opts)
    }

    /// A session at t = 0: the rig at the scenario's initial state, with the
    /// scenario's events due at t = 0 applied.
    pub fn new(scenario: Scenario, scene: Scene, opts: &SessionOptions) -> Result<Self, SessionError> {
        let rig = rig_for(&scenario, scene, opts)?;
        let mut s = Self {
            timeline: scenario.timeline(),
            scenario,
            rig,
            next_event: 0,
            refusals: Vec::new(),
            steps: 0,
            input_lost: None,
            unseen: Vec::new(),
        };
        s.apply_due_events();
        // the start is the session's, before anything can watch it
        s.unseen.clear();
        Ok(s)
    }

    /// A copy of the session as it is now, a checkpoint: stepping the copy
    /// gives what stepping this one would, bit for bit. The actions not yet
    /// handed to sinks stay with this one (a recorder of this one does not
    /// record the copy).
    pub fn checkpoint(&self) -> Self {
        Self {
            scenario: self.scenario.clone(),
            rig: self.rig.clone(),
            timeline: self.timeline.clone(),
            next_event: self.next_event,
            refusals: self.refusals.clone(),
            steps: self.steps,
            input_lost: self.input_lost.clone(),
            unseen: Vec::new(),
        }
    }

    /// Advances one fixed step, then applies the scenario's events that have
    /// become due.
    pub(super) fn step(&mut self) -> Result<(), SimError> {
        self.rig.step()?;
        self.steps += 1;
        self.apply_due_events();
        Ok(())
    }

    /// Applies an operator's or instructor's action now (at this step). A
    /// refusal says why, changes nothing and is kept in [`Self::refusals`].
    pub fn apply(&mut self, action: Action) -> Result<(), Refusal> {
        self.apply_from(action, true)
    }

    fn apply_from(&mut self, action: Action, live: bool) -> Result<(), Refusal> {
        let c = &mut self.rig.controller;
        let outcome = match &action {
            Action::Joystick(axes) => {
                c.joystick = *axes;
                Ok(())
            }
            Action::JoystickAxis { axis, value } => {
                c.joystick[*axis as usize] = *value;
                Ok(())
            }
            Action::TipVelocity(v) => {
                let max = c.params().tip_speed_max_m_s;
                c.joystick = v.map(|x| x / max);
                Ok(())
            }
            Action::RequestMode(m) => self.rig.request_mode(*m).map_err(Refusal::from),
            Action::SetPreset(p) => c.set_preset(p).map_err(Refusal::from),
            Action::SetGains(g) => match crate::config::param_ranges::check_gains(g) {
                Ok(()) => {
                    c.gains = (**g).clone();
                    Ok(())
                }
                Err(e) => Err(Refusal::Gains(e)),
            },
            Action::SetForceTarget(f) => {
                let (lo, hi) = FORCE_TARGET_RANGE_N;
                c.force_target_n = f.clamp(lo, hi);
                Ok(())
            }
            Action::InjectFault(f) if f.kind.needs_station_keeping() && self.rig.plant.station().is_none() => {
                Err(Refusal::NoStation(f.label()))
            }
            Action::InjectFault(f) => {
                self.rig.inject(*f);
                Ok(())
            }
            Action::ClearFault { kind, axis } => {
                if self.rig.clear_fault(*kind, *axis) {
                    Ok(())
                } else {
                    let label = crate::plant::safety::Fault {
                        kind: *kind,
                        axis: *axis,
                        rate: 0.0,
                    }
                    .label();
                    Err(Refusal::NoSuchFault(label))
                }
            }
            Action::SetSeaState {
                hs_m,
                tp_s,
                heading_deg,
                ramp_s,
            } => self.rig.change_sea(*hs_m, *tp_s, *heading_deg, *ramp_s),
            Action::Acknowledge => {
                self.rig.acknowledge();
                Ok(())
            }
            Action::ExtendCountdown => self.rig.extend_countdown().map_err(Refusal::from),
            Action::LiftOff => {
                self.rig.lift_off_now();
                Ok(())
            }
            Action::EStop => {
                self.rig.press_estop();
                Ok(())
            }
            Action::SafetyReset => self.rig.reset_safety().map_err(Refusal::from),
            Action::InstructorNote(_) | Action::ClearToLand | Action::Seat { .. } => Ok(()),
            Action::OperatorInput { connected, device } => {
                if *connected {
                    self.input_lost = None;
                } else {
                    c.joystick = [0.0; 3];
                    self.input_lost = Some(device.clone());
                }
                Ok(())
            }
        };
        if let Err(r) = &outcome {
            self.refusals.push(TimedRefusal {
                t_s: self.t_s(),
                refusal: r.clone(),
            });
        }
        self.unseen.push(AppliedAction {
            step: self.steps,
            t_s: self.rig.t_s(),
            action,
            outcome: outcome.clone(),
            live,
        });
        outcome
    }

    /// The vessel's motion from another model (a co-simulation master's
    /// inputs at this communication point, held until the next): the
    /// scenario's own sea is left behind.
    pub fn drive_vessel(&mut self, motion: crate::plant::vessel::HeldMotion) {
        self.rig.drive_vessel(motion);
    }

    fn apply_due_events(&mut self) {
        while let Some((t_s, a)) = self.timeline.get(self.next_event) {
            if *t_s > self.rig.t_s() + 1e-9 {
                break;
            }
            // a refusal is logged; the timeline goes on
            let a = a.clone();
            let _ = self.apply_from(a, false);
            self.next_event += 1;
        }
    }

    /// The snapshot of now (with the operator-input alarm while an input
    /// device is gone).
    pub fn sample(&self) -> Sample {
        let mut s = self.rig.sample();
        if self.input_lost.is_some() {
            s.control
                .alarms
                .set(crate::plant::control::Alarm::OperatorInputLost, true);
        }
        s
    }

    /// The operator's input device that is gone, if one is.
    pub fn input_lost(&self) -> Option<&str> {
        self.input_lost.as_deref()
    }

    /// Simulated time, s.
    pub fn t_s(&self) -> f64 {
        self.rig.t_s()
    }

    /// Steps taken since t = 0.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The fixed step, s.
    pub fn dt_s(&self) -> f64 {
        self.rig.plant.options.dt_s
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The plant, its sensors and its controller (read-only: inputs go through
    /// [`Self::apply`]).
    /// The rig, writable: for tests that inject what no input can (a
    /// non-finite state, to test what shows a failure).
    #[cfg(test)]
    pub(crate) fn rig_mut(&mut self) -> &mut Rig {
        &mut self.rig
    }

    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    pub fn scene(&self) -> &Scene {
        &self.rig.plant.scene
    }

    /// Every refused action so far, in order.
    pub fn refusals(&self) -> &[TimedRefusal] {
        &self.refusals
    }
}

/// The rig a scenario starts from: initial joints, load, platform, the
/// scenario's control settings and the preset.
fn rig_for(scenario: &Scenario, scene: Scene, opts: &SessionOptions) -> Result<Rig, SessionError> {
    check_initial(scenario, &scene.model)?;
    // the step is resolved here, once: the asked one or the file's, checked
    // against every limit of the scene
    let dt_s = scene.resolve_step(opts.dt_s)?;
    let i = &scenario.initial;
    let q0 = JointVector::new(i.slew_deg.to_radians(), i.luff_deg.to_radians(), i.telescope_m);
    let options = SimOptions {
        dt_s,
        tip_load_kg: scenario.load.tip_mass_kg,
        platform_face_x_m: match scenario.platform.face_gap_m {
            Some(gap_m) => Some(scene.braked_sample(0.0, &q0).tip_in_world.x + gap_m),
            None => scenario.platform.face_x_m,
        },
        contact_enabled: scenario.platform.contact,
    };
    let mut scene = scene;
    let control = &mut scene.params.control;
    if let Some(t) = scenario.control.joystick_tau_s {
        control.joystick_tau_s = t;
    }
    if let Some(f) = scenario.control.force_target_n {
        control.force_target_n = f;
    }
    let preset = opts
        .controller
        .clone()
        .or_else(|| scenario.control.preset.clone())
        .unwrap_or_else(|| control.default_preset.clone());
    let mut rig = Rig::new(scene, q0, options, &preset, scenario.mru.clone()).map_err(|e| match e {
        RigError::Sim(e) => SessionError::Sim(e),
        RigError::Control(source) => SessionError::Preset {
            scenario: scenario.name.clone(),
            source,
        },
    })?;
    if let Some(config) = &scenario.station {
        // the waves that move the vessel drift it too: the same components
        let sea = match &scenario.vessel {
            crate::plant::vessel::VesselConfig::Irregular(c) => {
                Some(crate::plant::vessel::IrregularSea::from_config(c).map_err(|e| SessionError::Scene(e.into()))?)
            }
            _ => None,
        };
        let station = crate::plant::station::Station::new(
            std::sync::Arc::new(crate::plant::station::StationParams::builtin()),
            config.clone(),
            crate::plant::station::Hull::builtin(),
            sea.as_ref(),
        );
        rig.plant.set_station(Some(station));
    }
    rig.set_sea_state(match &scenario.vessel {
        crate::plant::vessel::VesselConfig::Irregular(c) => Some(c.clone()),
        _ => None,
    });
    rig.safety.set_auto_lift_off(scenario.safety.auto_lift_off);
    Ok(rig)
}

/// The scenario's initial joints against the loaded model's limits (a user's
/// URDF may have other ranges than the built-in one).
fn check_initial(scenario: &Scenario, model: &crate::model::Model) -> Result<(), SessionError> {
    use crate::model::{LUFF, SLEW, TELESCOPE};
    let i = &scenario.initial;
    let lim = &model.limits;
    let mut c = crate::config::validate::Checker::new("initial");
    for (key, value, k, to_model, unit) in [
        ("slew_deg", i.slew_deg, SLEW, f64::to_radians as fn(f64) -> f64, "°"),
        ("luff_deg", i.luff_deg, LUFF, f64::to_radians, "°"),
        ("telescope_m", i.telescope_m, TELESCOPE, |v| v, "m"),
    ] {
        let (lo, hi) = (lim.lower[k], lim.upper[k]);
        let shown = |v: f64| if unit == "°" { v.to_degrees() } else { v };
        let q = to_model(value);
        c.check(
            key,
            value,
            q >= lo && q <= hi,
            format!(
                "the model's joint runs from {:.4} to {:.4} {unit}",
                shown(lo),
                shown(hi)
            ),
        );
    }
    c.finish().map_err(|source| SessionError::Initial {
        file: if scenario.file.is_empty() {
            format!("scenario '{}'", scenario.name)
        } else {
            scenario.file.clone()
        },
        source,
    })
}

#[cfg(test)]
mod tests;
