//! The simulation thread: steps a [`Session`] at its fixed step, paced to wall
//! time × speed, applies the UI's commands, and publishes the latest status
//! without ever waiting for the renderer (a slow frame never slows the
//! simulation). [`SimThread`] is the thread's state: `handle(command)`,
//! `advance()` and `publish()`; [`spawn`] runs it.

use crate::drive::live::{Command, Status, VesselChoice, SPEED_RANGE};
use crate::drive::scenario::{Scenario, ScenarioError};
use crate::drive::session::{Action, Flow, Session, SessionError, SessionOptions, Sink};
use crate::output::trace::{decimation, PLOT_SAMPLE_PERIOD_S};
use crate::plant::scene::SceneSource;
use crate::plant::sim::Sample;
use crate::plant::vessel::{IrregularConfig, RegularConfig, VesselConfig};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SimThreadError {
    #[error(transparent)]
    Session(#[from] SessionError),
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error("cannot start the simulation thread: {0}")]
    Spawn(#[source] std::io::Error),
    #[error("cannot take over: {0}")]
    TakeOver(String),
    #[error("the simulation thread ended before it started")]
    Ended,
}

/// What the simulation thread publishes (the latest wins).
#[derive(Debug, Clone)]
pub struct Published {
    pub status: Status,
    /// The vessel motion in use (the renderer draws the same sea).
    pub vessel: VesselConfig,
    /// Counts resets, so the renderer knows when to rebuild its sea.
    pub epoch: u64,
}

/// Where the thread leaves its latest status.
pub type Latest = Arc<Mutex<Arc<Published>>>;

/// The latest status in `latest` (a pointer copy under a lock held for
/// nanoseconds; a poisoned lock still holds the last good status).
pub fn latest_of(latest: &Latest) -> Arc<Published> {
    match latest.lock() {
        Ok(g) => g.clone(),
        Err(p) => p.into_inner().clone(),
    }
}

pub struct SimHandle {
    pub commands: Sender<Command>,
    pub latest: Latest,
    /// Samples at 50 Hz of simulated time, for the plots.
    pub samples: Receiver<Sample>,
    stop: Arc<AtomicBool>,
    join: Option<JoinHandle<()>>,
}

impl SimHandle {
    /// A handle on a thread that is not a simulation of ours (a remote
    /// view's client): it publishes into `latest`, sends `samples`, takes
    /// `commands`, and ends when `stop` is set.
    pub fn of_thread(
        commands: Sender<Command>,
        latest: Latest,
        samples: Receiver<Sample>,
        stop: Arc<AtomicBool>,
        join: JoinHandle<()>,
    ) -> Self {
        Self {
            commands,
            latest,
            samples,
            stop,
            join: Some(join),
        }
    }

    /// The latest status.
    pub fn latest(&self) -> Arc<Published> {
        latest_of(&self.latest)
    }
}

impl Drop for SimHandle {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(j) = self.join.take() {
            let _ = j.join();
        }
    }
}

/// The seed of the panel's irregular sea (a fixed one: the same choice gives
/// the same sea).
const PANEL_SEA_SEED: u64 = 1;

/// The vessel configuration a panel choice stands for.
pub fn vessel_config(choice: VesselChoice, scenario: &VesselConfig) -> VesselConfig {
    match choice {
        VesselChoice::Scenario => scenario.clone(),
        VesselChoice::Still => VesselConfig::Still,
        VesselChoice::Regular => VesselConfig::Regular(RegularConfig::reference()),
        VesselChoice::Irregular { hs_m, tp_s } => VesselConfig::Irregular(IrregularConfig {
            seed: PANEL_SEA_SEED,
            ..IrregularConfig::new(hs_m, tp_s)
        }),
    }
}

/// At most this much simulated time per pass when catching up, s (a stalled
/// machine does not make the thread spin for ever).
const MAX_CATCH_UP_S: f64 = 0.25;

/// The simulation thread's state.
pub struct SimThread {
    source: SceneSource,
    /// The scenario the window opened on (it may be a file: a reset by its name reuses it).
    original: Scenario,
    session: Session,
    choice: VesselChoice,
    epoch: u64,
    /// What the panel shows in red: the last refusal, a failed reset.
    notice: Option<String>,
    refusals_seen: usize,
    paused: bool,
    speed: f64,
    single_step: bool,
    /// Why the simulation stopped (a divergence, or a panic in a step): the
    /// window shows it with a reset; nothing steps until then.
    failure: Option<String>,
    /// Pacing anchor: wall time and simulated time when the pace last changed.
    wall0: Instant,
    sim0: f64,
    sample_every: u64,
    samples: Sender<Sample>,
    /// The session's recording (`recordings/DATE-SCENARIO.jsonl`), while one runs.
    recorder: Option<crate::drive::record::Recorder>,
    /// What the panel says of the recording: the file it goes into, or why
    /// there is none.
    recording_note: Option<String>,
    /// The file of the session before the last reset (the next recording names it).
    follows: Option<String>,
    /// Where recordings go (`None`: not recorded).
    record_dir: Option<std::path::PathBuf>,
    /// The exercise the session is, scored as it runs.
    exercise: Option<crate::drive::exercise::live::LiveExercise>,
    /// The recording this session took over from (its new recording names it).
    references: Option<String>,
    /// A recording being played back (`window --replay`).
    playback: Option<crate::drive::playback::Playback>,
    /// Who trains in the exercise sessions, and where their attempts go.
    trainee: Option<Trainee>,
    /// The attempt the running exercise is, in the training record.
    attempt: Option<attempts::LiveAttempt>,
}

