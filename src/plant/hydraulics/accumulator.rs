//! The emergency accumulator: a gas-charged (bladder) accumulator on the
//! pressure line at the valve end, charged through a one-way restrictor and
//! discharging through a check valve, both behind a normally closed isolating
//! valve (opened by the control system when it sees the pump stop, closed once
//! the pump has recharged it), so that after a pump trip the valves keep
//! their supply long enough to clear people off the gangway and lift off
//! (a manufacturer's rule: at least 60 s of compensation after any single
//! failure).
//!
//! The gas follows the polytropic law p V_gᵏ = p₀ V₀ᵏ (V₀ the bottle's gas
//! volume at the precharge p₀, k = 1.4 for a fast, adiabatic discharge,
//! 1.0 for a slow, isothermal one). Below the precharge the bladder is empty
//! and only the oil in the port remains.

use super::valves::{signed_root_and_slope, unit_clamp_and_slope, Orifice};

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Accumulator {
    /// Gas volume at the precharge, m³ (the bottle's size).
    pub volume_m3: f64,
    /// Precharge, Pa absolute.
    pub precharge_pa: f64,
    /// Polytropic index k.
    pub polytropic_index: f64,
    /// Oil between the bladder and the valves, m³ (its compliance when empty).
    pub port_volume_m3: f64,
    /// Discharge check valve (accumulator → line), with its crack pressure, Pa.
    pub check: Orifice,
    pub check_crack_pa: f64,
    /// Drop over which the check valves open fully, Pa.
    pub check_full_open_pa: f64,
    /// One-way charging restrictor (line → accumulator).
    pub charge: Orifice,
}

impl Accumulator {
    /// Gas volume at absolute pressure `p_pa`, m³ (V₀ below the precharge).
    pub fn gas_volume_m3(&self, p_pa: f64) -> f64 {
        if p_pa <= self.precharge_pa {
            self.volume_m3
        } else {
            self.volume_m3 * libm::pow(self.precharge_pa / p_pa, 1.0 / self.polytropic_index)
        }
    }

    /// Oil stored at `p_pa`, m³: V₀ − V_g(p).
    pub fn oil_volume_m3(&self, p_pa: f64) -> f64 {
        self.volume_m3 - self.gas_volume_m3(p_pa)
    }

    /// dp/dV_oil at `p_pa`, Pa/m³, with the port oil's compliance V_port/β in
    /// parallel: k p / V_g while the bladder holds oil, β / V_port once empty.
    pub fn stiffness_pa_m3(&self, p_pa: f64, bulk_modulus_pa: f64) -> f64 {
        let oil = self.port_volume_m3 / bulk_modulus_pa;
        let gas = if p_pa > self.precharge_pa {
            self.gas_volume_m3(p_pa) / (self.polytropic_index * p_pa)
        } else {
            0.0
        };
        1.0 / (oil + gas)
    }

    /// d(stiffness)/dp while the bladder holds oil and the port is negligible:
    /// (1 + 1/k) · stiffness / p; 0 below the precharge.
    pub fn stiffness_slope_per_m3(&self, p_pa: f64, bulk_modulus_pa: f64) -> f64 {
        if p_pa <= self.precharge_pa {
            return 0.0;
        }
        let s = self.stiffness_pa_m3(p_pa, bulk_modulus_pa);
        let gas_share = 1.0 - s * self.port_volume_m3 / bulk_modulus_pa;
        (1.0 + 1.0 / self.polytropic_index) * s * gas_share / p_pa
    }

    /// Net flow out of the accumulator into the line, m³/s, while the
    /// isolating valve is `open` (none while it is closed): discharge through
    /// the check valve above its crack pressure, less charging through the
    /// restrictor while the line is the higher.
    pub fn flow_to_line_m3_s(&self, acc_pa: f64, line_pa: f64, open: bool) -> f64 {
        self.flow_to_line_and_slope(acc_pa, line_pa, open).0
    }

