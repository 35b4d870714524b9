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

use crate::plant::sim::{Sample, SeaConfig};
use crate::plant::vessel::VesselConfig;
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
    /// What the operator's panels show besides the sample: the operator's
    /// seat only (`None` on a viewer's or the deck's).
    pub panels: Option<OperatorPanels>,
}

/// The operator's panels' state: the mode's refusal, the alarms with their
/// acknowledgement, the countdown's gauges, the exercise's briefing and
/// objectives. The simulation's own controls (pause, speed, scenario, sea,
/// the instructor station) are not the operator's, and not in it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperatorPanels {
    pub preset: String,
    pub force_target_n: f64,
    pub refusal: Option<String>,
    /// Why the simulation stopped, if it did.
    pub failure: Option<String>,
    pub exercise: Option<crate::drive::exercise::live::ExerciseView>,
    pub safety: crate::drive::live::SafetyView,
    pub paused: bool,
}

impl OperatorPanels {
    /// The operator's part of a session's `status`.
    pub fn of(status: &crate::drive::live::Status) -> Self {
        Self {
            preset: status.preset.clone(),
            force_target_n: status.force_target_n,
            refusal: status.refusal.clone(),
            failure: status.failure.clone(),
            exercise: status.exercise.clone(),
            safety: status.safety.clone(),
            paused: status.paused,
        }
    }

    /// Writes itself into a window's `status`.
    pub fn fill(&self, status: &mut crate::drive::live::Status) {
        status.preset = self.preset.clone();
        status.force_target_n = self.force_target_n;
        status.refusal = self.refusal.clone();
        status.failure = self.failure.clone();
        status.exercise = self.exercise.clone();
        status.safety = self.safety.clone();
        status.paused = self.paused;
    }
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
pub fn decode(bytes: &[u8]) -> Result<ViewFrame, DecodeError> {
    use bincode::Options;
    codec().deserialize(bytes).map_err(DecodeError)
}

/// Bytes that are not a view frame.
#[derive(Debug, thiserror::Error)]
#[error("a view frame does not decode: {0}")]
pub struct DecodeError(#[source] bincode::Error);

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
        let session = crate::drive::session::Session::load(
            crate::drive::scenario::Scenario::load("amc").expect("built-in"),
            &Default::default(),
            &Default::default(),
        )
        .expect("starts");
        let frame = ViewFrame {
            sample: session.sample(),
            sea: session.scenario().vessel.clone().into(),
            epoch: 3,
            panels: None,
        };
        let bytes = encode(&frame);
        assert_eq!(decode(&bytes).expect("decodes"), frame);
        assert!(decode(&bytes[..bytes.len() - 3]).is_err());
        // the state, not pixels: well under a kilobyte a frame
        assert!(bytes.len() < 1024, "{} bytes", bytes.len());
    }

    /// The operator's frame carries its panels (an alarm, the exercise and a
    /// refusal) and they arrive as they left.
    #[test]
    fn the_operators_panels_travel_whole() {
        let ex = crate::drive::exercise::Exercise::load("emergency").expect("built-in");
        let mut session =
            crate::drive::session::Session::load(ex.scenario.clone(), &Default::default(), &Default::default())
                .expect("starts");
        let trip = crate::plant::safety::Fault::new(crate::plant::safety::FaultKind::PumpTrip);
        session
            .apply(crate::drive::session::Action::InjectFault(trip))
            .expect("injected");
        session.run(session.steps() + 2000, &mut []).expect("steps");
        let mut status = crate::drive::live::Status::from_session(&session, crate::drive::live::VesselChoice::Scenario);
        status.refusal = Some("bumper mode needs contact".into());
        status.exercise = Some(crate::drive::exercise::live::ExerciseView {
            name: ex.name.clone(),
            title: ex.title.clone(),
            briefing: ex.briefing.clone(),
            objectives: ex.objectives.iter().map(|o| (o.text.clone(), Some(1.5))).collect(),
            duration_s: ex.scenario.duration_s,
            t_s: 4.0,
            points_now: 10.0,
            points_max: ex.max_points(),
            finished: None,
            seats: ex.seats.clone(),
            trainee: None,
        });
        assert!(!status.safety.active.is_empty(), "the pump trip raises a condition");
        let frame = ViewFrame {
            sample: session.sample(),
            sea: session.scenario().vessel.clone().into(),
            epoch: 0,
            panels: Some(OperatorPanels::of(&status)),
        };
        let bytes = encode(&frame);
        // still the state, not pixels: a few kilobytes with an alarm, its log and the exercise
        assert!(bytes.len() < 4096, "{} bytes", bytes.len());
        let back = decode(&bytes).expect("decodes");
        assert_eq!(back, frame);
        let mut shown = crate::drive::live::Status::from_session(&session, crate::drive::live::VesselChoice::Scenario);
        shown.safety = Default::default();
        back.panels.expect("panels").fill(&mut shown);
        assert_eq!(shown.safety, status.safety);
        assert_eq!(shown.exercise, status.exercise);
        assert_eq!(shown.refusal, status.refusal);
    }
}
