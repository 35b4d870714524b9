//! One FMU instance: FMI 2.0's phases, the variables' values, and the
//! model behind them (a gangway session or a vessel motion), with every
//! value checked as it is set and every failure a message that names the
//! variable.

use super::gangway::GangwayRun;
use super::message::{FmuError, Message};
use super::variables::{Base, Causality, Start, Type, Variable};
use super::vessel::VesselRun;
use super::ModelKind;
use std::path::PathBuf;

/// The longest communication step an instance takes, s: an hour of simulated
/// time, four seconds of wall time at the gangway's 900 times real time. A
/// master exchanges values far more often, and a longer call could not be
/// stopped (1e9 s would run for weeks).
pub const MAX_COMMUNICATION_STEP_S: f64 = 3600.0;

/// FMI 2.0's phases of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    Initializing,
    Stepping,
    Terminated,
}

/// The values of the variables, by value reference.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Values {
    pub reals: Vec<f64>,
    pub ints: Vec<i32>,
    pub bools: Vec<bool>,
    pub strings: Vec<String>,
}

impl Values {
    fn starts(vars: &[Variable]) -> Self {
        let n = vars.len();
        let mut v = Values {
            reals: vec![0.0; n],
            ints: vec![0; n],
            bools: vec![false; n],
            strings: vec![String::new(); n],
        };
        for var in vars {
            let k = var.vr as usize;
            match &var.start {
                Some(Start::Real(x)) => v.reals[k] = *x,
                Some(Start::Integer(x)) => v.ints[k] = *x,
                Some(Start::Boolean(x)) => v.bools[k] = *x,
                Some(Start::String(x)) => v.strings[k] = x.clone(),
                None => {}
            }
        }
        v
    }
}

pub(super) enum Model {
    Gangway(Box<GangwayRun>),
    Vessel(Box<VesselRun>),
}

impl Model {
    fn snapshot(&self) -> Model {
        match self {
            Model::Gangway(g) => Model::Gangway(Box::new(g.snapshot())),
            Model::Vessel(v) => Model::Vessel(v.clone()),
        }
    }
}

/// An instance's state, taken by `fmi2GetFMUstate` and given back by
/// `fmi2SetFMUstate`: stepping on from it gives what stepping on from the
/// moment it was taken gave, bit for bit.
pub struct Snapshot {
    values: Values,
    phase: Phase,
    model: Option<Model>,
    built_from: Option<Values>,
}

pub struct Instance {
    pub kind: ModelKind,
    pub name: String,
    /// The package's `resources/` folder.
    pub resources: PathBuf,
    pub(super) values: Values,
    pub phase: Phase,
    pub(super) model: Option<Model>,
    /// The parameter values the model was built from.
    built_from: Option<Values>,
    messages: Vec<Message>,
}

/// The leading bytes of a serialised state, with its format's version.
const STATE_MAGIC: &[u8; 16] = b"gangway-fmu-st1\n";

impl Instance {
    pub fn new(kind: ModelKind, name: &str, resources: PathBuf) -> Self {
        Self {
            kind,
            name: name.to_string(),
            resources,
            values: Values::starts(kind.variables()),
            phase: Phase::Instantiated,
            model: None,
            built_from: None,
            messages: Vec::new(),
        }
    }

    /// The messages since the last call, for the logger.
    pub fn take_messages(&mut self) -> Vec<Message> {
        std::mem::take(&mut self.messages)
    }

