//! What the live session publishes for its front ends to show: the sample,
//! the controller's preset and gains, the exercise or replay, the transport,
//! and the safety system's view.

use super::VesselChoice;
use crate::drive::session::Session;
use crate::plant::control::PresetParams;
use crate::plant::safety::{Cond, Level, LogEntry};
use crate::plant::sim::Sample;

/// What the panels show.
#[derive(Debug, Clone)]
pub struct Status {
    pub sample: Sample,
    pub preset: String,
    pub presets: Vec<String>,
    pub gains: PresetParams,
    pub force_target_n: f64,
    /// The last refused mode request, with its reason.
    pub refusal: Option<String>,
    /// Why the simulation stopped, if it did (its first line says what went
    /// wrong, the rest is the state dump); the window offers a reset.
    pub failure: Option<String>,
    /// The exercise being run, if the session is one.
    pub exercise: Option<crate::drive::exercise::live::ExerciseView>,
    /// The recording being played back, if one is.
    pub replay: Option<crate::drive::playback::ReplayView>,
    pub paused: bool,
    pub speed: f64,
    pub scenario: String,
    pub scenarios: Vec<String>,
    pub vessel: VesselChoice,
    /// Simulated time behind (+) or ahead of wall time × speed since the last reset, %.
    pub drift_pct: f64,
    pub fps: f32,
    /// Whether a gamepad is connected (feature `gamepad`).
    pub gamepad: Option<String>,
    pub safety: SafetyView,
    /// The file the session is recorded into, or why it is not.
    pub recording: Option<String>,
}

impl Status {
    /// The status of `session` now, with its last refusal; the caller fills in
    /// what only it knows (pause, speed, drift, frame rate, gamepad).
    pub fn from_session(session: &Session, vessel: VesselChoice) -> Self {
        let c = &session.rig().controller;
        Self {
            sample: session.sample(),
            preset: c.preset_name().to_string(),
            presets: c.preset_names(),
            gains: c.gains.clone(),
            force_target_n: c.force_target_n,
            refusal: session.refusals().last().map(|r| r.to_string()),
            failure: None,
            exercise: None,
            replay: None,
            paused: false,
            speed: 1.0,
            scenario: session.scenario().name.clone(),
            scenarios: crate::drive::scenario::BUILTIN
                .iter()
                .map(|(n, _)| n.to_string())
                .collect(),
            vessel,
            drift_pct: 0.0,
            fps: 0.0,
            gamepad: None,
            safety: SafetyView::of(session),
            recording: None,
        }
    }
}

/// What the panels show of the safety system.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SafetyView {
    /// Active conditions: the condition (its name and text), level, acknowledged.
    pub active: Vec<(Cond, Level, bool)>,
    /// The last entries of the alarm log, oldest first.
    pub log_tail: Vec<LogEntry>,
    /// Telescope stroke used from mid-stroke (1 = at the end stop).
    pub stroke_usage: f64,
    /// The force limit, N (the gauge's full scale).
    pub force_limit_n: f64,
    pub hs_m: Option<f64>,
    /// The irregular sea's peak period, s, and heading, deg.
    pub tp_s: Option<f64>,
    pub heading_deg: Option<f64>,
    /// Whether the lift-off has finished (a reset is possible).
    pub lift_off_done: bool,
    /// The emergency accumulator's pressure, bar absolute, and its falling
    /// limits (prealarm, alarm, action).
    pub accumulator_bar: f64,
    pub accumulator_limits_bar: crate::plant::safety::Limits,
    /// The gauge's scale, bar: from the gas precharge (empty) to the pump's
    /// setting (charged).
    pub accumulator_scale_bar: (f64, f64),
    /// The vessel's station keeping, if it has one.
    #[serde(default)]
    pub dp: Option<crate::plant::station::DpView>,
}

/// Log entries the panels show.
const LOG_SHOWN: usize = 40;

impl SafetyView {
    pub fn of(session: &Session) -> Self {
        let rig = session.rig();
        let lim = &rig.plant.scene.model.limits;
        let params = &rig.plant.scene.params;
        let log = rig.safety.log();
        Self {
            active: rig.safety.active().collect(),
            log_tail: log[log.len().saturating_sub(LOG_SHOWN)..].to_vec(),
            stroke_usage: lim
                .usage(crate::model::TELESCOPE, rig.plant.mech.q[crate::model::TELESCOPE])
                .min(1.0),
            force_limit_n: rig.plant.scene.params.control.alarms.force_max_n,
            hs_m: rig.hs_m(),
            tp_s: rig.sea_state().map(|s| s.tp_s),
            heading_deg: rig.sea_state().map(|s| s.heading_deg),
            lift_off_done: rig.lift_off_done(),
            accumulator_bar: rig.plant.net.x[crate::plant::hydraulics::ACC] / crate::plant::hydraulics::BAR,
            accumulator_limits_bar: params.safety.envelope.accumulator_bar,
            accumulator_scale_bar: (
                params.hydraulics.accumulator.precharge_bar,
                params.hydraulics.pump.p_set_bar + params.hydraulics.fluid.tank_pressure_bar,
            ),
            dp: rig.plant.station().map(|s| s.view(rig.t_s())),
        }
    }
}
