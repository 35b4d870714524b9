//! The hull's slow-motion mass and loads: the added masses by strip theory,
//! the current's drag by the cross-flow principle, and the wave drift, mean
//! and slowly varying.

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

/// The mean drift of a unit wave amplitude, per unit of the reflected share,
/// in the vessel's axes (surge, sway), N/m²: each face of the hull reflects the
/// waves that meet it, as a wall does (Longuet-Higgins' radiation stress: ½ ρ g
/// a² cos² α per metre of wall for waves at α from its normal), on the bow's
/// width for the surge and the side's length for the sway, times the
/// reflection fraction. `travel_rad` is the waves' travel from the bow (π:
/// head seas); the force pushes along it.
pub(crate) fn drift_per_m2(h: &HullParams, rho_kg_m3: f64, travel_rad: f64) -> [f64; 2] {
    let (s, c) = (libm::sin(travel_rad), libm::cos(travel_rad));
    let k = 0.5 * rho_kg_m3 * G_M_S2 * h.drift_reflection;
    [k * h.beam_m * c * c.abs(), k * h.length_m * s * s.abs()]
}

/// The share of a wave of frequency `omega` (rad/s, deep water) that the
/// hull reflects: 1 − e^(−2kT) (short waves reflect; long waves pass under
/// the keel).
pub(crate) fn reflected_share(h: &HullParams, omega: f64) -> f64 {
    let k = omega * omega / G_M_S2;
    1.0 - libm::exp(-2.0 * k * h.draught_m)
}

/// The wave drift force of the sea's own components, mean and slowly
/// varying.
///
/// Each component alone drifts the hull with D r_i a_i², where r_i = 1 −
/// e^(−2k_i T) is the share it reflects and D is [`drift_per_m2`]'s vector.
/// Pairs of components beat. Newman's approximation takes a pair's
/// coefficient as the geometric mean of the two components' own, so that the
/// force is
///
///   F(t) = D Σ_i Σ_j a_i a_j √(r_i r_j) cos((ω_i − ω_j) t + ε_i − ε_j)
///        = D |Σ_i a_i √r_i e^(i(ω_i t + ε_i))|²,
///
/// one sum over the components. Its time mean is the mean drift D Σ r_i a_i²,
/// and the rest varies at the wave groups' difference frequencies: it is
/// large when a group of high waves passes.
#[derive(Debug, Clone, Default)]
pub struct WaveDrift {
    /// D turned into the world (the set point's heading is the world's x), N/m².
    per_m2: [f64; 2],
    /// Per component: ω (rad/s), its phase ε (rad) and a √r (m).
    omega: Vec<f64>,
    phase_rad: Vec<f64>,
    root_m: Vec<f64>,
}

impl WaveDrift {
    /// The drift of waves `(ω rad/s, amplitude m, phase rad)` travelling
    /// towards `travel_rad` in the world, on a hull whose bow points along
    /// the world's x (the set point's heading).
    pub fn new(
        h: &HullParams,
        rho_kg_m3: f64,
        travel_rad: f64,
        waves: impl IntoIterator<Item = (f64, f64, f64)>,
    ) -> Self {
        let mut d = Self {
            per_m2: drift_per_m2(h, rho_kg_m3, travel_rad),
            ..Self::default()
        };
        for (omega, amplitude_m, phase_rad) in waves {
            d.omega.push(omega);
            d.phase_rad.push(phase_rad);
            d.root_m.push(amplitude_m * reflected_share(h, omega).sqrt());
        }
        d
    }

    /// |Σ a_i √r_i e^(i(ω_i t + ε_i))|² at `t_s`, m².
    fn envelope_m2(&self, t_s: f64) -> f64 {
        let (mut re, mut im) = (0.0, 0.0);
        for ((w, e), r) in self.omega.iter().zip(&self.phase_rad).zip(&self.root_m) {
            let (s, c) = crate::math::trig::sin_cos(w * t_s + e);
            re += r * c;
            im += r * s;
        }
        re * re + im * im
    }

    /// The force at `t_s` in the world (x, y), N.
    pub fn at(&self, t_s: f64) -> [f64; 2] {
        let e = self.envelope_m2(t_s);
        [e * self.per_m2[0], e * self.per_m2[1]]
    }

