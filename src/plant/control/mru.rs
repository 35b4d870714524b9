//! The motion reference unit: what the controller knows of the vessel's motion.
//! Ideal by default; a scenario can add white noise, a constant bias, a latency
//! and a sample-and-hold rate, so compensation can be tried with sensor faults.
//! The noise is seeded, so a run is reproducible bit for bit.

use crate::config::validate::{Checker, Invalid};
use crate::math::random::gaussian;
use crate::plant::vessel::{Dof6, VesselState};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use std::collections::VecDeque;

/// MRU faults (the `[mru]` table of a scenario). All zero = an ideal sensor.
#[derive(Debug, Clone, Deserialize, PartialEq, Default, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct MruConfig {
    /// White noise (1σ) on surge, sway and heave, m.
    #[serde(default)]
    pub noise_position_m: f64,
    /// White noise (1σ) on the linear velocities, m/s.
    #[serde(default)]
    pub noise_velocity_m_s: f64,
    /// White noise (1σ) on roll, pitch and yaw, rad.
    #[serde(default)]
    pub noise_angle_rad: f64,
    /// Constant offset on surge, sway, heave, m.
    #[serde(default)]
    pub bias_position_m: [f64; 3],
    /// Transport delay of the measurement, s.
    #[serde(default)]
    pub latency_s: f64,
    /// Output rate, Hz; 0 = a new value at every controller cycle.
    #[serde(default)]
    pub rate_hz: f64,
    /// Seed of the noise.
    #[serde(default)]
    pub seed: u64,
}

impl MruConfig {
    /// Checks the sensor settings; keys are written `mru.…`.
    pub fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("mru");
        c.non_negative("noise_position_m", self.noise_position_m);
        c.non_negative("noise_velocity_m_s", self.noise_velocity_m_s);
        c.non_negative("noise_angle_rad", self.noise_angle_rad);
        c.within("latency_s", self.latency_s, 0.0, 2.0, "s");
        c.non_negative("rate_hz", self.rate_hz);
        c.check_shown(
            "bias_position_m",
            format!("{:?}", self.bias_position_m),
            self.bias_position_m.iter().all(|b| b.is_finite() && b.abs() <= 10.0),
            "each within ±10 m",
        );
        c.finish()
    }
}

/// The sensor: feed it the true state at each controller cycle, read the measurement.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Mru {
    config: MruConfig,
    rng: ChaCha8Rng,
    /// True states not yet old enough to be output (time, state).
    pipeline: VecDeque<(f64, VesselState)>,
    /// The value on the output (held between samples).
    output: Option<VesselState>,
    next_sample_t_s: f64,
}

impl Mru {
    pub fn new(config: MruConfig) -> Self {
        let rng = ChaCha8Rng::seed_from_u64(config.seed);
        Self {
            config,
            rng,
            pipeline: VecDeque::new(),
            output: None,
            next_sample_t_s: f64::NEG_INFINITY,
        }
    }

    pub(crate) fn is_ideal(&self) -> bool {
        self.config
            == MruConfig {
                seed: self.config.seed,
                ..Default::default()
            }
    }

    /// The measurement at `t_s`, given the true state then (an ideal MRU's is
    /// the truth itself, not a copy).
    pub fn measure<'a>(&'a mut self, t_s: f64, truth: &'a VesselState) -> &'a VesselState {
        if self.is_ideal() {
            return truth;
        }
        self.pipeline.push_back((t_s, *truth));
        // the newest state at least `latency` old (the oldest one until then)
        let due = t_s - self.config.latency_s + 1e-12;
        while self.pipeline.len() > 1 && self.pipeline[1].0 <= due {
            self.pipeline.pop_front();
        }
        let delayed = self.pipeline[0].1;
        let sample_now = self.output.is_none() || self.config.rate_hz == 0.0 || t_s + 1e-12 >= self.next_sample_t_s;
        if sample_now {
            if self.config.rate_hz > 0.0 {
                let period = 1.0 / self.config.rate_hz;
                self.next_sample_t_s = if self.next_sample_t_s.is_finite() {
                    self.next_sample_t_s + period
                } else {
                    t_s + period
                };
            }
            self.output = Some(self.corrupt(&delayed));
        }
        // (set above whenever it was empty)
        self.output.get_or_insert(delayed)
    }

    fn corrupt(&mut self, s: &VesselState) -> VesselState {
        let c = &self.config;
        let mut dof: Dof6 = s.dof;
        let mut rate: Dof6 = s.dof_rate;
        for k in 0..3 {
            dof[k] += c.bias_position_m[k] + c.noise_position_m * gaussian(&mut self.rng);
            rate[k] += c.noise_velocity_m_s * gaussian(&mut self.rng);
            dof[k + 3] += c.noise_angle_rad * gaussian(&mut self.rng);
        }
        VesselState::from_dofs(dof, rate, s.dof_acc)
    }
}
