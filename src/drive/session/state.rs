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
    input_lost: Option<String>,
    /// The vessel's station keeping (`None`: it has none).
    station: Option<crate::plant::station::StationState>,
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
            station: rig.plant.station().map(|s| s.state().clone()),
        };
        bincode::Options::serialize(codec(), &state).map_err(|e| StateError::Encode(e.to_string()))
    }

    /// Takes the state `bytes` (from [`Self::state_bytes`] of a session of
    /// the same scenario and files); on an error the session is unchanged.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), StateError> {
        // (a recording older than this layout has its checkpoints skipped
        // when read: see the recording's format)
        let state: SessionState =
            bincode::Options::deserialize(codec(), bytes).map_err(|e| StateError::Decode(e.to_string()))?;
        if state.station.is_some() != self.rig.plant.station().is_some() {
            return Err(StateError::Decode(
                "the checkpoint's station keeping is not the session's".into(),
            ));
        }
        if state.next_event > self.timeline.len() {
            return Err(StateError::Decode(format!(
                "event {} of a timeline of {}",
                state.next_event,
                self.timeline.len()
            )));
        }
        let mut rig = self.rig.clone();
        rig.restore(state.rig)?;
        if let (Some(st), Some(s)) = (state.station, rig.plant.station_mut()) {
            s.restore(st);
        }
        self.rig = rig;
        self.next_event = state.next_event;
        self.refusals = state.refusals;
        self.steps = state.steps;
        self.input_lost = state.input_lost;
        Ok(())
    }
}
