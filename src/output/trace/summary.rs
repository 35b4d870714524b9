//! `summary.json`: a run's key figures, gathered over every step (not only the
//! trace rows, which would alias fast transients). The `{min, max}` extremes
//! are the schema's ([`super::schema::Extreme`]).

use super::schema::{Extreme, COLUMNS};
use crate::model::{JointLimits, LUFF, TELESCOPE};
use crate::output::run_status::RunStatus;
use crate::plant::control::Alarm;
use crate::plant::safety::{Cond, CondSource, Level, SafetyState};
use crate::plant::sim::tip_excursion_m;
use crate::plant::sim::Sample;
use serde::Serialize;
use std::collections::BTreeMap;
mod builder;
pub use builder::SummaryBuilder;

/// The window the compensation figures skip (the source's measure: after the first 3 s), s.
pub const SETTLE_S: f64 = 3.0;

/// Peak values of one signal.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    pub fn empty() -> Self {
        Self {
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
    pub fn add(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
    }
    /// Peak to peak (NaN when empty).
    pub fn span(&self) -> f64 {
        if self.max >= self.min {
            self.max - self.min
        } else {
            f64::NAN
        }
    }
    /// The larger magnitude of the two extremes.
    pub fn peak_abs(&self) -> f64 {
        self.max.abs().max(self.min.abs())
    }
}

#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct ForceStats {
    pub min: f64,
    pub mean: f64,
    pub max: f64,
}

/// Where a condition of the summary's `conditions` comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConditionSource {
    /// One of the machine's own alarms (end stops, reliefs, pressure, contact).
    Machine,
    /// The simulation's own alarm (`solver_unconverged`).
    Simulation,
    /// The safety system's operating envelope (strokes, force, sea state, …).
    Envelope,
    /// The safety system's fault detectors (MRUs, load cell, valves, pump, …).
    FaultDetector,
}

impl ConditionSource {
    fn of_alarm(a: Alarm) -> Self {
        match a {
            Alarm::SolverUnconverged => ConditionSource::Simulation,
            _ => ConditionSource::Machine,
        }
    }
    fn of_cond(c: Cond) -> Self {
        match c.source() {
            CondSource::Envelope => ConditionSource::Envelope,
            CondSource::FaultDetector => ConditionSource::FaultDetector,
        }
    }
    /// A machine's or the simulation's alarm, not the safety system's.
    pub fn is_alarm(self) -> bool {
        matches!(self, ConditionSource::Machine | ConditionSource::Simulation)
    }
}

/// One condition raised in a run, the machine's alarm or the safety
/// system's condition.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct ConditionStat {
    pub source: ConditionSource,
    /// The highest level it reached. The machine's alarms have one level,
    /// reported as `alarm`.
    pub severity: Level,
    pub first_t_s: f64,
    /// Time active in all, s.
    pub active_s: f64,
    /// Time active after `settle_s`, s.
    pub active_after_settle_s: f64,
    /// The highest level after `settle_s` (null: not active after it).
    pub severity_after_settle: Option<Level>,
}

