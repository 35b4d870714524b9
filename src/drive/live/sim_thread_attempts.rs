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
