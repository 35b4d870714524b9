//! The two models' variable tables, in value-reference order: the
//! gangway's (its inputs, the trace schema's columns as outputs, its
//! parameters) and the vessel's.

use super::variables::*;
use crate::output::trace::schema::Read;
use crate::output::trace::COLUMNS;
use crate::plant::control::{Alarm, Axis};
use crate::plant::safety::FaultKind;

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
    fn push(&mut self, name: impl Into<String>, ty: Type, causality: Causality, role: VariableRole) -> &mut Variable {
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

pub(super) fn gangway_table() -> Vec<Variable> {
    use Causality::*;
    let mut t = Table(Vec::new());
    // parameters
    t.push("scenario", Type::String, Parameter, VariableRole::Scenario)
        .describe("the scenario: a built-in name or a file under the FMU's resources/scenarios")
        .start(Start::String("amc".into()));
    t.push("controller", Type::String, Parameter, VariableRole::Controller)
        .describe("the controller preset (reference, enhanced); empty: the scenario's")
        .start(Start::String(String::new()));
    t.push("tip_mass", Type::Real, Parameter, VariableRole::TipMass)
        .unit("kg")
        .describe("live load at the tip; negative: the scenario's")
        .start(Start::Real(-1.0))
        .bounds(-1.0, crate::config::limits::TIP_MASS_KG.hi);
    t.push("force_target", Type::Real, Parameter, VariableRole::ForceTarget)
        .unit("N")
        .describe("bumper-mode contact force target F_d; negative: the scenario's")
        .start(Start::Real(-1.0))
        .bounds(-1.0, crate::config::limits::FORCE_TARGET_N.hi);
    t.push(
        "vessel_source",
        Type::Enumeration(&VESSEL_SOURCE),
        Parameter,
        VariableRole::VesselSource,
    )
    .describe("where the vessel's motion comes from")
    .start(Start::Integer(1));
    t.push(
        "vessel_acceleration",
        Type::Enumeration(&VESSEL_ACCELERATION),
        Parameter,
        VariableRole::VesselAcceleration,
    )
    .describe("where the vessel's accelerations come from when vessel_source = inputs")
    .start(Start::Integer(1));
    // inputs: the operator
    t.push(
        "command.mode",
        Type::Enumeration(&MODE_REQUEST),
        Input,
        VariableRole::ModeRequest,
    )
    .describe("the mode asked for, acted on when it changes")
    .start(Start::Integer(0));
    for (k, axis) in Axis::ALL.iter().enumerate() {
        t.push(
            format!("command.joystick[{k}]"),
            Type::Real,
            Input,
            VariableRole::Joystick(k),
        )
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
            VariableRole::TipVelocity(k),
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
        t.push(format!("command.{name}"), Type::Boolean, Input, VariableRole::Button(b))
            .describe(format!("a button: its rise to true {what}"))
            .start(Start::Boolean(false));
    }
    // inputs: the instructor's fault switches
    for (kind, axis) in faults() {
        t.push(
            format!("fault.{}{}", kind.name(), axis_suffix(axis)),
            Type::Boolean,
            Input,
            VariableRole::Fault(kind, axis),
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
            VariableRole::DriftRate(kind),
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
        [
            VariableRole::VesselDof,
            VariableRole::VesselRate,
            VariableRole::VesselAcc,
        ],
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
                t.push(name, Type::Real, Output, VariableRole::Column(i))
                    .unit(c.unit)
                    .describe(c.meaning);
            }
            (Read::Text(_), "mode") => {
                t.push(name, Type::Enumeration(&MODE), Output, VariableRole::Mode)
                    .describe("operating mode");
            }
            (Read::Text(_), "relief_open") => {
                for (k, axis) in Axis::ALL.iter().enumerate() {
                    t.push(
                        format!("{name}.{}", axis.name()),
                        Type::Boolean,
                        Output,
                        VariableRole::ReliefOpen(k),
                    )
                    .describe(format!("the {} relief valve passes flow", axis.name()));
                }
            }
            (Read::Text(_), "alarms") => {
                for a in Alarm::ALL {
                    t.push(
                        format!("{name}.{}", a.name()),
                        Type::Boolean,
                        Output,
                        VariableRole::Alarm(a),
                    )
                    .describe("the alarm is active");
                }
            }
            (Read::Text(_), "safety_state") => {
                t.push(
                    name,
                    Type::Enumeration(&SAFETY_STATE),
                    Output,
                    VariableRole::SafetyState,
                )
                .describe("the safety system's state");
            }
            (Read::Text(_), "traffic_light") => {
                t.push(
                    name,
                    Type::Enumeration(&TRAFFIC_LIGHT),
                    Output,
                    VariableRole::TrafficLight,
                )
                .describe(c.meaning);
            }
            (Read::Text(_), "warning_remaining_s") => {
                t.push(name, Type::Real, Output, VariableRole::WarningRemaining)
                    .unit("s")
                    .describe("s to the automatic lift-off while alarm counts down (0 otherwise)");
            }
            (Read::Text(_), "faults") => {
                for (kind, axis) in faults() {
                    t.push(
                        format!("{name}.{}{}", kind.name(), axis_suffix(axis)),
                        Type::Boolean,
                        Output,
                        VariableRole::FaultActive(kind, axis),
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
fn push_motion(t: &mut Table, causality: Causality, roles: [fn(usize) -> VariableRole; 3], notes: [&str; 3]) {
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

pub(super) fn vessel_table() -> Vec<Variable> {
    use Causality::*;
    let mut t = Table(Vec::new());
    let sea = crate::plant::vessel::SEA_LIMITS;
    t.push("scenario", Type::String, Parameter, VariableRole::SeaScenario)
        .describe("the scenario whose sea moves the vessel: a built-in name or a file under resources/scenarios")
        .start(Start::String("amc-irregular".into()));
    t.push(
        "motion",
        Type::Enumeration(&VESSEL_MOTION),
        Parameter,
        VariableRole::SeaMotion,
    )
    .describe("the scenario's sea, or the sea.* parameters'")
    .start(Start::Integer(1));
    t.push("sea.hs", Type::Real, Parameter, VariableRole::SeaHs)
        .unit("m")
        .describe("significant wave height (motion = irregular)")
        .start(Start::Real(2.0))
        .bounds(sea.hs_m.0, sea.hs_m.1);
    t.push("sea.tp", Type::Real, Parameter, VariableRole::SeaTp)
        .unit("s")
        .describe("peak period (motion = irregular)")
        .start(Start::Real(8.0))
        .bounds(sea.tp_s.0, sea.tp_s.1);
    t.push("sea.heading", Type::Real, Parameter, VariableRole::SeaHeading)
        .unit("deg")
        .describe("direction the waves travel towards, from the vessel's +x axis (180 = head seas)")
        .start(Start::Real(180.0))
        .bounds(
            crate::config::limits::HEADING_DEG.lo,
            crate::config::limits::HEADING_DEG.hi,
        );
    t.push("sea.gamma", Type::Real, Parameter, VariableRole::SeaGamma)
        .unit("1")
        .describe("JONSWAP peak enhancement factor")
        .start(Start::Real(3.3))
        .bounds(sea.gamma.0, sea.gamma.1);
    t.push("sea.seed", Type::Integer, Parameter, VariableRole::SeaSeed)
        .describe("seed of the random phases: the same seed gives the same sea")
        .start(Start::Integer(0))
        .bounds(0.0, i32::MAX as f64);
    push_motion(
        &mut t,
        Output,
        [VariableRole::OutDof, VariableRole::OutRate, VariableRole::OutAcc],
        ["", "", ""],
    );
    t.push("wave.elevation", Type::Real, Output, VariableRole::WaveElevation)
        .unit("m")
        .describe("sea-surface elevation at the vessel's origin");
    t.0
}
