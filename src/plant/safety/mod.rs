//! The gangway's safety system: the operating-envelope monitor, the fault
//! detectors, the safety states with their traffic light, the countdown to
//! the automatic lift-off, and the alarm log.
//!
//! It warns before it acts (UK HSE bulletins on motion-compensated gangways,
//! 2024–2025): `alarm` (red, clear the gangway) runs a countdown, and the
//! automatic lift-off never starts before it has run out. The one exception
//! is a hard limit, an end stop or the force limit within the next
//! `hard_limit_horizon_s`, logged as `lift_off_hard_limit`.

mod conditions;
mod faults;
mod log;

pub use crate::config::params::safety::{EnvelopeParams, Limits, SafetyParams};
pub use conditions::{hard_limit, Cond, CondLevels, CondSource, Level, Readings};
pub use faults::{ActiveFault, Fault, FaultKind, FaultSet, Faults};
pub use log::{readable_log, LogEntry, LogEvent, LogLine, LogSeverity, LogSubject, StateCause, UnknownName};

use serde::Serialize;
use thiserror::Error;

/// The safety state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SafetyState {
    /// Green: people may cross.
    #[default]
    Normal,
    /// Yellow: finish crossing, no new crossings.
    Prealarm,
    /// Red: clear the gangway; the countdown to the lift-off runs.
    Alarm,
    /// The tip lifts clear and the telescope retracts by itself.
    LiftOff,
    /// Valves centred, holding valves closed, nothing moves.
    Estop,
}

impl SafetyState {
    pub const ALL: [SafetyState; 5] = [
        SafetyState::Normal,
        SafetyState::Prealarm,
        SafetyState::Alarm,
        SafetyState::LiftOff,
        SafetyState::Estop,
    ];
    pub fn name(self) -> &'static str {
        match self {
            SafetyState::Normal => "normal",
            SafetyState::Prealarm => "prealarm",
            SafetyState::Alarm => "alarm",
            SafetyState::LiftOff => "lift_off",
            SafetyState::Estop => "estop",
        }
    }
    pub fn light(self) -> TrafficLight {
        match self {
            SafetyState::Normal => TrafficLight::Green,
            SafetyState::Prealarm => TrafficLight::Yellow,
            _ => TrafficLight::Red,
        }
    }
}

/// The traffic light at the gangway root.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TrafficLight {
    Green,
    Yellow,
    Red,
}

impl TrafficLight {
    pub fn name(self) -> &'static str {
        match self {
            TrafficLight::Green => "green",
            TrafficLight::Yellow => "yellow",
            TrafficLight::Red => "red",
        }
    }
}

/// Why a lift-off started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum LiftOffCause {
    /// The alarm's countdown ran out.
    Countdown,
    /// An end stop or the force limit was within the horizon.
    HardLimit,
    /// The operator asked for it.
    Operator,
}

impl LiftOffCause {
    pub fn name(self) -> &'static str {
        match self {
            LiftOffCause::Countdown => "lift_off_countdown",
            LiftOffCause::HardLimit => "lift_off_hard_limit",
            LiftOffCause::Operator => "lift_off_operator",
        }
    }
}

/// The log keeps this many entries (a 24-hour soak must not grow memory);
/// the later ones are counted.
pub const LOG_CAPACITY: usize = 10_000;

/// Why an operator's safety action was refused.
#[derive(Debug, Error, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SafetyRefusal {
    #[error("no countdown is running: there is nothing to extend")]
    NoCountdown,
    #[error("the countdown was already extended once")]
    AlreadyExtended,
    #[error("an action limit was passed: the countdown cannot be extended")]
    ActionLimit,
    #[error("reset refused: the gangway is {}, not in lift-off or E-stop", .0.name())]
    NothingToReset(SafetyState),
    #[error("reset refused: the lift-off has not finished")]
    LiftOffRunning,
}

