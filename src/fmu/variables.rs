//! The FMUs' variables: one table per model, each variable with its value
//! reference, its FMI type, causality, unit, description and start value.
//! The gangway's outputs are the trace schema's columns ([`COLUMNS`]): every
//! numeric column with its unit and meaning, each text column as the
//! enumeration or the flags it writes. The model description, the instance's
//! getters and setters, and the book's variable table are all made from it.

use crate::output::trace::schema::Read;
use crate::output::trace::COLUMNS;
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
pub enum Role {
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
    pub role: Role,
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

/// The six DOFs in the model docs' order and units.
pub const DOF_NAMES: [(&str, &str); 6] = [
    ("surge", "m"),
    ("sway", "m"),
    ("heave", "m"),
    ("roll", "rad"),
    ("pitch", "rad"),
    ("yaw", "rad"),
];

/// The structured name of each trace column, in the schema's order.
pub const COLUMN_NAMES: [(&str, &str); 40] = [
    ("t_s", "session.t"),
    ("slew_rad", "slew.angle"),
    ("luff_rad", "luff.angle"),
    ("telescope_m", "telescope.extension"),
    ("slew_rate_rad_s", "slew.rate"),
    ("luff_rate_rad_s", "luff.rate"),
    ("telescope_rate_m_s", "telescope.rate"),
    ("motor_speed_rad_s", "slew.motor_speed"),
    ("luff_cyl_len_m", "luff.cylinder_length"),
    ("luff_cyl_vel_m_s", "luff.cylinder_speed"),
    ("tele_cyl_len_m", "telescope.cylinder_length"),
    ("tele_cyl_vel_m_s", "telescope.cylinder_speed"),
    ("p_pump_pa", "hpu.p_pump"),
    ("p_slew_a_pa", "slew.p_a"),
    ("p_slew_b_pa", "slew.p_b"),
    ("p_luff_a_pa", "luff.p_head"),
    ("p_luff_b_pa", "luff.p_rod"),
    ("p_tele_a_pa", "telescope.p_head"),
    ("p_tele_b_pa", "telescope.p_rod"),
    ("u_slew", "slew.u"),
    ("u_luff", "luff.u"),
    ("u_tele", "telescope.u"),
    ("ship_x_m", "ship.surge"),
    ("ship_y_m", "ship.sway"),
    ("ship_z_m", "ship.heave"),
    ("ship_roll_rad", "ship.roll"),
    ("ship_pitch_rad", "ship.pitch"),
    ("ship_yaw_rad", "ship.yaw"),
    ("tip_x_m", "tip.x"),
    ("tip_y_m", "tip.y"),
    ("tip_z_m", "tip.z"),
    ("contact_force_n", "bumper.force"),
    ("mode", "control.mode"),
    ("min_pressure_pa", "hydraulics.p_min"),
    ("relief_open", "relief_open"),
    ("alarms", "alarm"),
    ("safety_state", "safety.state"),
    ("traffic_light", "safety.light"),
    ("warning_remaining_s", "safety.warning_remaining"),
    ("faults", "fault_active"),
];

/// The bounds of the vessel inputs: a pose within a kilometre and half a
/// turn, rates and accelerations far beyond any vessel's (a value past them
/// is a broken master, not a sea).
const DOF_BOUND: [f64; 2] = [1e3, std::f64::consts::PI];
const RATE_BOUND: f64 = 100.0;
const ACC_BOUND: f64 = 1e3;

struct Table(Vec<Variable>);

impl Table {
    fn push(&mut self, name: impl Into<String>, ty: Type, causality: Causality, role: Role) -> &mut Variable {
        let vr = self.0.len() as u32;
        self.0.push(Variable {
            vr,
            name: name.into(),
            ty,
            causality,
            unit: None,
            description: String::new(),
            start: None,
            min: None,
            max: None,
            role,
        });
        self.0.last_mut().expect("just pushed")
    }
}

impl Variable {
    fn unit(&mut self, u: &'static str) -> &mut Self {
        self.unit = Some(u);
        self
    }
    fn describe(&mut self, d: impl Into<String>) -> &mut Self {
        self.description = d.into();
        self
    }
    fn start(&mut self, s: Start) -> &mut Self {
        self.start = Some(s);
        self
    }
    fn bounds(&mut self, min: f64, max: f64) -> &mut Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }
}