impl SimThread {
    pub fn new(
        source: SceneSource,
        scenario: Scenario,
        controller: Option<String>,
        samples: Sender<Sample>,
    ) -> Result<Self, SimThreadError> {
        let session = start(&source, scenario.clone(), VesselChoice::Scenario, controller)?;
        let sample_every = decimation(session.dt_s(), 1.0 / PLOT_SAMPLE_PERIOD_S);
        let mut t = Self {
            source,
            original: scenario,
            sim0: session.t_s(),
            session,
            choice: VesselChoice::Scenario,
            epoch: 0,
            notice: None,
            refusals_seen: 0,
            paused: false,
            speed: 1.0,
            single_step: false,
            failure: None,
            wall0: Instant::now(),
            sample_every,
            samples,
            recorder: None,
            recording_note: None,
            follows: None,
            record_dir: None,
            exercise: None,
            references: None,
            playback: None,
            trainee: None,
            attempt: None,
        };
        t.note_refusals();
        Ok(t)
    }

    pub fn session(&self) -> &Session {
        &self.session
    }

    fn note_refusals(&mut self) {
        let r = self.session.refusals();
        if r.len() > self.refusals_seen {
            self.notice = r.last().map(|r| r.to_string());
            self.refusals_seen = r.len();
        }
    }

    fn reanchor(&mut self) {
        (self.wall0, self.sim0) = (Instant::now(), self.session.t_s());
    }

    /// Carries out one command from the UI.
    pub fn handle(&mut self, cmd: Command) {
        if self.handle_playback(&cmd) {
            return;
        }
        let action = match cmd {
            Command::Session(a) => Some(a),
            Command::EndExercise => {
                match self.exercise.as_mut() {
                    Some(e) => {
                        e.end_now();
                        self.paused = true;
                        self.reanchor();
                        self.score_attempt();
                    }
                    None => self.notice = Some("no exercise is running".into()),
                }
                None
            }
            Command::Trainee { id, name } => {
                self.name_trainee(&id, &name);
                None
            }
            Command::Seek(_) | Command::TakeOver => {
                self.notice = Some("no recording is playing".into());
                None
            }
            Command::Pause(p) => {
                self.paused = p;
                self.reanchor();
                None
            }
            Command::SingleStep => {
                self.single_step = true;
                None
            }
            Command::Speed(v) => {
                self.speed = v.clamp(SPEED_RANGE.0, SPEED_RANGE.1);
                self.reanchor();
                None
            }
            Command::Reset { scenario, vessel } => {
                self.reset(&scenario, vessel);
                self.reanchor();
                None
            }
        };
        if let Some(a) = action {
            let mode_or_preset = matches!(a, Action::RequestMode(_) | Action::SetPreset(_));
            if self.session.apply(a).is_ok() && mode_or_preset {
                self.notice = None;
            }
            // recorded and scored at once, as a step's actions are
            self.hand_over();
            self.note_refusals();
        }
    }

    /// Hands the actions applied since the last run to the session's sinks
    /// (its exercise and its recording) without a step.
    fn hand_over(&mut self) {
        self.session
            .hand_over(&mut session_sinks(&mut self.exercise, &mut self.recorder));
    }

    fn reset(&mut self, name: &str, vessel: VesselChoice) {
        let loaded = if name == self.original.name {
            Ok(self.original.clone())
        } else {
            Scenario::load(name).map_err(SimThreadError::from)
        };
        let preset = self.session.rig().controller.preset_name().to_string();
        match loaded.and_then(|sc| start(&self.source, sc, vessel, Some(preset))) {
            Ok(s) => {
                self.replace_session(s, vessel, None);
                let exercise = self.exercise.take().map(|e| e.exercise().clone());
                if exercise.is_some() {
                    // "try again": the briefing has been read, the time runs at once
                    self.paused = false;
                    self.reanchor();
                }
                self.set_exercise(exercise);
                self.start_recording();
                self.notice = None;
                // the new session's own start (a refused t = 0 event) is shown
                self.refusals_seen = 0;
                self.note_refusals();
            }
            Err(e) => self.notice = Some(format!("reset failed: {e}")),
        }
    }

    /// One step (as a paused window's single step takes).
    #[cfg(test)]
    pub(crate) fn step_once(&mut self) {
        self.run_until(self.session.steps() + 1);
    }

