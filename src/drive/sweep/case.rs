//! One case of a sweep: a closed-loop run with no trace and no plots, reduced
//! to the figures the criteria judge.

use super::light::{LightFigures, LightTally};
use super::spec::{Case, Criteria, SweepMode, SweepSpec};
use crate::drive::scenario::{Event, Initial, Load, Platform, Scenario, ScenarioControl};
use crate::drive::session::{Flow, RunStatus, Session, SessionOptions, Sink};
use crate::output::trace::SummaryBuilder;
use crate::plant::control::MruConfig;
use crate::plant::safety::{Cond, Level};
use crate::plant::scene::Scene;
use crate::plant::vessel::VesselConfig;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};

/// The figures of one case (after the settling time unless said otherwise).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    pub case: Case,
    /// `completed`, or `error: …` (a diverged case is not workable).
    pub status: RunStatus,
    /// Largest distance of the tip from its target, m.
    pub tip_excursion_m: f64,
    /// Largest |F − F_d| / F_d (bumper mode; 0 in AMC), which the criterion
    /// `force_band_fraction` bounds.
    pub force_deviation_fraction: f64,
    /// Largest stroke usage of the luff and the telescope (0 mid-stroke, 1 at a stop).
    pub stroke_usage: f64,
    /// The conditions active at alarm level or above at any step after the
    /// settling time, by name: the machine's alarms and the safety
    /// system's conditions alike (`sea_state` among them above the
    /// in-service sea limit).
    pub alarms: Vec<String>,
    /// The safety system's conditions active after the settling time at
    /// prealarm level only.
    pub prealarms: Vec<String>,
    pub unconverged_steps: u64,
    /// The gangway's light as the machine is configured.
    pub light: LightFigures,
    /// The light with the in-service sea limit (`sea_state`) set aside.
    pub light_without_sea_limit: LightFigures,
    /// Workable for the machine as configured: every criterion, the
    /// in-service sea limit's condition included.
    pub workable: bool,
    /// The criteria it failed, joined by `+` (empty when workable).
    pub failing: String,
    /// Workable for the compensation alone: the same criteria with the
    /// in-service sea limit set aside.
    pub compensation_workable: bool,
    pub compensation_failing: String,
    /// Where a case whose verdict was already a fail stopped, s (`None`:
    /// it ran its whole duration). Its figures are those up to there.
    #[serde(default)]
    pub stopped_at_s: Option<f64>,
    /// The criteria that had already failed there, joined by `+`.
    #[serde(default)]
    pub stopped_by: String,
}

/// Which of a sweep's two questions a verdict answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Question {
    /// Where will this machine, as configured, let people cross?
    Machine,
    /// What can the compensation do, the in-service sea limit set aside?
    Compensation,
}

/// The condition that the compensation's question sets aside.
pub const SEA_LIMIT: Cond = Cond::SeaState;

impl CaseResult {
    /// `case` before its run: completed, with no figures, no alarm and no
    /// verdict yet.
    pub fn before_run(case: Case) -> Self {
        Self {
            case,
            status: RunStatus::Completed,
            tip_excursion_m: 0.0,
            force_deviation_fraction: 0.0,
            stroke_usage: 0.0,
            alarms: Vec::new(),
            prealarms: Vec::new(),
            unconverged_steps: 0,
            light: LightFigures::default(),
            light_without_sea_limit: LightFigures::default(),
            workable: false,
            failing: String::new(),
            compensation_workable: false,
            compensation_failing: String::new(),
            stopped_at_s: None,
            stopped_by: String::new(),
        }
    }

    /// The light a question reads.
    pub fn light_for(&self, q: Question) -> LightFigures {
        match q {
            Question::Machine => self.light,
            Question::Compensation => self.light_without_sea_limit,
        }
    }

    /// The alarms a question counts (the compensation's without the sea
    /// limit's).
    pub fn alarms_for(&self, q: Question) -> impl Iterator<Item = &String> {
        self.alarms
            .iter()
            .filter(move |a| q == Question::Machine || a.as_str() != SEA_LIMIT.name())
    }

