//! Scoring: a [`Scorer`] follows a session step by step and the actions it
//! receives, tracks the objectives in order, measures the metrics the rules
//! score, and gives a [`ScoreReport`]. The same scorer runs live (the window's
//! objective list) and over a replayed recording (`gangway-sim score`).

use super::{Condition, Exercise, Objective, Rule};
use crate::drive::record::{Recording, ReplayError, Replayed};
use crate::drive::session::{Action, AppliedAction, Session};
use crate::plant::control::Mode;
use crate::plant::safety::SafetyState;
use crate::plant::scene::SceneSource;
use serde::{Deserialize, Serialize};

/// What a rule scores; every metric is better lower.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// When the last objective was met, s (not met: no points).
    TimeToCompleteS,
    /// The highest contact force within `LANDING_WINDOW_S` of a touch-down, N.
    LandingPeakForceN,
    /// Time in bumper mode (after `BUMPER_SETTLE_S`) with the force outside the band, s.
    OutsideForceBandS,
    /// Entries into the pre-alarm state.
    Prealarms,
    /// Entries into the alarm state.
    Alarms,
    /// The longest time from an alarm or pre-alarm to the trainee's reaction
    /// (acknowledge, lift off or E-stop), or to its clearing unanswered, s.
    ReactionTimeS,
    /// Lift-off while the light is green in bumper mode (people may be
    /// crossing), or an E-stop during a transfer with no alarm or fault.
    UnsafeActions,
    /// The largest telescope stroke usage while the bumper was on the face
    /// (0 at mid-stroke, 1 at a stop, as the safety system measures it;
    /// never on the face: not measured).
    TelescopeUsage,
}

impl Metric {
    pub fn unit(self) -> &'static str {
        match self {
            Metric::TimeToCompleteS | Metric::OutsideForceBandS | Metric::ReactionTimeS => "s",
            Metric::LandingPeakForceN => "N",
            Metric::TelescopeUsage => "",
            Metric::Prealarms | Metric::Alarms | Metric::UnsafeActions => "",
        }
    }
}

/// A touch-down's impact is the peak force this long after it, s (the bumper
/// rebounds or settles within ~1 s at 1e6 N/m on the telescope's mass).
pub const LANDING_WINDOW_S: f64 = 2.0;
/// A new touch-down needs the bumper clear of the face this long first, s.
const CLEAR_BEFORE_LANDING_S: f64 = 1.0;
/// The force band is judged once bumper mode has run this long, s (its
/// engagement transient).
pub const BUMPER_SETTLE_S: f64 = 3.0;