    /// `flow_to_line_m3_s` and its slope ∂Q/∂p_acc (= −∂Q/∂p_line: it depends
    /// on the drop only).
    pub fn flow_to_line_and_slope(&self, acc_pa: f64, line_pa: f64, open: bool) -> (f64, f64) {
        if !open {
            return (0.0, 0.0);
        }
        let dp = acc_pa - line_pa;
        let ramp = |over: f64| {
            let (r, d) = unit_clamp_and_slope(over / self.check_full_open_pa);
            (r, d / self.check_full_open_pa)
        };
        let (r_out, dr_out) = ramp(dp - self.check_crack_pa);
        let (g_out, dg_out) = signed_root_and_slope(dp, self.check.laminar_dp_pa);
        let (r_back, dr_back) = ramp(-dp);
        let (g_back, dg_back) = signed_root_and_slope(-dp, self.charge.laminar_dp_pa);
        let q = self.check.k * r_out * g_out - self.charge.k * r_back * g_back;
        // d/d(dp) of the back term: its ramp and root both take −dp
        let dq =
            self.check.k * (dr_out * g_out + r_out * dg_out) + self.charge.k * (dr_back * g_back + r_back * dg_back);
        (q, dq)
    }

    /// The oil delivered when the pressure falls from `p_from_pa` to `p_to_pa`,
    /// m³: V₀ p₀^(1/k) (p_to^(−1/k) − p_from^(−1/k)), both above the precharge.
    pub fn usable_oil_m3(&self, p_from_pa: f64, p_to_pa: f64) -> f64 {
        self.oil_volume_m3(p_from_pa) - self.oil_volume_m3(p_to_pa)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::units::{BAR, LITRE};

    fn acc() -> Accumulator {
        Accumulator {
            volume_m3: 100.0 * LITRE,
            precharge_pa: 100.0 * BAR,
            polytropic_index: 1.4,
            port_volume_m3: 1.0 * LITRE,
            check: Orifice::from_nominal(1e-3, 5.0 * BAR, 0.1 * BAR),
            check_crack_pa: 10.0 * BAR,
            check_full_open_pa: 1.0 * BAR,
            charge: Orifice::from_nominal(1e-4, 5.0 * BAR, 0.1 * BAR),
        }
    }

    #[test]
    fn gas_follows_the_polytropic_law() {
        let a = acc();
        for p in [120.0, 150.0, 200.0] {
            let p = p * BAR;
            let v = a.gas_volume_m3(p);
            let invariant = p * v.powf(1.4) / (a.precharge_pa * a.volume_m3.powf(1.4));
            assert!((invariant - 1.0).abs() < 1e-12, "p V^k not conserved: {invariant}");
        }
        assert_eq!(a.oil_volume_m3(50.0 * BAR), 0.0, "empty below the precharge");
    }

    #[test]
    fn stiffness_is_the_slope_of_pressure_over_oil_volume() {
        let a = acc();
        // without the port oil, dp/dV_oil = k p / V_g: compare with a finite difference
        let bare = Accumulator {
            port_volume_m3: 1e-12,
            ..a
        };
        let p = 170.0 * BAR;
        let h = 1.0e3;
        let dv = bare.oil_volume_m3(p + h) - bare.oil_volume_m3(p - h);
        let fd = 2.0 * h / dv;
        let s = bare.stiffness_pa_m3(p, 1e9);
        assert!((s / fd - 1.0).abs() < 1e-6, "{s} vs {fd}");
        let slope_fd = (bare.stiffness_pa_m3(p + h, 1e9) - bare.stiffness_pa_m3(p - h, 1e9)) / (2.0 * h);
        let slope = bare.stiffness_slope_per_m3(p, 1e9);
        assert!((slope / slope_fd - 1.0).abs() < 1e-5, "{slope} vs {slope_fd}");
    }

    #[test]
    fn check_valve_opens_past_its_crack_and_charging_is_one_way() {
        let a = acc();
        assert_eq!(a.flow_to_line_m3_s(190.0 * BAR, 185.0 * BAR, true), 0.0, "below crack");
        assert!(a.flow_to_line_m3_s(190.0 * BAR, 170.0 * BAR, true) > 0.0);
        assert_eq!(a.flow_to_line_m3_s(190.0 * BAR, 170.0 * BAR, false), 0.0, "isolated");
        assert!(
            a.flow_to_line_m3_s(180.0 * BAR, 190.0 * BAR, true) < 0.0,
            "charges from a higher line"
        );
    }
}
