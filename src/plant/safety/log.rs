//! The alarm log: what happened, to which condition or state, and how
//! serious it was, each a closed set of names. The log reads and writes
//! those names as text (`raise`, `tip_excursion`, `alarm`), so a checkpoint
//! or a report shows what the operator's panel shows.

use super::conditions::{Cond, Level};
use super::{LiftOffCause, SafetyState};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Something read back from a log that is not one of its names.
#[derive(Debug, thiserror::Error)]
#[error("unknown {what} in the alarm log: {text:?}")]
pub struct UnknownName {
    what: &'static str,
    text: String,
}

/// Writes a log name as its text and reads it back from the closed set.
macro_rules! log_name {
    ($ty:ident, $what:literal) => {
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
        impl From<$ty> for &'static str {
            fn from(v: $ty) -> Self {
                v.name()
            }
        }
        impl TryFrom<String> for $ty {
            type Error = UnknownName;
            fn try_from(text: String) -> Result<Self, UnknownName> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name() == text)
                    .ok_or(UnknownName { what: $what, text })
            }
        }
    };
}

/// What happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
pub enum LogEvent {
    /// A condition was raised.
    Raise,
    /// A raised condition rose to a higher level.
    Escalate,
    /// A raised condition fell to a lower level (it stays raised).
    Lower,
    /// A condition cleared.
    Clear,
    /// The operator acknowledged a raised condition.
    Acknowledge,
    /// The operator extended the alarm's countdown.
    Extend,
    /// The safety state changed.
    State,
    /// The scenario's bypass kept the automatic lift-off from starting.
    Inhibited,
}

impl LogEvent {
    pub const ALL: [LogEvent; 8] = [
        LogEvent::Raise,
        LogEvent::Escalate,
        LogEvent::Lower,
        LogEvent::Clear,
        LogEvent::Acknowledge,
        LogEvent::Extend,
        LogEvent::State,
        LogEvent::Inhibited,
    ];
    pub fn name(self) -> &'static str {
        match self {
            LogEvent::Raise => "raise",
            LogEvent::Escalate => "escalate",
            LogEvent::Lower => "lower",
            LogEvent::Clear => "clear",
            LogEvent::Acknowledge => "acknowledge",
            LogEvent::Extend => "extend",
            LogEvent::State => "state",
            LogEvent::Inhibited => "inhibited",
        }
    }
    /// Raised or escalated: a new alarm for the operator (and the timeline).
    pub fn is_new_alarm(self) -> bool {
        matches!(self, LogEvent::Raise | LogEvent::Escalate)
    }
}
log_name!(LogEvent, "event");

/// What it happened to: a condition, the safety state it went to, or the
/// alarm's countdown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
pub enum LogSubject {
    Cond(Cond),
    State(SafetyState),
    Countdown,
}

impl LogSubject {
    const COUNT: usize = Cond::COUNT + SafetyState::ALL.len() + 1;
    pub const ALL: [LogSubject; LogSubject::COUNT] = {
        let mut all = [LogSubject::Countdown; LogSubject::COUNT];
        let mut i = 0;
        while i < Cond::COUNT {
            all[i] = LogSubject::Cond(Cond::ALL[i]);
            i += 1;
        }
        while i < Cond::COUNT + SafetyState::ALL.len() {
            all[i] = LogSubject::State(SafetyState::ALL[i - Cond::COUNT]);
            i += 1;
        }
        all
    };
    pub fn name(self) -> &'static str {
        match self {
            LogSubject::Cond(c) => c.name(),
            LogSubject::State(s) => s.name(),
            LogSubject::Countdown => "countdown",
        }
    }
}
log_name!(LogSubject, "condition or state");

/// Why the safety state changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StateCause {
    /// The E-stop is latched (pressed before, held since).
    Estop,
    /// The E-stop was pressed this cycle.
    EstopPressed,
    AlarmRaised,
    PrealarmRaised,
    AllClear,
    LiftOff(LiftOffCause),
    /// The operator reset the system after a lift-off or an E-stop.
    Reset,
}

impl StateCause {
    pub fn name(self) -> &'static str {
        match self {
            StateCause::Estop => "estop",
            StateCause::EstopPressed => "E-stop pressed",
            StateCause::AlarmRaised => "alarm raised",
            StateCause::PrealarmRaised => "prealarm raised",
            StateCause::AllClear => "all clear",
            StateCause::LiftOff(c) => c.name(),
            StateCause::Reset => "reset by the operator",
        }
    }
}

/// How serious an entry is: a condition's level, or a state change's cause.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
pub enum LogSeverity {
    Level(Level),
    Cause(StateCause),
    /// The scenario's engineering bypass is on.
    Bypass,
}