/// The state the scorer last saw, for judging an action when it came.
#[derive(Debug, Clone, Copy, Default)]
struct Seen {
    step: u64,
    mode: Mode,
    state: SafetyState,
    faults: bool,
    alarms: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectiveScore {
    pub text: String,
    /// When it was met (its condition held for its hold time), s.
    pub met_at_s: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleScore {
    pub metric: Metric,
    /// The measured value (`null`: not measurable, as the time of an exercise
    /// not completed).
    pub value: Option<f64>,
    pub unit: String,
    pub points: f64,
    pub max_points: f64,
    /// The value passed the rule's `fail_above`.
    pub failed: bool,
    pub reason: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnsafeAction {
    pub t_s: f64,
    pub what: String,
}

/// The score of one session.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScoreReport {
    pub exercise: String,
    pub title: String,
    pub total: f64,
    pub max: f64,
    pub pass_score: f64,
    pub pass: bool,
    pub completed: bool,
    /// Why it failed, one line each (empty when it passed).
    pub failing: Vec<String>,
    pub objectives: Vec<ObjectiveScore>,
    pub rules: Vec<RuleScore>,
    pub unsafe_actions: Vec<UnsafeAction>,
    /// Each alarm or pre-alarm episode's reaction time, s.
    pub reaction_times_s: Vec<f64>,
    pub duration_s: f64,
}

/// Follows one session.
#[derive(Debug, Clone)]
pub struct Scorer {
    objectives: Vec<Objective>,
    band: f64,
    face_x_m: Option<f64>,
    next: usize,
    /// The session's step, s: every time below is a step count, so the
    /// figures carry no summed rounding.
    dt_s: f64,
    held_since: Option<u64>,
    met_at: Vec<Option<u64>>,
    seen: Seen,
    clear_since: Option<u64>,
    landing_at: Option<u64>,
    landing_peak_n: f64,
    bumper_since: Option<u64>,
    outside_band_steps: u64,
    prealarms: u32,
    alarms: u32,
    episode_since: Option<u64>,
    reaction_steps: Vec<u64>,
    unsafe_actions: Vec<UnsafeAction>,
    /// Bumper mode waits for the deck crew's clear to land (a team exercise).
    needs_clear_to_land: bool,
    cleared_to_land: bool,
    /// The joints' limits, and the largest telescope stroke usage on the
    /// face so far.
    limits: crate::model::JointLimits,
    telescope_usage: f64,
}

impl Scorer {
    pub fn new(exercise: &Exercise, session: &Session) -> Self {
        let mut s = Self {
            objectives: exercise.objectives.clone(),
            band: exercise.force_band_fraction,
            face_x_m: session.rig().plant.platform_face_x_m(),
            next: 0,
            dt_s: session.dt_s(),
            held_since: None,
            met_at: vec![None; exercise.objectives.len()],
            seen: Seen::default(),
            clear_since: Some(0),
            landing_at: None,
            landing_peak_n: 0.0,
            bumper_since: None,
            outside_band_steps: 0,
            prealarms: 0,
            alarms: 0,
            episode_since: None,
            reaction_steps: Vec::new(),
            unsafe_actions: Vec::new(),
            needs_clear_to_land: exercise.clear_to_land,
            cleared_to_land: false,
            limits: session.rig().plant.scene.model.limits,
            telescope_usage: f64::NEG_INFINITY,
        };
        s.observe(session);
        s
    }

    /// The simulated time last seen, s.
    pub fn t_s(&self) -> f64 {
        self.time_s(self.seen.step)
    }

    /// The time of step `step`, s.
    fn time_s(&self, step: u64) -> f64 {
        step as f64 * self.dt_s
    }

    /// The whole steps nearest `t_s` seconds.
    fn steps_in(&self, t_s: f64) -> u64 {
        (t_s / self.dt_s).round() as u64
    }

    /// The objectives met so far, each with its time.
    pub fn objectives(&self) -> impl Iterator<Item = (&Objective, Option<f64>)> {
        self.objectives
            .iter()
            .zip(self.met_at.iter().map(|m| m.map(|k| self.time_s(k))))
    }

    /// Each finished episode's reaction, and the open one's so far, s.
    fn reaction_times_s(&self) -> impl Iterator<Item = f64> + '_ {
        let open = self.episode_since.map(|k| self.seen.step.saturating_sub(k));
        self.reaction_steps.iter().copied().chain(open).map(|k| self.time_s(k))
    }

    /// An action the session received, judged by the state it came in.
    pub fn observe_action(&mut self, a: &AppliedAction) {
        if a.outcome.is_err() {
            return;
        }
        let s = self.seen;
        let react = matches!(a.action, Action::Acknowledge | Action::LiftOff | Action::EStop);
        if react {
            if let Some(since) = self.episode_since.take() {
                self.reaction_steps.push(a.step.saturating_sub(since));
            }
        }
        if a.action == Action::ClearToLand {
            self.cleared_to_land = true;
        }
        let unsafe_what = match a.action {
            Action::RequestMode(Mode::Bumper)
                if self.needs_clear_to_land && !self.cleared_to_land && s.mode != Mode::Bumper =>
            {
                Some("bumper mode engaged without the deck crew's clear to land")
            }
            Action::LiftOff if s.mode == Mode::Bumper && s.state == SafetyState::Normal => {
                Some("lift-off while the light was green in bumper mode (people may be crossing)")
            }
            Action::EStop if s.mode == Mode::Bumper && s.state == SafetyState::Normal && !s.faults && !s.alarms => {
                Some("E-stop during a transfer with no alarm and no fault")
            }
            _ => None,
        };
        if let Some(what) = unsafe_what {
            self.unsafe_actions.push(UnsafeAction {
                t_s: self.time_s(a.step),
                what: what.into(),
            });
        }
    }

    /// The session after a step.
    pub fn observe(&mut self, session: &Session) {
        let smp = session.sample();
        let k = session.steps();
        let force = smp.contact_force_n;
        let contact = force > 0.0;
        let state = smp.control.safety.state;
        let mode = smp.control.mode;
        let f_d = session.rig().controller.force_target_n;
        let in_band = contact && (force - f_d).abs() <= self.band * f_d;
        // landings: a touch-down after the bumper was clear for a while
        if contact {
            if self
                .clear_since
                .is_some_and(|c| k.saturating_sub(c) >= self.steps_in(CLEAR_BEFORE_LANDING_S))
            {
                self.landing_at = Some(k);
            }
            self.clear_since = None;
            if self
                .landing_at
                .is_some_and(|l| k.saturating_sub(l) <= self.steps_in(LANDING_WINDOW_S))
            {
                self.landing_peak_n = self.landing_peak_n.max(force);
            }
        } else if self.clear_since.is_none() {
            self.clear_since = Some(k);
        }
        if contact {
            let k = crate::model::TELESCOPE;
            let used = self.limits.usage(k, smp.joints.position[k]);
            self.telescope_usage = self.telescope_usage.max(used);
        }
        // the force band in bumper mode, after its engagement transient
        if mode == Mode::Bumper {
            let since = *self.bumper_since.get_or_insert(k);
            if k.saturating_sub(since) >= self.steps_in(BUMPER_SETTLE_S) && !in_band {
                self.outside_band_steps += k.saturating_sub(self.seen.step);
            }
        } else {
            self.bumper_since = None;
        }
        // alarm episodes and their reactions
        let was = self.seen.state;
        if state != was {
            match state {
                SafetyState::Prealarm => self.prealarms += 1,
                SafetyState::Alarm => self.alarms += 1,
                _ => {}
            }
            let raised = matches!(state, SafetyState::Prealarm | SafetyState::Alarm);
            if raised && self.episode_since.is_none() && was == SafetyState::Normal {
                self.episode_since = Some(k);
            }
            if state == SafetyState::Normal {
                if let Some(since) = self.episode_since.take() {
                    self.reaction_steps.push(k.saturating_sub(since));
                }
            }
        }
        // the objectives, in order
        if let Some(o) = self.objectives.get(self.next) {
            let q = smp.joints.position;
            let gap = self.face_x_m.map(|x| x - smp.tip_in_world.x);
            let holds = condition_holds(&o.when, mode, contact, in_band, state, q[2], q[1].to_degrees(), gap);
            if holds {
                let since = *self.held_since.get_or_insert(k);
                if k.saturating_sub(since) >= self.steps_in(o.hold_s) {
                    self.met_at[self.next] = Some(k);
                    self.next += 1;
                    self.held_since = None;
                }
            } else {
                self.held_since = None;
            }
        }
        self.seen = Seen {
            step: k,
            mode,
            state,
            faults: !smp.control.safety.faults.is_empty(),
            alarms: !smp.control.alarms.is_empty(),
        };
    }

    /// The metric's value now (`None`: not measurable yet).
    pub fn metric(&self, m: Metric) -> Option<f64> {
        Some(match m {
            Metric::TimeToCompleteS => return self.met_at.last().copied().flatten().map(|k| self.time_s(k)),
            Metric::LandingPeakForceN => self.landing_peak_n,
            Metric::OutsideForceBandS => self.time_s(self.outside_band_steps),
            Metric::Prealarms => self.prealarms as f64,
            Metric::Alarms => self.alarms as f64,
            Metric::ReactionTimeS => self.reaction_times_s().fold(0.0, f64::max),
            Metric::UnsafeActions => self.unsafe_actions.len() as f64,
            Metric::TelescopeUsage => return self.telescope_usage.is_finite().then_some(self.telescope_usage),
        })
    }

    /// The score as it stands (at the session's end: the final score).
    pub fn report(&self, exercise: &Exercise) -> ScoreReport {
        let rules: Vec<RuleScore> = exercise
            .rules
            .iter()
            .map(|r| rule_score(r, self.metric(r.metric)))
            .collect();
        let total: f64 = rules.iter().map(|r| r.points).sum();
        let max = exercise.max_points();
        let completed = self.next == self.objectives.len();
        let mut failing = Vec::new();
        if !completed {
            failing.push(format!(
                "objective {} not met: {}",
                self.next + 1,
                self.objectives[self.next].text
            ));
        }
        for r in rules.iter().filter(|r| r.failed) {
            failing.push(format!(
                "{}: {} {} is above the limit",
                name(r.metric),
                r.value.map_or("-".into(), |v| format!("{v:.3}")),
                r.unit
            ));
        }
        if total < exercise.pass_score {
            failing.push(format!(
                "total {total:.1} is below the pass mark {}",
                exercise.pass_score
            ));
        }
        ScoreReport {
            exercise: exercise.name.clone(),
            title: exercise.title.clone(),
            total,
            max,
            pass_score: exercise.pass_score,
            pass: failing.is_empty(),
            completed,
            failing,
            objectives: self
                .objectives()
                .map(|(o, t)| ObjectiveScore {
                    text: o.text.clone(),
                    met_at_s: t,
                })
                .collect(),
            rules,
            unsafe_actions: self.unsafe_actions.clone(),
            reaction_times_s: self.reaction_times_s().collect(),
            duration_s: self.t_s(),
        }
    }
}

/// The metric's name as written in an exercise file.
pub fn name(m: Metric) -> String {
    serde_json::to_value(m)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

#[allow(clippy::too_many_arguments)]
fn condition_holds(
    c: &Condition,
    mode: Mode,
    contact: bool,
    in_band: bool,
    state: SafetyState,
    telescope_m: f64,
    luff_deg: f64,
    gap_m: Option<f64>,
) -> bool {
    c.mode.is_none_or(|m| m == mode)
        && c.contact.is_none_or(|k| k == contact)
        && c.force_in_band.is_none_or(|b| b == in_band)
        && c.safety_state.is_none_or(|s| s == state)
        && c.telescope_max_m.is_none_or(|x| telescope_m <= x)
        && c.luff_max_deg.is_none_or(|x| luff_deg <= x)
        && c.face_gap_max_m.is_none_or(|x| gap_m.is_some_and(|g| g <= x))
        && c.face_gap_min_m.is_none_or(|x| gap_m.is_some_and(|g| g >= x))
}

/// A rule's points for a value: full at or below `full_at`, none at or above
/// `zero_at`, linear between; no value (not measurable) scores nothing.
pub fn rule_score(r: &Rule, value: Option<f64>) -> RuleScore {
    let points = value.map_or(0.0, |v| {
        r.points * ((r.zero_at - v) / (r.zero_at - r.full_at)).clamp(0.0, 1.0)
    });
    RuleScore {
        metric: r.metric,
        value,
        unit: r.metric.unit().to_string(),
        points,
        max_points: r.points,
        failed: match (r.fail_above, value) {
            (Some(limit), Some(v)) => v > limit,
            (Some(_), None) => r.metric == Metric::TimeToCompleteS,
            _ => false,
        },
        reason: r.reason.clone(),
    }
}

/// Refuses to score `rec` (read from `path`) against an exercise whose
/// scenario is not the one recorded: its objectives and rules would judge
/// another session.
pub fn check_is_of(rec: &Recording, path: &str, exercise: &Exercise) -> Result<(), ReplayError> {
    let recorded = rec.scenario(path)?;
    if recorded.same_session_as(&exercise.scenario) {
        return Ok(());
    }
    Err(ReplayError::NotTheExercise {
        path: path.into(),
        recorded: rec.header.scenario_name.clone(),
        exercise: exercise.name.clone(),
        named: rec
            .header
            .exercise
            .as_ref()
            .map_or(String::new(), |e| format!(", which it names: {e}")),
    })
}

/// Replays `rec` (read from `path`) headless with a scorer following it
/// (refused where the recording is not of the exercise: [`check_is_of`]).
pub fn score_recording(
    rec: &Recording,
    path: &str,
    exercise: &Exercise,
    source: &SceneSource,
) -> Result<ScoreReport, ReplayError> {
    check_is_of(rec, path, exercise)?;
    let mut scorer: Option<Scorer> = None;
    rec.replay_observed(path, source, |r| match r {
        Replayed::Start(s) => scorer = Some(Scorer::new(exercise, s)),
        Replayed::Action(a) => {
            if let Some(sc) = scorer.as_mut() {
                sc.observe_action(a);
            }
        }
        Replayed::Step(s) => {
            if let Some(sc) = scorer.as_mut() {
                sc.observe(s);
            }
        }
    })?;
    // the replay shows its start before any step (an invariant, not input)
    Ok(scorer.expect("a replay starts").report(exercise))
}
