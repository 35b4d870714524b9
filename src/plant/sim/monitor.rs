//! The operating-envelope monitor and the fault detectors: from one sensor
//! reading and the controller's state, the safety system's [`Readings`] and
//! the raw level of every [`Cond`]. Everything here is what a real control
//! system could know from its own sensors: encoders, MRUs, load cell, landed
//! switch, spool feedback, pump contactor, accumulator pressure.

use super::sensors::Reading;
use super::Simulation;
use crate::math::units::BAR;
use crate::model::{LUFF, SLEW, TELESCOPE};
use crate::plant::control::{Axis, Controller, Hold, Measurements, Mode};
use crate::plant::safety::{Cond, Level, Limits, Readings, SafetyParams};
use crate::plant::station::DpStatus;
use nalgebra::Point3;
use std::collections::VecDeque;

/// A valve at or above this fraction of its travel is saturated.
pub const SATURATED: f64 = 0.98;

/// Tip excursion, slew deviation and valve saturation are watched from this
/// long after the compensation's soft start, s: while it fades in, the tip
/// still moves with the vessel by design.
pub const TRACKING_AFTER_SOFT_START_S: f64 = 1.0;

/// How far the tip is from its target, m: the distance in AMC mode; in
/// bumper mode the distance across the platform's face only, since along
/// the face normal the force loop has the say. The safety envelope, the
/// run's summary and a sweep's verdicts all judge this one figure.
pub fn tip_excursion_m(tip_in_world: Point3<f64>, target_in_world: Point3<f64>, mode: Mode) -> f64 {
    let mut d = tip_in_world - target_in_world;
    if mode == Mode::Bumper {
        d.x = 0.0;
    }
    d.norm()
}

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Monitor {
    /// Load-cell forces over the last horizon (t, N): the force's trend.
    force_history: VecDeque<(f64, f64)>,
    horizon_s: f64,
    saturated_since_s: Option<f64>,
    /// Whether the force came from the bumper's deflection last cycle.
    force_from_deflection: bool,
}

/// The level of a rising quantity against its limits.
fn rising(v: f64, l: &Limits) -> Option<Level> {
    if v >= l.action {
        Some(Level::Action)
    } else if v >= l.alarm {
        Some(Level::Alarm)
    } else if v >= l.prealarm {
        Some(Level::Prealarm)
    } else {
        None
    }
}

/// The level of a falling quantity (the accumulator's pressure).
fn falling(v: f64, l: &Limits) -> Option<Level> {
    if v <= l.action {
        Some(Level::Action)
    } else if v <= l.alarm {
        Some(Level::Alarm)
    } else if v <= l.prealarm {
        Some(Level::Prealarm)
    } else {
        None
    }
}

impl Monitor {
    pub fn new(p: &SafetyParams) -> Self {
        Self {
            force_history: VecDeque::new(),
            horizon_s: p.hard_limit_horizon_s,
            saturated_since_s: None,
            force_from_deflection: false,
        }
    }