/// `summary.json` (documented in `docs/src/formats/summary.md`).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub scenario: String,
    /// `completed`, `interrupted` or `error: …`
    pub status: RunStatus,
    pub simulated_s: f64,
    pub dt_s: f64,
    pub steps: u64,
    pub wall_time_s: f64,
    pub real_time_factor: f64,
    /// `{min, max}` of every column the schema gives an extreme, by its key
    /// (`p_pump_bar`, `slew_rate_rpm`, …).
    #[serde(flatten)]
    pub extremes: BTreeMap<String, Range>,
    /// Lowest absolute pressure of any node, Pa (never below zero).
    pub min_pressure_pa: f64,
    pub newton_iterations_per_step: f64,
    /// Steps whose Newton iteration did not converge at the full step and were
    /// solved again in substeps (each substep converged unless counted below).
    pub substepped_steps: u64,
    /// Steps still unconverged at the finest substep, accepted and reported.
    pub unconverged_steps: u64,
    /// When those steps ended, s (the first [`UNCONVERGED_LISTED`]); each also
    /// raises the `solver_unconverged` alarm.
    pub unconverged_at_s: Vec<f64>,
    /// Controller preset of the run.
    pub controller: String,
    /// The compensation's figures below (the compensation ratios, the
    /// residual and vessel ranges, the contact force after settling and
    /// the tip excursion) cover the run from `settle_s` to
    /// `compensating_until_s`: the first time the safety system took the
    /// valves (a lift-off or an E-stop), after which nothing compensates;
    /// null when it never did (they then cover the run to its end).
    pub compensating_until_s: Option<f64>,
    /// Spec §8: 1 − p-p(tip, world) / p-p(vessel), per axis, after `settle_s`
    /// (null when the vessel does not move along that axis, or when no
    /// sample lies in the compensating part: a run shorter than `settle_s`).
    pub settle_s: f64,
    pub compensation_x: Option<f64>,
    pub compensation_z: Option<f64>,
    /// Peak-to-peak tip motion in the world after `settle_s`, m.
    pub residual_tip_range_x_m: f64,
    pub residual_tip_range_z_m: f64,
    /// Peak-to-peak vessel motion after `settle_s`, m.
    pub vessel_range_x_m: f64,
    pub vessel_range_z_m: f64,
    /// Contact force after `settle_s`, N.
    pub contact_force_after_settle_n: ForceStats,
    /// The tip's largest distance from its target after `settle_s`, m, as
    /// the safety envelope measures it (across the face only in bumper
    /// mode); null when nothing compensated.
    pub tip_excursion_max_m: Option<f64>,
    /// The largest use of the luff's and the telescope's travel over the
    /// run: 0 mid-stroke, 1 at an end stop.
    pub stroke_usage_max: f64,
    /// Every condition active at any step after `settle_s`, by name: the
    /// machine's alarms and the safety system's conditions alike.
    pub conditions_after_settle: Vec<String>,
    /// First time the bumper left the platform after touching it, s.
    pub first_contact_loss_t_s: Option<f64>,
    /// Every condition raised in the run, by name: the machine's alarms and
    /// the safety system's envelope and fault detectors, each with its
    /// source, its highest level, when first and for how long.
    pub conditions: BTreeMap<String, ConditionStat>,
    /// Mode requests the controller refused, with the time and the reason.
    pub refusals: Vec<String>,
    /// The safety state at the end of the run.
    pub safety_state: String,
    /// Time spent in each safety state, s.
    pub safety_state_s: BTreeMap<String, f64>,
    /// Time spent in each safety state after `settle_s`, s.
    pub safety_state_after_settle_s: BTreeMap<String, f64>,
    /// Time after `settle_s` in which a lift-off was due and the scenario's
    /// bypass (`[safety] auto_lift_off = false`) held it back, s.
    pub lift_off_held_back_after_settle_s: f64,
    /// The alarm log: every raise, escalation, acknowledgement and clear, and
    /// every safety-state change, in time order.
    pub alarm_log: Vec<crate::plant::safety::LogEntry>,
    /// Log entries past its capacity (counted, not kept).
    pub alarm_log_dropped: u64,
}

impl Summary {
    /// The `{min, max}` reported under `key` (see the schema).
    pub fn extreme(&self, key: &str) -> Option<Range> {
        self.extremes.get(key).copied()
    }

    /// The machine's and the simulation's alarms among the conditions.
    pub fn machine_alarms(&self) -> impl Iterator<Item = (&str, &ConditionStat)> {
        self.conditions
            .iter()
            .filter(|(_, c)| c.source.is_alarm())
            .map(|(k, c)| (k.as_str(), c))
    }
}

/// How many unconverged-step times the summary lists at most.
pub const UNCONVERGED_LISTED: usize = 100;

/// What the run itself knows at its end.
#[derive(Debug, Clone)]
pub struct RunInfo {
    pub scenario: String,
    pub status: RunStatus,
    pub wall_time_s: f64,
    pub newton_iterations: u64,
    pub substepped_steps: u64,
    pub unconverged_steps: u64,
    pub controller: String,
    pub refusals: Vec<String>,
    pub alarm_log: Vec<crate::plant::safety::LogEntry>,
    pub alarm_log_dropped: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `conditions` is keyed by name: no machine alarm may share one with a
    /// safety condition.
    #[test]
    fn the_alarms_and_the_safety_conditions_have_distinct_names() {
        for a in Alarm::ALL {
            assert!(Cond::ALL.iter().all(|c| c.name() != a.name()), "{}", a.name());
        }
    }
}
