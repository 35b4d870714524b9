//! What a front end asks of the live session: an [`Action`] to record, or
//! the session's own transport (pause, step, speed, reset, seek).

use crate::drive::session::Action;

/// The simulation speeds the window offers, relative to wall time (slower than
/// a quarter is a pause; faster than 4× outruns a software renderer's frames).
pub const SPEED_RANGE: (f64, f64) = (0.25, 4.0);

/// What the operator asks for; the simulation thread carries it out.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// An input to the session (the mode, the joystick, gains, the safety
    /// buttons, the instructor's faults and sea state): what is recorded.
    Session(Action),
    /// The window's own transport, not recorded: pause or run.
    Pause(bool),
    SingleStep,
    /// Simulation speed relative to wall time (0.25–4).
    Speed(f64),
    /// Restart with a scenario (built-in name) and a vessel motion.
    Reset {
        scenario: String,
        vessel: VesselChoice,
    },
    /// Playback: go to this time of the recording, s.
    Seek(f64),
    /// Playback: go on live from here (a take-over).
    TakeOver,
    /// End the exercise now: its score as it stands, and the session holds.
    EndExercise,
    /// Names the trainee (identifier and display name) of an exercise that has
    /// not begun: its attempt goes into the training record.
    Trainee {
        id: String,
        name: String,
    },
}

/// The vessel motions the panel offers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VesselChoice {
    /// The scenario's own.
    Scenario,
    Still,
    /// Spec §8's reference motion.
    Regular,
    Irregular {
        hs_m: f64,
        tp_s: f64,
    },
}
