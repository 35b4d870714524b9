//! The state a console draws, as the server streams it: built from the
//! simulation thread's latest [`Published`] status, once per frame for all
//! connections of a role. Only the instructor's frame names the faults in
//! effect: the trainee finds them from what the machine senses.

use super::tokens::Role;
use crate::drive::live::sim_thread::Published;
use crate::plant::safety::{readable_log, LogLine};
use crate::plant::sim::tip_excursion_m;
use serde::Serialize;
use std::collections::VecDeque;

/// How much plot history a console gets, s.
pub const HISTORY_S: f64 = 60.0;

/// One point of the plots: time, tip excursion (m), contact force (N).
pub type PlotPoint = (f64, f64, f64);

/// The plots' last [`HISTORY_S`], at the frame rate.
#[derive(Debug, Default)]
pub struct PlotHistory {
    points: VecDeque<PlotPoint>,
}

impl PlotHistory {
    /// Adds the point of `p` (a restart, whose time goes back, starts over).
    pub fn push(&mut self, p: PlotPoint) {
        if self.points.back().is_some_and(|last| p.0 < last.0) {
            self.points.clear();
        }
        if self.points.back().is_some_and(|last| p.0 == last.0) {
            return;
        }
        self.points.push_back(p);
        while self.points.front().is_some_and(|f| p.0 - f.0 > HISTORY_S) {
            self.points.pop_front();
        }
    }
    pub fn points(&self) -> Vec<PlotPoint> {
        self.points.iter().copied().collect()
    }
}

/// Who is connected, as the consoles list it.
#[derive(Debug, Clone, Serialize)]
pub struct Client {
    pub id: u64,
    pub role: Role,
    pub address: String,
    /// Seconds connected.
    pub connected_s: f64,
}

/// A fault in effect (the instructor's frame only).
#[derive(Debug, Clone, Serialize)]
pub struct FaultShown {
    pub label: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct ObjectiveFrame {
    pub text: String,
    pub met_at_s: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ExerciseShown {
    pub name: String,
    pub title: String,
    pub briefing: String,
    pub objectives: Vec<ObjectiveFrame>,
    pub duration_s: f64,
    pub t_s: f64,
    pub points: f64,
    pub points_max: f64,
    /// The final score once the time is up: total, pass.
    pub finished: Option<(f64, bool)>,
}

/// The state a console draws.
#[derive(Debug, Clone, Serialize)]
pub struct Frame {
    pub t_s: f64,
    pub scenario: String,
    pub mode: &'static str,
    pub preset: String,
    pub paused: bool,
    pub state: &'static str,
    pub light: &'static str,
    pub countdown_s: Option<f64>,
    pub horn: bool,
    pub hs_m: Option<f64>,
    pub tp_s: Option<f64>,
    pub heading_deg: Option<f64>,
    pub tip_excursion_m: Option<f64>,
    pub contact_force_n: f64,
    pub force_target_n: f64,
    /// The vessel's station keeping (`None`: it has none).
    pub dp: Option<crate::plant::station::DpView>,
    pub drift_pct: f64,
    pub log: Vec<LogLine>,
    pub exercise: Option<ExerciseShown>,
    pub failure: Option<String>,
    pub recording: Option<String>,
    pub clients: Vec<Client>,
    /// The faults in effect: the instructor's frame only (empty otherwise).
    pub faults: Vec<FaultShown>,
    /// The server's events (connections, refusals): the instructor's frame only.
    pub events: Vec<String>,
}

impl Frame {
    /// The instructor's frame of `p`.
    pub fn of(p: &Published, clients: &[Client], events: Vec<String>) -> Self {
        let st = &p.status;
        let s = &st.sample;
        let target = s.control.target_in_world;
        let names = s.control.safety.faults.names();
        let faults = names
            .split('+')
            .filter(|n| !n.is_empty())
            .map(|n| FaultShown { label: n.to_string() })
            .collect();
        Self {
            t_s: s.t_s,
            scenario: st.scenario.clone(),
            mode: s.control.mode.name(),
            preset: st.preset.clone(),
            paused: st.paused,
            state: s.control.safety.state.name(),
            light: s.control.safety.state.light().name(),
            countdown_s: s.control.safety.warning_remaining_s,
            horn: s.control.safety.horn,
            hs_m: st.safety.hs_m,
            tp_s: st.safety.tp_s,
            heading_deg: st.safety.heading_deg,
            tip_excursion_m: target.map(|g| tip_excursion_m(s.tip_in_world, g, s.control.mode)),
            contact_force_n: s.contact_force_n,
            force_target_n: st.force_target_n,
            dp: st.safety.dp,
            drift_pct: st.drift_pct,
            log: readable_log(&st.safety.log_tail),
            exercise: st.exercise.as_ref().map(|e| ExerciseShown {
                name: e.name.clone(),
                title: e.title.clone(),
                briefing: e.briefing.clone(),
                objectives: e
                    .objectives
                    .iter()
                    .map(|(text, met)| ObjectiveFrame {
                        text: text.clone(),
                        met_at_s: *met,
                    })
                    .collect(),
                duration_s: e.duration_s,
                t_s: e.t_s,
                points: e.points_now,
                points_max: e.points_max,
                finished: e.finished.as_ref().map(|r| (r.total, r.pass)),
            }),
            failure: st.failure.as_ref().map(|f| f.lines().next().unwrap_or("").to_string()),
            recording: st.recording.clone(),
            clients: clients.to_vec(),
            faults,
            events,
        }
    }

    /// The frame an operator's or a viewer's console gets: no faults named,
    /// no server events.
    pub fn for_trainee(mut self) -> Self {
        self.faults.clear();
        self.events.clear();
        self
    }

    /// The plots' point of this frame.
    pub fn plot_point(&self) -> PlotPoint {
        (self.t_s, self.tip_excursion_m.unwrap_or(0.0), self.contact_force_n)
    }
}