/// What the safety system asks of the machine this cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Demands {
    /// Start the lift-off sequence now.
    pub start_lift_off: Option<LiftOffCause>,
    /// Centre the valves and drop the loops.
    pub estop: bool,
}

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SafetySystem {
    params: SafetyParams,
    state: SafetyState,
    levels: [Option<Level>; Cond::COUNT],
    /// Since when each raw condition has held (for the confirmation time).
    pending: [Option<(f64, Level)>; Cond::COUNT],
    acknowledged: [bool; Cond::COUNT],
    countdown_remaining_s: Option<f64>,
    extended: bool,
    action_latched: bool,
    estop: bool,
    lift_off: Option<LiftOffCause>,
    last_t_s: f64,
    log: Vec<LogEntry>,
    log_dropped: u64,
    /// Whether the countdown and the hard limits lift off by themselves
    /// (false: an engineering test's bypass, which logs what it would do).
    auto_lift_off: bool,
    inhibited_logged: bool,
    /// The lift-off the bypass held back at the last cycle, if one was due
    /// (recomputed every cycle, so a checkpoint need not carry it).
    #[serde(skip)]
    held_back: Option<LiftOffCause>,
}

impl SafetySystem {
    pub fn new(params: SafetyParams) -> Self {
        Self {
            params,
            state: SafetyState::Normal,
            levels: [None; Cond::COUNT],
            pending: [None; Cond::COUNT],
            acknowledged: [true; Cond::COUNT],
            countdown_remaining_s: None,
            extended: false,
            action_latched: false,
            estop: false,
            lift_off: None,
            last_t_s: 0.0,
            log: Vec::new(),
            log_dropped: 0,
            auto_lift_off: true,
            inhibited_logged: false,
            held_back: None,
        }
    }

    /// Engineering bypass: the system raises and counts down as ever, but
    /// the automatic lift-off is only logged, not done.
    pub fn set_auto_lift_off(&mut self, on: bool) {
        self.auto_lift_off = on;
    }

    fn inhibited(&mut self, t_s: f64, cause: LiftOffCause, why: &'static str) {
        self.held_back = Some(cause);
        if !self.inhibited_logged {
            self.inhibited_logged = true;
            self.push(LogEntry {
                t_s,
                event: LogEvent::Inhibited,
                name: LogSubject::State(SafetyState::LiftOff),
                severity: LogSeverity::Bypass,
                text: format!("automatic lift-off inhibited by the scenario's bypass: {why}"),
            });
        }
    }

