//! Hydraulic pipe: two compressibility volumes (half the pipe each), one fluid
//! inertance ρl/A and a Reynolds-dependent friction loss (spec §6).

use std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pipe {
    pub length_m: f64,
    pub diameter_m: f64,
    pub roughness_m: f64,
    pub density_kg_m3: f64,
    /// Kinematic viscosity, m²/s.
    pub viscosity_m2_s: f64,
}

impl Pipe {
    pub fn area_m2(&self) -> f64 {
        PI * self.diameter_m * self.diameter_m / 4.0
    }
    /// Oil volume of the whole pipe, m³.
    pub fn volume_m3(&self) -> f64 {
        self.area_m2() * self.length_m
    }
    /// Inertance ρ l / A, Pa·s²/m³.
    pub fn inertance(&self) -> f64 {
        self.density_kg_m3 * self.length_m / self.area_m2()
    }
    /// Reynolds number at flow `q_m3_s`.
    pub fn reynolds(&self, q_m3_s: f64) -> f64 {
        (q_m3_s / self.area_m2()).abs() * self.diameter_m / self.viscosity_m2_s
    }
    /// Friction pressure loss (Pa, signed with the flow): laminar 64/Re below
    /// Re 2100, Swamee–Jain above 4000, blended by a smoothstep in between.
    pub fn friction_loss_pa(&self, q_m3_s: f64) -> f64 {
        let v = q_m3_s / self.area_m2();
        let d = self.diameter_m;
        let laminar = 32.0 * self.viscosity_m2_s * self.density_kg_m3 * self.length_m * v / (d * d);
        let re = self.reynolds(q_m3_s);
        if re <= 2100.0 {
            return laminar;
        }
        let f_turb = 0.25 / (self.roughness_m / (3.7 * d) + 5.74 / re.powf(0.9)).log10().powi(2);
        let turbulent = 0.5 * f_turb * self.density_kg_m3 * self.length_m / d * v * v.abs();
        let x = ((re - 2100.0) / 1900.0).min(1.0);
        let w = x * x * (3.0 - 2.0 * x);
        (1.0 - w) * laminar + w * turbulent
    }
    /// d(loss)/dQ by a central difference (the blend has no simple closed form).
    pub fn friction_slope(&self, q_m3_s: f64) -> f64 {
        let h = 1e-7 + 1e-6 * q_m3_s.abs();
        (self.friction_loss_pa(q_m3_s + h) - self.friction_loss_pa(q_m3_s - h)) / (2.0 * h)
    }
}