    /// Its time mean in the world (x, y), N: D Σ r_i a_i².
    pub fn mean(&self) -> [f64; 2] {
        let e: f64 = self.root_m.iter().map(|r| r * r).sum();
        [e * self.per_m2[0], e * self.per_m2[1]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mean wave drift force in the vessel's axes, N, in a sea of
    /// spectral density `s(ω)` (m²·s/rad) travelling at `travel_rad` from the
    /// bow: a² = 2 S dω per component, so Σ D r a² = 2 D ∫ S r dω. The
    /// oracle of [`WaveDrift`]'s mean, from the spectrum itself.
    fn mean_drift_n(h: &HullParams, rho_kg_m3: f64, travel_rad: f64, s: impl Fn(f64) -> f64) -> [f64; 2] {
        // ∫ S(ω) (1 − e^(−2kT)) dω by the midpoint rule, 0.1–4 rad/s
        let (lo, hi, n) = (0.1, 4.0, 400);
        let dw = (hi - lo) / n as f64;
        let mut m = 0.0;
        for i in 0..n {
            let w = lo + (i as f64 + 0.5) * dw;
            m += s(w) * reflected_share(h, w) * dw;
        }
        drift_per_m2(h, rho_kg_m3, travel_rad).map(|d| 2.0 * d * m)
    }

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
        let share = 1.0 - (-2.0 * w0 * w0 / G_M_S2 * h.draught_m).exp();
        let half_rho_g = 0.5 * 1025.0 * G_M_S2 * a * a * share;
        // head seas on the bow's width, astern; beam seas from starboard on
        // the side's length, to port
        let [fx, fy] = mean_drift_n(&h, 1025.0, std::f64::consts::PI, s);
        let want = -half_rho_g * h.beam_m;
        assert!(
            (fx - want).abs() < 0.02 * want.abs() && fy.abs() < 1e-9 * want.abs(),
            "{fx} {fy} against {want}"
        );
        let [fx, fy] = mean_drift_n(&h, 1025.0, std::f64::consts::FRAC_PI_2, s);
        let want = half_rho_g * h.length_m;
        assert!(
            (fy - want).abs() < 0.02 * want && fx.abs() < 1e-9 * want,
            "{fx} {fy} against {want}"
        );
        // 30° off the bow: cos² on the bow, sin² on the side (a wall's law)
        let b = std::f64::consts::PI - 30f64.to_radians();
        let [fx, fy] = mean_drift_n(&h, 1025.0, b, s);
        let (wx, wy) = (-half_rho_g * h.beam_m * 0.75, half_rho_g * h.length_m * 0.25);
        assert!(
            (fx - wx).abs() < 0.02 * wx.abs() && (fy - wy).abs() < 0.02 * wy,
            "{fx} {fy} against {wx} {wy}"
        );
    }

    #[test]
    fn one_waves_drift_is_steady_and_two_waves_beat_at_their_difference_frequency() {
        let h = hull();
        let rho = 1025.0;
        let head = std::f64::consts::PI;
        let d = drift_per_m2(&h, rho, head)[0];
        // one wave: D (1 − e^(−2kT)) a², the same at every instant
        let (w1, a1) = (0.9, 1.2);
        let one = WaveDrift::new(&h, rho, head, [(w1, a1, 0.3)]);
        let t1 = d * reflected_share(&h, w1);
        for t in [0.0, 1.7, 123.4] {
            let f = one.at(t)[0];
            assert!((f - t1 * a1 * a1).abs() < 1e-9 * f.abs(), "{f} at {t} s");
        }
        // two: T₁a₁² + T₂a₂² + 2a₁a₂√(T₁T₂) cos((ω₁ − ω₂)t + ε₁ − ε₂)
        let (w2, a2, e1, e2) = (1.1, 0.7, 0.3, 2.0);
        let two = WaveDrift::new(&h, rho, head, [(w1, a1, e1), (w2, a2, e2)]);
        let t2 = d * reflected_share(&h, w2);
        for t in [0.0, 3.3, 17.0, 250.0] {
            let want = t1 * a1 * a1 + t2 * a2 * a2 - 2.0 * a1 * a2 * (t1 * t2).sqrt() * ((w1 - w2) * t + e1 - e2).cos();
            let [fx, fy] = two.at(t);
            assert!((fx - want).abs() < 1e-9 * want.abs(), "{fx} against {want} at {t} s");
            // head seas push the bow (+x) astern, and nothing abeam
            assert!(fx < 0.0 && fy.abs() < 1e-9 * fx.abs(), "{fx} {fy}");
        }
        assert!((two.mean()[0] - (t1 * a1 * a1 + t2 * a2 * a2)).abs() < 1e-6);
    }

    #[test]
    fn a_seas_drift_has_the_spectrums_mean_and_varies_slowly_about_it() {
        use crate::plant::vessel::{IrregularConfig, IrregularSea, Jonswap, RaoTable};
        let h = hull();
        let rho = 1025.0;
        let config = IrregularConfig {
            seed: 4,
            heading_deg: 150.0,
            ..IrregularConfig::new(2.5, 8.0)
        };
        let sea = IrregularSea::new(&config, &RaoTable::builtin()).unwrap();
        let drift = WaveDrift::new(&h, rho, sea.travel_rad(), sea.waves());
        let spectrum = Jonswap {
            hs_m: 2.5,
            tp_s: 8.0,
            gamma: config.gamma,
        };
        // the components' mean is the spectrum's (the components span
        // 0.5–3.5 ωp and hold the exact Hs; the oracle integrates 0.1–4 rad/s)
        let oracle = mean_drift_n(&h, rho, sea.travel_rad(), |w| spectrum.density(w));
        let mean = drift.mean();
        for i in 0..2 {
            assert!(
                (mean[i] - oracle[i]).abs() < 0.03 * oracle[i].abs(),
                "{mean:?} against {oracle:?}"
            );
        }
        // over three hours the force averages to that mean, and it varies by
        // as much again: the slowly varying part is no small correction
        let (dt, n) = (0.5, 21_600);
        let f: Vec<f64> = (0..n).map(|k| drift.at(k as f64 * dt)[0]).collect();
        let avg = f.iter().sum::<f64>() / n as f64;
        let sd = (f.iter().map(|v| (v - avg).powi(2)).sum::<f64>() / n as f64).sqrt();
        assert!(
            (avg - mean[0]).abs() < 0.05 * mean[0].abs(),
            "{avg} against {}",
            mean[0]
        );
        assert!(
            sd > 0.5 * avg.abs() && f.iter().all(|v| *v <= 0.0),
            "sd {sd}, mean {avg}"
        );
    }
}
