//! Hydraulic slew motor: an ideal transformer with friction (model equations §6).

/// Motor and its friction law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Motor {
    /// Displacement per radian V_m/2π, m³/rad.
    pub displacement_m3_rad: f64,
    /// Static friction torque τ_s = (V_m/2π)·1 bar, N·m.
    pub static_friction_nm: f64,
    /// Pressure-dependent friction C_p (fraction of the hydraulic torque).
    pub pressure_friction: f64,
    /// Speed below which friction is smoothed linearly, rad/s.
    pub smoothing_speed_rad_s: f64,
    /// Viscous friction, N·m·s/rad (chosen).
    pub viscous_nm_s_rad: f64,
    /// Rotor and gearbox input inertia, kg·m² (chosen).
    pub inertia_kg_m2: f64,
    /// Internal cross-port leakage, m³/(s·Pa) (chosen).
    pub leakage_m3_s_pa: f64,
}

impl Motor {
    /// Hydraulic torque (V_m/2π)(p_A − p_B), N·m.
    pub(crate) fn hydraulic_torque(&self, dp_pa: f64) -> f64 {
        self.displacement_m3_rad * dp_pa
    }
    /// Flow swallowed at speed ω, m³/s.
    pub fn flow(&self, speed_rad_s: f64) -> f64 {
        self.displacement_m3_rad * speed_rad_s
    }
    /// Shaft torque: hydraulic torque less friction at speed ω, N·m.
    pub fn shaft_torque(&self, dp_pa: f64, speed_rad_s: f64) -> f64 {
        let th = self.hydraulic_torque(dp_pa);
        let sat = (speed_rad_s / self.smoothing_speed_rad_s).clamp(-1.0, 1.0);
        th - (self.static_friction_nm + self.pressure_friction * th.abs()) * sat - self.viscous_nm_s_rad * speed_rad_s
    }
}
