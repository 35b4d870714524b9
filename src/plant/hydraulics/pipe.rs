//! Hydraulic pipe: two compressibility volumes (half the pipe each), one fluid
//! inertance ρl/A and a Reynolds-dependent friction loss (model equations §6).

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
        self.friction_loss_and_slope(q_m3_s).0
    }

    /// The friction loss (Pa) and its analytic slope d(loss)/dQ (Pa·s/m³),
    /// through the Swamee–Jain factor's dependence on Re and the blend's.
    /// (The slope was a central difference: four more laws of logarithms
    /// and powers per Jacobian, which the tests now check it against.)
    pub fn friction_loss_and_slope(&self, q_m3_s: f64) -> (f64, f64) {
        let area = self.area_m2();
        let v = q_m3_s / area;
        let d = self.diameter_m;
        let laminar_per_v = 32.0 * self.viscosity_m2_s * self.density_kg_m3 * self.length_m / (d * d);
        let laminar = laminar_per_v * v;
        let laminar_slope = laminar_per_v / area;
        let re = self.reynolds(q_m3_s);
        if re <= 2100.0 {
            return (laminar, laminar_slope);
        }
        // X = ε/(3.7 d) + 5.74 Re^-0.9, f = 0.25 / log10(X)²
        let rough = self.roughness_m / (3.7 * d);
        let re_term = 5.74 / libm::pow(re, 0.9);
        let big_x = rough + re_term;
        let lg = libm::log10(big_x);
        let f_turb = 0.25 / lg.powi(2);
        let df_dx = -0.5 / (lg * lg * lg) / (big_x * std::f64::consts::LN_10);
        let df_dre = df_dx * (-0.9 * re_term / re);
        let k = 0.5 * self.density_kg_m3 * self.length_m / d;
        let turbulent = 0.5 * f_turb * self.density_kg_m3 * self.length_m / d * v * v.abs();
        // dRe/dQ = sign(Q) d/(ν A), and sign(Q) · v|v| = v²
        let dre_dq_abs = d / (self.viscosity_m2_s * area);
        let turbulent_slope = k * (df_dre * dre_dq_abs * v * v + f_turb * 2.0 * v.abs() / area);
        let x = ((re - 2100.0) / 1900.0).min(1.0);
        let w = x * x * (3.0 - 2.0 * x);
        let dw_dre = if x < 1.0 { 6.0 * x * (1.0 - x) / 1900.0 } else { 0.0 };
        // (T − L) dw/dRe dRe/dQ: T − L is odd in Q, dRe/dQ too, their product even
        let blend_slope = (turbulent - laminar) * dw_dre * dre_dq_abs * q_m3_s.signum();
        (
            (1.0 - w) * laminar + w * turbulent,
            (1.0 - w) * laminar_slope + w * turbulent_slope + blend_slope,
        )
    }
}
