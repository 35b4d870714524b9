//! The FMUs' variables: one table per model, each variable with its value
//! reference, its FMI type, causality, unit, description and start value.
//! The gangway's outputs are the trace schema's columns ([`COLUMNS`](crate::output::trace::COLUMNS)): every
//! numeric column with its unit and meaning, each text column as the
//! enumeration or the flags it writes. The model description, the instance's
//! getters and setters, and the book's variable table are all made from it.

use crate::plant::control::{Alarm, Axis, Mode};
use crate::plant::safety::{FaultKind, SafetyState, TrafficLight};
use std::sync::OnceLock;

/// An FMI 2.0 base type (an enumeration is read and set as an Integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration(&'static Enum),
}

impl Type {
    /// The base type the `fmi2Get…`/`fmi2Set…` functions use.
    pub fn base(self) -> Base {
        match self {
            Type::Real => Base::Real,
            Type::Integer | Type::Enumeration(_) => Base::Integer,
            Type::Boolean => Base::Boolean,
            Type::String => Base::String,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Base {
    Real,
    Integer,
    Boolean,
    String,
}

impl Base {
    pub fn name(self) -> &'static str {
        match self {
            Base::Real => "Real",
            Base::Integer => "Integer",
            Base::Boolean => "Boolean",
            Base::String => "String",
        }
    }
}

/// An enumeration type of the model description: its items are numbered
/// from `first`.
#[derive(Debug, PartialEq, Eq)]
pub struct Enum {
    pub name: &'static str,
    pub first: i32,
    pub items: &'static [(&'static str, &'static str)],
}

impl Enum {
    /// The item's value (`None`: not an item).
    pub fn value_of(&self, item: &str) -> Option<i32> {
        self.items
            .iter()
            .position(|(n, _)| *n == item)
            .map(|k| self.first + k as i32)
    }
    /// Its values and items: `1 = internal, 2 = inputs`.
    pub fn listing(&self) -> String {
        self.items
            .iter()
            .enumerate()
            .map(|(k, (n, _))| format!("{} = {n}", self.first + k as i32))
            .collect::<Vec<_>>()
            .join(", ")
    }
    /// The item of `value` (`None`: out of range).
    pub fn item(&self, value: i32) -> Option<&'static str> {
        let k = value.checked_sub(self.first)?;
        usize::try_from(k).ok().and_then(|k| self.items.get(k)).map(|(n, _)| *n)
    }
}

pub static MODE: Enum = Enum {
    name: "Mode",
    first: 1,
    items: &[
        ("joint", "each joystick axis drives one valve"),
        ("amc", "active motion compensation: the tip held still in the world"),
        ("bumper", "AMC with a constant contact force on the platform"),
    ],
};

pub static MODE_REQUEST: Enum = Enum {
    name: "ModeRequest",
    first: 0,
    items: &[
        ("none", "no request: the mode stays as it is"),
        ("joint", "joint mode"),
        ("amc", "active motion compensation"),
        ("bumper", "bumper mode (the tip within the engage distance of the face)"),
    ],
};

pub static SAFETY_STATE: Enum = Enum {
    name: "SafetyState",
    first: 1,
    items: &[
        ("normal", "green: people may cross"),
        ("prealarm", "yellow: finish crossing, no new crossings"),
        ("alarm", "red: clear the gangway, the countdown to the lift-off runs"),
        ("lift_off", "the tip lifts clear and the telescope retracts"),
        ("estop", "valves centred, nothing moves"),
    ],
};

pub static TRAFFIC_LIGHT: Enum = Enum {
    name: "TrafficLight",
    first: 1,
    items: &[("green", "green"), ("yellow", "yellow"), ("red", "red")],
};

pub static VESSEL_SOURCE: Enum = Enum {
    name: "VesselSource",
    first: 1,
    items: &[
        ("internal", "the scenario's own sea"),
        ("inputs", "the vessel.dof inputs, held over each communication step"),
    ],
};

pub static VESSEL_ACCELERATION: Enum = Enum {
    name: "VesselAcceleration",
    first: 1,
    items: &[
        ("inputs", "the vessel.dof_acc inputs"),
        (
            "from_rates",
            "the vessel.dof_rate inputs differenced over the communication step",
        ),
    ],
};

pub static VESSEL_MOTION: Enum = Enum {
    name: "VesselMotionSource",
    first: 1,
    items: &[
        ("scenario", "the sea of the scenario parameter"),
        ("irregular", "a JONSWAP sea from the sea.* parameters"),
    ],
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// The operator's buttons, acted on when their input rises to true.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Button {
    Engage,
    Acknowledge,
    ExtendCountdown,
    LiftOff,
    EStop,
    SafetyReset,
}

/// What a variable is in the instance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VariableRole {
    // gangway parameters
    Scenario,
    Controller,
    TipMass,
    ForceTarget,
    VesselSource,
    VesselAcceleration,
    // gangway inputs
    ModeRequest,
    Joystick(usize),
    TipVelocity(usize),
    Button(Button),
    Fault(FaultKind, Option<Axis>),
    DriftRate(FaultKind),
    VesselDof(usize),
    VesselRate(usize),
    VesselAcc(usize),
    // gangway outputs
    Column(usize),
    Mode,
    ReliefOpen(usize),
    Alarm(Alarm),
    SafetyState,
    TrafficLight,
    WarningRemaining,
    FaultActive(FaultKind, Option<Axis>),
    // vessel parameters
    SeaScenario,
    SeaMotion,
    SeaHs,
    SeaTp,
    SeaHeading,
    SeaGamma,
    SeaSeed,
    // vessel outputs
    OutDof(usize),
    OutRate(usize),
    OutAcc(usize),
    WaveElevation,
}