    pub fn params(&self) -> &SafetyParams {
        &self.params
    }
    pub fn state(&self) -> SafetyState {
        self.state
    }
    /// The countdown's remaining time, s, while one runs.
    pub fn warning_remaining_s(&self) -> Option<f64> {
        self.countdown_remaining_s
    }
    pub fn level(&self, c: Cond) -> Option<Level> {
        self.levels[c.index()]
    }
    /// Every condition's confirmed level, packed.
    pub fn levels(&self) -> CondLevels {
        CondLevels::from_levels(&self.levels)
    }
    /// The lift-off that the engineering bypass held back at the last
    /// cycle: one was due (a hard limit, or the countdown run out) and the
    /// machine, as it is normally configured, would have lifted off.
    pub fn lift_off_held_back(&self) -> Option<LiftOffCause> {
        self.held_back
    }
    /// Active conditions with their level and whether they are acknowledged.
    pub fn active(&self) -> impl Iterator<Item = (Cond, Level, bool)> + '_ {
        Cond::ALL
            .into_iter()
            .filter_map(|c| self.levels[c.index()].map(|l| (c, l, self.acknowledged[c.index()])))
    }
    /// The horn sounds during `alarm` until every condition is acknowledged.
    pub fn horn(&self) -> bool {
        self.state == SafetyState::Alarm && self.active().any(|(_, l, ack)| l >= Level::Alarm && !ack)
    }
    pub fn lift_off_cause(&self) -> Option<LiftOffCause> {
        self.lift_off
    }
    pub fn log(&self) -> &[LogEntry] {
        &self.log
    }
    /// Entries past [`LOG_CAPACITY`], counted, not kept.
    pub fn log_dropped(&self) -> u64 {
        self.log_dropped
    }

    /// The entries logged since `seen` of them had been (counting those the
    /// cap dropped); `seen` moves on to all of them.
    pub fn log_since(&self, seen: &mut u64) -> &[LogEntry] {
        let total = self.log_dropped + self.log.len() as u64;
        let new = (total.saturating_sub(*seen) as usize).min(self.log.len());
        *seen = total;
        &self.log[self.log.len() - new..]
    }

    fn push(&mut self, e: LogEntry) {
        if self.log.len() < LOG_CAPACITY {
            self.log.push(e);
        } else {
            self.log_dropped += 1;
        }
    }

    fn set_state(&mut self, t_s: f64, to: SafetyState, cause: StateCause) {
        if to != self.state {
            self.state = to;
            self.push(LogEntry {
                t_s,
                event: LogEvent::State,
                name: LogSubject::State(to),
                severity: LogSeverity::Cause(cause),
                text: format!("safety state {} ({})", to.name(), cause.name()),
            });
        }
    }

    /// One control cycle: confirms each raw condition, logs changes, runs the
    /// state machine and says what the machine must do.
    pub fn update(&mut self, r: &Readings, raw: &[(Cond, Option<Level>); Cond::COUNT], force_limit_n: f64) -> Demands {
        let dt = (r.t_s - self.last_t_s).max(0.0);
        self.last_t_s = r.t_s;
        self.held_back = None;
        for (c, want) in raw {
            let i = c.index();
            // raising waits for the confirmation time; clearing is at once
            let confirmed = match want {
                Some(l) => {
                    let since = match self.pending[i] {
                        Some((t, pl)) if pl <= *l => t,
                        _ => r.t_s,
                    };
                    self.pending[i] = Some((since, *l));
                    (r.t_s - since + 1e-9 >= self.confirm_s(*c)).then_some(*l)
                }
                None => {
                    self.pending[i] = None;
                    None
                }
            };
            let confirmed = match (confirmed, self.levels[i]) {
                // a raised level holds until its raw condition clears
                (None, Some(old)) if want.is_some() => Some(old),
                (new, _) => new,
            };
            self.log_change(r.t_s, *c, confirmed);
        }
        let mut demands = Demands::default();
        if self.estop {
            self.set_state(r.t_s, SafetyState::Estop, StateCause::Estop);
            demands.estop = true;
            return demands;
        }
        if self.lift_off.is_some() {
            return demands;
        }
        if let Some(why) = hard_limit(r, self.params.hard_limit_horizon_s, force_limit_n) {
            if self.auto_lift_off {
                return self.start_lift_off(r.t_s, LiftOffCause::HardLimit, why);
            }
            self.inhibited(r.t_s, LiftOffCause::HardLimit, why);
        }
        let worst = self.levels.iter().flatten().max().copied();
        if worst == Some(Level::Action) {
            self.action_latched = true;
        }
        if worst >= Some(Level::Alarm) || (self.action_latched && self.state == SafetyState::Alarm) {
            match self.countdown_remaining_s {
                None => {
                    self.countdown_remaining_s = Some(self.params.countdown_s);
                    self.extended = false;
                    self.set_state(r.t_s, SafetyState::Alarm, StateCause::AlarmRaised);
                }
                Some(left) => {
                    let left = left - dt;
                    if left <= 1e-9 {
                        if self.auto_lift_off {
                            return self.start_lift_off(r.t_s, LiftOffCause::Countdown, "the countdown ran out");
                        }
                        self.inhibited(r.t_s, LiftOffCause::Countdown, "the countdown ran out");
                    }
                    self.countdown_remaining_s = Some(left.max(0.0));
                }
            }
        } else {
            self.countdown_remaining_s = None;
            self.action_latched = false;
            let (to, why) = match worst {
                Some(_) => (SafetyState::Prealarm, StateCause::PrealarmRaised),
                None => (SafetyState::Normal, StateCause::AllClear),
            };
            self.set_state(r.t_s, to, why);
        }
        demands
    }

    fn confirm_s(&self, c: Cond) -> f64 {
        match c {
            // a status flag, a contactor, an E-stop circuit: at once
            Cond::MruLost | Cond::PumpStopped | Cond::EstopFailed | Cond::DpStatus => 0.0,
            // the envelope's values are physical and filtered by the plant
            Cond::TelescopeStroke
            | Cond::LuffAngle
            | Cond::ContactForce
            | Cond::ValveSaturation
            | Cond::SeaState
            | Cond::AccumulatorLow
            | Cond::Wind => 0.0,
            _ => self.params.confirm_s,
        }
    }

    fn log_change(&mut self, t_s: f64, c: Cond, new: Option<Level>) {
        let i = c.index();
        let old = self.levels[i];
        if old == new {
            return;
        }
        self.levels[i] = new;
        let event = match (old, new) {
            (None, Some(_)) => LogEvent::Raise,
            (Some(o), Some(n)) if n > o => LogEvent::Escalate,
            (Some(_), Some(_)) => LogEvent::Lower,
            (_, None) => LogEvent::Clear,
        };
        // old == new returned above, so one of the two is a level
        let Some(level) = new.or(old) else { return };
        if event.is_new_alarm() {
            self.acknowledged[i] = false;
        }
        self.push(LogEntry {
            t_s,
            event,
            name: LogSubject::Cond(c),
            severity: LogSeverity::Level(level),
            text: c.text().to_string(),
        });
    }

    fn start_lift_off(&mut self, t_s: f64, cause: LiftOffCause, why: &'static str) -> Demands {
        self.lift_off = Some(cause);
        self.countdown_remaining_s = None;
        self.set_state(t_s, SafetyState::LiftOff, StateCause::LiftOff(cause));
        if let Some(e) = self.log.last_mut() {
            e.text = format!("lift-off ({}): {why}", cause.name());
        }
        Demands {
            start_lift_off: Some(cause),
            estop: false,
        }
    }

    /// The operator acknowledges every active condition (the horn stops).
    pub fn acknowledge(&mut self, t_s: f64) {
        for c in Cond::ALL {
            let i = c.index();
            if let (Some(l), false) = (self.levels[i], self.acknowledged[i]) {
                self.acknowledged[i] = true;
                self.push(LogEntry {
                    t_s,
                    event: LogEvent::Acknowledge,
                    name: LogSubject::Cond(c),
                    severity: LogSeverity::Level(l),
                    text: c.text().to_string(),
                });
            }
        }
    }

    /// Extends the running countdown, once.
    pub fn extend(&mut self, t_s: f64) -> Result<(), SafetyRefusal> {
        let Some(left) = self.countdown_remaining_s else {
            return Err(SafetyRefusal::NoCountdown);
        };
        if self.action_latched {
            return Err(SafetyRefusal::ActionLimit);
        }
        if self.extended {
            return Err(SafetyRefusal::AlreadyExtended);
        }
        self.extended = true;
        let ext = self.params.countdown_extension_s;
        self.countdown_remaining_s = Some(left + ext);
        self.push(LogEntry {
            t_s,
            event: LogEvent::Extend,
            name: LogSubject::Countdown,
            severity: LogSeverity::Level(Level::Alarm),
            text: format!("countdown extended by {ext:.0} s"),
        });
        Ok(())
    }

    /// The operator lifts off now.
    pub fn lift_off_now(&mut self, t_s: f64) -> Demands {
        if self.lift_off.is_some() || self.estop {
            return Demands::default();
        }
        self.start_lift_off(t_s, LiftOffCause::Operator, "the operator lifted off")
    }

    /// The E-stop is pressed; `works` is false when its circuit has failed.
    pub fn press_estop(&mut self, t_s: f64, works: bool) {
        if works {
            self.estop = true;
            self.countdown_remaining_s = None;
            self.set_state(t_s, SafetyState::Estop, StateCause::EstopPressed);
        }
        // a failed circuit changes nothing here: the rig sees the button's
        // contact with the valves still live and raises `estop_failed`
    }

    /// Back to normal from a finished lift-off or an E-stop.
    pub fn reset(&mut self, t_s: f64, lift_off_done: bool) -> Result<(), SafetyRefusal> {
        match self.state {
            SafetyState::Estop => {}
            SafetyState::LiftOff if lift_off_done => {}
            SafetyState::LiftOff => return Err(SafetyRefusal::LiftOffRunning),
            s => return Err(SafetyRefusal::NothingToReset(s)),
        }
        self.estop = false;
        self.lift_off = None;
        self.action_latched = false;
        self.countdown_remaining_s = None;
        self.set_state(t_s, SafetyState::Normal, StateCause::Reset);
        Ok(())
    }
}

#[cfg(test)]
mod tests;
