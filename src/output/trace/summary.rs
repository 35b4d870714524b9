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

/// The machine's alarms and the safety system's conditions, a slot each.
const CONDITION_SLOTS: usize = Alarm::ALL.len() + Cond::COUNT;

/// One condition's figures as the run goes.
#[derive(Debug, Clone, Copy)]
struct ConditionTally {
    name: &'static str,
    source: ConditionSource,
    severity: Level,
    first_step: u64,
    active_steps: u64,
    after_settle_steps: u64,
    severity_after_settle: Option<Level>,
}

/// Gathers the summary from one sample per step. Its times are step counts
/// times the step, so they carry no summed rounding.
pub struct SummaryBuilder {
    dt_s: f64,
    limits: JointLimits,
    tip_excursion_max_m: Option<f64>,
    stroke_usage_max: f64,
    /// The first step of the settled part (`SETTLE_S`, to the nearest step).
    settle_step: u64,
    last_step: u64,
    extremes: Vec<(Extreme, usize, Range)>,
    min_pressure_pa: f64,
    tip_x: Range,
    tip_z: Range,
    ship_x: Range,
    ship_z: Range,
    force: Range,
    force_sum: f64,
    /// Settled samples that the compensation's figures gathered.
    settled_steps: u64,
    /// The first step at which the safety system held the valves (lift-off
    /// or E-stop): the compensation's figures stop there.
    taken_over_step: Option<u64>,
    was_in_contact: bool,
    first_loss_step: Option<u64>,
    /// Each condition raised so far, by name.
    /// (the machine's alarms first, in [`Alarm::ALL`]'s order, then the
    /// safety system's, in [`Cond::ALL`]'s: a slot each, no look-up by name
    /// on a step)
    conditions: [Option<ConditionTally>; CONDITION_SLOTS],
    /// Steps in each safety state after the settling time.
    safety_steps_after_settle: BTreeMap<SafetyState, u64>,
    held_back_steps_after_settle: u64,
    unconverged_at_step: Vec<u64>,
    /// Steps in each safety state, but for the run of steps in the state
    /// now (`safety_run`), counted into it when the state changes.
    safety_steps: BTreeMap<SafetyState, u64>,
    safety_run: Option<(SafetyState, u64)>,
    last_safety: SafetyState,
}

impl SummaryBuilder {
    /// A summary of a run with step `dt_s`, s, of a gangway with joint
    /// limits `limits`.
    pub fn new(dt_s: f64, limits: JointLimits) -> Self {
        let extremes = COLUMNS
            .iter()
            .enumerate()
            .filter_map(|(k, c)| c.extreme.map(|e| (e, k, Range::empty())))
            .collect();
        Self {
            dt_s,
            limits,
            tip_excursion_max_m: None,
            stroke_usage_max: 0.0,
            settle_step: (SETTLE_S / dt_s).round() as u64,
            last_step: 0,
            extremes,
            min_pressure_pa: f64::INFINITY,
            tip_x: Range::empty(),
            tip_z: Range::empty(),
            ship_x: Range::empty(),
            ship_z: Range::empty(),
            force: Range::empty(),
            force_sum: 0.0,
            settled_steps: 0,
            taken_over_step: None,
            was_in_contact: false,
            first_loss_step: None,
            conditions: [None; CONDITION_SLOTS],
            safety_steps_after_settle: BTreeMap::new(),
            held_back_steps_after_settle: 0,
            unconverged_at_step: Vec::new(),
            safety_steps: BTreeMap::new(),
            safety_run: None,
            last_safety: SafetyState::Normal,
        }
    }

    /// The first step of the settled part of the run.
    pub fn settle_step(&self) -> u64 {
        self.settle_step
    }