    /// Runs the session on to `until` (a playback to at most its end), with
    /// the exercise's scorer and the sample feed on the driver.
    fn run_until(&mut self, until: u64) {
        if self.failure.is_some() || until <= self.session.steps() {
            return;
        }
        if self.playback.as_ref().is_some_and(|p| p.at_end(&self.session)) {
            // the end of the recording: it holds there (seek back, or take over)
            self.paused = true;
            self.reanchor();
            return;
        }
        let was_finished = self.exercise.as_ref().is_some_and(|e| e.is_finished());
        let mut feed = SampleFeed {
            samples: &self.samples,
            every: self.sample_every,
        };
        // a panic inside a step (a bug, not an input: every input is checked)
        // must not take the window with it; the session is not used again
        let session = &mut self.session;
        let stepped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let mut sinks = session_sinks(&mut self.exercise, &mut self.recorder);
            sinks.push(&mut feed);
            match self.playback.as_mut() {
                Some(p) => p.run_to(session, until, &mut sinks),
                None => session.run(until, &mut sinks),
            }
        }));
        let failure = match stepped {
            Ok(Ok(_)) => None,
            Ok(Err(e)) => Some(e.to_string()),
            Err(panic) => Some(format!(
                "the simulation step panicked at t = {:.4} s: {}",
                self.session.t_s(),
                panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "(no message)".into())
            )),
        };
        self.note_refusals();
        if let Some(f) = failure {
            // the recording so far is kept, ended where the session stopped
            self.stop_recording();
            self.failure = Some(f);
            return;
        }
        if !was_finished && self.exercise.as_ref().is_some_and(|e| e.is_finished()) {
            // the time is up: the score is shown (and kept in the record), the session holds
            self.paused = true;
            self.reanchor();
            self.score_attempt();
        }
    }

    /// Steps as far as wall time × speed asks (or once, when paused and a
    /// single step was asked for).
    pub fn advance(&mut self) {
        if self.paused {
            if std::mem::take(&mut self.single_step) {
                self.run_until(self.session.steps() + 1);
            }
            self.reanchor();
            return;
        }
        self.single_step = false;
        let target = self.sim0 + self.wall0.elapsed().as_secs_f64() * self.speed;
        let max_steps = (MAX_CATCH_UP_S / self.session.dt_s()) as u64;
        // the steps that end before the wall clock's time, at most a catch-up's worth
        let until = self.session.step_at(target).min(self.session.steps() + max_steps);
        self.run_until(until);
    }

    /// The status to publish now.
    pub fn publish(&self) -> Arc<Published> {
        let mut status = Status::from_session(&self.session, self.choice);
        if !status.scenarios.contains(&self.original.name) {
            status.scenarios.insert(0, self.original.name.clone());
        }
        status.refusal = self.notice.clone();
        status.recording = self.recording_note.clone();
        status.failure = self.failure.clone();
        status.exercise = self.exercise.as_ref().map(|e| {
            let mut v = e.view();
            v.trainee = self.trainee.as_ref().map(|t| t.trainee.clone());
            v
        });
        status.replay = self.playback.as_ref().map(|p| p.view(self.session.dt_s()));
        status.paused = self.paused;
        status.speed = self.speed;
        let wall = self.wall0.elapsed().as_secs_f64();
        status.drift_pct = if wall > 0.5 && !self.paused {
            100.0 * ((self.sim0 + wall * self.speed) - self.session.t_s()) / (wall * self.speed)
        } else {
            0.0
        };
        Arc::new(Published {
            status,
            vessel: self.session.scenario().vessel.clone(),
            epoch: self.epoch,
        })
    }

    /// How long the loop sleeps between passes.
    fn nap(&self) -> Duration {
        Duration::from_millis(if self.paused || self.failure.is_some() { 10 } else { 2 })
    }
}

#[cfg(test)]
#[path = "sim_thread_tests.rs"]
mod tests;

#[path = "sim_thread_attempts.rs"]
mod attempts;
#[path = "sim_thread_recording.rs"]
mod recording;
#[path = "sim_thread_spawn.rs"]
mod spawn;
pub use attempts::Trainee;
use spawn::start;
pub use spawn::{spawn, FromRecording};

/// The sinks of the session itself, whatever front end shows it: its
/// exercise's scorer and its recording (each where it has one).
fn session_sinks<'a>(
    exercise: &'a mut Option<crate::drive::exercise::live::LiveExercise>,
    recorder: &'a mut Option<crate::drive::record::Recorder>,
) -> Vec<&'a mut dyn Sink> {
    let mut sinks: Vec<&mut dyn Sink> = Vec::with_capacity(3);
    if let Some(e) = exercise.as_mut() {
        sinks.push(e);
    }
    if let Some(r) = recorder.as_mut() {
        sinks.push(r);
    }
    sinks
}

/// The window's plot history on the driver: a sample every `every` steps.
struct SampleFeed<'a> {
    samples: &'a Sender<Sample>,
    every: u64,
}

impl Sink for SampleFeed<'_> {
    fn after_step(&mut self, session: &Session) -> Flow {
        if session.steps().is_multiple_of(self.every) {
            let _ = self.samples.send(session.sample());
        }
        Flow::Continue
    }
}
