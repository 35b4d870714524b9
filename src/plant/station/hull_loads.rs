//! The hull's slow-motion mass and loads: the added masses by strip theory,
//! the current's drag by the cross-flow principle, and the mean wave drift.

use super::params::HullParams;

/// Strips of the cross-flow drag integral along the hull.
const STRIPS: usize = 16;

/// Gravity, m/s² (the drift force's ρ g).
const G_M_S2: f64 = 9.81;

/// The slow-motion inertia in surge, sway, yaw (kg, kg, kg·m²): the mass
/// and yaw inertia with the zero-frequency added masses. Sway and yaw by
/// strip theory on a flat section of the draught in the rigid-free-surface
/// limit (a'₂₂ = ρπT²/2 per metre; A₆₆ = a'₂₂ L³/12); surge a fraction of the
/// mass.
pub fn inertia(h: &HullParams, mass_kg: f64, yaw_inertia_kg_m2: f64, rho_kg_m3: f64) -> [f64; 3] {
    let a22_per_m = rho_kg_m3 * std::f64::consts::PI * h.draught_m * h.draught_m / 2.0;
    let l = h.length_m;
    [
        mass_kg * (1.0 + h.surge_added_mass_fraction),
        mass_kg + a22_per_m * l,
        yaw_inertia_kg_m2 + a22_per_m * l * l * l / 12.0,
    ]
}

/// The water's drag on the hull moving at `u_r`, `v_r` (m/s) and turning at
/// `r` (rad/s) through it, in the vessel's axes (surge N, sway N, yaw N·m):
/// quadratic surge drag on the midship section, and each strip's cross-flow
/// drag at its own sway speed v_r + x r.
pub fn drag(h: &HullParams, rho_kg_m3: f64, [u_r, v_r, r]: [f64; 3]) -> [f64; 3] {
    let x = -0.5 * rho_kg_m3 * h.surge_drag * h.beam_m * h.draught_m * u_r.abs() * u_r;
    let dx = h.length_m / STRIPS as f64;
    let (mut y, mut n) = (0.0, 0.0);
    for i in 0..STRIPS {
        let xs = -h.length_m / 2.0 + (i as f64 + 0.5) * dx;
        let vs = v_r + xs * r;
        let f = -0.5 * rho_kg_m3 * h.cross_flow_drag * h.draught_m * vs.abs() * vs * dx;
        y += f;
        n += xs * f;
    }
    [x, y, n]
}

/// The mean wave drift force's size, N, in a sea of spectral density `s(ω)`
/// (m²·s/rad) on waves meeting the hull at `rel_rad` (0: from astern, π:
/// head on): each component's ½ ρ g a² on the width that reflects it, the
/// projected waterline width times the reflection fraction times
/// (1 − e^(−2kT)) (short waves reflect; long waves pass under the keel). It
/// acts along the waves' travel; the slowly varying part is not modelled.
pub fn mean_drift_n(h: &HullParams, rho_kg_m3: f64, rel_rad: f64, s: impl Fn(f64) -> f64) -> f64 {
    let width = h.drift_reflection * (h.beam_m * libm::cos(rel_rad).abs() + h.length_m * libm::sin(rel_rad).abs());
    // ∫ S(ω) (1 − e^(−2kT)) dω by the midpoint rule, 0.1–4 rad/s
    let (lo, hi, n) = (0.1, 4.0, 400);
    let dw = (hi - lo) / n as f64;
    let mut m = 0.0;
    for i in 0..n {
        let w = lo + (i as f64 + 0.5) * dw;
        let k = w * w / G_M_S2;
        m += s(w) * (1.0 - libm::exp(-2.0 * k * h.draught_m)) * dw;
    }
    // a² = 2 S dω per component, so Σ ½ ρ g a² = ρ g ∫ S dω
    rho_kg_m3 * G_M_S2 * width * m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hull() -> HullParams {
        super::super::params::StationParams::builtin().hull
    }

    #[test]
    fn pure_sway_drag_is_the_whole_hulls_and_pure_yaw_drag_is_a_moment_only() {
        let h = hull();
        let [x, y, n] = drag(&h, 1025.0, [0.0, 0.5, 0.0]);
        let want = -0.5 * 1025.0 * h.cross_flow_drag * h.draught_m * h.length_m * 0.25;
        assert!(
            (y - want).abs() < 1e-9 * want.abs() && x == 0.0 && n.abs() < 1e-6,
            "{y} {n}"
        );
        // turning on the spot: the strips' forces cancel, their moments add;
        // ∫ x |x r| x r dx = r|r| L⁴/32 for the exact integral
        let r = 0.01;
        let [_, y, n] = drag(&h, 1025.0, [0.0, 0.0, r]);
        let exact = -0.5 * 1025.0 * h.cross_flow_drag * h.draught_m * r * r * h.length_m.powi(4) / 32.0;
        assert!(y.abs() < 1e-6 * exact.abs(), "{y}");
        assert!((n - exact).abs() < 0.01 * exact.abs(), "{n} against {exact}");
    }

    #[test]
    fn the_drift_of_short_waves_on_a_wall_is_half_rho_g_a_squared() {
        // a wall-like hull (reflection 1) in a narrow band of short waves:
        // ½ ρ g a² per metre of width (the full reflection's drift force)
        let mut h = hull();
        h.drift_reflection = 1.0;
        let a = 1.0_f64;
        let (w0, sd) = (3.0, 0.05);
        // a narrow Gaussian band holding a²/2 of variance
        let s =
            |w: f64| a * a / 2.0 * (-(w - w0).powi(2) / (2.0 * sd * sd)).exp() / (sd * std::f64::consts::TAU.sqrt());
        let f = mean_drift_n(&h, 1025.0, std::f64::consts::PI, s);
        let k = w0 * w0 / G_M_S2;
        let want = 0.5 * 1025.0 * G_M_S2 * a * a * h.beam_m * (1.0 - (-2.0 * k * h.draught_m).exp());
        assert!((f - want).abs() < 0.02 * want, "{f} against {want}");
    }
}