    /// The sample after step `step` (the run's first sample is step 0's).
    pub fn add(&mut self, step: u64, s: &Sample) {
        let steps = step.saturating_sub(self.last_step);
        // the steps since the last sample that lie after the settling time
        let settled_steps = step.saturating_sub(self.last_step.max(self.settle_step));
        self.last_step = step;
        let q = s.joints.position;
        let usage = self
            .limits
            .usage(LUFF, q[LUFF])
            .max(self.limits.usage(TELESCOPE, q[TELESCOPE]));
        self.stroke_usage_max = self.stroke_usage_max.max(usage);
        let settled = step >= self.settle_step;
        if self.taken_over_step.is_none() && matches!(s.control.safety.state, SafetyState::LiftOff | SafetyState::Estop)
        {
            self.taken_over_step = Some(step);
        }
        // the compensation's figures: from the settling time until the
        // safety system takes the valves (a lift-off or an E-stop)
        if settled && self.taken_over_step.is_none() {
            if let Some(target) = s.control.target_in_world {
                let e = tip_excursion_m(s.tip_in_world, target, s.control.mode);
                self.tip_excursion_max_m = Some(self.tip_excursion_max_m.map_or(e, |m| m.max(e)));
            }
            self.tip_x.add(s.tip_in_world.x);
            self.tip_z.add(s.tip_in_world.z);
            self.ship_x.add(s.vessel.surge_m);
            self.ship_z.add(s.vessel.heave_m);
            self.force.add(s.contact_force_n);
            self.force_sum += s.contact_force_n;
            self.settled_steps += 1;
        }
        if settled {
            if settled_steps > 0 {
                *self
                    .safety_steps_after_settle
                    .entry(s.control.safety.state)
                    .or_insert(0) += settled_steps;
            }
            if s.control.safety.lift_off_held_back.is_some() {
                self.held_back_steps_after_settle += settled_steps;
            }
        }
        let in_contact = s.contact_force_n > 0.0;
        if self.was_in_contact && !in_contact && self.first_loss_step.is_none() {
            self.first_loss_step = Some(step);
        }
        self.was_in_contact = in_contact;
        if s.solver_unconverged && self.unconverged_at_step.len() < UNCONVERGED_LISTED {
            self.unconverged_at_step.push(step);
        }
        let state = s.control.safety.state;
        match &mut self.safety_run {
            Some((run_state, run_steps)) if *run_state == state => *run_steps += steps,
            run => {
                if let Some((before, n)) = run.replace((state, steps)) {
                    *self.safety_steps.entry(before).or_insert(0) += n;
                }
            }
        }
        self.last_safety = state;
        // (most steps raise nothing: two words say so)
        if !(s.control.alarms.is_empty() && s.control.safety.conditions.is_empty()) {
            self.add_conditions(step, steps, settled.then_some(settled_steps), s);
        }
        // in the column's own unit: a conversion is non-decreasing, so it
        // commutes with min and max, and `finish` converts the two extremes
        for (_, k, r) in &mut self.extremes {
            if let Some(v) = COLUMNS[*k].number(s) {
                r.add(v);
            }
        }
        self.min_pressure_pa = self.min_pressure_pa.min(s.pressures.min_pa);
    }

    /// The conditions active at the sample after step `step`, which stands
    /// for `steps` steps, `settled_steps` of them after the settling time
    /// (`None`: the sample lies before it).
    fn add_conditions(&mut self, step: u64, steps: u64, settled_steps: Option<u64>, s: &Sample) {
        let raised = s
            .control
            .alarms
            .iter()
            .map(|a| (a as usize, a.name(), ConditionSource::of_alarm(a), Level::Alarm))
            .chain(
                s.control
                    .safety
                    .conditions
                    .indexed()
                    .map(|(i, c, l)| (Alarm::ALL.len() + i, c.name(), ConditionSource::of_cond(c), l)),
            );
        for (slot, name, source, level) in raised {
            let t = self.conditions[slot].get_or_insert(ConditionTally {
                name,
                source,
                severity: level,
                first_step: step,
                active_steps: 0,
                after_settle_steps: 0,
                severity_after_settle: None,
            });
            t.severity = t.severity.max(level);
            t.active_steps += steps;
            if let Some(n) = settled_steps {
                t.after_settle_steps += n;
                t.severity_after_settle = t.severity_after_settle.max(Some(level));
            }
        }
    }

