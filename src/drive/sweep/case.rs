//! One case of a sweep: a closed-loop run with no trace and no plots, reduced
//! to the figures the criteria judge.

use super::spec::{Case, Criteria, SweepMode, SweepSpec};
use crate::control::MruConfig;
use crate::scenario::{Event, Initial, Load, Platform, Scenario, ScenarioControl};
use crate::scene::Scene;
use crate::session::{Flow, RunStatus, Session, SessionOptions, Sink};
use crate::trace::SummaryBuilder;
use crate::vessel::VesselConfig;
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
    /// Largest |F − F_d| / F_d (bumper mode; 0 in AMC).
    pub force_band_fraction: f64,
    /// Largest stroke usage of the luff and the telescope (0 mid-stroke, 1 at a stop).
    pub stroke_usage: f64,
    /// Alarms raised after the settling time, by name.
    pub alarms: Vec<String>,
    pub unconverged_steps: u64,
    pub workable: bool,
    /// The criteria it failed, joined by `+` (empty when workable).
    pub failing: String,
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
        safety: crate::scenario::ScenarioSafety { auto_lift_off: false },
    }
}

/// Which criteria fail, in a fixed order.
pub fn judge(r: &CaseResult, mode: SweepMode, c: &Criteria) -> Vec<&'static str> {
    // within a limit, and a number (NaN fails)
    let within = |v: f64, limit: f64| v.partial_cmp(&limit).is_some_and(|o| o.is_le());
    let mut fail = Vec::new();
    if !r.status.is_completed() {
        fail.push("diverged");
    }
    if !within(r.tip_excursion_m, c.max_tip_excursion_m) {
        fail.push("tip_excursion");
    }
    if mode == SweepMode::Bumper && !within(r.force_band_fraction, c.force_band_fraction) {
        fail.push("force_band");
    }
    if !within(r.stroke_usage, c.max_stroke_usage) {
        fail.push("stroke_usage");
    }
    if c.no_alarm && !r.alarms.is_empty() {
        fail.push("alarm");
    }
    fail
}

/// Runs one case on `scene` (a fresh copy per case: cases share nothing).
/// Its figures are the run summary's, so a case reads as `run` would.
pub fn run_case(spec: &SweepSpec, case: &Case, scene: Scene, interrupt: &AtomicBool) -> Option<CaseResult> {
    let f_d = spec.force_target_n.unwrap_or(scene.params.control.force_target_n);
    let mut result = CaseResult {
        case: *case,
        status: RunStatus::Completed,
        tip_excursion_m: 0.0,
        force_band_fraction: 0.0,
        stroke_usage: 0.0,
        alarms: Vec::new(),
        unconverged_steps: 0,
        workable: false,
        failing: String::new(),
    };
    let opts = SessionOptions::default();
    let mut session = match Session::new(scenario(spec, case), scene, &opts) {
        Ok(s) => s,
        Err(e) => {
            result.status = RunStatus::Error(e.to_string());
            return Some(finish(result, spec));
        }
    };
    let mut figures = CaseFigures {
        summary: SummaryBuilder::new(session.dt_s(), session.rig().plant.scene.model.limits),
        interrupt,
        interrupted: false,
    };
    figures.summary.add(session.steps(), &session.sample());
    let status = match session.run(session.step_at(spec.duration_s), &mut [&mut figures]) {
        Ok(_) => RunStatus::Completed,
        Err(e) => RunStatus::Error(e.to_string()),
    };
    if figures.interrupted {
        return None;
    }
    let summary = figures.summary.finish(crate::runner::run_info(&session, status, 0.0));
    let force = &summary.contact_force_after_settle_n;
    result.status = summary.status;
    result.tip_excursion_m = summary.tip_excursion_max_m.unwrap_or(0.0);
    if spec.mode == SweepMode::Bumper {
        result.force_band_fraction = ((f_d - force.min).max(force.max - f_d) / f_d).max(0.0);
    }
    result.stroke_usage = summary.stroke_usage_max;
    result.alarms = summary.alarms_after_settle;
    result.unconverged_steps = summary.unconverged_steps;
    Some(finish(result, spec))
}

/// A case on the driver: the run's summary, and Ctrl-C.
struct CaseFigures<'a> {
    summary: SummaryBuilder,
    interrupt: &'a AtomicBool,
    interrupted: bool,
}

impl Sink for CaseFigures<'_> {
    fn after_step(&mut self, session: &Session) -> Flow {
        if session.steps().is_multiple_of(500) && self.interrupt.load(Ordering::Relaxed) {
            self.interrupted = true;
            return Flow::Stop;
        }
        self.summary.add(session.steps(), &session.sample());
        Flow::Continue
    }
}

fn finish(mut r: CaseResult, spec: &SweepSpec) -> CaseResult {
    let fail = judge(&r, spec.mode, &spec.criteria);
    r.workable = fail.is_empty();
    r.failing = fail.join("+");
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(tip: f64, force: f64, stroke: f64, alarms: &[&str]) -> CaseResult {
        CaseResult {
            case: Case {
                index: 0,
                hs_m: 1.0,
                tp_s: 8.0,
                heading_deg: 180.0,
                seed: 1,
            },
            status: RunStatus::Completed,
            tip_excursion_m: tip,
            force_band_fraction: force,
            stroke_usage: stroke,
            alarms: alarms.iter().map(|a| a.to_string()).collect(),
            unconverged_steps: 0,
            workable: false,
            failing: String::new(),
        }
    }

    #[test]
    fn each_criterion_fails_on_its_own_and_nan_fails() {
        let c = Criteria {
            max_tip_excursion_m: 0.1,
            force_band_fraction: 0.25,
            max_stroke_usage: 0.9,
            no_alarm: true,
        };
        let b = SweepMode::Bumper;
        assert!(judge(&result(0.05, 0.2, 0.5, &[]), b, &c).is_empty());
        assert_eq!(judge(&result(0.2, 0.2, 0.5, &[]), b, &c), ["tip_excursion"]);
        assert_eq!(judge(&result(0.05, 0.3, 0.5, &[]), b, &c), ["force_band"]);
        assert!(
            judge(&result(0.05, 0.3, 0.5, &[]), SweepMode::Amc, &c).is_empty(),
            "AMC has no band"
        );
        assert_eq!(judge(&result(0.05, 0.2, 0.95, &[]), b, &c), ["stroke_usage"]);
        assert_eq!(judge(&result(0.05, 0.2, 0.5, &["pressure_high"]), b, &c), ["alarm"]);
        assert_eq!(judge(&result(f64::NAN, 0.2, 0.5, &[]), b, &c), ["tip_excursion"]);
        let mut d = result(0.05, 0.2, 0.5, &[]);
        d.status = RunStatus::Error("diverged".into());
        assert_eq!(judge(&d, b, &c), ["diverged"]);
    }
}