fn axis_suffix(axis: Option<Axis>) -> String {
    axis.map_or(String::new(), |a| format!(".{}", a.name()))
}

fn faults() -> impl Iterator<Item = (FaultKind, Option<Axis>)> {
    FaultKind::ALL.into_iter().flat_map(|kind| {
        let axes: Vec<Option<Axis>> = if kind.needs_axis() {
            Axis::ALL.into_iter().map(Some).collect()
        } else {
            vec![None]
        };
        axes.into_iter().map(move |a| (kind, a))
    })
}

fn gangway_table() -> Vec<Variable> {
    use Causality::*;
    let mut t = Table(Vec::new());
    // parameters
    t.push("scenario", Type::String, Parameter, Role::Scenario)
        .describe("the scenario: a built-in name or a file under the FMU's resources/scenarios")
        .start(Start::String("amc".into()));
    t.push("controller", Type::String, Parameter, Role::Controller)
        .describe("the controller preset (reference, enhanced); empty: the scenario's")
        .start(Start::String(String::new()));
    t.push("tip_mass", Type::Real, Parameter, Role::TipMass)
        .unit("kg")
        .describe("live load at the tip; negative: the scenario's")
        .start(Start::Real(-1.0))
        .bounds(-1.0, crate::config::limits::TIP_MASS_KG.hi);
    t.push("force_target", Type::Real, Parameter, Role::ForceTarget)
        .unit("N")
        .describe("bumper-mode contact force target F_d; negative: the scenario's")
        .start(Start::Real(-1.0))
        .bounds(-1.0, crate::config::limits::FORCE_TARGET_N.hi);
    t.push(
        "vessel_source",
        Type::Enumeration(&VESSEL_SOURCE),
        Parameter,
        Role::VesselSource,
    )
    .describe("where the vessel's motion comes from")
    .start(Start::Integer(1));
    t.push(
        "vessel_acceleration",
        Type::Enumeration(&VESSEL_ACCELERATION),
        Parameter,
        Role::VesselAcceleration,
    )
    .describe("where the vessel's accelerations come from when vessel_source = inputs")
    .start(Start::Integer(1));
    // inputs: the operator
    t.push(
        "command.mode",
        Type::Enumeration(&MODE_REQUEST),
        Input,
        Role::ModeRequest,
    )
    .describe("the mode asked for, acted on when it changes")
    .start(Start::Integer(0));
    for (k, axis) in Axis::ALL.iter().enumerate() {
        t.push(format!("command.joystick[{k}]"), Type::Real, Input, Role::Joystick(k))
            .unit("1")
            .describe(format!(
                "joystick axis {} in [-1, 1] (joint mode: its valve; AMC: the tip target's velocity)",
                axis.name()
            ))
            .start(Start::Real(0.0))
            .bounds(crate::config::limits::JOYSTICK.lo, crate::config::limits::JOYSTICK.hi);
    }
    for k in 0..3 {
        t.push(
            format!("command.tip_velocity[{k}]"),
            Type::Real,
            Input,
            Role::TipVelocity(k),
        )
        .unit("m/s")
        .describe(format!(
            "the tip target's world velocity, {} component (AMC and bumper mode; within the controller's speed limit)",
            ["x", "y", "z"][k]
        ))
        .start(Start::Real(0.0))
        .bounds(
            crate::config::limits::TIP_VELOCITY_M_S.lo,
            crate::config::limits::TIP_VELOCITY_M_S.hi,
        );
    }
    for (b, name, what) in [
        (Button::Engage, "engage", "engages motion compensation (AMC)"),
        (Button::Acknowledge, "acknowledge", "acknowledges the alarms"),
        (
            Button::ExtendCountdown,
            "extend_countdown",
            "extends the lift-off countdown, once",
        ),
        (Button::LiftOff, "lift_off", "lifts off now"),
        (Button::EStop, "estop", "presses the E-stop"),
        (
            Button::SafetyReset,
            "safety_reset",
            "resets a finished lift-off or an E-stop",
        ),
    ] {
        t.push(format!("command.{name}"), Type::Boolean, Input, Role::Button(b))
            .describe(format!("a button: its rise to true {what}"))
            .start(Start::Boolean(false));
    }
    // inputs: the instructor's fault switches
    for (kind, axis) in faults() {
        t.push(
            format!("fault.{}{}", kind.name(), axis_suffix(axis)),
            Type::Boolean,
            Input,
            Role::Fault(kind, axis),
        )
        .describe("fault switch: true injects the fault, false clears it")
        .start(Start::Boolean(false));
    }
    for (kind, start) in [(FaultKind::MruDrift, 0.02), (FaultKind::LoadCellDrift, 200.0)] {
        let Some(range) = kind.rate_range() else { continue };
        t.push(
            format!("fault.{}.rate", kind.name()),
            Type::Real,
            Input,
            Role::DriftRate(kind),
        )
        .unit(range.unit)
        .describe("growth rate of the drift, taken when its switch turns on")
        .start(Start::Real(start))
        .bounds(range.lo, range.hi);
    }
    // inputs: the vessel
    push_motion(
        &mut t,
        Input,
        [Role::VesselDof, Role::VesselRate, Role::VesselAcc],
        [
            " (used when vessel_source = inputs)",
            "",
            " (used when vessel_acceleration = inputs)",
        ],
    );
    // outputs: the trace's columns
    for (i, c) in COLUMNS.iter().enumerate() {
        let name = COLUMN_NAMES[i].1;
        match (c.read, c.name) {
            (Read::Number(_), _) => {
                t.push(name, Type::Real, Output, Role::Column(i))
                    .unit(c.unit)
                    .describe(c.meaning);
            }
            (Read::Text(_), "mode") => {
                t.push(name, Type::Enumeration(&MODE), Output, Role::Mode)
                    .describe("operating mode");
            }
            (Read::Text(_), "relief_open") => {
                for (k, axis) in Axis::ALL.iter().enumerate() {
                    t.push(
                        format!("{name}.{}", axis.name()),
                        Type::Boolean,
                        Output,
                        Role::ReliefOpen(k),
                    )
                    .describe(format!("the {} relief valve passes flow", axis.name()));
                }
            }
            (Read::Text(_), "alarms") => {
                for a in Alarm::ALL {
                    t.push(format!("{name}.{}", a.name()), Type::Boolean, Output, Role::Alarm(a))
                        .describe("the alarm is active");
                }
            }
            (Read::Text(_), "safety_state") => {
                t.push(name, Type::Enumeration(&SAFETY_STATE), Output, Role::SafetyState)
                    .describe("the safety system's state");
            }
            (Read::Text(_), "traffic_light") => {
                t.push(name, Type::Enumeration(&TRAFFIC_LIGHT), Output, Role::TrafficLight)
                    .describe(c.meaning);
            }
            (Read::Text(_), "warning_remaining_s") => {
                t.push(name, Type::Real, Output, Role::WarningRemaining)
                    .unit("s")
                    .describe("s to the automatic lift-off while alarm counts down (0 otherwise)");
            }
            (Read::Text(_), "faults") => {
                for (kind, axis) in faults() {
                    t.push(
                        format!("{name}.{}{}", kind.name(), axis_suffix(axis)),
                        Type::Boolean,
                        Output,
                        Role::FaultActive(kind, axis),
                    )
                    .describe("the fault is in effect");
                }
            }
            (Read::Text(_), other) => unreachable!("the trace's text column {other} has no FMU output"),
        }
    }
    t.0
}

