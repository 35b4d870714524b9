//! A recording played back in the window: a first pass runs it through
//! headless (as fast as the machine goes) and keeps a checkpoint of the whole
//! session every [`CHECKPOINT_EVERY_S`] and the alarm marks; a seek then
//! restores the checkpoint before the target and runs on to it, which takes
//! at most that much simulated time (about 50 ms at 200x real time).

use crate::record::{apply_due, Record, Recording};
use crate::session::Session;

/// Simulated time between checkpoints, s.
pub const CHECKPOINT_EVERY_S: f64 = 10.0;

/// A mark on the timeline: a warning raised or a safety state entered.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub t_s: f64,
    /// `prealarm`, `alarm`, `action`, or a state (`lift_off`, `estop`, …).
    pub severity: String,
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
    checkpoints: Vec<(u64, Session, usize)>,
    marks: Vec<Mark>,
}

impl Playback {
    /// Runs the recording through from `start` (its session at t = 0),
    /// keeping checkpoints and marks; `start` is left at t = 0.
    pub fn prepare(rec: &Recording, file: &str, start: &Session) -> Result<Self, crate::sim::SimError> {
        let end_step = rec.last_step();
        let every = (CHECKPOINT_EVERY_S / start.dt_s()).round().max(1.0) as u64;
        let mut p = Self {
            file: file.into(),
            recording: rec.clone(),
            end_step,
            next: 0,
            checkpoints: vec![(0, start.checkpoint(), 0)],
            marks: Vec::new(),
        };
        let mut s = start.checkpoint();
        let mut seen = 0u64;
        while s.steps() < end_step {
            p.step(&mut s)?;
            for e in s.rig().safety.log_since(&mut seen) {
                if e.event == "raise" || e.event == "escalate" || e.event == "state" {
                    p.marks.push(Mark {
                        t_s: e.t_s,
                        severity: if e.event == "state" { e.name } else { e.severity }.to_string(),
                        text: format!("{} {}", e.event, e.name),
                    });
                }
            }
            if s.steps().is_multiple_of(every) {
                p.checkpoints.push((s.steps(), s.checkpoint(), p.next));
            }
        }
        p.next = 0;
        Ok(p)
    }

    /// One step of the recorded session: the records due, then the step.
    pub fn step(&mut self, s: &mut Session) -> Result<(), crate::sim::SimError> {
        apply_due(&self.recording.records, &mut self.next, s);
        s.step()
    }

    /// Whether the recording has been played to its end.
    pub fn at_end(&self, s: &Session) -> bool {
        s.steps() >= self.end_step
    }

    /// The session at `step` (clamped to the recording): the checkpoint
    /// before it, run on to it.
    pub fn seek(&mut self, step: u64) -> Result<Session, crate::sim::SimError> {
        let step = step.min(self.end_step);
        let k = self.checkpoints.partition_point(|(at, _, _)| *at <= step).max(1) - 1;
        let (_, cp, next) = &self.checkpoints[k];
        let mut s = cp.checkpoint();
        self.next = *next;
        while s.steps() < step {
            self.step(&mut s)?;
        }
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
}
