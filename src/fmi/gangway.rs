//! The gangway model of the FMU: one [`Session`], built from the parameters
//! and the package's resources, stepped by the one driver in whole internal
//! steps; the inputs reach it as [`Action`]s when they change, and its
//! outputs are read from the session's [`Sample`].

use super::instance::{Instance, Values};
use super::message::{Category, FmuError, Message};
use super::variables::{self, Button, Variable, VariableRole};
use crate::drive::scenario::Scenario;
use crate::drive::session::{Action, Session, SessionOptions};
use crate::output::trace::COLUMNS;
use crate::plant::control::Mode;
use crate::plant::safety::Fault;
use crate::plant::scene::SceneSource;
use crate::plant::sim::Sample;
use crate::plant::vessel::HeldMotion;
use std::path::{Component, Path, PathBuf};

pub(super) struct GangwayRun {
    session: Session,
    /// The input values the session has been given (a change is an action).
    applied: Values,
    /// The vessel rates at the last communication point (`from_rates`).
    prev_rates: Option<[f64; 6]>,
    inputs_drive_vessel: bool,
    acceleration_from_rates: bool,
    sample: Sample,
}

/// The file `name` under `resources` (a relative path that stays inside).
pub(super) fn resource(resources: &Path, name: &str, var: &str) -> Result<PathBuf, FmuError> {
    let rel = Path::new(name);
    if rel.components().any(|c| !matches!(c, Component::Normal(_))) {
        return Err(FmuError::new(format!(
            "{var}: '{name}' must be a built-in name or a path inside the FMU's resources"
        )));
    }
    Ok(resources.join(rel))
}

/// The scenario named by a parameter: a built-in, or a file under
/// `resources/scenarios`.
pub(super) fn scenario_of(inst: &Instance, name: &str, var: &str) -> Result<Scenario, FmuError> {
    let builtin: Vec<&str> = crate::drive::scenario::BUILTIN.iter().map(|(n, _)| *n).collect();
    if builtin.contains(&name) {
        return Scenario::load(name).map_err(|e| FmuError::new(format!("{var}: {e}")));
    }
    let path = resource(&inst.resources.join("scenarios"), name, var)?;
    if !path.is_file() {
        return Err(FmuError::new(format!(
            "{var}: '{name}' is neither a built-in scenario ({}) nor a file in the FMU's resources/scenarios",
            builtin.join(", ")
        )));
    }
    Scenario::load(&path.to_string_lossy()).map_err(|e| FmuError::new(format!("{var}: {e}")))
}

impl GangwayRun {
    pub(super) fn start(inst: &Instance) -> Result<Self, FmuError> {
        let v = &inst.values;
        let at = |role| variables::index_of(variables::gangway(), role);
        let name = &v.strings[at(VariableRole::Scenario)];
        let mut scenario = scenario_of(inst, name, "scenario")?;
        let tip_mass = v.reals[at(VariableRole::TipMass)];
        if tip_mass >= 0.0 {
            scenario.load.tip_mass_kg = tip_mass;
        }
        let force = v.reals[at(VariableRole::ForceTarget)];
        if force >= 0.0 {
            let (lo, hi) = crate::drive::session::FORCE_TARGET_RANGE_N;
            if !(lo..=hi).contains(&force) {
                return Err(FmuError::new(format!(
                    "force_target: {force} N is outside [{lo}, {hi}] N (or negative: the scenario's)"
                )));
            }
            scenario.control.force_target_n = Some(force);
        }
        let controller = v.strings[at(VariableRole::Controller)].clone();
        let source = SceneSource {
            urdf: Some(inst.resources.join("gangway.urdf")),
            params: Some(inst.resources.join("params.toml")),
        };
        let opts = SessionOptions {
            dt_s: None,
            controller: (!controller.is_empty()).then_some(controller),
        };
        let session = Session::load(scenario, &source, &opts).map_err(|e| {
            let text = e.to_string();
            if matches!(e, crate::drive::session::SessionError::Preset { .. }) {
                FmuError::new(format!("controller: {text}"))
            } else {
                FmuError::new(text)
            }
        })?;
        let sample = session.sample();
        Ok(Self {
            session,
            applied: v.clone(),
            prev_rates: None,
            inputs_drive_vessel: variables::VESSEL_SOURCE.item(v.ints[at(VariableRole::VesselSource)])
                == Some("inputs"),
            acceleration_from_rates: variables::VESSEL_ACCELERATION.item(v.ints[at(VariableRole::VesselAcceleration)])
                == Some("from_rates"),
            sample,
        })
    }

