//! Faults an instructor can inject. Each is a physical or sensor effect on the
//! plant ([`crate::plant::sim::Rig`] applies it), never a scripted outcome: the
//! control system has to find it from its own sensors.

use crate::plant::control::Axis;

/// What fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// MRU 1's status flag drops (its values are no longer valid).
    MruLoss,
    /// MRU 1's values stick where they are; its status flag stays good.
    MruFreeze,
    /// MRU 1's heave gains a bias growing at `rate` m/s.
    MruDrift,
    /// The bumper's load cell reads 0 N.
    LoadCellFail,
    /// The load cell's reading gains a bias growing at `rate` N/s.
    LoadCellDrift,
    /// The landed switch at the tip reads "landed" with no contact.
    FalseLanded,
    /// The power unit's pump stops.
    PumpTrip,
    /// An axis's directional valve spool freezes where it is.
    DcvStuck,
    /// The telescope's sliding section jams in its rollers (a mechanical lock).
    TelescopeFreeze,
    /// The slew motor's drive to the slewing ring is lost: no torque, the
    /// slew is free to drift with the vessel.
    SlewMotorLoss,
    /// An axis's relief valve is stuck open (off its seat at any pressure).
    ReliefStuckOpen,
    /// The E-stop circuit does nothing when pressed.
    EstopFail,
    /// The vessel's DP loses all thrust: it drifts with the weather (a
    /// drift-off). Nothing without station keeping.
    DpDriftOff,
    /// A thruster runs at full thrust astern, away from the platform,
    /// whatever the DP asks (a drive-off).
    DpDriveOff,
    /// The DP's position reference jumps ahead; the DP takes the jump for
    /// the vessel's motion and drives it astern to make up for it.
    PositionReferenceJump,
}

impl FaultKind {
    pub const ALL: [FaultKind; 15] = [
        FaultKind::MruLoss,
        FaultKind::MruFreeze,
        FaultKind::MruDrift,
        FaultKind::LoadCellFail,
        FaultKind::LoadCellDrift,
        FaultKind::FalseLanded,
        FaultKind::PumpTrip,
        FaultKind::DcvStuck,
        FaultKind::TelescopeFreeze,
        FaultKind::SlewMotorLoss,
        FaultKind::ReliefStuckOpen,
        FaultKind::EstopFail,
        FaultKind::DpDriftOff,
        FaultKind::DpDriveOff,
        FaultKind::PositionReferenceJump,
    ];

    /// The name used in scenario files, the trace and the panels.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::MruLoss => "mru_loss",
            FaultKind::MruFreeze => "mru_freeze",
            FaultKind::MruDrift => "mru_drift",
            FaultKind::LoadCellFail => "load_cell_fail",
            FaultKind::LoadCellDrift => "load_cell_drift",
            FaultKind::FalseLanded => "false_landed",
            FaultKind::PumpTrip => "pump_trip",
            FaultKind::DcvStuck => "dcv_stuck",
            FaultKind::TelescopeFreeze => "telescope_freeze",
            FaultKind::SlewMotorLoss => "slew_motor_loss",
            FaultKind::ReliefStuckOpen => "relief_stuck_open",
            FaultKind::EstopFail => "estop_fail",
            FaultKind::DpDriftOff => "dp_drift_off",
            FaultKind::DpDriveOff => "dp_drive_off",
            FaultKind::PositionReferenceJump => "position_reference_jump",
        }
    }

    pub fn parse(s: &str) -> Option<FaultKind> {
        FaultKind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Whether the fault is the vessel's station keeping's (refused on a
    /// vessel without it: there is nothing for it to hit).
    pub fn needs_station_keeping(self) -> bool {
        matches!(
            self,
            FaultKind::DpDriftOff | FaultKind::DpDriveOff | FaultKind::PositionReferenceJump
        )
    }

    /// Whether the fault hits one axis, which must be named.
    pub fn needs_axis(self) -> bool {
        matches!(self, FaultKind::DcvStuck | FaultKind::ReliefStuckOpen)
    }

    /// The unit of the fault's growth rate, for the drifts (`None`: no rate).
    pub fn rate_unit(self) -> Option<&'static str> {
        self.rate_range().map(|r| r.unit)
    }

    /// The range a drift's rate is held to (`None`: the fault does not drift).
    pub fn rate_range(self) -> Option<crate::config::limits::InputRange> {
        match self {
            FaultKind::MruDrift => Some(crate::config::limits::MRU_DRIFT_RATE_M_S),
            FaultKind::LoadCellDrift => Some(crate::config::limits::LOAD_CELL_DRIFT_RATE_N_S),
            _ => None,
        }
    }
}

/// One fault as injected.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Fault {
    pub kind: FaultKind,
    /// The axis, for the faults that hit one.
    pub axis: Option<Axis>,
    /// Growth rate of a drift (units of [`FaultKind::rate_unit`]); 0 otherwise.
    pub rate: f64,
}