    /// Whether a question finds the case workable, and what it failed.
    pub fn verdict(&self, q: Question) -> (bool, &str) {
        match q {
            Question::Machine => (self.workable, &self.failing),
            Question::Compensation => (self.compensation_workable, &self.compensation_failing),
        }
    }
}

/// The scenario of a case.
pub fn scenario(spec: &SweepSpec, case: &Case) -> Scenario {
    let bumper = spec.mode == SweepMode::Bumper;
    Scenario {
        name: format!("{}-{:05}", spec.name, case.index),
        file: String::new(),
        source_text: String::new(),
        description: String::new(),
        duration_s: spec.duration_s,
        // the AMC pose: mid-stroke, the tip on the platform face
        initial: Initial {
            slew_deg: 0.0,
            luff_deg: 0.0,
            telescope_m: 1.5,
        },
        vessel: VesselConfig::Irregular(spec.sea(case)),
        load: Load {
            tip_mass_kg: spec.tip_mass_kg,
        },
        // the bumper starts just pressed in (4 mm: 4 kN at the built-in
        // 1e6 N/m) wherever the sea has the vessel at t = 0: a face fixed at
        // the URDF's 9.29 m pressed it in by up to decimetres (135 kN at Hs
        // 1.5 m), a start transient no operator would make
        platform: Platform {
            contact: bumper,
            face_x_m: None,
            face_gap_m: bumper.then_some(-0.004),
        },
        control: ScenarioControl {
            preset: spec.preset.clone(),
            joystick_tau_s: None,
            force_target_n: spec.force_target_n,
        },
        mru: MruConfig::default(),
        events: vec![Event {
            t_s: 0.0,
            u_slew: None,
            u_luff: None,
            u_tele: None,
            mode: Some(if bumper { "bumper" } else { "amc" }.into()),
            tip_vel_m_s: None,
            hs_m: None,
            hs_ramp_s: None,
            tp_s: None,
            heading_deg: None,
        }],
        faults: Vec::new(),
        // an operability analysis asks what the compensation can do: the
        // safety system raises and logs, but does not lift off
        safety: crate::drive::scenario::ScenarioSafety { auto_lift_off: false },
        // the weather's gusts and the position reference's noise vary with
        // the case's seed, as its waves do
        station: spec.station.clone().map(|mut s| {
            s.seed = case.seed;
            s
        }),
    }
}

/// Which criteria fail, in a fixed order, for one of the two questions.
pub fn judge(r: &CaseResult, mode: SweepMode, c: &Criteria, q: Question) -> Vec<&'static str> {
    let light = r.light_for(q);
    // within a limit, and a number (NaN fails)
    let within = |v: f64, limit: f64| v.partial_cmp(&limit).is_some_and(|o| o.is_le());
    let mut fail = Vec::new();
    if !r.status.is_completed() {
        fail.push("diverged");
    }
    if !within(r.tip_excursion_m, c.max_tip_excursion_m) {
        fail.push("tip_excursion");
    }
    if mode == SweepMode::Bumper && !within(r.force_deviation_fraction, c.force_band_fraction) {
        fail.push("force_band");
    }
    if !within(r.stroke_usage, c.max_stroke_usage) {
        fail.push("stroke_usage");
    }
    if c.no_alarm && r.alarms_for(q).next().is_some() {
        fail.push("alarm");
    }
    if light.red_s > 0.0 {
        fail.push("red_light");
    }
    if !within(light.prealarm_fraction, c.max_prealarm_fraction) {
        fail.push("prealarm");
    }
    fail
}

