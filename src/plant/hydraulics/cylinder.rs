//! Hydraulic cylinder: two chambers whose volumes follow the piston, friction and
//! stiff end stops (model equations §6). Positions are piston strokes x ∈ [0, stroke] (m),
//! measured from fully retracted.

use std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cylinder {
    /// Piston area A_p, m².
    pub piston_area_m2: f64,
    /// Annulus area A_r = A_p − rod area, m².
    pub annulus_area_m2: f64,
    pub stroke_m: f64,
    /// Dead volume of each chamber, m³.
    pub dead_volume_m3: f64,
    /// Static friction F_s = A_p·1 bar, N.
    pub static_friction_n: f64,
    /// Pressure-dependent friction C_p.
    pub pressure_friction: f64,
    /// Speed below which friction is smoothed linearly, m/s.
    pub smoothing_speed_m_s: f64,
    pub end_stop_stiffness_n_m: f64,
    pub end_stop_damping_n_s_m: f64,
}

impl Cylinder {
    /// From piston and rod diameters (m).
    pub fn areas_from_diameters(piston_d_m: f64, rod_d_m: f64) -> (f64, f64) {
        let ap = PI * piston_d_m * piston_d_m / 4.0;
        (ap, ap - PI * rod_d_m * rod_d_m / 4.0)
    }
    /// Piston-side and rod-side chamber volumes at stroke x, m³.
    pub fn volumes_m3(&self, x_m: f64) -> (f64, f64) {
        let x = x_m.clamp(0.0, self.stroke_m);
        (
            self.dead_volume_m3 + self.piston_area_m2 * x,
            self.dead_volume_m3 + self.annulus_area_m2 * (self.stroke_m - x),
        )
    }
    /// Hydraulic force A_p p_A − A_r p_B, N (+ extends).
    pub fn hydraulic_force(&self, p_a_pa: f64, p_b_pa: f64) -> f64 {
        self.piston_area_m2 * p_a_pa - self.annulus_area_m2 * p_b_pa
    }
    /// Friction force opposing velocity v, N.
    pub fn friction(&self, hydraulic_force_n: f64, v_m_s: f64) -> f64 {
        let sat = (v_m_s / self.smoothing_speed_m_s).clamp(-1.0, 1.0);
        -(self.static_friction_n + self.pressure_friction * hydraulic_force_n.abs()) * sat
    }
    /// End-stop force (spring-damper beyond either end, never pulling), N.
    pub fn end_stop(&self, x_m: f64, v_m_s: f64) -> f64 {
        let (k, c) = (self.end_stop_stiffness_n_m, self.end_stop_damping_n_s_m);
        if x_m < 0.0 {
            (-k * x_m - c * v_m_s).max(0.0)
        } else if x_m > self.stroke_m {
            (-k * (x_m - self.stroke_m) - c * v_m_s).min(0.0)
        } else {
            0.0
        }
    }
    /// The largest damping coefficient the rod's force has at these
    /// pressures, N·s/m: the friction's slope in its smoothed band,
    /// (F_s + C_p |F_h|)/v₀, plus the end stop's damper when the piston is
    /// beyond a stop. On the piston's mass m it is a real mode of rate c/m,
    /// 1/s, which an explicit step resolves only while rate × dt stays inside
    /// its stability region; the pressure term makes it stiffest at a stop
    /// under full pressure (the telescope: ~3000 1/s at 200 bar).
    pub fn damping_n_s_m(&self, p_a_pa: f64, p_b_pa: f64, x_m: f64) -> f64 {
        let fh = self.hydraulic_force(p_a_pa, p_b_pa);
        let friction = (self.static_friction_n + self.pressure_friction * fh.abs()) / self.smoothing_speed_m_s;
        let beyond = x_m < 0.0 || x_m > self.stroke_m;
        friction + if beyond { self.end_stop_damping_n_s_m } else { 0.0 }
    }
    /// Net force on the piston rod: hydraulic less friction plus end stop, N.
    pub fn force(&self, p_a_pa: f64, p_b_pa: f64, x_m: f64, v_m_s: f64) -> f64 {
        let fh = self.hydraulic_force(p_a_pa, p_b_pa);
        fh + self.friction(fh, v_m_s) + self.end_stop(x_m, v_m_s)
    }
}