/// A start value.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// One model variable.
#[derive(Debug, Clone)]
pub struct Variable {
    pub vr: u32,
    pub name: String,
    pub ty: Type,
    pub causality: Causality,
    pub unit: Option<&'static str>,
    pub description: String,
    /// Inputs and parameters have one; outputs are calculated.
    pub start: Option<Start>,
    /// Bounds a value set must keep (Reals and Integers).
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub role: VariableRole,
}

impl Variable {
    /// Its description; an enumerated Integer's lists its values.
    pub fn described(&self) -> String {
        match self.ty {
            Type::Enumeration(e) => format!("{}: {}", self.description, e.listing()),
            _ => self.description.clone(),
        }
    }

    /// FMI 2.0's `variability`.
    pub fn variability(&self) -> &'static str {
        match (self.causality, self.ty) {
            (Causality::Parameter, _) => "fixed",
            (_, Type::Real) => "continuous",
            _ => "discrete",
        }
    }
}

/// The value reference of the variable with `role` in `vars`.
pub fn index_of(vars: &[Variable], role: VariableRole) -> usize {
    vars.iter()
        .position(|v| v.role == role)
        .expect("every role a model reads is in its table")
}

/// The gangway model's variables, value reference = index.
pub fn gangway() -> &'static [Variable] {
    static T: OnceLock<Vec<Variable>> = OnceLock::new();
    T.get_or_init(super::tables::gangway_table)
}

/// The vessel model's variables, value reference = index.
pub fn vessel() -> &'static [Variable] {
    static T: OnceLock<Vec<Variable>> = OnceLock::new();
    T.get_or_init(super::tables::vessel_table)
}

/// The book's variable table of a model (Markdown, `docs/src/user/fmu.md`),
/// one row per variable in value-reference order.
pub fn markdown_table(vars: &[Variable]) -> String {
    let mut t = String::from(
        "| name | causality | type | unit | start | range | description |\n|---|---|---|---|---|---|---|\n",
    );
    for v in vars {
        let ty = match v.ty {
            Type::Enumeration(_) => "Integer",
            other => other.base().name(),
        };
        let start = match &v.start {
            Some(Start::Real(x)) => format!("{x}"),
            Some(Start::Integer(x)) => format!("{x}"),
            Some(Start::Boolean(x)) => format!("{x}"),
            Some(Start::String(x)) if x.is_empty() => "\"\"".into(),
            Some(Start::String(x)) => format!("`{x}`"),
            None => String::new(),
        };
        let what = v.described();
        // the bounds an FMU checks a set value against (`min`, `max`)
        let range = match (v.min, v.max) {
            (Some(lo), Some(hi)) => format!("[{lo}, {hi}]"),
            _ => String::new(),
        };
        t.push_str(&format!(
            "| `{}` | {} | {ty} | {} | {start} | {range} | {} |\n",
            v.name,
            v.causality.name(),
            v.unit.unwrap_or(""),
            what.replace('|', "\\|")
        ));
    }
    t
}

/// The safety state's enumeration value.
pub fn safety_state_value(s: SafetyState) -> i32 {
    SAFETY_STATE.value_of(s.name()).unwrap_or(0)
}

/// The traffic light's enumeration value.
pub fn light_value(l: TrafficLight) -> i32 {
    TRAFFIC_LIGHT.value_of(l.name()).unwrap_or(0)
}

/// The mode's enumeration value.
pub fn mode_value(m: Mode) -> i32 {
    MODE.value_of(m.name()).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::tables::COLUMN_NAMES;
    use crate::output::trace::COLUMNS;

    #[test]
    fn every_trace_column_is_an_output_under_its_structured_name() {
        for (c, (col, _)) in COLUMNS.iter().zip(COLUMN_NAMES) {
            assert_eq!(c.name, col, "the structured names follow the schema's order");
        }
        let vars = gangway();
        for (i, c) in COLUMNS.iter().enumerate() {
            let stem = COLUMN_NAMES[i].1;
            let n = vars
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .filter(|v| v.name == stem || v.name.starts_with(&format!("{stem}.")))
                .count();
            assert!(n >= 1, "{} has no output", c.name);
        }
    }

    #[test]
    fn names_are_unique_and_references_are_indices() {
        for vars in [gangway(), vessel()] {
            for (k, v) in vars.iter().enumerate() {
                assert_eq!(v.vr as usize, k);
                assert!(vars[..k].iter().all(|o| o.name != v.name), "{} twice", v.name);
                assert_eq!(v.start.is_some(), v.causality != Causality::Output, "{}", v.name);
            }
        }
    }

    #[test]
    fn the_enumerations_name_the_models_own_states() {
        for m in Mode::ALL {
            assert_eq!(MODE.item(mode_value(m)), Some(m.name()));
        }
        for s in SafetyState::ALL {
            assert_eq!(SAFETY_STATE.item(safety_state_value(s)), Some(s.name()));
        }
        assert_eq!(MODE_REQUEST.item(0), Some("none"));
        assert_eq!(MODE_REQUEST.item(4), None);
        assert_eq!(MODE_REQUEST.item(-1), None);
    }
}