/// The criteria whose failure a run cannot undo: the maxima only grow
/// (the tip's excursion, the force's deviation, the stroke used), an alarm
/// or a red light once seen stays seen, and the prealarm's share is decided
/// once its time passes the share of the whole settled run. Judged for the
/// compensation's question: a case that fails it fails the machine's too
/// (the machine's criteria are the compensation's and the sea limit's).
/// `prealarm_s` is the time yellow so far (the compensation's light), and
/// `settled_in_run_s` the settled part of the whole run, s.
fn decided_failures(
    partial: &CaseResult,
    spec: &SweepSpec,
    prealarm_s: f64,
    settled_in_run_s: f64,
) -> Vec<&'static str> {
    judge(partial, spec.mode, &spec.criteria, Question::Compensation)
        .into_iter()
        .filter(|f| match *f {
            "prealarm" => prealarm_s > spec.criteria.max_prealarm_fraction * settled_in_run_s,
            "diverged" => false,
            _ => true,
        })
        .collect()
}

/// For a case stopped at `stopped_at_s` and judged again by other criteria:
/// what those criteria find failed for good on its figures up to the stop
/// (`None`: nothing, and the case must run again to be judged).
pub fn still_decided(r: &CaseResult, spec: &SweepSpec, stopped_at_s: f64) -> Option<String> {
    let settled_so_far_s = (stopped_at_s - crate::output::trace::SETTLE_S).max(0.0);
    let settled_in_run_s = (spec.duration_s - crate::output::trace::SETTLE_S).max(0.0);
    // the prealarm's time so far, from its share of the settled time so far
    let prealarm_s = r.light_without_sea_limit.prealarm_fraction * settled_so_far_s;
    let decided = decided_failures(r, spec, prealarm_s, settled_in_run_s);
    (!decided.is_empty()).then(|| decided.join("+"))
}

/// How often a running case asks whether its verdict is already a fail,
/// steps (1 s at the 2 ms step).
const EARLY_STOP_CHECK_STEPS: u64 = 500;

/// Runs one case on `scene` (a fresh copy per case: cases share nothing).
/// Its figures are the run summary's, so a case reads as `run` would. With
/// `early_stop`, a case whose verdict is already a fail stops there (its
/// verdict is then what the whole run's would be).
pub fn run_case(
    spec: &SweepSpec,
    case: &Case,
    scene: Scene,
    interrupt: &AtomicBool,
    early_stop: bool,
) -> Option<CaseResult> {
    let f_d = spec.force_target_n.unwrap_or(scene.params.control.force_target_n);
    let mut result = CaseResult::before_run(*case);
    let opts = SessionOptions::default();
    let mut session = match Session::new(scenario(spec, case), scene, &opts) {
        Ok(s) => s,
        Err(e) => {
            result.status = RunStatus::Error(e.to_string());
            return Some(judged(result, spec));
        }
    };
    let summary = SummaryBuilder::new(session.dt_s(), session.rig().plant.scene.model.limits);
    let settle_step = summary.settle_step();
    let last_step = session.step_at(spec.duration_s);
    let mut figures = CaseFigures {
        summary,
        light: LightTally::machine(settle_step),
        light_without_sea_limit: LightTally::recomputed(Some(SEA_LIMIT), settle_step),
        interrupt,
        interrupted: false,
        early: early_stop.then(|| EarlyStop {
            spec,
            template: result.clone(),
            f_d,
            settled_steps_in_run: last_step.saturating_sub(settle_step),
            stopped: None,
        }),
    };
    figures.add(session.steps(), &session.sample());
    let status = match session.run(last_step, &mut [&mut figures]) {
        Ok(_) => RunStatus::Completed,
        Err(e) => RunStatus::Error(e.to_string()),
    };
    if figures.interrupted {
        return None;
    }
    if let Some((t_s, by)) = figures.early.as_ref().and_then(|e| e.stopped.clone()) {
        result.stopped_at_s = Some(t_s);
        result.stopped_by = by;
    }
    let summary = figures
        .summary
        .finish(crate::drive::runner::run_info(&session, status, 0.0));
    fill(&mut result, &summary, &figures, f_d, spec);
    Some(judged(result, spec))
}

