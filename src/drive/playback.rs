//! A recording played back in the window. A seek restores the checkpoint
//! before the target and runs on to it, which takes at most
//! [`CHECKPOINT_EVERY_S`] of simulated time (about 50 ms at 200x real time).
//! The checkpoints are the recording's own (version 2): opening it then runs
//! only from its last checkpoint to its end, for the alarm marks there. A
//! recording without them (version 1, or one cut before its first) gets a
//! first pass instead: it is run through headless, as fast as the machine
//! goes, keeping a checkpoint of the whole session every
//! [`CHECKPOINT_EVERY_S`] in memory and the alarm marks. So does a recording
//! whose first checkpoint this build does not reach by running the recording
//! from its start (another build's state layout, or other model files): its
//! checkpoints are not trusted, and [`Playback::notice`] says so.

use crate::drive::record::{Record, Recording, RecordsDue, ReplayError};
use crate::drive::session::{Ended, Flow, Session, Sink, SinkChain};
use crate::plant::safety::{Level, LogEvent, LogSeverity, LogSubject, TrafficLight};

pub use crate::drive::record::CHECKPOINT_EVERY_S;

/// Where a checkpoint's session comes from.
enum Source {
    /// Kept in memory by a first pass (or the start).
    Memory(Box<Session>),
    /// The recording's checkpoint of this index, restored onto the start.
    File(usize),
}

/// A mark on the timeline: a warning raised or a safety state entered.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub t_s: f64,
    /// The colour of the mark: the level raised, or the state gone to.
    pub light: TrafficLight,
    pub text: String,
}

/// What the timeline shows.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayView {
    pub file: String,
    pub duration_s: f64,
    pub marks: Vec<Mark>,
}

/// A recording being played back.
pub struct Playback {
    pub file: String,
    pub recording: Recording,
    pub end_step: u64,
    /// The next record to apply.
    pub next: usize,
    /// (step, the session then, the next record then), in step order.
    checkpoints: Vec<(u64, Source, usize)>,
    /// The session at t = 0 (what a file checkpoint is restored onto).
    start: Session,
    marks: Vec<Mark>,
    /// Why the recording's own checkpoints were not used, if they were not.
    pub notice: Option<String>,
}

/// Whether this build, running `rec` from `start` (its t = 0) to its first
/// checkpoint, arrives at that checkpoint's state, bit for bit (`None`: it
/// has no checkpoints).
fn first_checkpoint_holds(rec: &Recording, start: &Session) -> Result<Option<bool>, crate::plant::sim::SimError> {
    let Some(first) = rec.checkpoints.first() else {
        return Ok(None);
    };
    let mut s = start.checkpoint();
    s.run(first.step, &mut [&mut rec.records_due()])?;
    Ok(Some(s.state_bytes().is_ok_and(|b| b == first.state)))
}

/// The marks of the log entries `s` made since `seen`.
fn mark(marks: &mut Vec<Mark>, s: &Session, seen: &mut u64) {
    for e in s.rig().safety.log_since(seen) {
        if e.event.is_new_alarm() || e.event == LogEvent::State {
            marks.push(Mark {
                t_s: e.t_s,
                light: match (e.name, e.severity) {
                    (LogSubject::State(state), _) => state.light(),
                    (_, LogSeverity::Level(Level::Prealarm)) => TrafficLight::Yellow,
                    _ => TrafficLight::Red,
                },
                text: format!("{} {}", e.event, e.name),
            });
        }
    }
}

/// The pass that opens a recording: its records applied, the alarm marks
/// taken, and (without trusted checkpoints of its own) a checkpoint of the
/// whole session kept every `every` steps.
struct FirstPass<'a> {
    marks: &'a mut Vec<Mark>,
    checkpoints: &'a mut Vec<(u64, Source, usize)>,
    every: Option<u64>,
    seen: u64,
    due: RecordsDue<'a>,
}

impl Sink for FirstPass<'_> {
    fn before_step(&mut self, s: &mut Session) {
        self.due.before_step(s);
    }

    fn after_step(&mut self, s: &Session) -> Flow {
        mark(self.marks, s, &mut self.seen);
        if self.every.is_some_and(|n| s.steps().is_multiple_of(n)) {
            self.checkpoints
                .push((s.steps(), Source::Memory(Box::new(s.checkpoint())), self.due.next));
        }
        Flow::Continue
    }
}

