//! The traffic light a case's verdict reads: how long, after the settling
//! time, the gangway's light was red or yellow. Two lights are kept:
//! the machine's own, as it is configured, and the light the safety system
//! would show with the in-service sea limit set aside (the compensation's
//! own question: what can it do, whatever the sea limit says).

use crate::plant::safety::{Cond, Level, LiftOffCause, SafetyState};
use crate::plant::sim::SafetySample;
use serde::{Deserialize, Serialize};

/// The light over the settled part of a case.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LightFigures {
    /// Time red (alarm, lift-off or E-stop), or with a lift-off due that the
    /// sweep's bypass held back, s.
    pub red_s: f64,
    /// Share of the settled time in prealarm (yellow: no new crossings).
    pub prealarm_fraction: f64,
}

/// Counts one light step by step.
#[derive(Debug, Clone, Default)]
pub struct LightTally {
    /// `None`: the state the safety system reports; `Some(c)`: the state
    /// recomputed from the levels of every condition but `c` (`Some(None)`:
    /// of every condition).
    recompute: Option<Option<Cond>>,
    /// A condition other than the one set aside reached its action limit:
    /// with the lift-off bypassed the state then stays `alarm` (as the
    /// safety system latches it).
    action_latched: bool,
    /// The first step of the settled part, and the step of the last sample.
    settle_step: u64,
    last_step: u64,
    settled_steps: u64,
    red_steps: u64,
    prealarm_steps: u64,
}

impl LightTally {
    /// The machine's light: the safety state the safety system reports,
    /// counted from step `settle_step` on.
    pub fn machine(settle_step: u64) -> Self {
        Self {
            settle_step,
            ..Self::default()
        }
    }

    /// The light the safety system would show without `set_aside`: the
    /// state recomputed from the other conditions' levels, as the safety
    /// system computes it while its lift-off is bypassed.
    pub fn recomputed(set_aside: Option<Cond>, settle_step: u64) -> Self {
        Self {
            recompute: Some(set_aside),
            settle_step,
            ..Self::default()
        }
    }

    /// The state of this light at one sample.
    pub fn state(&mut self, s: &SafetySample) -> SafetyState {
        let Some(set_aside) = self.recompute else {
            return s.state;
        };
        // lift-off and E-stop come from the machine, not from a level
        if matches!(s.state, SafetyState::LiftOff | SafetyState::Estop) {
            return s.state;
        }
        let worst = s.conditions.worst_except(set_aside);
        self.action_latched |= worst == Some(Level::Action);
        match worst {
            _ if self.action_latched => SafetyState::Alarm,
            Some(Level::Alarm | Level::Action) => SafetyState::Alarm,
            Some(Level::Prealarm) => SafetyState::Prealarm,
            None => SafetyState::Normal,
        }
    }

    /// The sample after step `step`: it stands for the steps since the last
    /// one, and counts for those of them after the settling time.
    pub fn add(&mut self, step: u64, s: &SafetySample) {
        let state = self.state(s);
        let steps = step.saturating_sub(self.last_step.max(self.settle_step));
        self.last_step = step;
        if steps == 0 {
            return;
        }
        self.settled_steps += steps;
        // the countdown's lift-off follows the red light it counts down
        // (which a recomputed light may not show); a hard limit's (an end
        // stop, the force limit within the horizon) is the machine's own
        let held_back = match s.lift_off_held_back {
            Some(LiftOffCause::HardLimit) => true,
            Some(_) => self.recompute.is_none(),
            None => false,
        };
        if state >= SafetyState::Alarm || held_back {
            self.red_steps += steps;
        } else if state == SafetyState::Prealarm {
            self.prealarm_steps += steps;
        }
    }

    /// Settled steps counted in prealarm so far.
    pub fn prealarm_steps(&self) -> u64 {
        self.prealarm_steps
    }

    pub fn figures(&self, dt_s: f64) -> LightFigures {
        LightFigures {
            red_s: self.red_steps as f64 * dt_s,
            prealarm_fraction: self.prealarm_steps as f64 / self.settled_steps.max(1) as f64,
        }
    }
}
