//! What the safety system can raise: the operating envelope's quantities and
//! the fault detectors, each from the control system's own sensors.

use crate::control::Axis;
use serde::Serialize;

/// How serious a condition is. `Action` is past the action limit: the alarm
/// cannot be extended and its countdown runs to the lift-off even if the
/// value comes back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    Prealarm,
    Alarm,
    Action,
}

impl Level {
    pub fn name(self) -> &'static str {
        match self {
            Level::Prealarm => "prealarm",
            Level::Alarm => "alarm",
            Level::Action => "action",
        }
    }
}

/// One condition the safety system watches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
pub enum Cond {
    TelescopeStroke,
    LuffAngle,
    SlewDeviation,
    ContactForce,
    ValveSaturation,
    TipExcursion,
    SeaState,
    AccumulatorLow,
    /// MRU 1 invalid (status flag) or stale (frozen values): MRU 2 holds.
    MruLost,
    /// MRU 1 and MRU 2 disagree: the system cannot tell which is right.
    MruDisagree,
    /// The load cell disagrees with the bumper's measured deflection.
    LoadCell,
    /// The landed switch says landed with the bumper off the face.
    Landed,
    PumpStopped,
    Valve(Axis),
    TelescopeStalled,
    EstopFailed,
}

impl Cond {
    pub const COUNT: usize = 18;
    pub const ALL: [Cond; Cond::COUNT] = [
        Cond::TelescopeStroke,
        Cond::LuffAngle,
        Cond::SlewDeviation,
        Cond::ContactForce,
        Cond::ValveSaturation,
        Cond::TipExcursion,
        Cond::SeaState,
        Cond::AccumulatorLow,
        Cond::MruLost,
        Cond::MruDisagree,
        Cond::LoadCell,
        Cond::Landed,
        Cond::PumpStopped,
        Cond::Valve(Axis::Slew),
        Cond::Valve(Axis::Luff),
        Cond::Valve(Axis::Telescope),
        Cond::TelescopeStalled,
        Cond::EstopFailed,
    ];

    pub fn index(self) -> usize {
        Cond::ALL.iter().position(|c| *c == self).unwrap_or(0)
    }

    /// The name in the alarm log.
    pub fn name(self) -> &'static str {
        match self {
            Cond::TelescopeStroke => "telescope_stroke",
            Cond::LuffAngle => "luff_angle",
            Cond::SlewDeviation => "slew_deviation",
            Cond::ContactForce => "contact_force",
            Cond::ValveSaturation => "valve_saturation",
            Cond::TipExcursion => "tip_excursion",
            Cond::SeaState => "sea_state",
            Cond::AccumulatorLow => "accumulator_low",
            Cond::MruLost => "mru1_lost",
            Cond::MruDisagree => "mru_disagree",
            Cond::LoadCell => "load_cell_implausible",
            Cond::Landed => "landed_implausible",
            Cond::PumpStopped => "pump_stopped",
            Cond::Valve(Axis::Slew) => "valve_slew_not_following",
            Cond::Valve(Axis::Luff) => "valve_luff_not_following",
            Cond::Valve(Axis::Telescope) => "valve_telescope_not_following",
            Cond::TelescopeStalled => "telescope_stalled",
            Cond::EstopFailed => "estop_failed",
        }
    }

    /// What the operator reads.
    pub fn text(self) -> &'static str {
        match self {
            Cond::TelescopeStroke => "telescope stroke usage high",
            Cond::LuffAngle => "luff angle near its limit",
            Cond::SlewDeviation => "slew off its set point",
            Cond::ContactForce => "bumper force high",
            Cond::ValveSaturation => "compensation saturated: a valve at full opening",
            Cond::TipExcursion => "tip off its target",
            Cond::SeaState => "sea state above the in-service limit",
            Cond::AccumulatorLow => "emergency accumulator pressure low",
            Cond::MruLost => "MRU 1 failed (no status or frozen data): MRU 2 holding",
            Cond::MruDisagree => "MRU 1 and MRU 2 disagree",
            Cond::LoadCell => "load cell disagrees with the bumper deflection",
            Cond::Landed => "landed signal without contact",
            Cond::PumpStopped => "pump stopped: running on the emergency accumulator",
            Cond::Valve(Axis::Slew) => "slew valve not following its command",
            Cond::Valve(Axis::Luff) => "luff valve not following its command",
            Cond::Valve(Axis::Telescope) => "telescope valve not following its command",
            Cond::TelescopeStalled => "telescope not moving when commanded",
            Cond::EstopFailed => "E-stop pressed but the valves are still live",
        }
    }
}

/// What the sensors and the controller read at one control cycle, as the
/// safety system takes it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Readings {
    pub t_s: f64,
    /// Whether AMC or bumper mode is compensating.
    pub compensating: bool,
    /// Stroke and luff used from mid-range (1 = at the end stop), and their rates per s.
    pub telescope_usage: f64,
    pub telescope_usage_rate: f64,
    pub luff_usage: f64,
    pub luff_usage_rate: f64,
    /// Slew from its AMC set point, deg (`None` outside AMC).
    pub slew_deviation_deg: Option<f64>,
    /// Load cell, N, and its rate, N/s.
    pub force_n: f64,
    pub force_rate_n_s: f64,
    /// Longest time a valve has been at ≥ 98 %, s (compensating only).
    pub valve_saturated_s: f64,
    /// Tip from its target, m (`None` outside AMC).
    pub tip_excursion_m: Option<f64>,
    pub hs_m: Option<f64>,
    pub accumulator_bar: f64,
    /// MRU 1: status flag good and values not frozen.
    pub mru1_ok: bool,
    /// MRU 1 and MRU 2 disagree beyond the limit.
    pub mru_disagree: bool,
    /// Load cell minus the force the bumper's deflection implies, N (`None`
    /// when no platform is known).
    pub load_cell_error_n: Option<f64>,
    /// Landed switch, and the bumper's gap to the face, m (negative: pressed in).
    pub landed: bool,
    pub gap_m: Option<f64>,
    /// Pump motor running (the starter's feedback contact).
    pub pump_running: bool,
    /// Valve commands and spool feedback, and the telescope's rate, m/s.
    pub valve_command: [f64; 3],
    pub spool_feedback: [f64; 3],
    pub telescope_rate_m_s: f64,
}

/// A hard limit ahead: an end stop or the force limit within the horizon.
pub fn hard_limit(r: &Readings, horizon_s: f64, force_limit_n: f64) -> Option<&'static str> {
    let ahead = |v: f64, rate: f64| v + rate.max(0.0) * horizon_s;
    if r.compensating && ahead(r.telescope_usage, r.telescope_usage_rate) >= 1.0 {
        return Some("telescope end stop within the horizon");
    }
    if r.compensating && ahead(r.luff_usage, r.luff_usage_rate) >= 1.0 {
        return Some("luff end stop within the horizon");
    }
    if ahead(r.force_n, r.force_rate_n_s) >= force_limit_n {
        return Some("bumper force limit within the horizon");
    }
    None
}
