//! Replaying a recording: its records as a sink on the session's driver, a
//! check of its checkpoints, and a headless replay with an observer.

use super::{Record, RecordError, Recording};
use crate::drive::session::{Flow, Session, Sink};
use thiserror::Error;

impl Recording {
    /// The records as a sink: each applied before the step it was recorded
    /// at (for [`Session::run`] and [`crate::drive::runner::run_with`]).
    pub fn records_due(&self) -> RecordsDue<'_> {
        RecordsDue::from(&self.records, 0)
    }

    /// [`Self::records_due`] that also compares the session, at each
    /// checkpoint's step, with the recorded state, bit for bit, and notes it
    /// in [`CheckedRecords::check`].
    pub fn checked_records(&self) -> CheckedRecords<'_> {
        CheckedRecords {
            due: self.records_due(),
            checkpoints: &self.checkpoints,
            next_checkpoint: 0,
            check: CheckpointCheck::default(),
        }
    }

    /// The last step the recorded session ran: its end, or (a recording cut
    /// short) its last record's or checkpoint's step.
    pub fn last_step(&self) -> u64 {
        self.end_step.unwrap_or_else(|| {
            let record = self.records.last().map_or(0, |r| r.step);
            record.max(self.checkpoints.last().map_or(0, |c| c.step))
        })
    }

    /// The recorded session at the last checkpoint at or before `step`
    /// (`start`, its session at t = 0, if none), and the index of the first
    /// record still to apply.
    pub fn session_before(&self, step: u64, start: &Session, path: &str) -> Result<(Session, usize), ReplayError> {
        match self.checkpoints.partition_point(|c| c.step <= step) {
            0 => Ok((start.checkpoint(), 0)),
            k => Ok((
                self.session_at(k - 1, start, path)?,
                self.checkpoints[k - 1].next_record,
            )),
        }
    }

    /// The recorded session at checkpoint `k`: `start` (its session at t = 0,
    /// [`Self::session`]) with the checkpoint's state.
    pub fn session_at(&self, k: usize, start: &Session, path: &str) -> Result<Session, ReplayError> {
        let mut s = start.checkpoint();
        if let Some(c) = self.checkpoints.get(k) {
            s.restore_state(&c.state).map_err(|source| ReplayError::Checkpoint {
                path: path.into(),
                step: c.step,
                source: Box::new(source),
            })?;
        }
        Ok(s)
    }

    /// The records before `step`: what a session taken over at `step` had
    /// received (a record at `step` itself is still to come).
    pub fn records_before(&self, step: u64) -> Vec<Record> {
        self.records.iter().take_while(|r| r.step < step).cloned().collect()
    }

    /// The recorded session at t = 0: the embedded scenario with the
    /// recorded step and preset, on the scene from `source`.
    pub fn session(&self, path: &str, source: &crate::plant::scene::SceneSource) -> Result<Session, ReplayError> {
        let opts = crate::drive::session::SessionOptions {
            dt_s: self.header.dt_s,
            controller: self.header.preset.clone(),
        };
        Ok(Session::load(self.scenario(path)?, source, &opts)?)
    }
}

/// What a replay found at the recording's checkpoints.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CheckpointCheck {
    /// Checkpoints the replay passed.
    pub checked: usize,
    /// The first one whose state the replay's session did not have.
    pub first_divergence: Option<u64>,
}

/// A recording's records on the driver: before each step, those due at it
/// (recorded before the step from `step` to `step + 1`) are applied, in
/// order. A refusal replays as a refusal: the recorded session had it too.
pub struct RecordsDue<'a> {
    records: &'a [Record],
    /// The first record not yet applied.
    pub next: usize,
}

impl<'a> RecordsDue<'a> {
    /// `records` from index `next` on (a session restored from a checkpoint
    /// goes on from that checkpoint's next record).
    pub fn from(records: &'a [Record], next: usize) -> Self {
        Self { records, next }
    }
}

