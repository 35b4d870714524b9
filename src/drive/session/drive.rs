//! The one driver of a session: [`Session::run`] steps it to a step count,
//! and everything that watches or feeds a run is a [`Sink`] on it: the trace
//! writer and the summary of a headless run, a recording's records, a
//! checkpoint check, a scorer, a sweep case's figures, the window's sample
//! feed. A front end keeps only what is its own (the window's pacing, the
//! progress bar), so "apply what is due, step, look" is written once.

use super::Session;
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

    /// After each step, in sink order, with the session as it now is.
    fn after_step(&mut self, _session: &Session) -> Flow {
        Flow::Continue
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
    /// step every sink sees it (all of them, even after one asked to stop).
    /// The session is unchanged when it is already at or past `until_step`.
    pub fn run(&mut self, until_step: u64, sinks: &mut [&mut dyn Sink]) -> Result<Ended, SimError> {
        while self.steps() < until_step {
            let mut all = SinkChain(sinks);
            all.before_step(self);
            self.step()?;
            if all.after_step(self) == Flow::Stop {
                return Ok(Ended::Stopped);
            }
        }
        Ok(Ended::Reached)
    }

    /// The step count at which the session's clock reads `t_s` (to the
    /// nearest step): what a run "to t" is given.
    pub fn step_at(&self, t_s: f64) -> u64 {
        (t_s / self.dt_s()).round().max(0.0) as u64
    }
}
