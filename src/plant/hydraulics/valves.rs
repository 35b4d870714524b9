//! Valves as variable orifices (model equations §6): Q = ξ K √Δp sign(Δp), with the
//! square root regularised below a small Δp so that its slope stays finite.

pub use crate::math::units::{BAR, L_MIN};

/// A turbulent orifice Q = K · g(Δp) with g the signed square root, made
/// linear-to-cubic below `laminar_dp_pa` (odd, C¹ at the join, slope 1.25/√Δp_l at 0).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Orifice {
    /// Flow coefficient K = Q_nom / √Δp_nom, m³/(s·√Pa).
    pub k: f64,
    pub laminar_dp_pa: f64,
}

impl Orifice {
    /// The orifice that passes `q_nom_m3_s` at `dp_nom_pa`.
    pub fn from_nominal(q_nom_m3_s: f64, dp_nom_pa: f64, laminar_dp_pa: f64) -> Self {
        Self {
            k: q_nom_m3_s / dp_nom_pa.sqrt(),
            laminar_dp_pa,
        }
    }

    /// Flow (m³/s) at pressure drop `dp_pa` with opening ξ ∈ [0, 1].
    pub fn flow(&self, opening: f64, dp_pa: f64) -> f64 {
        self.flow_and_slope(opening, dp_pa).0
    }

    /// Flow and its slope ∂Q/∂Δp (m³/(s·Pa)) at opening ξ.
    pub fn flow_and_slope(&self, opening: f64, dp_pa: f64) -> (f64, f64) {
        let (g, dg) = signed_root_and_slope(dp_pa, self.laminar_dp_pa);
        (opening * self.k * g, opening * self.k * dg)
    }
}

/// g(x) = sign(x) √|x| for |x| ≥ x_l; a x + b x³ below (a = 5/(4√x_l),
/// b = −1/(4 √x_l x_l²)), matching value and slope at x_l.
pub fn signed_root(x: f64, x_l: f64) -> f64 {
    signed_root_and_slope(x, x_l).0
}

/// g(x) and its slope g'(x): 1/(2√|x|) above x_l, a + 3 b x² below (1.25/√x_l at 0).
pub fn signed_root_and_slope(x: f64, x_l: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax >= x_l {
        let r = ax.sqrt();
        (r.copysign(x), 0.5 / r)
    } else {
        let s = x_l.sqrt();
        let b = ax * ax / (4.0 * s * x_l * x_l);
        (x * (1.25 / s - b), 1.25 / s - 3.0 * b)
    }
}

/// The slope of `x.clamp(0, 1)`: 1 strictly inside, 0 where the clamp holds.
pub fn unit_clamp_and_slope(x: f64) -> (f64, f64) {
    if x <= 0.0 {
        (0.0, 0.0)
    } else if x >= 1.0 {
        (1.0, 0.0)
    } else {
        (x, 1.0)
    }
}

/// Two orifices in series with no volume between them act as one with
/// K = K₁K₂ / √(K₁² + K₂²).
pub fn series(k1: f64, k2: f64) -> f64 {
    series_and_slope(k1, k2).0
}

/// `series(k1, k2)` and its slope ∂K/∂k₁ = k₂³ / (k₁² + k₂²)^(3/2).
pub fn series_and_slope(k1: f64, k2: f64) -> (f64, f64) {
    if k1 <= 0.0 || k2 <= 0.0 {
        (0.0, 0.0)
    } else {
        let n2 = k1 * k1 + k2 * k2;
        let n = n2.sqrt();
        (k1 * k2 / n, k2 * k2 * k2 / (n2 * n))
    }
}

/// Pressure-compensator valve: keeps the drop across the DCV near Δp_set,
/// ξ = clamp((Δp_set − Δp_dcv)/Δp_set, 0, 1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pcv {
    pub orifice: Orifice,
    pub dp_set_pa: f64,
}

impl Pcv {
    /// Opening for a DCV drop `dp_dcv_pa` (PCV outlet minus the higher load port).
    pub fn opening(&self, dp_dcv_pa: f64) -> f64 {
        self.opening_and_slope(dp_dcv_pa).0
    }

    /// Opening and its slope ∂ξ/∂Δp_dcv (1/Pa).
    pub fn opening_and_slope(&self, dp_dcv_pa: f64) -> (f64, f64) {
        let (xi, d) = unit_clamp_and_slope((self.dp_set_pa - dp_dcv_pa) / self.dp_set_pa);
        (xi, -d / self.dp_set_pa)
    }
}

/// 4/3 closed-centre directional control valve with a dead band; its four
/// orifices are equal. Valve dynamics neglected (model equations §6).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dcv {
    pub orifice: Orifice,
    /// Dead band as a fraction of full spool travel, in [0, 1).
    pub dead_band: f64,
}

impl Dcv {
    /// Openings (ξ₊ for P→A and B→T, ξ₋ for P→B and A→T) at spool `u` ∈ [−1, 1].
    pub fn openings(&self, u: f64) -> (f64, f64) {
        let u = u.clamp(-1.0, 1.0);
        let xi = ((u.abs() - self.dead_band) / (1.0 - self.dead_band)).clamp(0.0, 1.0);
        if u > 0.0 {
            (xi, 0.0)
        } else {
            (0.0, xi)
        }
    }
}

/// Counterbalance valve: a check valve in the free direction (towards the
/// actuator) in parallel with a pilot-to-open valve, whose pilot (from the
/// opposite line) reaches it through a damping orifice modelled as a first-order
/// lag.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cbv {
    pub pilot_valve: Orifice,
    pub crack_pa: f64,
    pub full_pa: f64,
    pub check: Orifice,
    /// Check valve pressure drop at which it is fully open, Pa.
    pub check_full_open_pa: f64,
    /// Pilot line time constant τ_pilot, s.
    pub pilot_tau_s: f64,
}

impl Cbv {
    /// Pilot valve opening for a (lagged) pilot pressure above tank.
    pub fn pilot_opening(&self, pilot_gauge_pa: f64) -> f64 {
        ((pilot_gauge_pa - self.crack_pa) / (self.full_pa - self.crack_pa)).clamp(0.0, 1.0)
    }

    /// Flow coefficient between the line and the chamber for a drop `dp_pa`
    /// (line minus chamber): the check passes only positive drops.
    pub fn coefficient(&self, pilot_opening: f64, dp_pa: f64) -> f64 {
        self.coefficient_and_slope(pilot_opening, dp_pa).0
    }

    /// The coefficient and its slope ∂K/∂Δp (the check valve's ramp).
    pub fn coefficient_and_slope(&self, pilot_opening: f64, dp_pa: f64) -> (f64, f64) {
        let (check, d) = unit_clamp_and_slope(dp_pa / self.check_full_open_pa);
        (
            self.check.k * check + self.pilot_valve.k * pilot_opening,
            self.check.k * d / self.check_full_open_pa,
        )
    }
}

/// Relief valve: Q = K_rv √(Δp − P_cr) above its crack pressure, else 0; sized to
/// pass its nominal flow at Δp_nom above crack.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReliefValve {
    pub orifice: Orifice,
    pub crack_pa: f64,
}

impl ReliefValve {
    pub fn flow(&self, dp_pa: f64) -> f64 {
        self.flow_and_slope(dp_pa).0
    }

    /// Flow and its slope ∂Q/∂Δp.
    pub fn flow_and_slope(&self, dp_pa: f64) -> (f64, f64) {
        let over = dp_pa - self.crack_pa;
        if over <= 0.0 {
            (0.0, 0.0)
        } else {
            self.orifice.flow_and_slope(1.0, over)
        }
    }
}