impl Fault {
    pub fn new(kind: FaultKind) -> Self {
        Self {
            kind,
            axis: None,
            rate: 0.0,
        }
    }

    /// `kind` or `kind:axis`, as the trace's `faults` column writes it.
    pub fn label(&self) -> String {
        match self.axis {
            Some(a) => format!("{}:{}", self.kind.name(), a.name()),
            None => self.kind.name().to_string(),
        }
    }
}

/// A fault in effect since `since_s`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ActiveFault {
    pub fault: Fault,
    pub since_s: f64,
}

/// A compact set of faults (kind and axis), carried in every sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize, serde::Deserialize)]
pub struct FaultSet(u64);

impl FaultSet {
    fn bit(f: &Fault) -> u64 {
        let slot = f.axis.map_or(0, |a| a as usize + 1);
        1 << (f.kind as usize * 4 + slot)
    }
    pub fn is_empty(&self) -> bool {
        self.0 == 0
    }
    /// Whether `kind` on `axis` is in the set.
    pub fn contains(&self, kind: FaultKind, axis: Option<Axis>) -> bool {
        self.0 & Self::bit(&Fault { kind, axis, rate: 0.0 }) != 0
    }
    /// Labels joined by `+` in the order of [`FaultKind::ALL`] (empty when none).
    pub fn names(&self) -> String {
        let mut out = Vec::new();
        for kind in FaultKind::ALL {
            for axis in [None, Some(Axis::Slew), Some(Axis::Luff), Some(Axis::Telescope)] {
                let f = Fault { kind, axis, rate: 0.0 };
                if self.0 & Self::bit(&f) != 0 {
                    out.push(f.label());
                }
            }
        }
        out.join("+")
    }
}

/// The faults in effect now, in the order they were injected.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Faults {
    active: Vec<ActiveFault>,
}

impl Faults {
    /// Injects `fault` at `t_s` (the same kind on the same axis is replaced).
    pub fn inject(&mut self, fault: Fault, t_s: f64) {
        self.clear(fault.kind, fault.axis);
        self.active.push(ActiveFault { fault, since_s: t_s });
    }

    /// Clears a fault; whether it was active.
    pub fn clear(&mut self, kind: FaultKind, axis: Option<Axis>) -> bool {
        let before = self.active.len();
        self.active.retain(|a| !(a.fault.kind == kind && a.fault.axis == axis));
        self.active.len() != before
    }

    pub fn get(&self, kind: FaultKind) -> Option<&ActiveFault> {
        self.active.iter().find(|a| a.fault.kind == kind)
    }

    pub fn has(&self, kind: FaultKind) -> bool {
        self.get(kind).is_some()
    }

    pub fn on_axis(&self, kind: FaultKind, axis: Axis) -> Option<&ActiveFault> {
        self.active
            .iter()
            .find(|a| a.fault.kind == kind && a.fault.axis == Some(axis))
    }

    pub fn iter(&self) -> impl Iterator<Item = &ActiveFault> {
        self.active.iter()
    }

    pub fn is_empty(&self) -> bool {
        self.active.is_empty()
    }

    /// Labels joined by `+` (empty when none).
    pub fn names(&self) -> String {
        self.active
            .iter()
            .map(|a| a.fault.label())
            .collect::<Vec<_>>()
            .join("+")
    }

    pub fn set(&self) -> FaultSet {
        FaultSet(self.active.iter().fold(0, |b, a| b | FaultSet::bit(&a.fault)))
    }

    /// The grown bias of a drift fault at `t_s` (0 when it is not active).
    pub fn drift(&self, kind: FaultKind, t_s: f64) -> f64 {
        self.get(kind)
            .map_or(0.0, |a| a.fault.rate * (t_s - a.since_s).max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_axes_are_kept_apart() {
        for k in FaultKind::ALL {
            assert_eq!(FaultKind::parse(k.name()), Some(k));
        }
        let mut f = Faults::default();
        let stuck = |axis| Fault {
            axis: Some(axis),
            ..Fault::new(FaultKind::DcvStuck)
        };
        f.inject(stuck(Axis::Luff), 1.0);
        f.inject(stuck(Axis::Slew), 2.0);
        f.inject(stuck(Axis::Luff), 3.0);
        assert_eq!(f.names(), "dcv_stuck:slew+dcv_stuck:luff");
        assert_eq!(f.on_axis(FaultKind::DcvStuck, Axis::Luff).map(|a| a.since_s), Some(3.0));
        assert!(f.clear(FaultKind::DcvStuck, Some(Axis::Slew)));
        assert!(!f.clear(FaultKind::DcvStuck, Some(Axis::Slew)));
        f.inject(
            Fault {
                rate: 0.01,
                ..Fault::new(FaultKind::MruDrift)
            },
            10.0,
        );
        assert!((f.drift(FaultKind::MruDrift, 15.0) - 0.05).abs() < 1e-12);
    }
}
