//! A session's state as bytes: what a recording's checkpoint holds. The
//! scenario, its timeline and the scene are not in it: a checkpoint is
//! restored onto a session of the same recording (made from its embedded
//! scenario and the same model files), which then steps on bit for bit as the
//! recorded one did. The encoding is bincode 1 (little-endian, f64 as its
//! bits, so infinities and every last bit come back).

use super::{Session, TimedRefusal};
use crate::plant::sim::{CheckpointError, RigState};
use serde::{Deserialize, Serialize};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum StateError {
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    #[error("the session's state could not be encoded: {0}")]
    Encode(String),
    #[error("the checkpoint does not decode as this build's session state: {0}")]
    Decode(String),
}

#[derive(Serialize, Deserialize)]
struct SessionState {
    rig: RigState,
    next_event: usize,
    refusals: Vec<TimedRefusal>,
    steps: u64,
    /// Last: a checkpoint written before it decodes as [`SessionStateV1`].
    input_lost: Option<String>,
}

/// A session's state as the checkpoints before the operator-input alarm hold it.
#[derive(Deserialize)]
struct SessionStateV1 {
    rig: RigState,
    next_event: usize,
    refusals: Vec<TimedRefusal>,
    steps: u64,
}

/// bincode 1 with fixed-size integers, no trailing bytes, and a limit (a
/// corrupt length cannot ask for more memory than a session has).
fn codec() -> impl bincode::Options {
    use bincode::Options;
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .reject_trailing_bytes()
        .with_limit(64 << 20)
}

impl Session {
    /// The session's state now, encoded (see the module's notes).
    pub fn state_bytes(&self) -> Result<Vec<u8>, StateError> {
        let Session {
            scenario: _,
            rig,
            timeline: _,
            next_event,
            refusals,
            steps,
            input_lost,
            // not state: the actions not yet handed to the driver's sinks
            unseen: _,
        } = self;
        let state = SessionState {
            rig: rig.state()?,
            next_event: *next_event,
            refusals: refusals.clone(),
            steps: *steps,
            input_lost: input_lost.clone(),
        };
        bincode::Options::serialize(codec(), &state).map_err(|e| StateError::Encode(e.to_string()))
    }

    /// Takes the state `bytes` (from [`Self::state_bytes`] of a session of
    /// the same scenario and files); on an error the session is unchanged.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), StateError> {
        let state: SessionState = match bincode::Options::deserialize(codec(), bytes) {
            Ok(s) => s,
            Err(e) => match bincode::Options::deserialize::<SessionStateV1>(codec(), bytes) {
                Ok(v1) => SessionState {
                    rig: v1.rig,
                    next_event: v1.next_event,
                    refusals: v1.refusals,
                    steps: v1.steps,
                    input_lost: None,
                },
                Err(_) => return Err(StateError::Decode(e.to_string())),
            },
        };
        if state.next_event > self.timeline.len() {
            return Err(StateError::Decode(format!(
                "event {} of a timeline of {}",
                state.next_event,
                self.timeline.len()
            )));
        }
        let mut rig = self.rig.clone();
        rig.restore(state.rig)?;
        self.rig = rig;
        self.next_event = state.next_event;
        self.refusals = state.refusals;
        self.steps = state.steps;
        self.input_lost = state.input_lost;
        Ok(())
    }
}