impl Playback {
    /// Opens `rec` (read from `file`) for playback from `start`, its
    /// session at t = 0: its checkpoints and alarm marks (see the module's
    /// notes). The playback keeps the recording (its checkpoints are most of
    /// it: about 20 MB an hour), so it takes it rather than a copy.
    pub fn prepare(rec: Recording, file: &str, start: &Session) -> Result<Self, ReplayError> {
        let mut p = Self {
            file: file.into(),
            end_step: rec.last_step(),
            recording: rec,
            next: 0,
            checkpoints: vec![(0, Source::Memory(Box::new(start.checkpoint())), 0)],
            start: start.checkpoint(),
            marks: Vec::new(),
            notice: None,
        };
        let step_error = |source| ReplayError::Step {
            path: file.into(),
            source: Box::new(source),
        };
        let rec = &p.recording;
        let trusted = match first_checkpoint_holds(rec, start).map_err(step_error)? {
            Some(true) => true,
            Some(false) => {
                p.notice = Some(format!(
                    "{file}: this build does not reach the recording's first checkpoint (step {}): \
                     its checkpoints are another build's or of other model files, so a first pass made them again",
                    rec.checkpoints[0].step
                ));
                false
            }
            None => false,
        };
        let (mut s, every) = match rec.checkpoints.last().filter(|_| trusted) {
            Some(last) => {
                let k = rec.checkpoints.len() - 1;
                let s = rec.session_at(k, start, file)?;
                p.next = last.next_record;
                for (k, c) in rec.checkpoints.iter().enumerate() {
                    p.checkpoints.push((c.step, Source::File(k), c.next_record));
                }
                (s, None)
            }
            None => (
                start.checkpoint(),
                Some(crate::drive::record::checkpoint_every_steps(start.dt_s())),
            ),
        };
        let mut pass = FirstPass {
            marks: &mut p.marks,
            checkpoints: &mut p.checkpoints,
            every,
            seen: 0,
            due: RecordsDue::from(&p.recording.records, p.next),
        };
        mark(pass.marks, &s, &mut pass.seen);
        s.run(p.end_step, &mut [&mut pass]).map_err(step_error)?;
        p.next = 0;
        Ok(p)
    }

    /// The recorded session run on to `step` (at most the recording's end),
    /// its records applied on the way, with `sinks` after them.
    pub fn run_to(
        &mut self,
        s: &mut Session,
        step: u64,
        sinks: &mut [&mut dyn Sink],
    ) -> Result<Ended, crate::plant::sim::SimError> {
        let mut due = RecordsDue::from(&self.recording.records, self.next);
        let ended = s.run(step.min(self.end_step), &mut [&mut due, &mut SinkChain(sinks)]);
        self.next = due.next;
        ended
    }

    /// Whether the recording has been played to its end.
    pub fn at_end(&self, s: &Session) -> bool {
        s.steps() >= self.end_step
    }

    /// The session at `step` (clamped to the recording): the checkpoint
    /// before it, run on to it.
    pub fn seek(&mut self, step: u64) -> Result<Session, ReplayError> {
        let step = step.min(self.end_step);
        let k = self.checkpoints.partition_point(|(at, _, _)| *at <= step).max(1) - 1;
        let (_, source, next) = &self.checkpoints[k];
        let mut s = match source {
            Source::Memory(s) => s.checkpoint(),
            Source::File(k) => self.recording.session_at(*k, &self.start, &self.file)?,
        };
        self.next = *next;
        self.run_to(&mut s, step, &mut []).map_err(|source| ReplayError::Step {
            path: self.file.clone(),
            source: Box::new(source),
        })?;
        Ok(s)
    }

    /// The records before `step` (what a take-over's recording carries).
    pub fn records_before(&self, step: u64) -> Vec<Record> {
        self.recording.records_before(step)
    }

    pub fn view(&self, dt_s: f64) -> ReplayView {
        ReplayView {
            file: self.file.clone(),
            duration_s: self.end_step as f64 * dt_s,
            marks: self.marks.clone(),
        }
    }

    /// Checkpoints kept (the first at t = 0).
    pub fn checkpoints(&self) -> usize {
        self.checkpoints.len()
    }

    /// Whether the checkpoints are the recording's own (no first pass ran).
    pub fn from_file(&self) -> bool {
        self.checkpoints.iter().any(|(_, s, _)| matches!(s, Source::File(_)))
    }
}
