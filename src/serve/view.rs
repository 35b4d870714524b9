//! Remote views of a served session: `GET /view?token=T&seat=viewer|operator`
//! is a WebSocket that streams [`ViewFrame`]s, binary, at the console's
//! 30 Hz: the state a window needs to draw the session exactly (the sample,
//! the sea it moves on), never pixels. The server is authoritative: a
//! remote window steps nothing.
//!
//! A seat is `viewer` (the CCTV monitor, the deck crew's view: no action is
//! taken from it) or `operator` (the joystick, the mode keys and the safety
//! buttons, as the console protocol's actions within the operator's role).
//! At most one operator seat is live; a second is refused with who holds it.
//! A `deck` seat (the deck crew, any token) draws as a viewer and may give
//! one action: the clear to land. The operator's and the deck's seats are
//! recorded in the session as they are taken and left, for the debrief.

use crate::sim::{Sample, SeaConfig};
use crate::vessel::VesselConfig;
use serde::{Deserialize, Serialize};

/// What a remote window draws a frame from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewFrame {
    /// The session's instant (its time is `sample.t_s`).
    pub sample: Sample,
    /// The sea the vessel moves on (the renderer draws the same surface),
    /// tagged as a binary encoding needs.
    pub sea: SeaConfig,
    /// Counts the session's resets.
    pub epoch: u64,
}

impl ViewFrame {
    /// The sea as a scene takes it.
    pub fn vessel(&self) -> VesselConfig {
        self.sea.clone().into()
    }
}

/// A frame's bytes on the stream: bincode 1, fixed-width integers, f64 as
/// its bits (the remote frame is the session's, bit for bit).
pub fn encode(frame: &ViewFrame) -> Vec<u8> {
    use bincode::Options;
    codec().serialize(frame).unwrap_or_default()
}

/// A frame from the stream's bytes.
pub fn decode(bytes: &[u8]) -> Result<ViewFrame, String> {
    use bincode::Options;
    codec()
        .deserialize(bytes)
        .map_err(|e| format!("a view frame does not decode: {e}"))
}

fn codec() -> impl bincode::Options {
    use bincode::Options;
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .reject_trailing_bytes()
        .with_limit(1 << 20)
}

/// The seat a remote window takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Seat {
    Viewer,
    Operator,
    /// The deck crew at the gangway's foot: a viewer that may give one
    /// action, the clear to land.
    Deck,
}

impl Seat {
    pub fn name(self) -> &'static str {
        match self {
            Seat::Viewer => "viewer",
            Seat::Operator => "operator",
            Seat::Deck => "deck",
        }
    }
    pub fn parse(s: &str) -> Option<Seat> {
        [Seat::Viewer, Seat::Operator, Seat::Deck]
            .into_iter()
            .find(|x| x.name() == s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_travels_bit_for_bit_and_a_corrupt_one_is_refused() {
        let session = crate::session::Session::load(
            crate::Scenario::load("amc").expect("built-in"),
            &Default::default(),
            &Default::default(),
        )
        .expect("starts");
        let frame = ViewFrame {
            sample: session.sample(),
            sea: session.scenario().vessel.clone().into(),
            epoch: 3,
        };
        let bytes = encode(&frame);
        assert_eq!(decode(&bytes).expect("decodes"), frame);
        assert!(decode(&bytes[..bytes.len() - 3]).is_err());
        // the state, not pixels: well under a kilobyte a frame
        assert!(bytes.len() < 1024, "{} bytes", bytes.len());
    }
}
