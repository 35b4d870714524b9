//! The simulation thread's recordings: the session's own recording, a
//! playback of another and a take-over from one, and the exercise a session
//! is.

use super::{SimThread, SimThreadError};
use crate::drive::live::{Command, VesselChoice};
use crate::drive::scenario::Scenario;
use crate::drive::session::Session;

impl SimThread {
    /// Makes the session an exercise (call it before recording starts: the
    /// recording names the exercise). The session pauses when its time is up.
    pub fn set_exercise(&mut self, exercise: Option<crate::drive::exercise::Exercise>) {
        self.hand_over();
        self.exercise = exercise.map(|e| crate::drive::exercise::live::LiveExercise::attach(e, &self.session));
    }

    /// Records where recordings go (`None`: the window does not record).
    pub fn set_record_dir(&mut self, dir: Option<std::path::PathBuf>) {
        self.stop_recording();
        self.record_dir = dir;
        self.start_recording();
    }

    /// Starts recording the session into the recording folder. A session on
    /// another sea than its scenario's is not recorded (its scenario text
    /// would not be the session's), and says so.
    /// An exercise with a trainee starts its attempt in the training record
    /// here, with the recording (or without one, where nothing is recorded).
    pub(super) fn start_recording(&mut self) {
        self.start_recording_file();
        self.begin_attempt();
    }

    fn start_recording_file(&mut self) {
        let Some(dir) = self.record_dir.clone() else {
            return;
        };
        if self.session.scenario().source_text.is_empty() {
            self.recording_note = Some("not recorded: the scenario has no text to embed".into());
            return;
        }
        let path =
            crate::drive::record::default_path(&dir, &self.session.scenario().name, std::time::SystemTime::now());
        let preset = Some(self.session.rig().controller.preset_name().to_string());
        let header =
            crate::drive::record::Header::new(self.session.scenario(), &self.source, preset, None).map(|mut h| {
                h.exercise = self.exercise.as_ref().map(|e| e.exercise().source.clone());
                if h.exercise.is_some() {
                    h.trainee = self.trainee.as_ref().map(|t| t.trainee.clone());
                    h.instructor = self.trainee.as_ref().and_then(|t| t.instructor.clone());
                }
                h.references = self.references.clone();
                h.follows = self.follows.clone();
                h
            });
        match header
            .map_err(|e| crate::drive::record::RecordError::Io {
                path: path.display().to_string(),
                source: e,
            })
            .and_then(|h| crate::drive::record::Recorder::create(&path, &h))
        {
            Ok(r) => {
                self.recording_note = Some(match &self.follows {
                    Some(before) => format!("recording into {} (after {before})", path.display()),
                    None => format!("recording into {}", path.display()),
                });
                self.recorder = Some(r);
            }
            Err(e) => self.recording_note = Some(format!("not recorded: {e}")),
        }
    }

    /// Takes over from a recording at `step` ("take over"): its session is
    /// restored from the recording's last checkpoint at or before `step` (or
    /// rebuilt at t = 0) and run through its records up to `step` as fast as
    /// the machine goes (deterministic: the exact state the recorded session
    /// had there), then goes on live from there. The new recording carries
    /// those records and names the original in `references`, so it replays
    /// alone.
    pub fn take_over(
        &mut self,
        rec: &crate::drive::record::Recording,
        rec_path: &str,
        step: u64,
    ) -> Result<(), SimThreadError> {
        let (scenario, start) = self.session_of(rec, rec_path)?;
        let exercise = match &rec.header.exercise {
            Some(name) => Some(
                crate::drive::exercise::Exercise::load(name)
                    .map_err(|e| SimThreadError::TakeOver(format!("{rec_path}: the exercise it records: {e}")))?,
            ),
            None => None,
        };
        // an exercise's scorer follows the session from its start, so the
        // exercise goes on scored as if it had never stopped; without one the
        // session starts from the last checkpoint before `step`
        let (mut session, next, mut live) = match exercise {
            Some(ex) => {
                let live = crate::drive::exercise::live::LiveExercise::attach(ex, &start);
                (start, 0, Some(live))
            }
            None => {
                let (session, next) = rec
                    .session_before(step, &start, rec_path)
                    .map_err(|e| SimThreadError::TakeOver(e.to_string()))?;
                (session, next, None)
            }
        };
        let mut due = crate::drive::record::RecordsDue::from(&rec.records, next);
        let ran = match live.as_mut() {
            Some(e) => session.run(step, &mut [&mut due, e]),
            None => session.run(step, &mut [&mut due]),
        };
        ran.map_err(|e| SimThreadError::TakeOver(format!("{rec_path}: the replay stopped: {e}")))?;
        let before = rec.records_before(step);
        self.replace_session(session, VesselChoice::Scenario, Some(scenario));
        if live.is_some() {
            // the briefing shows again; the session waits for "Begin"
            self.paused = true;
        }
        self.exercise = live;
        self.go_live(rec_path, &before);
        Ok(())
    }

