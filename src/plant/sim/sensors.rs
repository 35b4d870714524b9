//! The machine's sensors, as the control and safety systems see them, with
//! the instructor's sensor faults applied: two MRUs (MRU 1 in use, MRU 2 on
//! standby), the joint encoders, the bumper's load cell and its landed
//! switch, the pump's running contact and the accumulator's pressure.

use super::mechanics::same_bits;
use super::Simulation;
use crate::plant::control::{Measurements, Mru, MruConfig};
use crate::plant::safety::{FaultKind, Faults, SafetyParams};
use crate::plant::vessel::{Dof6, VesselState};
use std::borrow::Cow;

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Sensors {
    mru1: Mru,
    mru2: Mru,
    /// MRU 1's output held by a freeze fault.
    mru1_frozen: Option<VesselState>,
    /// MRU 1's and MRU 2's last outputs' six motions (what staleness
    /// compares), and since when MRU 1's have not changed.
    mru1_last: Option<(Dof6, f64)>,
    mru2_last: Option<Dof6>,
    mru2_changed_since_s: f64,
}

/// One reading of every sensor.
#[derive(Debug, Clone, Copy)]
pub struct Reading {
    /// What the controller gets (the MRU in use; the load cell as read).
    pub measurements: Measurements,
    /// MRU 1 has a good status flag and live values.
    pub mru1_ok: bool,
    /// MRU 1 and MRU 2 differ beyond the limits.
    pub mru_disagree: bool,
    /// The force the bumper's measured deflection implies, N (the bumper's
    /// law at the measured pose; `None` without a platform).
    pub deflection_force_n: Option<f64>,
    /// The bumper's gap to the face, m (negative: pressed in).
    pub gap_m: Option<f64>,
}

/// The standby MRU's noise seed: independent of MRU 1's.
const MRU2_SEED_OFFSET: u64 = 0x6d72_7532;

impl Sensors {
    pub fn new(config: MruConfig) -> Self {
        let mut second = config.clone();
        second.seed = config.seed.wrapping_add(MRU2_SEED_OFFSET);
        Self {
            mru1: Mru::new(config),
            mru2: Mru::new(second),
            mru1_frozen: None,
            mru1_last: None,
            mru2_last: None,
            mru2_changed_since_s: 0.0,
        }
    }

    /// Reads every sensor at the plant's time.
    pub fn read(&mut self, p: &Simulation, faults: &Faults, sp: &SafetyParams) -> Reading {
        let t = p.t_s;
        let truth = &p.vessel_now;
        let m1 = self.mru1.measure(t, truth);
        let m2 = self.mru2.measure(t, truth);
        let mut m1 = if faults.has(FaultKind::MruFreeze) {
            Cow::Owned(*self.mru1_frozen.get_or_insert(*m1))
        } else {
            self.mru1_frozen = None;
            Cow::Borrowed(m1)
        };
        let drift = faults.drift(FaultKind::MruDrift, t);
        if drift != 0.0 {
            let mut dof = m1.dof;
            dof[2] += drift;
            m1 = Cow::Owned(VesselState::from_dofs(dof, m1.dof_rate, m1.dof_acc));
        }
        // stale: MRU 1 unchanged for the stale time while MRU 2 moved (a
        // still sea leaves both unchanged, and that is no fault)
        let since = match self.mru1_last {
            Some((last, since)) if last == m1.dof => since,
            _ => t,
        };
        self.mru1_last = Some((m1.dof, since));
        if self.mru2_last.is_some_and(|l| l != m2.dof) {
            self.mru2_changed_since_s = t;
        }
        self.mru2_last = Some(m2.dof);
        let stale = t - since >= sp.mru_stale_s && self.mru2_changed_since_s > since;
        let valid = !faults.has(FaultKind::MruLoss);
        let mru1_ok = valid && !stale;
        let vessel = if mru1_ok { *m1 } else { *m2 };
        let mru_disagree = mru1_ok && disagree(&m1, m2, sp);
        let (q, qd) = (p.mech.q, p.mech.qd);
        let geometry = p.geometry_at(&q);
        let true_force = p.contact_in(truth, &geometry, &qd).force_n;
        let mut load_cell = true_force + faults.drift(FaultKind::LoadCellDrift, t);
        if faults.has(FaultKind::LoadCellFail) {
            load_cell = 0.0;
        }
        let face_x = p.platform_face_x_m();
        // the deflection as the measured vessel gives it: where the MRU
        // passes the truth on unchanged (no noise, bias or latency), the
        // contact just computed
        let deflection_force_n = face_x.map(|_| {
            if same_motion(&vessel, truth) {
                true_force
            } else {
                p.contact_in(&vessel, &geometry, &qd).force_n
            }
        });
        let tip_x = (vessel.world_from_vessel * geometry.tip_in_base).x;
        let gap_m = face_x.map(|f| f - tip_x);
        Reading {
            measurements: Measurements {
                t_s: t,
                q,
                qd,
                geometry,
                vessel,
                contact_force_n: load_cell.max(0.0),
                landed: true_force > 0.0 || faults.has(FaultKind::FalseLanded),
                face_x_m: face_x,
                load_pressure_pa: p.load_pressures_pa(),
            },
            mru1_ok,
            mru_disagree,
            deflection_force_n,
            gap_m,
        }
    }
}

/// Whether `a` and `b` hold the same pose and velocities, bit for bit (all
/// the contact reads of the vessel).
fn same_motion(a: &VesselState, b: &VesselState) -> bool {
    let (pa, pb) = (&a.world_from_vessel, &b.world_from_vessel);
    same_bits(pa.translation.vector.as_slice(), pb.translation.vector.as_slice())
        && same_bits(pa.rotation.coords.as_slice(), pb.rotation.coords.as_slice())
        && same_bits(a.velocity_in_world.as_slice(), b.velocity_in_world.as_slice())
        && same_bits(
            a.angular_velocity_in_world.as_slice(),
            b.angular_velocity_in_world.as_slice(),
        )
}

fn disagree(a: &VesselState, b: &VesselState, sp: &SafetyParams) -> bool {
    let lim = sp.mru_disagreement_deg.to_radians();
    (0..3).any(|k| (a.dof[k] - b.dof[k]).abs() > sp.mru_disagreement_m)
        || (3..6).any(|k| (a.dof[k] - b.dof[k]).abs() > lim)
}