fn rate_unit(unit: &str) -> &'static str {
    if unit == "m" {
        "m/s"
    } else {
        "rad/s"
    }
}

fn acc_unit(unit: &str) -> &'static str {
    if unit == "m" {
        "m/s2"
    } else {
        "rad/s2"
    }
}

/// The vessel's motion at its origin: `vessel.dof[k]`, `vessel.dof_rate[k]`
/// and `vessel.dof_acc[k]` (inputs with start 0 and bounds, or outputs),
/// each description followed by its `notes` entry.
fn push_motion(t: &mut Table, causality: Causality, roles: [fn(usize) -> Role; 3], notes: [&str; 3]) {
    for (d, prefix) in ["dof", "dof_rate", "dof_acc"].into_iter().enumerate() {
        for (k, (dof, unit)) in DOF_NAMES.iter().enumerate() {
            let (unit, what, bound) = match d {
                0 => (*unit, format!("vessel {dof} at its origin {{0}}"), DOF_BOUND[k / 3]),
                1 => (rate_unit(unit), format!("rate of vessel {dof}"), RATE_BOUND),
                _ => (acc_unit(unit), format!("acceleration of vessel {dof}"), ACC_BOUND),
            };
            let v = t
                .push(format!("vessel.{prefix}[{k}]"), Type::Real, causality, roles[d](k))
                .unit(unit)
                .describe(format!("{what}{}", notes[d]));
            if causality == Causality::Input {
                v.start(Start::Real(0.0)).bounds(-bound, bound);
            }
        }
    }
}