    /// The readings and the raw conditions of one control cycle.
    #[allow(clippy::too_many_arguments)]
    pub fn assess(
        &mut self,
        plant: &Simulation,
        c: &Controller,
        r: &Reading,
        m: &Measurements,
        sp: &SafetyParams,
        hs_m: Option<f64>,
        pump_running: bool,
        accumulator_pa: f64,
        estop_failed: bool,
    ) -> (Readings, [(Cond, Option<Level>); Cond::COUNT]) {
        let t = m.t_s;
        let lim = &plant.scene.model.limits;
        let usage = |k: usize| (lim.usage(k, m.q[k]), lim.usage_rate(k, m.q[k], m.qd[k]));
        let (tele_u, tele_rate) = usage(TELESCOPE);
        let (luff_u, luff_rate) = usage(LUFF);
        let compensating = c.hold() == Hold::None && c.mode() != Mode::Joint;
        // the tracking quantities count once the compensation has faded in
        let tracking = compensating && c.compensation_settled(t, TRACKING_AFTER_SOFT_START_S);
        // the force's trend over the horizon: a stiff bumper's instantaneous
        // rate at a landing says nothing of where the force is going (and a
        // switch from the load cell to the deflection starts a new trend)
        let from_deflection = m.contact_force_n != r.measurements.contact_force_n;
        if from_deflection != self.force_from_deflection {
            self.force_history.clear();
            self.force_from_deflection = from_deflection;
        }
        self.force_history.push_back((t, m.contact_force_n));
        while self.force_history.len() > 1 && self.force_history[0].0 < t - self.horizon_s - 1e-9 {
            self.force_history.pop_front();
        }
        let (t0, f0) = self.force_history[0];
        // (a trend needs the whole horizon behind it)
        let force_rate = if t - t0 >= 0.9 * self.horizon_s && t > t0 {
            (m.contact_force_n - f0) / (t - t0)
        } else {
            0.0
        };
        let command = plant.u.map(|v| v.clamp(-1.0, 1.0));
        let spools = plant.spools();
        let saturated = tracking && command.iter().any(|u| u.abs() >= SATURATED);
        self.saturated_since_s = match (saturated, self.saturated_since_s) {
            (true, Some(s)) => Some(s),
            (true, None) => Some(t),
            (false, _) => None,
        };
        let target = c.target_in_world().filter(|_| tracking);
        let tip = crate::plant::control::tip_in_world(m);
        let tip_excursion_m = target.map(|g| tip_excursion_m(tip, g, c.mode()));
        let slew_deviation_deg = c
            .desired()
            .filter(|_| tracking)
            .map(|d| (d.q[SLEW] - m.q[SLEW]).abs().to_degrees());
        let readings = Readings {
            t_s: t,
            compensating,
            telescope_usage: tele_u,
            telescope_usage_rate: tele_rate,
            luff_usage: luff_u,
            luff_usage_rate: luff_rate,
            slew_deviation_deg,
            force_n: m.contact_force_n,
            force_rate_n_s: force_rate,
            valve_saturated_s: self.saturated_since_s.map_or(0.0, |s| t - s),
            tip_excursion_m,
            hs_m,
            accumulator_bar: accumulator_pa / BAR,
            mru1_ok: r.mru1_ok,
            mru_disagree: r.mru_disagree,
            load_cell_error_n: r.deflection_force_n.map(|f| r.measurements.contact_force_n - f),
            landed: m.landed,
            gap_m: r.gap_m,
            pump_running,
            valve_command: command,
            spool_feedback: spools,
            telescope_rate_m_s: m.qd[TELESCOPE],
            dp_status: plant.station().map(|s| s.status()),
            wind_m_s: plant.station().map(|s| s.wind_m_s(t)),
        };
        let e = &sp.envelope;
        let when = |on: bool, l: Level| on.then_some(l);
        let raw = Cond::ALL.map(|cond| {
            let level = match cond {
                Cond::TelescopeStroke => rising(tele_u, &e.telescope_stroke_usage).filter(|_| compensating),
                Cond::LuffAngle => rising(luff_u, &e.luff_usage).filter(|_| compensating),
                Cond::SlewDeviation => slew_deviation_deg.and_then(|v| rising(v, &e.slew_deviation_deg)),
                Cond::ContactForce => rising(m.contact_force_n, &e.contact_force_n),
                Cond::ValveSaturation => {
                    rising(readings.valve_saturated_s, &e.valve_saturation_s).filter(|_| saturated)
                }
                Cond::TipExcursion => tip_excursion_m.and_then(|v| rising(v, &e.tip_excursion_m)),
                Cond::SeaState => hs_m.and_then(|v| rising(v, &e.hs_m)),
                Cond::AccumulatorLow => falling(readings.accumulator_bar, &e.accumulator_bar),
                Cond::MruLost => when(!r.mru1_ok, Level::Prealarm),
                Cond::MruDisagree => when(r.mru_disagree, Level::Alarm),
                Cond::LoadCell => when(
                    readings
                        .load_cell_error_n
                        .is_some_and(|err| err.abs() > sp.load_cell_tolerance_n),
                    Level::Alarm,
                ),
                Cond::Landed => when(
                    r.measurements.landed && r.gap_m.is_some_and(|g| g > sp.landed_gap_m),
                    Level::Alarm,
                ),
                Cond::PumpStopped => when(!pump_running, Level::Prealarm),
                Cond::Valve(axis) => {
                    let k = axis as usize;
                    when((command[k] - spools[k]).abs() > sp.spool_tolerance, Level::Alarm)
                }
                Cond::TelescopeStalled => when(
                    spools[Axis::Telescope as usize].abs() > sp.stall_command
                        && m.qd[TELESCOPE].abs() < sp.stall_speed_m_s
                        && tele_u < e.telescope_stroke_usage.action,
                    Level::Alarm,
                ),
                Cond::EstopFailed => when(estop_failed, Level::Alarm),
                Cond::Wind => plant.station().zip(readings.wind_m_s).and_then(|(s, w)| {
                    let [prealarm, alarm, action] = s.params().wind.gangway_limits_m_s;
                    rising(
                        w,
                        &Limits {
                            prealarm,
                            alarm,
                            action,
                        },
                    )
                }),
                Cond::DpStatus => match readings.dp_status {
                    Some(DpStatus::Yellow) => Some(Level::Alarm),
                    Some(DpStatus::Red) => Some(Level::Action),
                    _ => None,
                },
            };
            (cond, level)
        });
        (readings, raw)
    }
}
