//! Regular (harmonic) vessel motion: each DOF = A sin(2π t / T + φ).

use super::{Dof6, VesselMotion, VesselState};
use crate::config::validate::{Checker, Invalid};
use serde::Deserialize;
use std::f64::consts::TAU;

/// One harmonic: amplitude (m or rad), period (s), phase (rad).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    pub amplitude: f64,
    pub period_s: f64,
    #[serde(default)]
    pub phase_rad: f64,
}

impl Harmonic {
    pub const ZERO: Harmonic = Harmonic {
        amplitude: 0.0,
        period_s: 12.0,
        phase_rad: 0.0,
    };

    /// Value, rate, acceleration at `t_s` (a DOF without motion costs no
    /// sin/cos: the reference motion moves two of six).
    fn eval(&self, t_s: f64) -> (f64, f64, f64) {
        if self.amplitude == 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let w = TAU / self.period_s;
        let (s, c) = crate::math::trig::sin_cos(w * t_s + self.phase_rad);
        (self.amplitude * s, self.amplitude * w * c, -self.amplitude * w * w * s)
    }
}

impl Default for Harmonic {
    fn default() -> Self {
        Self::ZERO
    }
}

/// Harmonic motion of each DOF. Defaults: the source's reference motion
/// (model equations §8), surge 0.5 m and heave 1 m at
/// 12 s, nothing else.
#[derive(Debug, Clone, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegularConfig {
    #[serde(default = "reference_surge")]
    pub surge: Harmonic,
    #[serde(default)]
    pub sway: Harmonic,
    #[serde(default = "reference_heave")]
    pub heave: Harmonic,
    #[serde(default)]
    pub roll: Harmonic,
    #[serde(default)]
    pub pitch: Harmonic,
    #[serde(default)]
    pub yaw: Harmonic,
}

fn reference_surge() -> Harmonic {
    Harmonic {
        amplitude: 0.5,
        period_s: 12.0,
        phase_rad: 0.0,
    }
}
fn reference_heave() -> Harmonic {
    Harmonic {
        amplitude: 1.0,
        period_s: 12.0,
        phase_rad: 0.0,
    }
}

impl Default for RegularConfig {
    fn default() -> Self {
        Self::reference()
    }
}

impl RegularConfig {
    /// Spec §8: x = 0.5 sin(2π t/12) m, z = sin(2π t/12) m.
    pub fn reference() -> Self {
        Self {
            surge: reference_surge(),
            sway: Harmonic::ZERO,
            heave: reference_heave(),
            roll: Harmonic::ZERO,
            pitch: Harmonic::ZERO,
            yaw: Harmonic::ZERO,
        }
    }

    /// No motion at all.
    pub fn still() -> Self {
        Self {
            surge: Harmonic::ZERO,
            heave: Harmonic::ZERO,
            ..Self::reference()
        }
    }

    /// Checks amplitudes and periods; the message names the DOF.
    pub fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("vessel");
        for (k, (name, h)) in self.named().into_iter().enumerate() {
            let amplitude = if k < 3 {
                crate::config::limits::REGULAR_TRANSLATION_M
            } else {
                crate::config::limits::REGULAR_ROTATION_RAD
            };
            amplitude.check(&mut c, &format!("{name}.amplitude"), h.amplitude);
            c.finite(&format!("{name}.phase_rad"), h.phase_rad);
            c.check(
                &format!("{name}.period_s"),
                h.period_s,
                h.period_s > 0.0,
                "a period must be positive",
            );
        }
        c.finish()
    }

    fn named(&self) -> [(&'static str, &Harmonic); 6] {
        [
            ("surge", &self.surge),
            ("sway", &self.sway),
            ("heave", &self.heave),
            ("roll", &self.roll),
            ("pitch", &self.pitch),
            ("yaw", &self.yaw),
        ]
    }
}

/// Regular motion model.
#[derive(Debug, Clone)]
pub struct RegularMotion {
    config: RegularConfig,
}

impl RegularMotion {
    pub fn new(config: RegularConfig) -> Self {
        Self { config }
    }
}

impl VesselMotion for RegularMotion {
    fn config(&self) -> Option<super::VesselConfig> {
        Some(super::VesselConfig::Regular(self.config.clone()))
    }

    fn state(&self, t_s: f64) -> VesselState {
        let mut v: Dof6 = [0.0; 6];
        let mut r: Dof6 = [0.0; 6];
        let mut a: Dof6 = [0.0; 6];
        for (k, (_, h)) in self.config.named().iter().enumerate() {
            (v[k], r[k], a[k]) = h.eval(t_s);
        }
        VesselState::from_dofs(v, r, a)
    }

    /// A long-crested regular wave travelling along +x whose elevation at the
    /// vessel origin equals the heave.
    fn wave_elevation_m(&self, t_s: f64, x_m: f64, _y_m: f64) -> f64 {
        let h = &self.config.heave;
        let w = TAU / h.period_s;
        let k = w * w / crate::plant::vessel::irregular::STANDARD_GRAVITY_M_S2;
        h.amplitude * (w * t_s + h.phase_rad - k * x_m).sin()
    }
}
