//! Bumper mode (model equations §7): an outer force loop shifts the AMC target along world x
//! so that the bumper presses on the platform with the force F_d.
//!
//!   X_f = F_d / K_b + K_f (F_d − F) + K_fi ∫ (F_d − F) dt,   Ẋ_f = −K_f Ḟ + K_fi (F_d − F)
//!
//! with Ḟ = K_b · ẋ_tip while in contact. The integral starts where X_f = 0, so
//! engaging the mode does not move the target.

use super::joint::low_pass;
use crate::config::params::control::PresetParams;

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ForceLoop {
    /// K_fi ∫ (F_d − F) dt, m.
    integral_m: f64,
    /// The measured force after the preset's filter, N.
    force_filtered_n: f64,
    /// Target offset along world x and its rate, m and m/s.
    pub offset_m: f64,
    pub offset_rate_m_s: f64,
    /// When the mode was engaged, s.
    pub engaged_t_s: f64,
    /// Whether the bumper has touched the platform since the mode was engaged.
    pub had_contact: bool,
}

impl ForceLoop {
    /// Engages at `t_s` with the measured force `force_n`.
    pub fn engage(t_s: f64, force_n: f64, gains: &PresetParams, f_d: f64, k_b: f64) -> Self {
        Self {
            integral_m: -(f_d / k_b + gains.force_k_f * (f_d - force_n)),
            force_filtered_n: force_n,
            offset_m: 0.0,
            offset_rate_m_s: 0.0,
            engaged_t_s: t_s,
            had_contact: force_n > 0.0,
        }
    }

    /// One controller cycle: `force_n` from the load cell, `tip_rate_x_m_s` the
    /// tip's world x velocity (for Ḟ).
    pub fn update(&mut self, force_n: f64, tip_rate_x_m_s: f64, gains: &PresetParams, f_d: f64, k_b: f64, dt_s: f64) {
        self.force_filtered_n = low_pass(self.force_filtered_n, force_n, gains.force_filter_tau_s, dt_s);
        let in_contact = force_n > 0.0;
        self.had_contact |= in_contact;
        let e = f_d - self.force_filtered_n;
        self.integral_m += gains.force_k_fi * e * dt_s;
        let f_rate = if in_contact { k_b * tip_rate_x_m_s } else { 0.0 };
        self.offset_m = f_d / k_b + gains.force_k_f * e + self.integral_m;
        self.offset_rate_m_s = -gains.force_k_f * f_rate + gains.force_k_fi * e;
    }

    /// The loop's dynamic states (K_fi ∫ (F_d − F) dt in m, the filtered
    /// force in N), for a linearisation of the closed loop.
    pub(crate) fn loop_states(&self) -> Vec<f64> {
        vec![self.integral_m, self.force_filtered_n]
    }

    /// Sets what [`Self::loop_states`] gives, in its order.
    pub(crate) fn set_loop_states(&mut self, s: &[f64]) {
        self.integral_m = s[0];
        self.force_filtered_n = s[1];
    }

    /// The filtered force the loop acts on, N.
    pub fn force_n(&self) -> f64 {
        self.force_filtered_n
    }
}
