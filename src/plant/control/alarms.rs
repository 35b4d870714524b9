//! Alarms are data: a set of conditions active at one instant, carried in the
//! snapshot and written to the trace (column `alarms`, names joined by `+`).

/// One alarm condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
pub enum Alarm {
    EndStopSlew,
    EndStopLuff,
    EndStopTelescope,
    ReliefOpenSlew,
    ReliefOpenLuff,
    ReliefOpenTelescope,
    PressureHigh,
    ContactForceOutOfBand,
    TargetOutOfReach,
    ContactLost,
    /// The hydraulic step's Newton iteration did not converge (the step was
    /// accepted; the results near it are less accurate).
    SolverUnconverged,
    /// The operator's joystick was unplugged: its axes are centred until it
    /// comes back (last, so that its bit leaves the others' as they were).
    OperatorInputLost,
}

impl Alarm {
    pub const ALL: [Alarm; 12] = [
        Alarm::EndStopSlew,
        Alarm::EndStopLuff,
        Alarm::EndStopTelescope,
        Alarm::ReliefOpenSlew,
        Alarm::ReliefOpenLuff,
        Alarm::ReliefOpenTelescope,
        Alarm::PressureHigh,
        Alarm::ContactForceOutOfBand,
        Alarm::TargetOutOfReach,
        Alarm::ContactLost,
        Alarm::SolverUnconverged,
        Alarm::OperatorInputLost,
    ];

    /// The name used in the trace and the summary.
    pub fn name(self) -> &'static str {
        match self {
            Alarm::EndStopSlew => "end_stop_slew",
            Alarm::EndStopLuff => "end_stop_luff",
            Alarm::EndStopTelescope => "end_stop_telescope",
            Alarm::ReliefOpenSlew => "relief_open_slew",
            Alarm::ReliefOpenLuff => "relief_open_luff",
            Alarm::ReliefOpenTelescope => "relief_open_telescope",
            Alarm::PressureHigh => "pressure_high",
            Alarm::ContactForceOutOfBand => "contact_force_out_of_band",
            Alarm::TargetOutOfReach => "target_out_of_reach",
            Alarm::ContactLost => "contact_lost",
            Alarm::SolverUnconverged => "solver_unconverged",
            Alarm::OperatorInputLost => "operator_input_lost",
        }
    }

    /// What an operator reads in the alarm list.
    pub fn text(self) -> &'static str {
        match self {
            Alarm::EndStopSlew => "slew at its end stop",
            Alarm::EndStopLuff => "luffing cylinder at its end stop",
            Alarm::EndStopTelescope => "telescope at its end stop",
            Alarm::ReliefOpenSlew => "slew relief valve open",
            Alarm::ReliefOpenLuff => "luff relief valve open",
            Alarm::ReliefOpenTelescope => "telescope relief valve open",
            Alarm::PressureHigh => "hydraulic pressure high",
            Alarm::ContactForceOutOfBand => "contact force out of band",
            Alarm::TargetOutOfReach => "target out of reach: holding at the workspace limit",
            Alarm::ContactLost => "contact with the platform lost",
            Alarm::SolverUnconverged => "simulation: a hydraulic step did not converge",
            Alarm::OperatorInputLost => "operator input lost: the joystick is unplugged, its axes centred",
        }
    }

    fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

/// A set of active alarms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize, serde::Deserialize)]
pub struct Alarms(u16);

impl Alarms {
    pub fn none() -> Self {
        Self(0)
    }
    pub fn set(&mut self, a: Alarm, on: bool) {
        if on {
            self.0 |= a.bit();
        } else {
            self.0 &= !a.bit();
        }
    }
    pub fn contains(&self, a: Alarm) -> bool {
        self.0 & a.bit() != 0
    }
    pub fn is_empty(&self) -> bool {
        self.0 == 0
    }
    pub fn union(self, other: Alarms) -> Alarms {
        Alarms(self.0 | other.0)
    }
    pub fn iter(&self) -> impl Iterator<Item = Alarm> + '_ {
        Alarm::ALL.into_iter().filter(|a| self.contains(*a))
    }
    /// Names joined by `+` (empty when none), as the trace writes them.
    pub fn names(&self) -> String {
        self.iter().map(Alarm::name).collect::<Vec<_>>().join("+")
    }
}