fn vessel_table() -> Vec<Variable> {
    use Causality::*;
    let mut t = Table(Vec::new());
    let sea = crate::plant::vessel::SEA_LIMITS;
    t.push("scenario", Type::String, Parameter, Role::SeaScenario)
        .describe("the scenario whose sea moves the vessel: a built-in name or a file under resources/scenarios")
        .start(Start::String("amc-irregular".into()));
    t.push("motion", Type::Enumeration(&VESSEL_MOTION), Parameter, Role::SeaMotion)
        .describe("the scenario's sea, or the sea.* parameters'")
        .start(Start::Integer(1));
    t.push("sea.hs", Type::Real, Parameter, Role::SeaHs)
        .unit("m")
        .describe("significant wave height (motion = irregular)")
        .start(Start::Real(2.0))
        .bounds(sea.hs_m.0, sea.hs_m.1);
    t.push("sea.tp", Type::Real, Parameter, Role::SeaTp)
        .unit("s")
        .describe("peak period (motion = irregular)")
        .start(Start::Real(8.0))
        .bounds(sea.tp_s.0, sea.tp_s.1);
    t.push("sea.heading", Type::Real, Parameter, Role::SeaHeading)
        .unit("deg")
        .describe("direction the waves travel towards, from the vessel's +x axis (180 = head seas)")
        .start(Start::Real(180.0))
        .bounds(
            crate::config::limits::HEADING_DEG.lo,
            crate::config::limits::HEADING_DEG.hi,
        );
    t.push("sea.gamma", Type::Real, Parameter, Role::SeaGamma)
        .unit("1")
        .describe("JONSWAP peak enhancement factor")
        .start(Start::Real(3.3))
        .bounds(sea.gamma.0, sea.gamma.1);
    t.push("sea.seed", Type::Integer, Parameter, Role::SeaSeed)
        .describe("seed of the random phases: the same seed gives the same sea")
        .start(Start::Integer(0))
        .bounds(0.0, i32::MAX as f64);
    push_motion(
        &mut t,
        Output,
        [Role::OutDof, Role::OutRate, Role::OutAcc],
        ["", "", ""],
    );
    t.push("wave.elevation", Type::Real, Output, Role::WaveElevation)
        .unit("m")
        .describe("sea-surface elevation at the vessel's origin");
    t.0
}

/// The value reference of the variable with `role` in `vars`.
pub fn index_of(vars: &[Variable], role: Role) -> usize {
    vars.iter()
        .position(|v| v.role == role)
        .expect("every role a model reads is in its table")
}

/// The gangway model's variables, value reference = index.
pub fn gangway() -> &'static [Variable] {
    static T: OnceLock<Vec<Variable>> = OnceLock::new();
    T.get_or_init(gangway_table)
}

/// The vessel model's variables, value reference = index.
pub fn vessel() -> &'static [Variable] {
    static T: OnceLock<Vec<Variable>> = OnceLock::new();
    T.get_or_init(vessel_table)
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