    pub(super) fn snapshot(&self) -> Self {
        Self {
            session: self.session.checkpoint(),
            applied: self.applied.clone(),
            prev_rates: self.prev_rates,
            inputs_drive_vessel: self.inputs_drive_vessel,
            acceleration_from_rates: self.acceleration_from_rates,
            sample: self.sample,
        }
    }

    pub(super) fn t_s(&self) -> f64 {
        self.session.t_s()
    }

    /// Sets the vessel from the inputs (when they drive it), `h_s` the
    /// communication step the rates are differenced over (`from_rates`).
    pub(super) fn take_vessel_inputs(&mut self, v: &Values, h_s: Option<f64>) {
        if !self.inputs_drive_vessel {
            return;
        }
        let vars = variables::gangway();
        let mut held = HeldMotion::at_rest(self.session.t_s());
        for var in vars {
            let x = v.reals[var.vr as usize];
            match var.role {
                VariableRole::VesselDof(k) => held.dof[k] = x,
                VariableRole::VesselRate(k) => held.dof_rate[k] = x,
                VariableRole::VesselAcc(k) if !self.acceleration_from_rates => held.dof_acc[k] = x,
                _ => {}
            }
        }
        if self.acceleration_from_rates {
            if let (Some(prev), Some(h)) = (self.prev_rates, h_s) {
                held.dof_acc = std::array::from_fn(|k| (held.dof_rate[k] - prev[k]) / h);
            }
        }
        self.prev_rates = Some(held.dof_rate);
        self.session.drive_vessel(held);
        self.sample = self.session.sample();
    }

    /// The actions that the inputs' changes since the last step make.
    fn actions(&self, v: &Values) -> Vec<(String, Action)> {
        let mut out = Vec::new();
        let vars = variables::gangway();
        let changed = |var: &Variable| {
            let k = var.vr as usize;
            v.reals[k].to_bits() != self.applied.reals[k].to_bits()
                || v.ints[k] != self.applied.ints[k]
                || v.bools[k] != self.applied.bools[k]
        };
        let real = |role| v.reals[variables::index_of(vars, role)];
        let mut joystick = false;
        let mut tip = false;
        for var in vars.iter().filter(|var| changed(var)) {
            let k = var.vr as usize;
            match var.role {
                VariableRole::ModeRequest => {
                    let mode = variables::MODE_REQUEST
                        .item(v.ints[k])
                        .and_then(|n| Mode::ALL.into_iter().find(|m| m.name() == n));
                    if let Some(m) = mode {
                        out.push((var.name.clone(), Action::RequestMode(m)));
                    }
                }
                VariableRole::Joystick(_) => joystick = true,
                VariableRole::TipVelocity(_) => tip = true,
                VariableRole::Button(b) if v.bools[k] => {
                    let a = match b {
                        Button::Engage => Action::RequestMode(Mode::Amc),
                        Button::Acknowledge => Action::Acknowledge,
                        Button::ExtendCountdown => Action::ExtendCountdown,
                        Button::LiftOff => Action::LiftOff,
                        Button::EStop => Action::EStop,
                        Button::SafetyReset => Action::SafetyReset,
                    };
                    out.push((var.name.clone(), a));
                }
                VariableRole::Fault(kind, axis) => {
                    let a = if v.bools[k] {
                        let mut f = Fault::new(kind);
                        f.axis = axis;
                        if kind.rate_unit().is_some() {
                            f.rate = real(VariableRole::DriftRate(kind));
                        }
                        Action::InjectFault(f)
                    } else {
                        Action::ClearFault { kind, axis }
                    };
                    out.push((var.name.clone(), a));
                }
                _ => {}
            }
        }
        if joystick {
            let axes = std::array::from_fn(|k| real(VariableRole::Joystick(k)));
            out.push(("command.joystick".into(), Action::Joystick(axes)));
        }
        if tip {
            let vel = std::array::from_fn(|k| real(VariableRole::TipVelocity(k)));
            out.push(("command.tip_velocity".into(), Action::TipVelocity(vel)));
        }
        out
    }