/// A case's figures from its run's summary and lights.
fn fill(
    result: &mut CaseResult,
    summary: &crate::output::trace::Summary,
    figures: &CaseFigures,
    f_d: f64,
    spec: &SweepSpec,
) {
    let force = &summary.contact_force_after_settle_n;
    result.status = summary.status.clone();
    result.tip_excursion_m = summary.tip_excursion_max_m.unwrap_or(0.0);
    if spec.mode == SweepMode::Bumper {
        result.force_deviation_fraction = ((f_d - force.min).max(force.max - f_d) / f_d).max(0.0);
    }
    result.stroke_usage = summary.stroke_usage_max;
    for (name, c) in &summary.conditions {
        match c.severity_after_settle {
            Some(Level::Prealarm) => result.prealarms.push(name.clone()),
            Some(_) => result.alarms.push(name.clone()),
            None => {}
        }
    }
    result.unconverged_steps = summary.unconverged_steps;
    result.light = figures.light.figures(summary.dt_s);
    result.light_without_sea_limit = figures.light_without_sea_limit.figures(summary.dt_s);
}

/// A case on the driver: the run's summary, the two lights, Ctrl-C, and
/// the early stop.
struct CaseFigures<'a> {
    summary: SummaryBuilder,
    light: LightTally,
    light_without_sea_limit: LightTally,
    interrupt: &'a AtomicBool,
    interrupted: bool,
    early: Option<EarlyStop<'a>>,
}

/// What the early stop needs: the figures so far judged as the end judges
/// them, and where it stopped, with why.
struct EarlyStop<'a> {
    spec: &'a SweepSpec,
    template: CaseResult,
    f_d: f64,
    settled_steps_in_run: u64,
    stopped: Option<(f64, String)>,
}

impl CaseFigures<'_> {
    /// The criteria already failed for good at `session`'s step.
    fn decided(&self, session: &Session) -> Vec<&'static str> {
        let Some(e) = &self.early else {
            return Vec::new();
        };
        let summary = self
            .summary
            .finish(crate::drive::runner::run_info(session, RunStatus::Completed, 0.0));
        let mut partial = e.template.clone();
        fill(&mut partial, &summary, self, e.f_d, e.spec);
        let dt_s = session.dt_s();
        decided_failures(
            &partial,
            e.spec,
            self.light_without_sea_limit.prealarm_steps() as f64 * dt_s,
            e.settled_steps_in_run as f64 * dt_s,
        )
    }
}

impl CaseFigures<'_> {
    fn add(&mut self, step: u64, s: &crate::plant::sim::Sample) {
        self.light.add(step, &s.control.safety);
        self.light_without_sea_limit.add(step, &s.control.safety);
        self.summary.add(step, s);
    }
}

impl Sink for CaseFigures<'_> {
    fn after_step(&mut self, session: &Session) -> Flow {
        if session.steps().is_multiple_of(500) && self.interrupt.load(Ordering::Relaxed) {
            self.interrupted = true;
            return Flow::Stop;
        }
        self.add(session.steps(), &session.sample());
        if self.early.is_some() && session.steps().is_multiple_of(EARLY_STOP_CHECK_STEPS) {
            let decided = self.decided(session);
            if !decided.is_empty() {
                if let Some(e) = &mut self.early {
                    e.stopped = Some((session.t_s(), decided.join("+")));
                }
                return Flow::Stop;
            }
        }
        Flow::Continue
    }
}

/// A case's figures judged by `spec`'s criteria, for both questions.
pub fn judged(mut r: CaseResult, spec: &SweepSpec) -> CaseResult {
    let fail = judge(&r, spec.mode, &spec.criteria, Question::Machine);
    r.workable = fail.is_empty();
    r.failing = fail.join("+");
    let fail = judge(&r, spec.mode, &spec.criteria, Question::Compensation);
    r.compensation_workable = fail.is_empty();
    r.compensation_failing = fail.join("+");
    r
}

#[cfg(test)]
#[path = "case_tests.rs"]
mod tests;
