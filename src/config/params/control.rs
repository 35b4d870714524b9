//! Control parameters (`[control]` in `assets/params.toml`): the controller's
//! rates and smoothing, the alarm thresholds and the gain presets.

use crate::config::validate::{Checker, Invalid};
use serde::Deserialize;
use std::collections::BTreeMap;

/// The `[control]` table.
#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControlParams {
    /// Preset used when a scenario names none.
    pub default_preset: String,
    /// Controller sample rate, Hz (it runs every ⌈1/(rate·dt)⌉ steps).
    pub rate_hz: f64,
    /// Time constant of the joint-mode joystick smoothing, s (0 = none).
    pub joystick_tau_s: f64,
    /// Engaging AMC (or bumper mode from joint mode) fades the compensation in
    /// over this time, s (0 = at once).
    pub soft_start_s: f64,
    /// Largest speed of the operator's tip target in AMC and bumper mode, m/s.
    pub tip_speed_max_m_s: f64,
    /// Bumper mode is refused when the tip is farther than this from the platform face, m.
    pub bumper_engage_distance_m: f64,
    /// Contact force target F_d in bumper mode, N.
    pub force_target_n: f64,
    pub alarms: AlarmParams,
    /// Gain presets by name.
    pub presets: BTreeMap<String, PresetParams>,
}

/// Alarm thresholds.
#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct AlarmParams {
    /// Any actuator line or chamber above this, bar (absolute).
    pub pressure_high_bar: f64,
    /// A relief valve is "open" (alarm) when it passes more than this fraction
    /// of its circuit's DCV nominal flow.
    pub relief_flow_fraction: f64,
    /// A joint this close to a limit has reached its end stop (rad or m).
    pub end_stop_margin: f64,
    /// Bumper mode: the force is out of band when |F − F_d| > fraction · F_d.
    pub force_band_fraction: f64,
    /// The band is checked from this long after bumper mode is engaged, s.
    pub force_band_settle_s: f64,
    /// Contact force above this is out of band in any mode, N.
    pub force_max_n: f64,
}

/// Gains of one actuator's position loop (model equations §7): u = K_ff Ṡ_d + K_p e + K_d ė (+ K_i ∫e).
#[derive(Debug, Clone, Copy, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ActuatorGains {
    /// Feedforward per unit actuator rate while Ṡ_d ≥ 0 (1/(m/s) or 1/(rad/s) of the motor).
    pub k_ff_out: f64,
    /// Feedforward while Ṡ_d < 0.
    pub k_ff_in: f64,
    /// Position gain (1/m, or 1/rad of the motor).
    pub k_p: f64,
    /// Rate gain (s/m, or s/rad).
    pub k_d: f64,
    /// Integral gain (1/(m·s)); 0 in the source.
    #[serde(default)]
    pub k_i: f64,
    /// Dynamic pressure feedback: valve fraction per bar of the high-passed
    /// load pressure (damping for the oil column; 0 = none).
    #[serde(default)]
    pub k_pf: f64,
}

/// One controller preset. The fields after the force gains are the enhanced
/// controller's additions; zero turns each off (the `reference` preset).
#[derive(Debug, Clone, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PresetParams {
    pub slew: ActuatorGains,
    pub luff: ActuatorGains,
    pub telescope: ActuatorGains,
    /// Proportional force gain K_f, m/N.
    pub force_k_f: f64,
    /// Integral force gain K_fi, m/(N·s).
    pub force_k_fi: f64,
    /// DCV dead band to compensate (fraction of the spool stroke; 0 = none).
    #[serde(default)]
    pub dead_band_compensation: f64,
    /// Lead on the feedforward: K_ff (Ṡ_d + lead · S̈_d), s (0 = none).
    #[serde(default)]
    pub feedforward_lead_s: f64,
    /// Low-pass on the measured force in the force loop, s (0 = none).
    #[serde(default)]
    pub force_filter_tau_s: f64,
    /// Largest magnitude of each position-loop integral term (valve fraction).
    #[serde(default)]
    pub integral_limit: f64,
    /// The dynamic pressure feedback's high-pass time constant, s: the load
    /// pressure's slow part (the load held, the wave's period) is left alone.
    #[serde(default)]
    pub pressure_feedback_tau_s: f64,
}

impl PresetParams {
    pub fn actuator(&self, k: usize) -> &ActuatorGains {
        match k {
            0 => &self.slew,
            1 => &self.luff,
            _ => &self.telescope,
        }
    }
}

impl ControlParams {
    /// The rules the range table cannot state (each number's own range is
    /// checked against it first); the first failure names its key.
    pub fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("control");
        c.check_shown(
            "default_preset",
            &self.default_preset,
            self.presets.contains_key(&self.default_preset),
            "names no preset in [control.presets]",
        );
        c.finish()
    }
}
