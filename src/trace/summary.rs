//! `summary.json`: a run's key figures, gathered over every step (not only the
//! trace rows, which would alias fast transients). The `{min, max}` extremes
//! are the schema's ([`super::schema::Extreme`]).

use super::schema::{Extreme, COLUMNS};
use crate::session::RunStatus;
use crate::sim::Sample;
use serde::Serialize;
use std::collections::BTreeMap;

/// The window the compensation figures skip (spec §8: after the first 3 s), s.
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

#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct AlarmStat {
    pub first_t_s: f64,
    pub active_s: f64,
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
    /// Spec §8: 1 − p-p(tip, world) / p-p(vessel), per axis, after `settle_s`
    /// (null when the vessel does not move along that axis).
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
    /// First time the bumper left the platform after touching it, s.
    pub first_contact_loss_t_s: Option<f64>,
    /// Every alarm raised: when first, and for how long in all.
    pub alarms: BTreeMap<String, AlarmStat>,
    /// Mode requests the controller refused, with the time and the reason.
    pub refusals: Vec<String>,
    /// The safety state at the end of the run.
    pub safety_state: String,
    /// Time spent in each safety state, s.
    pub safety_state_s: BTreeMap<String, f64>,
    /// The alarm log: every raise, escalation, acknowledgement and clear, and
    /// every safety-state change, in time order.
    pub alarm_log: Vec<crate::safety::LogEntry>,
    /// Log entries past its capacity (counted, not kept).
    pub alarm_log_dropped: u64,
}

impl Summary {
    /// The `{min, max}` reported under `key` (see the schema).
    pub fn extreme(&self, key: &str) -> Option<Range> {
        self.extremes.get(key).copied()
    }
}

/// How many unconverged-step times the summary lists at most.
pub const UNCONVERGED_LISTED: usize = 100;

/// What the run itself knows at its end.
#[derive(Debug, Clone)]
pub struct RunInfo {
    pub scenario: String,
    pub status: RunStatus,
    pub simulated_s: f64,
    pub dt_s: f64,
    pub wall_time_s: f64,
    pub newton_iterations: u64,
    pub substepped_steps: u64,
    pub unconverged_steps: u64,
    pub controller: String,
    pub refusals: Vec<String>,
    pub alarm_log: Vec<crate::safety::LogEntry>,
    pub alarm_log_dropped: u64,
}

/// Gathers the summary from one sample per step.
pub struct SummaryBuilder {
    extremes: Vec<(Extreme, usize, Range)>,
    min_pressure_pa: f64,
    tip_x: Range,
    tip_z: Range,
    ship_x: Range,
    ship_z: Range,
    force: Range,
    force_sum: f64,
    settled_steps: u64,
    last_t_s: f64,
    was_in_contact: bool,
    first_loss_t_s: Option<f64>,
    alarms: BTreeMap<String, AlarmStat>,
    unconverged_at_s: Vec<f64>,
    safety_s: BTreeMap<&'static str, f64>,
    last_safety: &'static str,
}

impl Default for SummaryBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl SummaryBuilder {
    pub fn new() -> Self {
        let extremes = COLUMNS
            .iter()
            .enumerate()
            .filter_map(|(k, c)| c.extreme.map(|e| (e, k, Range::empty())))
            .collect();
        Self {
            extremes,
            min_pressure_pa: f64::INFINITY,
            tip_x: Range::empty(),
            tip_z: Range::empty(),
            ship_x: Range::empty(),
            ship_z: Range::empty(),
            force: Range::empty(),
            force_sum: 0.0,
            settled_steps: 0,
            last_t_s: 0.0,
            was_in_contact: false,
            first_loss_t_s: None,
            alarms: BTreeMap::new(),
            unconverged_at_s: Vec::new(),
            safety_s: BTreeMap::new(),
            last_safety: "normal",
        }
    }

    pub fn add(&mut self, s: &Sample) {
        let dt = s.t_s - self.last_t_s;
        self.last_t_s = s.t_s;
        if s.t_s >= SETTLE_S - 1e-9 {
            self.tip_x.add(s.tip_in_world.x);
            self.tip_z.add(s.tip_in_world.z);
            self.ship_x.add(s.vessel.surge_m);
            self.ship_z.add(s.vessel.heave_m);
            self.force.add(s.contact_force_n);
            self.force_sum += s.contact_force_n;
            self.settled_steps += 1;
        }
        let in_contact = s.contact_force_n > 0.0;
        if self.was_in_contact && !in_contact && self.first_loss_t_s.is_none() {
            self.first_loss_t_s = Some(s.t_s);
        }
        self.was_in_contact = in_contact;
        if s.solver_unconverged && self.unconverged_at_s.len() < UNCONVERGED_LISTED {
            self.unconverged_at_s.push(s.t_s);
        }
        let state = s.control.safety.state.name();
        *self.safety_s.entry(state).or_insert(0.0) += dt;
        self.last_safety = state;
        for a in s.control.alarms.iter() {
            // looked up by name first: an alarm active for hours allocates its
            // key once, not on every step
            match self.alarms.get_mut(a.name()) {
                Some(stat) => stat.active_s += dt,
                None => {
                    self.alarms.insert(
                        a.name().to_string(),
                        AlarmStat {
                            first_t_s: s.t_s,
                            active_s: dt,
                        },
                    );
                }
            }
        }
        for (e, k, r) in &mut self.extremes {
            if let Some(v) = COLUMNS[*k].number(s) {
                r.add((e.convert)(v));
            }
        }
        self.min_pressure_pa = self.min_pressure_pa.min(s.pressures.min_pa);
    }

    pub fn finish(&self, run: RunInfo) -> Summary {
        let ratio = |tip: &Range, ship: &Range| {
            let s = ship.span();
            (s > 1e-9).then(|| 1.0 - tip.span() / s)
        };
        let n = self.settled_steps.max(1) as f64;
        let steps = (run.simulated_s / run.dt_s).round() as u64;
        let wall = run.wall_time_s;
        Summary {
            scenario: run.scenario,
            status: run.status,
            simulated_s: run.simulated_s,
            dt_s: run.dt_s,
            steps,
            wall_time_s: wall,
            real_time_factor: if wall > 0.0 {
                run.simulated_s / wall
            } else {
                f64::INFINITY
            },
            extremes: self.extremes.iter().map(|(e, _, r)| (e.key.to_string(), *r)).collect(),
            min_pressure_pa: self.min_pressure_pa,
            newton_iterations_per_step: run.newton_iterations as f64 / steps.max(1) as f64,
            substepped_steps: run.substepped_steps,
            unconverged_steps: run.unconverged_steps,
            unconverged_at_s: self.unconverged_at_s.clone(),
            controller: run.controller,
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
            first_contact_loss_t_s: self.first_loss_t_s,
            alarms: self.alarms.clone(),
            refusals: run.refusals,
            safety_state: self.last_safety.to_string(),
            safety_state_s: self.safety_s.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
            alarm_log: run.alarm_log,
            alarm_log_dropped: run.alarm_log_dropped,
        }
    }
}
