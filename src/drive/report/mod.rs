//! The debrief report: one self-contained HTML file of a
//! recorded session, for the trainee and the instructor to look back at
//! together. A recording is replayed headless; the report gathers the
//! conditions, the timeline of actions, alarms, safety states and notes, the
//! score when the session was an exercise, and plots that answer the trainee's
//! questions (how far the tip strayed from its target, in mm; the contact
//! force against its band; the stroke used; the valves).

pub(crate) mod html;

use crate::drive::exercise::{score::ScoreReport, Exercise, Scorer};
use crate::drive::record::{Recording, ReplayError, Replayed};
use crate::drive::session::{Action, Session};
use crate::plant::safety::{LogEvent, SafetyState};
use crate::plant::scene::SceneSource;

/// Samples per simulated second kept for the plots (a 1-hour session: 36,000).
pub const REPORT_SAMPLE_HZ: f64 = 10.0;

/// One instant of the plots.
#[derive(Debug, Clone, Copy)]
pub struct ReportSample {
    pub t_s: f64,
    /// Tip minus its AMC/bumper target in the world, mm (no target: joint mode).
    pub excursion_mm: Option<[f64; 3]>,
    /// The highest contact force since the sample before, N (a landing's
    /// peak lasts a few steps: a plain 10 Hz sample would miss it).
    pub force_n: f64,
    pub force_target_n: f64,
    /// Stroke used from mid-range (0 middle, 1 end stop): luff, telescope.
    pub usage: [f64; 2],
    /// Spool commands: slew, luff, telescope.
    pub valves: [f64; 3],
    pub state: SafetyState,
}

/// One line of the timeline.
#[derive(Debug, Clone, PartialEq)]
pub struct TimelineEntry {
    pub t_s: f64,
    /// `operator`, `instructor`, `scenario`, `alarm`, `state`, `note`.
    pub kind: &'static str,
    pub text: String,
}

/// Everything the report shows.
#[derive(Debug, Clone)]
pub struct ReportData {
    pub file: String,
    pub scenario: String,
    pub description: String,
    pub preset: String,
    pub sea: String,
    pub build: String,
    pub duration_s: f64,
    pub force_band_fraction: f64,
    pub samples: Vec<ReportSample>,
    pub timeline: Vec<TimelineEntry>,
    pub notes: Vec<(f64, String)>,
    /// Faults named in the scenario or injected, with their times.
    pub faults: Vec<(f64, String)>,
    pub score: Option<ScoreReport>,
    pub exercise_title: Option<String>,
    /// Who trained, and who instructed, as the recording's header names them.
    pub trainee: Option<crate::drive::records::Person>,
    pub instructor: Option<crate::drive::records::Person>,
    /// Entries the safety log dropped (its cap), if any.
    pub log_dropped: u64,
}

/// The kind of an action in the timeline: who gave it.
fn kind_of(a: &Action, live: bool) -> &'static str {
    match a {
        _ if !live => "scenario",
        Action::InjectFault(_) | Action::ClearFault { .. } | Action::SetSeaState { .. } => "instructor",
        Action::InstructorNote(_) => "note",
        Action::ClearToLand => "deck",
        Action::Seat { .. } => "team",
        _ => "operator",
    }
}

/// An action as a reader writes it.
pub fn describe(a: &Action) -> String {
    match a {
        Action::Joystick(v) => format!("joystick {:.2} / {:.2} / {:.2}", v[0], v[1], v[2]),
        Action::JoystickAxis { axis, value } => format!("joystick {} {value:.2}", axis.name()),
        Action::TipVelocity(v) => format!("tip target velocity {:.3} / {:.3} / {:.3} m/s", v[0], v[1], v[2]),
        Action::RequestMode(m) => format!("mode {}", m.name()),
        Action::SetPreset(p) => format!("preset {p}"),
        Action::SetGains(_) => "gains changed".into(),
        Action::SetForceTarget(f) => format!("F_d {f:.0} N"),
        Action::InjectFault(f) => format!("fault injected: {}", f.kind.name()),
        Action::ClearFault { kind, .. } => format!("fault cleared: {}", kind.name()),
        Action::SetSeaState { hs_m, ramp_s, .. } => format!("sea state: Hs {hs_m:.2} m over {ramp_s:.0} s"),
        Action::Acknowledge => "acknowledge".into(),
        Action::ExtendCountdown => "countdown extended".into(),
        Action::LiftOff => "lift off".into(),
        Action::EStop => "E-STOP".into(),
        Action::SafetyReset => "safety reset".into(),
        Action::InstructorNote(t) => t.clone(),
        Action::OperatorInput {
            connected: true,
            device,
        } => format!("joystick back: {device}"),
        Action::OperatorInput {
            connected: false,
            device,
        } => format!("joystick lost: {device}"),
        Action::ClearToLand => "deck crew: clear to land".into(),
        Action::Seat { seat, by, taken: true } => format!("{seat} seat taken ({by})"),
        Action::Seat { seat, by, taken: false } => format!("{seat} seat left ({by})"),
    }
}

/// A regular swell as the debrief names it: each DOF that moves, with its
/// amplitude and period (`surge 0.50 m, heave 1.00 m, 12 s`).
fn regular_swell(r: &crate::plant::vessel::RegularConfig) -> String {
    let dofs = [
        ("surge", &r.surge, "m", 1.0),
        ("sway", &r.sway, "m", 1.0),
        ("heave", &r.heave, "m", 1.0),
        ("roll", &r.roll, "°", 180.0 / std::f64::consts::PI),
        ("pitch", &r.pitch, "°", 180.0 / std::f64::consts::PI),
        ("yaw", &r.yaw, "°", 180.0 / std::f64::consts::PI),
    ];
    let moving: Vec<String> = dofs
        .iter()
        .filter(|(_, h, _, _)| h.amplitude != 0.0)
        .map(|(name, h, unit, scale)| format!("{name} {:.2} {unit} at {:.0} s", h.amplitude * scale, h.period_s))
        .collect();
    if moving.is_empty() {
        "a regular swell that moves nothing".into()
    } else {
        format!("regular swell: {}", moving.join(", "))
    }
}

