//! The one driver of a session: [`Session::run`] steps it to a step count,
//! and everything that watches or feeds a run is a [`Sink`] on it: the trace
//! writer and the summary of a headless run, a recording's records, a
//! checkpoint check, a scorer, a sweep case's figures, the window's sample
//! feed. A front end keeps only what is its own (the window's pacing, the
//! progress bar), so "apply what is due, step, look" is written once.
//!
//! The actions a session receives reach the sinks the same way: the session
//! keeps each one it applies (a sink's, a front end's between runs, its
//! timeline's) until the driver hands it to every sink, once, in order:
//! those applied before a step ahead of that step, those the step made due
//! after it. A front end that applies actions outside a run hands them over
//! with a run to the step it is at ([`Session::hand_over`]).

use super::Session;
use crate::plant::action::AppliedAction;
use crate::plant::sim::SimError;

/// What a sink tells the driver after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// End the run after this step (the sink keeps its reason: an error of
    /// its own, an interruption, a finished exercise).
    Stop,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The session reached the step asked for.
    Reached,
    /// A sink stopped it (at [`Session::steps`]).
    Stopped,
}

/// Something that feeds or watches a session as the driver steps it.
pub trait Sink {
    /// Before each step, in sink order: what is due at this step is applied
    /// here (a recording's records, an exercise's marks).
    fn before_step(&mut self, _session: &mut Session) {}

    /// Each action the session received, once, in the order it was applied
    /// (after the sinks' `before_step` for those they applied, before the
    /// step's `after_step` for those the step made due).
    fn action(&mut self, _session: &Session, _applied: &AppliedAction) {}

    /// After each step, in sink order, with the session as it now is.
    fn after_step(&mut self, _session: &Session) -> Flow {
        Flow::Continue
    }
}

/// A sink that keeps every action it is handed (a test's or a tool's log).
#[derive(Debug, Default)]
pub struct ActionLog(pub Vec<AppliedAction>);

impl Sink for ActionLog {
    fn action(&mut self, _session: &Session, applied: &AppliedAction) {
        self.0.push(applied.clone());
    }
}

/// A closure as a sink that only looks, after each step.
pub struct Each<F>(pub F);

impl<F: FnMut(&Session) -> Flow> Sink for Each<F> {
    fn after_step(&mut self, session: &Session) -> Flow {
        (self.0)(session)
    }
}

/// A closure as a sink that only feeds, before each step.
pub struct Before<F>(pub F);

impl<F: FnMut(&mut Session)> Sink for Before<F> {
    fn before_step(&mut self, session: &mut Session) {
        (self.0)(session)
    }
}

/// Several sinks as one, in their order (a caller's sinks ahead of a front
/// end's own).
pub struct SinkChain<'a, 'b>(pub &'a mut [&'b mut dyn Sink]);

impl Sink for SinkChain<'_, '_> {
    fn before_step(&mut self, session: &mut Session) {
        for s in self.0.iter_mut() {
            s.before_step(session);
        }
    }

    fn action(&mut self, session: &Session, applied: &AppliedAction) {
        for s in self.0.iter_mut() {
            s.action(session, applied);
        }
    }

    fn after_step(&mut self, session: &Session) -> Flow {
        let mut flow = Flow::Continue;
        for s in self.0.iter_mut() {
            if s.after_step(session) == Flow::Stop {
                flow = Flow::Stop;
            }
        }
        flow
    }
}

impl Session {
    /// Steps the session until it has taken `until_step` steps in all, or a
    /// sink stops it: before each step every sink may feed it, after each
    /// step every sink sees it (all of them, even after one asked to stop),
    /// and every action the session receives is handed to every sink. The
    /// session is not stepped when it is already at or past `until_step`;
    /// the actions applied since the last run are handed over all the same.
    pub fn run(&mut self, until_step: u64, sinks: &mut [&mut dyn Sink]) -> Result<Ended, SimError> {
        let mut all = SinkChain(sinks);
        self.hand_over_to(&mut all);
        while self.steps() < until_step {
            all.before_step(self);
            self.hand_over_to(&mut all);
            self.step()?;
            self.hand_over_to(&mut all);
            if all.after_step(self) == Flow::Stop {
                return Ok(Ended::Stopped);
            }
        }
        Ok(Ended::Reached)
    }

    /// Hands the actions applied since the last run to `sinks`, without a
    /// step (a front end that applies its commands between runs, before it
    /// ends a recording or an exercise).
    pub fn hand_over(&mut self, sinks: &mut [&mut dyn Sink]) {
        self.hand_over_to(&mut SinkChain(sinks));
    }

    fn hand_over_to(&mut self, sink: &mut dyn Sink) {
        if self.unseen.is_empty() {
            return;
        }
        let mut unseen = std::mem::take(&mut self.unseen);
        for a in &unseen {
            sink.action(self, a);
        }
        // the buffer is kept for the next step's (a sink cannot apply)
        unseen.clear();
        self.unseen = unseen;
    }

    /// The step count at which the session's clock reads `t_s` (to the
    /// nearest step): what a run "to t" is given.
    pub fn step_at(&self, t_s: f64) -> u64 {
        (t_s / self.dt_s()).round().max(0.0) as u64
    }
}
