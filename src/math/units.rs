//! Units, once. The physics runs in SI (Pa, m³/s, rad/s); the parameter file,
//! the summary and the panels speak the hydraulic engineer's units (bar, l/min,
//! rpm, cm³/rev). Each conversion keeps the exact floating-point operations the
//! model was verified with, so results do not move by a bit.

use std::f64::consts::TAU;

/// Pa per bar.
pub const BAR: f64 = 1.0e5;
/// m³/s per l/min.
pub const L_MIN: f64 = 1.0e-3 / 60.0;
/// m³ per litre.
pub const LITRE: f64 = 1e-3;
/// m³ per cm³ (a displacement in cm³/rev times this is m³/rev).
pub const CM3: f64 = 1e-6;
/// Seconds per minute (rpm ↔ rev/s).
pub const S_PER_MIN: f64 = 60.0;

/// Pa → bar.
pub fn pa_to_bar(p_pa: f64) -> f64 {
    p_pa / BAR
}

/// bar → Pa.
pub fn bar_to_pa(p_bar: f64) -> f64 {
    p_bar * BAR
}

/// m³/s → l/min.
pub fn m3_s_to_l_min(q_m3_s: f64) -> f64 {
    q_m3_s * 60_000.0
}

/// rad/s → rpm.
pub fn rad_s_to_rpm(w_rad_s: f64) -> f64 {
    w_rad_s * S_PER_MIN / TAU
}

/// A displacement in cm³/rev → m³/rev.
pub fn cm3_to_m3(v_cm3: f64) -> f64 {
    v_cm3 * CM3
}

/// A displacement in cm³/rev → m³/rad (the motor's D of Q = D ω).
pub fn cm3_rev_to_m3_rad(v_cm3_rev: f64) -> f64 {
    v_cm3_rev * CM3 / TAU
}

/// cSt → m²/s.
pub fn cst_to_m2_s(nu_cst: f64) -> f64 {
    nu_cst * 1e-6
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        assert!((bar_to_pa(pa_to_bar(123_456.0)) - 123_456.0).abs() < 1e-9);
        assert!((m3_s_to_l_min(L_MIN) - 1.0).abs() < 1e-12);
        assert!((rad_s_to_rpm(TAU) - 60.0).abs() < 1e-12);
        assert!((cm3_rev_to_m3_rad(TAU * 1e6) - 1.0).abs() < 1e-12);
    }
}
