//! The summary as a run goes: the extremes of every column, the force's
//! statistics in contact, each condition's time and count, gathered step by
//! step and finished into a [`Summary`].

use super::*;

/// The machine's alarms and the safety system's conditions, a slot each.
pub(super) const CONDITION_SLOTS: usize = Alarm::ALL.len() + Cond::COUNT;

/// One condition's figures as the run goes.
#[derive(Debug, Clone, Copy)]
pub(super) struct ConditionTally {
    pub(super) name: &'static str,
    pub(super) source: ConditionSource,
    pub(super) severity: Level,
    pub(super) first_step: u64,
    pub(super) active_steps: u64,
    pub(super) after_settle_steps: u64,
    pub(super) severity_after_settle: Option<Level>,
}

/// Gathers the summary from one sample per step. Its times are step counts
/// times the step, so they carry no summed rounding.
pub struct SummaryBuilder {
    pub(super) dt_s: f64,
    pub(super) limits: JointLimits,
    pub(super) tip_excursion_max_m: Option<f64>,
    pub(super) stroke_usage_max: f64,
    /// The first step of the settled part (`SETTLE_S`, to the nearest step).
    pub(super) settle_step: u64,
    pub(super) last_step: u64,
    pub(super) extremes: Vec<(Extreme, usize, Range)>,
    pub(super) min_pressure_pa: f64,
    pub(super) tip_x: Range,
    pub(super) tip_z: Range,
    pub(super) ship_x: Range,
    pub(super) ship_z: Range,
    pub(super) force: Range,
    pub(super) force_sum: f64,
    /// Settled samples that the compensation's figures gathered.
    pub(super) settled_steps: u64,
    /// The first step at which the safety system held the valves (lift-off
    /// or E-stop): the compensation's figures stop there.
    pub(super) taken_over_step: Option<u64>,
    pub(super) was_in_contact: bool,
    pub(super) first_loss_step: Option<u64>,
    /// Each condition raised so far, by name.
    /// (the machine's alarms first, in [`Alarm::ALL`]'s order, then the
    /// safety system's, in [`Cond::ALL`]'s: a slot each, no look-up by name
    /// on a step)
    pub(super) conditions: [Option<ConditionTally>; CONDITION_SLOTS],
    /// Steps in each safety state after the settling time.
    pub(super) safety_steps_after_settle: BTreeMap<SafetyState, u64>,
    pub(super) held_back_steps_after_settle: u64,
    pub(super) unconverged_at_step: Vec<u64>,
    /// Steps in each safety state, but for the run of steps in the state
    /// now (`safety_run`), counted into it when the state changes.
    pub(super) safety_steps: BTreeMap<SafetyState, u64>,
    pub(super) safety_run: Option<(SafetyState, u64)>,
    pub(super) last_safety: SafetyState,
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
    pub(super) fn add_conditions(&mut self, step: u64, steps: u64, settled_steps: Option<u64>, s: &Sample) {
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