    fn var(&self, vr: u32, base: Base) -> Result<&'static Variable, FmuError> {
        let vars = self.kind.variables();
        let v = vars
            .get(vr as usize)
            .ok_or_else(|| FmuError::new(format!("no variable has value reference {vr}")))?;
        if v.ty.base() != base {
            return Err(FmuError::new(format!(
                "{} is a {}, not a {}",
                v.name,
                v.ty.base().name(),
                base.name()
            )));
        }
        Ok(v)
    }

    fn settable(&self, v: &Variable) -> Result<(), FmuError> {
        match (v.causality, self.phase) {
            (Causality::Output, _) => Err(FmuError::new(format!("{} is an output: it cannot be set", v.name))),
            (_, Phase::Terminated) => Err(FmuError::new(format!("{}: the instance has terminated", v.name))),
            (Causality::Parameter, Phase::Stepping) => Err(FmuError::new(format!(
                "{} is a fixed parameter: it cannot change after initialization",
                v.name
            ))),
            _ => Ok(()),
        }
    }

    fn check_bounds(v: &Variable, x: f64) -> Result<(), FmuError> {
        if !x.is_finite() {
            return Err(FmuError::new(format!("{}: {x} is not a finite value", v.name)));
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            if !(lo..=hi).contains(&x) {
                let unit = v.unit.map_or(String::new(), |u| format!(" {u}"));
                return Err(FmuError::new(format!(
                    "{}: {x}{unit} is outside [{lo}, {hi}]{unit}",
                    v.name
                )));
            }
        }
        Ok(())
    }

    pub fn set_real(&mut self, vr: u32, x: f64) -> Result<(), FmuError> {
        let v = self.var(vr, Base::Real)?;
        self.settable(v)?;
        Self::check_bounds(v, x)?;
        self.values.reals[vr as usize] = x;
        Ok(())
    }

    pub fn set_integer(&mut self, vr: u32, x: i32) -> Result<(), FmuError> {
        let v = self.var(vr, Base::Integer)?;
        self.settable(v)?;
        if let Type::Enumeration(e) = v.ty {
            if e.item(x).is_none() {
                return Err(FmuError::new(format!(
                    "{}: {x} is not one of its values ({})",
                    v.name,
                    e.listing()
                )));
            }
        } else {
            Self::check_bounds(v, x as f64)?;
        }
        self.values.ints[vr as usize] = x;
        Ok(())
    }

    pub fn set_boolean(&mut self, vr: u32, x: bool) -> Result<(), FmuError> {
        let v = self.var(vr, Base::Boolean)?;
        self.settable(v)?;
        self.values.bools[vr as usize] = x;
        Ok(())
    }

    pub fn set_string(&mut self, vr: u32, x: &str) -> Result<(), FmuError> {
        let v = self.var(vr, Base::String)?;
        self.settable(v)?;
        if x.len() > 4096 {
            return Err(FmuError::new(format!(
                "{}: a value of {} bytes is too long",
                v.name,
                x.len()
            )));
        }
        self.values.strings[vr as usize] = x.to_string();
        Ok(())
    }

    /// The model, built from the parameters as they are now (again if they
    /// changed since: only during initialization).
    fn model(&mut self) -> Result<&mut Model, FmuError> {
        // once stepping, the parameters are fixed: no comparison per call
        let stale = || self.built_from.as_ref() != Some(&self.values);
        if self.model.is_none() || (self.phase != Phase::Stepping && stale()) {
            let model = match self.kind {
                ModelKind::Gangway => Model::Gangway(Box::new(GangwayRun::start(self)?)),
                ModelKind::Vessel => Model::Vessel(Box::new(VesselRun::start(self)?)),
            };
            self.model = Some(model);
            self.built_from = Some(self.values.clone());
        }
        self.model
            .as_mut()
            .ok_or_else(|| FmuError::new("the model was not built"))
    }

    fn output_ready(&mut self, v: &Variable) -> Result<(), FmuError> {
        match self.phase {
            Phase::Instantiated => Err(FmuError::new(format!(
                "{}: outputs are known from initialization on",
                v.name
            ))),
            _ => self.model().map(|_| ()),
        }
    }

    pub fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        let v = self.var(vr, Base::Real)?;
        if v.causality != Causality::Output {
            return Ok(self.values.reals[vr as usize]);
        }
        self.output_ready(v)?;
        match &self.model {
            Some(Model::Gangway(g)) => Ok(g.real(v.role)),
            Some(Model::Vessel(m)) => Ok(m.real(v.role)),
            None => Err(FmuError::new("the model was not built")),
        }
    }

    pub fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        let v = self.var(vr, Base::Integer)?;
        if v.causality != Causality::Output {
            return Ok(self.values.ints[vr as usize]);
        }
        self.output_ready(v)?;
        match &self.model {
            Some(Model::Gangway(g)) => Ok(g.integer(v.role)),
            _ => Err(FmuError::new(format!("{} has no value", v.name))),
        }
    }

    pub fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        let v = self.var(vr, Base::Boolean)?;
        if v.causality != Causality::Output {
            return Ok(self.values.bools[vr as usize]);
        }
        self.output_ready(v)?;
        match &self.model {
            Some(Model::Gangway(g)) => Ok(g.boolean(v.role)),
            _ => Err(FmuError::new(format!("{} has no value", v.name))),
        }
    }

    pub fn get_string(&mut self, vr: u32) -> Result<String, FmuError> {
        self.var(vr, Base::String)?;
        Ok(self.values.strings[vr as usize].clone())
    }

    pub fn enter_initialization(&mut self) -> Result<(), FmuError> {
        if self.phase != Phase::Instantiated {
            return Err(FmuError::new("initialization was entered already"));
        }
        self.phase = Phase::Initializing;
        Ok(())
    }

    /// Ends initialization: the model is built from the parameters (and
    /// any error in them is reported now, by name).
    pub fn exit_initialization(&mut self) -> Result<(), FmuError> {
        if self.phase != Phase::Initializing {
            return Err(FmuError::new("initialization was not entered"));
        }
        self.model()?;
        self.phase = Phase::Stepping;
        if let Some(Model::Gangway(g)) = &mut self.model {
            let values = self.values.clone();
            g.take_vessel_inputs(&values, None);
        }
        Ok(())
    }

    /// Advances from `t_s` by `h_s` (a whole number of the model's steps, at
    /// most [`MAX_COMMUNICATION_STEP_S`]).
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), FmuError> {
        if self.phase != Phase::Stepping {
            return Err(FmuError::new(
                "fmi2DoStep is called after initialization, before termination",
            ));
        }
        if h_s > MAX_COMMUNICATION_STEP_S {
            return Err(FmuError::new(format!(
                "communicationStepSize {h_s} s is over this FMU's maximum of {MAX_COMMUNICATION_STEP_S} s \
                 (one call runs to its end without returning: take shorter steps)"
            )));
        }
        let values = self.values.clone();
        let mut said = Vec::new();
        let result = match &mut self.model {
            Some(Model::Gangway(g)) => g.do_step(&values, t_s, h_s, &mut said),
            Some(Model::Vessel(m)) => m.do_step(t_s, h_s),
            None => Err(FmuError::new("the model was not built")),
        };
        self.messages.extend(said);
        result
    }

    /// The model's time now, s.
    pub fn time_s(&self) -> Option<f64> {
        match &self.model {
            Some(Model::Gangway(g)) => Some(g.t_s()),
            Some(Model::Vessel(m)) => Some(m.t_s()),
            None => None,
        }
    }

    pub fn terminate(&mut self) -> Result<(), FmuError> {
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// Back to the state after instantiation (the start values).
    pub fn reset(&mut self) {
        self.values = Values::starts(self.kind.variables());
        self.phase = Phase::Instantiated;
        self.model = None;
        self.built_from = None;
    }

    /// The bytes of a state taken earlier (`fmi2SerializeFMUstate`).
    pub fn serialize_snapshot(&self, s: &Snapshot) -> Result<Vec<u8>, FmuError> {
        let mut scratch = Instance::new(self.kind, &self.name, self.resources.clone());
        scratch.restore(s);
        scratch.serialize()
    }

    /// A state from bytes (`fmi2DeSerializeFMUstate`), for a later
    /// [`Self::restore`]; this instance is unchanged.
    pub fn deserialize_snapshot(&self, bytes: &[u8]) -> Result<Snapshot, FmuError> {
        let mut scratch = Instance::new(self.kind, &self.name, self.resources.clone());
        scratch.deserialize(bytes)?;
        Ok(scratch.snapshot())
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            values: self.values.clone(),
            phase: self.phase,
            model: self.model.as_ref().map(Model::snapshot),
            built_from: self.built_from.clone(),
        }
    }

    pub fn restore(&mut self, s: &Snapshot) {
        self.values = s.values.clone();
        self.phase = s.phase;
        self.model = s.model.as_ref().map(Model::snapshot);
        self.built_from = s.built_from.clone();
    }

    /// The instance's state as bytes (`fmi2SerializeFMUstate`): the values,
    /// and the model's own state (the session's checkpoint).
    pub fn serialize(&self) -> Result<Vec<u8>, FmuError> {
        let model = match &self.model {
            Some(Model::Gangway(g)) => Some(g.state_bytes()?),
            Some(Model::Vessel(m)) => Some(m.state_bytes()),
            None => None,
        };
        let state = Serialized {
            kind: self.kind.identifier().to_string(),
            values: self.values.clone(),
            stepping: self.phase == Phase::Stepping,
            built_from: self.built_from.clone(),
            model,
        };
        let mut out = STATE_MAGIC.to_vec();
        let body =
            bincode::serialize(&state).map_err(|e| FmuError::new(format!("the state could not be encoded: {e}")))?;
        out.extend(body);
        Ok(out)
    }

    /// Takes a state from [`Self::serialize`] of an instance of the same
    /// model and package; on an error the instance is unchanged.
    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<(), FmuError> {
        let body = bytes
            .strip_prefix(STATE_MAGIC.as_slice())
            .ok_or_else(|| FmuError::new("the bytes are not a serialised state of this FMU"))?;
        use bincode::Options;
        let state: Serialized = bincode::DefaultOptions::new()
            .with_fixint_encoding()
            .allow_trailing_bytes()
            .with_limit(256 << 20)
            .deserialize(body)
            .map_err(|e| FmuError::new(format!("the serialised state does not decode: {e}")))?;
        if state.kind != self.kind.identifier() {
            return Err(FmuError::new(format!(
                "the serialised state is of the {} model, not the {}",
                state.kind,
                self.kind.identifier()
            )));
        }
        let n = self.kind.variables().len();
        let sized = |v: &Values| v.reals.len() == n && v.ints.len() == n && v.bools.len() == n && v.strings.len() == n;
        if !sized(&state.values) || state.built_from.as_ref().is_some_and(|b| !sized(b)) {
            return Err(FmuError::new("the serialised state is of another build's variables"));
        }
        let mut next = Instance::new(self.kind, &self.name, self.resources.clone());
        next.values = state.built_from.clone().unwrap_or_else(|| state.values.clone());
        next.phase = Phase::Initializing;
        if let Some(bytes) = &state.model {
            next.model()?;
            match &mut next.model {
                Some(Model::Gangway(g)) => g.restore(bytes)?,
                Some(Model::Vessel(m)) => m.restore(bytes)?,
                None => {}
            }
        }
        next.values = state.values;
        next.phase = if state.stepping { Phase::Stepping } else { self.phase };
        self.values = next.values;
        self.phase = next.phase;
        self.model = next.model;
        self.built_from = next.built_from;
        Ok(())
    }
}

#[derive(serde::Serialize, serde::Deserialize)]
struct Serialized {
    kind: String,
    values: Values,
    stepping: bool,
    built_from: Option<Values>,
    model: Option<Vec<u8>>,
}
