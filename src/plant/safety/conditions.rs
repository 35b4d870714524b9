//! What the safety system can raise: the operating envelope's quantities and
//! the fault detectors, each from the control system's own sensors.

use crate::plant::control::Axis;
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
    /// The vessel's DP status, as its DP operator raises it: yellow (off
    /// position past the first footprint) an alarm, red (past the second,
    /// or the thrust lost) the action: disconnect.
    DpStatus,
    /// The wind at the reference height past the gangway's limits.
    Wind,
}

impl Cond {
    pub const COUNT: usize = 20;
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
        Cond::DpStatus,
        Cond::Wind,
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
            Cond::DpStatus => "dp_status",
            Cond::Wind => "wind",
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
            Cond::DpStatus => "vessel DP alert: off position or thrust lost",
            Cond::Wind => "wind above the gangway's limit",
        }
    }
}

/// Where a condition comes from: the operating envelope (a physical quantity
/// against its limits: the strokes, the force, the sea state) or a fault
/// detector (a sensor or a component that disagrees with the others).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CondSource {
    Envelope,
    FaultDetector,
}

impl Cond {
    pub fn source(self) -> CondSource {
        match self {
            Cond::TelescopeStroke
            | Cond::LuffAngle
            | Cond::SlewDeviation
            | Cond::ContactForce
            | Cond::ValveSaturation
            | Cond::TipExcursion
            | Cond::SeaState
            | Cond::AccumulatorLow
            | Cond::Wind => CondSource::Envelope,
            _ => CondSource::FaultDetector,
        }
    }
}

/// The confirmed level of every condition at one instant, two bits each
/// (0: clear, 1 to 3: prealarm, alarm, action), so that a sample carries
/// them in one word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, Serialize, serde::Deserialize)]
pub struct CondLevels(u64);

const _: () = assert!(2 * Cond::COUNT <= 64, "CondLevels holds two bits a condition in a u64");

impl CondLevels {
    fn code(l: Option<Level>) -> u64 {
        match l {
            None => 0,
            Some(Level::Prealarm) => 1,
            Some(Level::Alarm) => 2,
            Some(Level::Action) => 3,
        }
    }

    pub fn from_levels(levels: &[Option<Level>; Cond::COUNT]) -> Self {
        let bits = levels
            .iter()
            .enumerate()
            .fold(0, |acc, (i, l)| acc | Self::code(*l) << (2 * i));
        Self(bits)
    }

    pub fn get(self, c: Cond) -> Option<Level> {
        self.at(c.index())
    }

    /// The level of the condition at `i` in [`Cond::ALL`].
    fn at(self, i: usize) -> Option<Level> {
        match (self.0 >> (2 * i)) & 3 {
            1 => Some(Level::Prealarm),
            2 => Some(Level::Alarm),
            3 => Some(Level::Action),
            _ => None,
        }
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The active conditions with their levels, in [`Cond::ALL`]'s order.
    pub fn iter(self) -> impl Iterator<Item = (Cond, Level)> {
        self.indexed().map(|(_, c, l)| (c, l))
    }

    /// The same, each with its index in [`Cond::ALL`] (only the set ones
    /// are visited: a step raises one or two).
    pub fn indexed(self) -> impl Iterator<Item = (usize, Cond, Level)> {
        let mut bits = self.0;
        std::iter::from_fn(move || {
            if bits == 0 {
                return None;
            }
            let i = bits.trailing_zeros() as usize / 2;
            bits &= !(3 << (2 * i));
            self.at(i).map(|l| (i, Cond::ALL[i], l))
        })
    }

    /// The highest level of any condition but `set_aside`.
    pub fn worst_except(self, set_aside: Option<Cond>) -> Option<Level> {
        self.iter().filter(|(c, _)| Some(*c) != set_aside).map(|(_, l)| l).max()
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
    /// The vessel's DP status (`None`: no station keeping).
    pub dp_status: Option<crate::plant::station::DpStatus>,
    /// The wind at the reference height, m/s (`None`: no weather).
    pub wind_m_s: Option<f64>,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packed_levels_read_back_as_given() {
        let levels_of = |k: usize| [None, Some(Level::Prealarm), Some(Level::Alarm), Some(Level::Action)][k % 4];
        let mut levels = [None; Cond::COUNT];
        for (i, l) in levels.iter_mut().enumerate() {
            *l = levels_of(i * 7 + 1);
        }
        let packed = CondLevels::from_levels(&levels);
        for c in Cond::ALL {
            assert_eq!(packed.get(c), levels[c.index()], "{}", c.name());
        }
        let listed: Vec<(usize, Cond, Level)> = packed.indexed().collect();
        let want: Vec<(usize, Cond, Level)> = Cond::ALL
            .iter()
            .enumerate()
            .filter_map(|(i, c)| levels[i].map(|l| (i, *c, l)))
            .collect();
        assert_eq!(listed, want);
        assert_eq!(packed.worst_except(None), Some(Level::Action));
        assert!(CondLevels::from_levels(&[None; Cond::COUNT]).is_empty());
    }
}
