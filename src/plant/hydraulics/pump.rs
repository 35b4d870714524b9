//! Pressure-compensated pump with internal leakage (model equations §6).

use super::valves::Orifice;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pump {
    /// Q_max = V_p ω / 2π, m³/s.
    pub q_max_m3_s: f64,
    /// Compensator setting P_set (gauge), Pa.
    pub p_set_pa: f64,
    /// Regulation band ΔP_dev, Pa.
    pub dp_dev_pa: f64,
    /// Internal leakage to tank, sized by (1 − η) Q_max at P_set.
    pub leakage: Orifice,
}

impl Pump {
    /// Delivered flow (m³/s) at outlet gauge pressure `p_gauge_pa`, before leakage.
    pub fn displacement_flow(&self, p_gauge_pa: f64) -> f64 {
        self.displacement_and_slope(p_gauge_pa).0
    }
    /// Delivered flow and its slope ∂Q/∂p: the compensator's linear band.
    fn displacement_and_slope(&self, p_gauge_pa: f64) -> (f64, f64) {
        let (share, d) = super::valves::unit_clamp_and_slope((self.p_set_pa - p_gauge_pa) / self.dp_dev_pa);
        (share * self.q_max_m3_s, -d * self.q_max_m3_s / self.dp_dev_pa)
    }
    /// Leakage to tank, m³/s.
    pub fn leakage_flow(&self, p_gauge_pa: f64) -> f64 {
        self.leakage.flow(1.0, p_gauge_pa)
    }
    /// Net flow into the pressure line, m³/s.
    pub fn net_flow(&self, p_gauge_pa: f64) -> f64 {
        self.net_flow_and_slope(p_gauge_pa).0
    }
    /// Net flow and its slope ∂Q/∂p (m³/(s·Pa)).
    pub fn net_flow_and_slope(&self, p_gauge_pa: f64) -> (f64, f64) {
        let (q, dq) = self.displacement_and_slope(p_gauge_pa);
        let (leak, dleak) = self.leakage.flow_and_slope(1.0, p_gauge_pa);
        (q - leak, dq - dleak)
    }
}