    /// Puts `session` in place of the running one (`scenario`: a new one to
    /// reset to), as a reset, a take-over or a playback does: the recording
    /// of the old one is ended, a playback or a failure is over, a new
    /// recording references nothing until told, and the renderer rebuilds its
    /// sea (the epoch).
    pub(super) fn replace_session(&mut self, session: Session, choice: VesselChoice, scenario: Option<Scenario>) {
        self.follows = self.stop_recording().map(|p| p.display().to_string());
        self.session = session;
        self.choice = choice;
        if let Some(sc) = scenario {
            self.original = sc;
        }
        self.playback = None;
        self.references = None;
        self.failure = None;
        self.epoch += 1;
        self.refusals_seen = self.session.refusals().len();
    }

    /// Goes on live from the session as it is, recording (if recording) into
    /// a new file that carries `carried` and names `original`.
    pub(super) fn go_live(&mut self, original: &str, carried: &[crate::drive::record::Record]) {
        self.references = Some(original.to_string());
        self.start_recording();
        if let Some(r) = self.recorder.as_mut() {
            for b in carried {
                r.record(b.step, &b.action);
            }
        }
        self.refusals_seen = self.session.refusals().len();
        self.reanchor();
    }

    /// A recording's session at t = 0, with its scenario.
    pub(super) fn session_of(
        &self,
        rec: &crate::drive::record::Recording,
        rec_path: &str,
    ) -> Result<(Scenario, Session), SimThreadError> {
        let session = rec
            .session(rec_path, &self.source)
            .map_err(|e| SimThreadError::TakeOver(e.to_string()))?;
        Ok((session.scenario().clone(), session))
    }

    /// Opens a recording for playback (`window --replay`): its session at
    /// t = 0, paused, with its checkpoints (the recording's own, or a first
    /// pass's) and alarm marks.
    /// Nothing is recorded while it plays; a take-over goes on live.
    pub fn open_replay(&mut self, rec: crate::drive::record::Recording, rec_path: &str) -> Result<(), SimThreadError> {
        let (scenario, session) = self.session_of(&rec, rec_path)?;
        let playback = crate::drive::playback::Playback::prepare(rec, rec_path, &session)
            .map_err(|e| SimThreadError::TakeOver(format!("{rec_path}: the replay stopped: {e}")))?;
        self.exercise = None;
        self.replace_session(session, VesselChoice::Scenario, Some(scenario));
        if let Some(n) = &playback.notice {
            self.notice = Some(n.clone());
        }
        self.playback = Some(playback);
        self.paused = true;
        self.reanchor();
        Ok(())
    }

    /// Playback commands: seek, take over; `false` for any other command.
    pub(super) fn handle_playback(&mut self, cmd: &Command) -> bool {
        let Some(p) = self.playback.as_mut() else {
            return false;
        };
        match cmd {
            Command::Seek(t_s) => {
                let step = self.session.step_at(*t_s);
                match p.seek(step) {
                    Ok(s) => {
                        self.session = s;
                        self.epoch += 1;
                        self.reanchor();
                    }
                    Err(e) => self.failure = Some(e.to_string()),
                }
                true
            }
            Command::TakeOver => {
                let carried = p.records_before(self.session.steps());
                let file = p.file.clone();
                self.playback = None;
                self.go_live(&file, &carried);
                true
            }
            Command::Pause(_) | Command::SingleStep | Command::Speed(_) | Command::Reset { .. } => false,
            _ => {
                self.notice = Some(format!("replaying {}: take over to act", p.file));
                true
            }
        }
    }

    /// Ends the recording (if one runs) at the session's step; returns its file.
    /// Ends the recording and the attempt it is (see [`Self::end_attempt`]).
    pub fn stop_recording(&mut self) -> Option<std::path::PathBuf> {
        self.hand_over();
        let path = self.recorder.take().map(|mut r| {
            r.end(self.session.steps());
            r.path().to_path_buf()
        });
        self.recording_note = None;
        self.end_attempt();
        path
    }

    /// The file the session is being recorded into.
    pub fn recording(&self) -> Option<std::path::PathBuf> {
        self.recorder.as_ref().map(|r| r.path().to_path_buf())
    }
}
