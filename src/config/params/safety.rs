//! `[safety]` in the parameter file: the countdown, the detectors' thresholds,
//! the lift-off sequence and the operating envelope's limits.

use crate::config::validate::{Checker, Invalid};
use serde::Deserialize;

/// Pre-alarm, alarm and action limits of one watched quantity, in its unit.
/// A rising quantity raises at `value ≥ limit`; the accumulator pressure,
/// which falls, at `value ≤ limit`.
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    pub prealarm: f64,
    pub alarm: f64,
    pub action: f64,
}

/// `[safety.envelope]`.
#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeParams {
    /// Telescope stroke used from mid-stroke, fraction of half the stroke (1 = at an end stop).
    pub telescope_stroke_usage: Limits,
    /// Luff angle used from mid-range, fraction of half the range.
    pub luff_usage: Limits,
    /// Slew from its AMC set point, deg.
    pub slew_deviation_deg: Limits,
    /// Bumper load-cell force, N.
    pub contact_force_n: Limits,
    /// Time a valve has been at ≥ 98 % in AMC or bumper mode, s.
    pub valve_saturation_s: Limits,
    /// Tip from its AMC target, m (bumper mode: across the face only).
    pub tip_excursion_m: Limits,
    /// Significant wave height reported to the gangway, m.
    pub hs_m: Limits,
    /// Accumulator pressure, bar absolute (falling).
    pub accumulator_bar: Limits,
}

/// `[safety]`.
#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SafetyParams {
    /// Time `alarm` runs before the automatic lift-off, s.
    pub countdown_s: f64,
    /// The one extension an operator may ask for, s.
    pub countdown_extension_s: f64,
    /// A hard limit: an end stop or the force limit within this time, s.
    pub hard_limit_horizon_s: f64,
    /// A detector's condition must hold this long before it raises, s.
    pub confirm_s: f64,
    /// MRU values unchanged for this long are stale, s.
    pub mru_stale_s: f64,
    /// MRU 1 and MRU 2 disagree beyond this on a position, m ...
    pub mru_disagreement_m: f64,
    /// ... or on an angle, deg.
    pub mru_disagreement_deg: f64,
    /// Load cell against the bumper's deflection: disagreement above this, N.
    pub load_cell_tolerance_n: f64,
    /// The landed switch is implausible with the bumper this far off the face, m.
    pub landed_gap_m: f64,
    /// A spool further than this from its command is not following (fraction of travel).
    pub spool_tolerance: f64,
    /// A commanded telescope (|u| above this) that moves slower than
    /// `stall_speed_m_s` has stalled.
    pub stall_command: f64,
    pub stall_speed_m_s: f64,
    /// Lift-off: raise the luff by this much, deg ...
    pub lift_off_luff_deg: f64,
    /// ... and retract the telescope to this far above its lower limit, m.
    pub lift_off_telescope_margin_m: f64,
    /// Largest valve signals during the lift-off (fraction of full).
    pub lift_off_valve_max: f64,
    pub envelope: EnvelopeParams,
}

impl SafetyParams {
    /// The rules across keys: each key's own range is in
    /// [`crate::config::param_ranges`], checked before this.
    pub fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("safety");
        let e = &self.envelope;
        for (key, l, rising) in [
            ("telescope_stroke_usage", &e.telescope_stroke_usage, true),
            ("luff_usage", &e.luff_usage, true),
            ("slew_deviation_deg", &e.slew_deviation_deg, true),
            ("contact_force_n", &e.contact_force_n, true),
            ("valve_saturation_s", &e.valve_saturation_s, true),
            ("tip_excursion_m", &e.tip_excursion_m, true),
            ("hs_m", &e.hs_m, true),
            ("accumulator_bar", &e.accumulator_bar, false),
        ] {
            let ordered = if rising {
                l.prealarm <= l.alarm && l.alarm <= l.action
            } else {
                l.prealarm >= l.alarm && l.alarm >= l.action
            };
            let order = if rising {
                "prealarm ≤ alarm ≤ action (a rising quantity)"
            } else {
                "prealarm ≥ alarm ≥ action (a falling quantity)"
            };
            c.check(
                &format!("envelope.{key}.alarm"),
                l.alarm,
                ordered,
                format!("the limits must be ordered {order}"),
            );
        }
        c.finish()
    }
}
