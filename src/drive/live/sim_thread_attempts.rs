//! The simulation thread's training record: an exercise session with a
//! trainee is an attempt in the record, written when the exercise starts and
//! completed when it ends (or abandoned when the session ends first).

use super::SimThread;
use crate::drive::records::{AttemptId, AttemptStart, Person, Records};

/// Who trains in a live session, and where their attempts are kept.
#[derive(Debug, Clone)]
pub struct Trainee {
    pub trainee: Person,
    pub instructor: Option<Person>,
    /// The record's file (SQLite).
    pub records: std::path::PathBuf,
}

/// The attempt a session is, in its record.
pub(super) struct LiveAttempt {
    records: Records,
    id: AttemptId,
    scored: bool,
}

impl SimThread {
    /// Names the trainee (and the instructor) of the exercise sessions from
    /// now on; an exercise already running becomes their attempt.
    pub fn set_trainee(&mut self, trainee: Option<Trainee>) {
        self.trainee = trainee;
        self.begin_attempt();
    }

    /// Names the trainee of an exercise that has not begun (the briefing's
    /// field): the recording starts again with them in its header, carrying
    /// what the first one held, and the attempt starts. The record is the
    /// one already named, or the default one.
    pub(super) fn name_trainee(&mut self, id: &str, name: &str) {
        let person = match Person::new(id, Some(name)) {
            Ok(p) => p,
            Err(e) => {
                self.notice = Some(format!("trainee: {e}"));
                return;
            }
        };
        if self.trainee.as_ref().is_some_and(|t| t.trainee == person) {
            return;
        }
        let ready = self.exercise.as_ref().is_some_and(|e| !e.is_finished()) && self.session.steps() == 0;
        if !ready || self.playback.is_some() {
            self.notice = Some("a trainee is named before the exercise begins".into());
            return;
        }
        let Some(records) = self
            .trainee
            .as_ref()
            .map(|t| t.records.clone())
            .or_else(crate::drive::records::default_path)
        else {
            self.notice = Some("no folder for the training record: start with --records PATH".into());
            return;
        };
        let instructor = self.trainee.as_ref().and_then(|t| t.instructor.clone());
        // the attempt of someone else (named before) never began: it goes
        if let Some(a) = self.attempt.take() {
            if let Err(e) = a.records.discard_attempt(a.id) {
                self.notice = Some(format!("the training record: {e}"));
            }
        }
        let first = self.stop_recording();
        self.trainee = Some(Trainee {
            trainee: person,
            instructor,
            records,
        });
        let carried = first
            .as_ref()
            .and_then(|p| crate::drive::record::Recording::read(p).ok())
            .map(|r| r.records)
            .unwrap_or_default();
        self.start_recording();
        if let Some(r) = self.recorder.as_mut() {
            for b in &carried {
                r.record(b.step, &b.action);
            }
        }
        // the first recording named nobody and holds nothing the new one lacks
        if let (Some(p), true) = (first, self.recorder.is_some()) {
            let _ = std::fs::remove_file(p);
        }
    }

    /// The attempt the session is, once its exercise has started with a trainee.
    pub fn attempt(&self) -> Option<AttemptId> {
        self.attempt.as_ref().map(|a| a.id)
    }

    /// Starts the running exercise's attempt, if it has a trainee and none yet.
    pub(super) fn begin_attempt(&mut self) {
        let (Some(t), Some(e)) = (self.trainee.as_ref(), self.exercise.as_ref()) else {
            return;
        };
        if self.attempt.is_some() || e.is_finished() {
            return;
        }
        let what = AttemptStart {
            exercise: e.exercise().name.clone(),
            exercise_title: e.exercise().title.clone(),
            scenario: self.session.scenario().name.clone(),
            sea: crate::drive::report::sea_of(&self.session),
            recording: self.recorder.as_ref().map(|r| r.path().to_path_buf()),
        };
        let started = Records::open(&t.records).and_then(|records| {
            let id = records.start_attempt(&t.trainee, t.instructor.as_ref(), &what)?;
            Ok(LiveAttempt {
                records,
                id,
                scored: false,
            })
        });
        match started {
            Ok(a) => self.attempt = Some(a),
            Err(e) => self.notice = Some(format!("not in the training record: {e}")),
        }
    }

    /// Keeps the score of an exercise whose time is up (or that the
    /// instructor ended) in its attempt.
    pub(super) fn score_attempt(&mut self) {
        let (Some(a), Some(e)) = (self.attempt.as_mut(), self.exercise.as_ref()) else {
            return;
        };
        let Some(report) = e.view().finished else { return };
        if a.scored {
            return;
        }
        match a.records.finish_attempt(a.id, &report) {
            Ok(()) => a.scored = true,
            Err(e) => self.notice = Some(format!("the score is not in the training record: {e}")),
        }
    }

    /// Ends the attempt with the session's recording: abandoned if it was
    /// never scored, and the recording's fingerprint kept.
    pub(super) fn end_attempt(&mut self) {
        let Some(a) = self.attempt.take() else { return };
        let ended = if a.scored {
            Ok(())
        } else {
            a.records.abandon_attempt(a.id)
        };
        if let Err(e) = ended.and_then(|()| a.records.seal_recording(a.id)) {
            self.notice = Some(format!("the training record: {e}"));
        }
    }
}
