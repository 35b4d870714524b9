//! [`Action`]: every input that reaches the plant, from an operator, an
//! instructor or a scenario's timeline. A session is its scenario plus the
//! actions it received, each at its step.

pub use crate::plant::control::Axis;
use crate::plant::control::{ControlError, Mode, ModeRefusal, PresetParams};
use crate::plant::safety::{Fault, FaultKind, SafetyRefusal};
use thiserror::Error;

/// An input to a [`super::Session`]. Its serde form is a recording's
/// (`{"joystick": [0.0, 0.2, 0.0]}`, `"acknowledge"`, …).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Action {
    /// All three joystick axes in [−1, 1] (joint mode: valves; AMC/bumper: the
    /// tip target's velocity as a fraction of the speed limit).
    Joystick([f64; 3]),
    /// One joystick axis in [−1, 1]; the others keep their values.
    JoystickAxis {
        axis: Axis,
        value: f64,
    },
    /// The tip target's world velocity, m/s (AMC and bumper mode; bounded by
    /// the controller's speed limit).
    TipVelocity([f64; 3]),
    RequestMode(Mode),
    /// Switch gain preset (the loops keep their state).
    SetPreset(String),
    /// Live gains.
    SetGains(Box<PresetParams>),
    /// Bumper-mode force target F_d, N (held within [`FORCE_TARGET_RANGE_N`]).
    SetForceTarget(f64),
    /// The instructor injects a fault now.
    InjectFault(Fault),
    /// The instructor clears a fault.
    ClearFault {
        kind: FaultKind,
        axis: Option<Axis>,
    },
    /// The sea's Hs, m, and optionally a new peak period and heading, reached
    /// over `ramp_s` (an irregular sea only).
    SetSeaState {
        hs_m: f64,
        tp_s: Option<f64>,
        heading_deg: Option<f64>,
        ramp_s: f64,
    },
    /// The operator acknowledges the alarms (the horn stops).
    Acknowledge,
    /// The operator extends the countdown, once.
    ExtendCountdown,
    /// The operator lifts off now.
    LiftOff,
    /// The E-stop button.
    EStop,
    /// Back to normal after a finished lift-off or an E-stop.
    SafetyReset,
    /// The instructor's note at this moment, for the debrief (changes nothing
    /// in the plant; kept in the recording and shown in the report).
    InstructorNote(String),
    /// The operator's input device went (`connected: false`: the joystick is
    /// centred and the operator-input alarm stands) or came back.
    OperatorInput {
        connected: bool,
        device: String,
    },
    /// The deck crew's "clear to land": the walkway and the landing zone are
    /// clear (changes nothing in the plant; a team exercise scores bumper
    /// mode engaged before it as unsafe).
    ClearToLand,
    /// A team seat was taken (`taken`) or left, by whom: for the debrief
    /// (changes nothing in the plant).
    Seat {
        seat: String,
        by: String,
        taken: bool,
    },
}

/// The force targets an operator can set, N: from a light touch to twice the
/// contact parameters' rated force.
pub const FORCE_TARGET_RANGE_N: (f64, f64) = (
    crate::config::limits::FORCE_TARGET_N.lo,
    crate::config::limits::FORCE_TARGET_N.hi,
);

/// Why an action was refused (nothing changed).
#[derive(Debug, Error, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Refusal {
    #[error(transparent)]
    Mode(#[from] ModeRefusal),
    #[error(transparent)]
    Preset(#[from] ControlError),
    #[error(transparent)]
    Safety(#[from] SafetyRefusal),
    #[error("no fault {0} is active to clear")]
    NoSuchFault(String),
    #[error("sea state refused: {0}")]
    Sea(#[source] crate::config::validate::Invalid),
    #[error("sea state refused: {0}")]
    SeaModel(String),
    #[error("gains refused: {0}")]
    Gains(#[source] crate::config::validate::Invalid),
    /// Last, so that the refusals in older checkpoints decode as they were.
    #[error("fault {0} refused: the vessel is not on station keeping")]
    NoStation(String),
}

/// A refusal and when it happened.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimedRefusal {
    pub t_s: f64,
    pub refusal: Refusal,
}

impl std::fmt::Display for TimedRefusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "t = {:.3} s: {}", self.t_s, self.refusal)
    }
}

/// An action as a session received it: its step index and time.
#[derive(Debug, Clone, PartialEq)]
pub struct AppliedAction {
    pub step: u64,
    pub t_s: f64,
    pub action: Action,
    pub outcome: Result<(), Refusal>,
    /// From an operator or instructor (not the scenario's own timeline, which
    /// a replay rebuilds from the scenario).
    pub live: bool,
}