pub(crate) fn sea_of(s: &Session) -> String {
    match &s.scenario().vessel {
        crate::plant::vessel::VesselConfig::Still => "still water".into(),
        crate::plant::vessel::VesselConfig::Regular(r) => regular_swell(r),
        crate::plant::vessel::VesselConfig::Irregular(c) => format!(
            "irregular sea: Hs {:.2} m, Tp {:.1} s, heading {:.0}°, JONSWAP γ {:.1}, seed {}",
            c.hs_m, c.tp_s, c.heading_deg, c.gamma, c.seed
        ),
        crate::plant::vessel::VesselConfig::Held(_) => "the vessel's motion from another model".into(),
    }
}

fn sample_of(s: &Session, smp: &crate::plant::sim::Sample) -> ReportSample {
    let lim = &s.scene().model.limits;
    let q = smp.joints.position;
    ReportSample {
        t_s: smp.t_s,
        excursion_mm: smp
            .control
            .target_in_world
            .map(|t| [0, 1, 2].map(|k| 1e3 * (smp.tip_in_world[k] - t[k]))),
        force_n: smp.contact_force_n,
        force_target_n: s.rig().controller.force_target_n,
        usage: [lim.usage(1, q[1]), lim.usage(2, q[2])],
        valves: smp.valve_signals,
        state: smp.control.safety.state,
    }
}

/// Replays `rec` and gathers the report; `exercise` (or the one the
/// recording names) is scored along.
pub fn collect(
    rec: &Recording,
    path: &str,
    source: &SceneSource,
    exercise: Option<&Exercise>,
) -> Result<ReportData, ReplayError> {
    let mut data = ReportData {
        file: path.into(),
        scenario: rec.header.scenario_name.clone(),
        description: String::new(),
        preset: String::new(),
        sea: String::new(),
        build: rec.header.build.clone(),
        duration_s: 0.0,
        force_band_fraction: exercise.map_or(crate::drive::exercise::DEFAULT_FORCE_BAND_FRACTION, |e| {
            e.force_band_fraction
        }),
        samples: Vec::new(),
        timeline: Vec::new(),
        notes: Vec::new(),
        faults: Vec::new(),
        score: None,
        exercise_title: exercise.map(|e| e.title.clone()),
        trainee: rec.header.trainee.clone(),
        instructor: rec.header.instructor.clone(),
        log_dropped: 0,
    };
    if let Some(e) = exercise {
        crate::drive::exercise::score::check_is_of(rec, path, e)?;
    }
    let mut scorer: Option<Scorer> = None;
    let mut every = 1u64;
    let mut force_peak_n = 0.0f64;
    // log entries seen so far (the log drops its oldest past its cap)
    let mut log_seen = 0u64;
    rec.replay_observed(path, source, |r| match r {
        Replayed::Start(s) => {
            data.description = s.scenario().description.clone();
            data.preset = s.rig().controller.preset_name().to_string();
            data.sea = sea_of(s);
            every = ((1.0 / REPORT_SAMPLE_HZ) / s.dt_s()).round().max(1.0) as u64;
            data.samples.push(sample_of(s, &s.sample()));
            scorer = exercise.map(|e| Scorer::new(e, s));
        }
        Replayed::Action(a) => {
            if let Some(sc) = scorer.as_mut() {
                sc.observe_action(a);
            }
            let kind = kind_of(&a.action, a.live);
            let mut text = describe(&a.action);
            if let Err(e) = &a.outcome {
                text = format!("{text} (refused: {e})");
            }
            match &a.action {
                Action::InstructorNote(n) => data.notes.push((a.t_s, n.clone())),
                Action::InjectFault(f) => data.faults.push((a.t_s, f.kind.name().to_string())),
                _ => {}
            }
            data.timeline.push(TimelineEntry { t_s: a.t_s, kind, text });
        }
        Replayed::Step(s) => {
            if let Some(sc) = scorer.as_mut() {
                sc.observe(s);
            }
            let smp = s.sample();
            force_peak_n = force_peak_n.max(smp.contact_force_n);
            if s.steps().is_multiple_of(every) {
                let mut row = sample_of(s, &smp);
                row.force_n = std::mem::take(&mut force_peak_n);
                data.samples.push(row);
            }
            for e in s.rig().safety.log_since(&mut log_seen) {
                let kind = if e.event == LogEvent::State { "state" } else { "alarm" };
                let text = if e.event == LogEvent::State {
                    format!("safety state {} ({})", e.name, e.severity)
                } else {
                    format!("{} {} ({}): {}", e.event, e.name, e.severity, e.text)
                };
                data.timeline.push(TimelineEntry { t_s: e.t_s, kind, text });
            }
            data.duration_s = s.t_s();
            data.log_dropped = s.rig().safety.log_dropped();
        }
    })?;
    data.timeline.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    data.score = scorer.zip(exercise).map(|(s, e)| s.report(e));
    Ok(data)
}

/// The report of `data` as one self-contained HTML document.
pub fn render_html(data: &ReportData) -> Result<String, crate::output::plot::PlotError> {
    html::render(data)
}