impl Sink for RecordsDue<'_> {
    fn before_step(&mut self, s: &mut Session) {
        while let Some(r) = self.records.get(self.next).filter(|r| r.step <= s.steps()) {
            let _ = s.apply(r.action.clone());
            self.next += 1;
        }
    }
}

/// [`RecordsDue`] that checks the recorded checkpoints on the way.
pub struct CheckedRecords<'a> {
    due: RecordsDue<'a>,
    checkpoints: &'a [super::Checkpoint],
    next_checkpoint: usize,
    pub check: CheckpointCheck,
}

impl Sink for CheckedRecords<'_> {
    fn before_step(&mut self, s: &mut Session) {
        while let Some(c) = self
            .checkpoints
            .get(self.next_checkpoint)
            .filter(|c| c.step <= s.steps())
        {
            if c.step == s.steps() {
                self.check.checked += 1;
                let same = s.state_bytes().is_ok_and(|b| b == c.state);
                if !same && self.check.first_divergence.is_none() {
                    self.check.first_divergence = Some(c.step);
                }
            }
            self.next_checkpoint += 1;
        }
        self.due.before_step(s);
    }
}

/// What a replay shows its observer, in order.
pub enum Replayed<'a> {
    /// The session at t = 0 (the scenario's t = 0 events applied).
    Start(&'a Session),
    /// An action the session received: a recorded one, or one of the
    /// scenario's own timeline.
    Action(&'a crate::drive::session::AppliedAction),
    /// The session after a step.
    Step(&'a Session),
}

#[derive(Debug, Error)]
pub enum ReplayError {
    #[error(transparent)]
    Record(#[from] RecordError),
    #[error(transparent)]
    Session(#[from] crate::drive::session::SessionError),
    #[error("{path}: the checkpoint at step {step}: {source}")]
    Checkpoint {
        path: String,
        step: u64,
        #[source]
        source: Box<crate::drive::session::StateError>,
    },
    #[error("{path}: the replay stopped: {source}")]
    Step {
        path: String,
        #[source]
        source: Box<crate::plant::sim::SimError>,
    },
    #[error(
        "{path}: a recording of scenario '{recorded}', not of exercise '{exercise}' (whose scenario \
         differs); score it against the exercise it was made of{named}"
    )]
    NotTheExercise {
        path: String,
        recorded: String,
        exercise: String,
        /// ", which it names: X" where the recording names one.
        named: String,
    },
}

/// A replay's observer on the driver: the actions the session received
/// before and during each step, then the session.
struct Observed<'a, F: FnMut(Replayed<'_>)> {
    on: &'a mut F,
}

impl<F: FnMut(Replayed<'_>)> Sink for Observed<'_, F> {
    fn action(&mut self, _s: &Session, applied: &crate::drive::session::AppliedAction) {
        (self.on)(Replayed::Action(applied));
    }

    fn after_step(&mut self, s: &Session) -> Flow {
        (self.on)(Replayed::Step(s));
        Flow::Continue
    }
}

impl Recording {
    /// Replays the recording headless (read from `path`, for messages) for
    /// as long as it ran, showing `on` the start, every action and every step.
    pub fn replay_observed(
        &self,
        path: &str,
        source: &crate::plant::scene::SceneSource,
        mut on: impl FnMut(Replayed<'_>),
    ) -> Result<(), ReplayError> {
        let mut session = self.session(path, source)?;
        on(Replayed::Start(&session));
        let duration_s = self.header.duration_s.unwrap_or(session.scenario().duration_s);
        let steps = self.end_step.unwrap_or_else(|| session.step_at(duration_s));
        let mut due = self.records_due();
        let mut observed = Observed { on: &mut on };
        session
            .run(steps, &mut [&mut due, &mut observed])
            .map(|_| ())
            .map_err(|source| ReplayError::Step {
                path: path.into(),
                source: Box::new(source),
            })
    }
}
