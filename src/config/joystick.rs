//! The operator's joystick: which of its axes and buttons do what, and how
//! an axis's travel becomes a command (a dead band about the centre, then an
//! expo curve for fine control near it). The device itself is read by the
//! window (the kernel's evdev interface, no libudev).

use serde::{Deserialize, Serialize};

/// `[joystick]` of the parameter file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct JoystickParams {
    /// Fraction of each axis's half-travel about its centre read as 0.
    pub dead_band: f64,
    /// 0: linear; 1: cubic. Past the dead band, v ↦ (1 − e) v + e v³.
    pub expo: f64,
    /// The evdev axes of slew, luff and telescope (`ABS_X`, …).
    pub axes: [String; 3],
    /// Reverse an axis (evdev's y grows towards the operator).
    pub invert: [bool; 3],
    pub buttons: JoystickButtons,
}

/// The evdev buttons (`BTN_SOUTH`, …) of the mode and safety actions.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct JoystickButtons {
    pub joint: String,
    pub amc: String,
    pub bumper: String,
    pub acknowledge: String,
    pub lift_off: String,
    pub estop: String,
}

impl JoystickParams {
    /// An axis's command from its raw value in [`min`, `max`]: centred,
    /// scaled to ±1, the dead band taken out and the expo curve applied.
    pub fn command(&self, raw: i32, min: i32, max: i32, invert: bool) -> f64 {
        if max <= min {
            return 0.0;
        }
        let mid = 0.5 * (min as f64 + max as f64);
        let half = 0.5 * (max as f64 - min as f64);
        let v = ((raw as f64 - mid) / half).clamp(-1.0, 1.0);
        let v = if invert { -v } else { v };
        self.shape(v)
    }

    /// The dead band and the expo curve on a travel `v` in [−1, 1].
    pub fn shape(&self, v: f64) -> f64 {
        let a = v.abs();
        if a.is_nan() || a <= self.dead_band {
            return 0.0;
        }
        let x = ((a - self.dead_band) / (1.0 - self.dead_band)).min(1.0);
        let y = (1.0 - self.expo) * x + self.expo * x * x * x;
        y.copysign(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> JoystickParams {
        crate::config::params::Params::builtin().joystick
    }

    #[test]
    fn the_dead_band_reads_zero_and_full_travel_reads_one() {
        let p = params();
        assert_eq!(p.shape(0.0), 0.0);
        assert_eq!(p.shape(p.dead_band), 0.0);
        assert_eq!(p.shape(-p.dead_band * 0.99), 0.0);
        assert_eq!(p.shape(1.0), 1.0);
        assert_eq!(p.shape(-1.0), -1.0);
        assert!(p.shape(p.dead_band + 1e-3) > 0.0);
    }

    #[test]
    fn the_curve_is_odd_monotonic_and_finer_than_linear_near_the_centre() {
        let p = params();
        let mut last = -2.0;
        for k in -100..=100 {
            let v = k as f64 / 100.0;
            let y = p.shape(v);
            assert!(y >= last, "monotonic at {v}");
            assert_eq!(y, -p.shape(-v), "odd at {v}");
            last = y;
        }
        let x = 0.5;
        let linear = (x - p.dead_band) / (1.0 - p.dead_band);
        assert!(p.expo > 0.0 && p.shape(x) < linear, "expo softens the middle");
    }

    #[test]
    fn raw_values_are_centred_scaled_and_inverted() {
        let p = params();
        assert_eq!(p.command(512, 0, 1024, false), 0.0);
        assert_eq!(p.command(1024, 0, 1024, false), 1.0);
        assert_eq!(p.command(0, 0, 1024, false), -1.0);
        assert_eq!(p.command(0, 0, 1024, true), 1.0);
        assert_eq!(p.command(-40000, -32768, 32767, false), -1.0, "held to its travel");
        assert_eq!(p.command(5, 5, 5, false), 0.0, "a degenerate range reads 0");
    }
}