    pub fn finish(&self, run: RunInfo) -> Summary {
        let ratio = |tip: &Range, ship: &Range| {
            let s = ship.span();
            (s > 1e-9).then(|| 1.0 - tip.span() / s)
        };
        let n = self.settled_steps.max(1) as f64;
        let steps = self.last_step;
        let time_s = |k: u64| k as f64 * self.dt_s;
        let simulated_s = time_s(steps);
        let wall = run.wall_time_s;
        Summary {
            scenario: run.scenario,
            status: run.status,
            simulated_s,
            dt_s: self.dt_s,
            steps,
            wall_time_s: wall,
            real_time_factor: if wall > 0.0 { simulated_s / wall } else { f64::INFINITY },
            extremes: self
                .extremes
                .iter()
                .map(|(e, _, r)| {
                    let converted = Range {
                        min: (e.convert)(r.min),
                        max: (e.convert)(r.max),
                    };
                    (e.key.to_string(), converted)
                })
                .collect(),
            min_pressure_pa: self.min_pressure_pa,
            newton_iterations_per_step: run.newton_iterations as f64 / steps.max(1) as f64,
            substepped_steps: run.substepped_steps,
            unconverged_steps: run.unconverged_steps,
            unconverged_at_s: self.unconverged_at_step.iter().map(|&k| time_s(k)).collect(),
            controller: run.controller,
            compensating_until_s: self.taken_over_step.map(time_s),
            settle_s: SETTLE_S,
            compensation_x: ratio(&self.tip_x, &self.ship_x),
            compensation_z: ratio(&self.tip_z, &self.ship_z),
            residual_tip_range_x_m: self.tip_x.span(),
            residual_tip_range_z_m: self.tip_z.span(),
            vessel_range_x_m: self.ship_x.span(),
            vessel_range_z_m: self.ship_z.span(),
            contact_force_after_settle_n: ForceStats {
                min: self.force.min,
                mean: self.force_sum / n,
                max: self.force.max,
            },
            tip_excursion_max_m: self.tip_excursion_max_m,
            stroke_usage_max: self.stroke_usage_max,
            conditions_after_settle: {
                let mut names: Vec<String> = self
                    .conditions
                    .iter()
                    .flatten()
                    .filter(|t| t.severity_after_settle.is_some())
                    .map(|t| t.name.to_string())
                    .collect();
                names.sort();
                names
            },
            first_contact_loss_t_s: self.first_loss_step.map(time_s),
            conditions: self
                .conditions
                .iter()
                .flatten()
                .map(|t| {
                    let stat = ConditionStat {
                        source: t.source,
                        severity: t.severity,
                        first_t_s: time_s(t.first_step),
                        active_s: time_s(t.active_steps),
                        active_after_settle_s: time_s(t.after_settle_steps),
                        severity_after_settle: t.severity_after_settle,
                    };
                    (t.name.to_string(), stat)
                })
                .collect(),
            refusals: run.refusals,
            safety_state: self.last_safety.name().to_string(),
            safety_state_s: {
                let mut steps_in = self.safety_steps.clone();
                if let Some((state, n)) = self.safety_run {
                    *steps_in.entry(state).or_insert(0) += n;
                }
                steps_in
                    .iter()
                    .map(|(k, &v)| (k.name().to_string(), time_s(v)))
                    .collect()
            },
            safety_state_after_settle_s: self
                .safety_steps_after_settle
                .iter()
                .map(|(k, &v)| (k.name().to_string(), time_s(v)))
                .collect(),
            lift_off_held_back_after_settle_s: time_s(self.held_back_steps_after_settle),
            alarm_log: run.alarm_log,
            alarm_log_dropped: run.alarm_log_dropped,
        }
    }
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