    pub(super) fn do_step(&mut self, v: &Values, t_s: f64, h_s: f64, said: &mut Vec<Message>) -> Result<(), FmuError> {
        let dt = self.session.dt_s();
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(FmuError::new(format!(
                "communicationStepSize {h_s} s is not a positive step"
            )));
        }
        let n = (h_s / dt).round();
        if n < 1.0 || (n * dt - h_s).abs() > 1e-6 * dt {
            return Err(FmuError::new(format!(
                "communicationStepSize {h_s} s is not a whole number of the model's {dt} s steps"
            )));
        }
        let now = self.session.t_s();
        if !t_s.is_finite() || (t_s - now).abs() > 0.25 * dt {
            return Err(FmuError::new(format!(
                "currentCommunicationPoint {t_s} s is not the model's time {now} s (set an earlier state to go back)"
            )));
        }
        for (name, action) in self.actions(v) {
            let label = format!("{action:?}");
            match self.session.apply(action) {
                Ok(()) => said.push(Message {
                    category: Category::Events,
                    text: format!("t = {now:.3} s: {name}: {label}"),
                }),
                Err(r) => said.push(Message {
                    category: Category::Warning,
                    text: format!("t = {now:.3} s: {name}: refused: {r}"),
                }),
            }
        }
        self.applied = v.clone();
        self.take_vessel_inputs(v, Some(h_s));
        let until = self.session.steps() + n as u64;
        self.session
            .run(until, &mut [])
            .map_err(|e| FmuError::new(format!("the simulation failed at t = {:.3} s: {e}", self.session.t_s())))?;
        self.sample = self.session.sample();
        Ok(())
    }

    pub(super) fn real(&self, role: VariableRole) -> f64 {
        let s = &self.sample;
        match role {
            VariableRole::Column(i) => COLUMNS[i].number(s).unwrap_or(f64::NAN),
            VariableRole::WarningRemaining => s.control.safety.warning_remaining_s.unwrap_or(0.0),
            _ => f64::NAN,
        }
    }

    pub(super) fn integer(&self, role: VariableRole) -> i32 {
        let s = &self.sample;
        match role {
            VariableRole::Mode => variables::mode_value(s.control.mode),
            VariableRole::SafetyState => variables::safety_state_value(s.control.safety.state),
            VariableRole::TrafficLight => variables::light_value(s.control.safety.state.light()),
            _ => 0,
        }
    }

    pub(super) fn boolean(&self, role: VariableRole) -> bool {
        let s = &self.sample;
        match role {
            VariableRole::ReliefOpen(k) => s.reliefs.open[k],
            VariableRole::Alarm(a) => s.control.alarms.contains(a),
            VariableRole::FaultActive(kind, axis) => s.control.safety.faults.contains(kind, axis),
            _ => false,
        }
    }

    pub(super) fn state_bytes(&self) -> Result<Vec<u8>, FmuError> {
        let session = self
            .session
            .state_bytes()
            .map_err(|e| FmuError::new(format!("the session's state: {e}")))?;
        let extra = (self.applied.clone(), self.prev_rates);
        let extra = bincode::serialize(&extra).map_err(|e| FmuError::new(format!("the inputs' state: {e}")))?;
        bincode::serialize(&(session, extra)).map_err(|e| FmuError::new(format!("the state: {e}")))
    }

    pub(super) fn restore(&mut self, bytes: &[u8]) -> Result<(), FmuError> {
        let bad = |e: &dyn std::fmt::Display| FmuError::new(format!("the serialised state does not decode: {e}"));
        let (session, extra): (Vec<u8>, Vec<u8>) = bincode::deserialize(bytes).map_err(|e| bad(&e))?;
        let (applied, prev_rates): (Values, Option<[f64; 6]>) = bincode::deserialize(&extra).map_err(|e| bad(&e))?;
        if applied.reals.len() != self.applied.reals.len() {
            return Err(FmuError::new("the serialised state is of another build's variables"));
        }
        self.session.restore_state(&session).map_err(|e| bad(&e))?;
        self.applied = applied;
        self.prev_rates = prev_rates;
        self.sample = self.session.sample();
        Ok(())
    }
}