impl LogSeverity {
    pub const ALL: [LogSeverity; 13] = [
        LogSeverity::Level(Level::Prealarm),
        LogSeverity::Level(Level::Alarm),
        LogSeverity::Level(Level::Action),
        LogSeverity::Cause(StateCause::Estop),
        LogSeverity::Cause(StateCause::EstopPressed),
        LogSeverity::Cause(StateCause::AlarmRaised),
        LogSeverity::Cause(StateCause::PrealarmRaised),
        LogSeverity::Cause(StateCause::AllClear),
        LogSeverity::Cause(StateCause::LiftOff(LiftOffCause::Countdown)),
        LogSeverity::Cause(StateCause::LiftOff(LiftOffCause::HardLimit)),
        LogSeverity::Cause(StateCause::LiftOff(LiftOffCause::Operator)),
        LogSeverity::Cause(StateCause::Reset),
        LogSeverity::Bypass,
    ];
    pub fn name(self) -> &'static str {
        match self {
            LogSeverity::Level(l) => l.name(),
            LogSeverity::Cause(c) => c.name(),
            LogSeverity::Bypass => "bypass",
        }
    }
}

log_name!(LogSeverity, "severity");

/// One line of the alarm log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogEntry {
    pub t_s: f64,
    pub event: LogEvent,
    /// The condition, or the new safety state.
    pub name: LogSubject,
    /// The condition's level; for a state change, its cause.
    pub severity: LogSeverity,
    pub text: String,
}

/// One line of the alarm log in the operator's words, with repeats merged.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LogLine {
    /// When it last happened, s.
    pub t_s: f64,
    pub text: String,
    /// `prealarm`, `alarm`, `action` or `state`.
    pub kind: &'static str,
    /// How many times it happened (a condition raised and cleared again and
    /// again is one line).
    pub count: u32,
}

/// The log's entries as lines a person reads, repeats merged.
pub fn readable_log(entries: &[LogEntry]) -> Vec<LogLine> {
    let mut lines: Vec<LogLine> = Vec::new();
    for e in entries {
        let (text, kind) = match (e.event, e.name) {
            (LogEvent::State, LogSubject::State(s)) => (
                format!(
                    "Safety state {}: {}",
                    s.name().replace('_', "-").to_uppercase(),
                    e.severity
                ),
                "state",
            ),
            (event, LogSubject::Cond(c)) => {
                let verb = match event {
                    LogEvent::Raise => "Raised",
                    LogEvent::Escalate => "Escalated",
                    LogEvent::Lower => "Lowered",
                    LogEvent::Clear => "Cleared",
                    LogEvent::Acknowledge => "Acknowledged",
                    _ => "Noted",
                };
                (format!("{verb}: {} ({})", c.text(), e.severity), level_kind(e))
            }
            _ => (e.text.clone(), "state"),
        };
        match lines.iter_mut().find(|l| l.text == text) {
            Some(l) => {
                l.count += 1;
                l.t_s = e.t_s;
            }
            None => lines.push(LogLine {
                t_s: e.t_s,
                text,
                kind,
                count: 1,
            }),
        }
    }
    lines.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    lines
}

fn level_kind(e: &LogEntry) -> &'static str {
    match e.severity {
        LogSeverity::Level(Level::Prealarm) => "prealarm",
        LogSeverity::Level(Level::Action) => "action",
        _ => "alarm",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readable_log_merges_repeats_and_speaks_the_operators_words() {
        let entry = |t_s: f64, event: LogEvent| LogEntry {
            t_s,
            event,
            name: LogSubject::Cond(Cond::TipExcursion),
            severity: LogSeverity::Level(Level::Prealarm),
            text: String::new(),
        };
        let log: Vec<LogEntry> = (0..6)
            .map(|k| entry(k as f64, if k % 2 == 0 { LogEvent::Raise } else { LogEvent::Clear }))
            .collect();
        let lines = readable_log(&log);
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert_eq!(lines[0].text, "Raised: tip off its target (prealarm)");
        assert_eq!((lines[0].count, lines[0].t_s), (3, 4.0));
        assert_eq!(lines[1].kind, "prealarm");
    }

    #[test]
    fn every_name_reads_back_as_itself() {
        for e in LogEvent::ALL {
            assert_eq!(LogEvent::try_from(e.name().to_string()).unwrap(), e);
        }
        for s in LogSubject::ALL {
            assert_eq!(LogSubject::try_from(s.name().to_string()).unwrap(), s);
        }
        for s in LogSeverity::ALL {
            assert_eq!(LogSeverity::try_from(s.name().to_string()).unwrap(), s);
        }
    }

    #[test]
    fn an_entry_round_trips_through_json_with_its_names_as_text() {
        let e = LogEntry {
            t_s: 1.5,
            event: LogEvent::Raise,
            name: LogSubject::Cond(Cond::TipExcursion),
            severity: LogSeverity::Level(Level::Alarm),
            text: "x".into(),
        };
        let json = serde_json::to_string(&e).unwrap();
        assert_eq!(
            json,
            r#"{"t_s":1.5,"event":"raise","name":"tip_excursion","severity":"alarm","text":"x"}"#
        );
        assert_eq!(serde_json::from_str::<LogEntry>(&json).unwrap(), e);
        let bad = json.replace("tip_excursion", "tip_excursoin");
        let err = serde_json::from_str::<LogEntry>(&bad).unwrap_err().to_string();
        assert!(err.contains("tip_excursoin"), "{err}");
    }
}
