//! The wind: a mean speed with gusts from the NPD spectrum (ISO 19901-1,
//! DNV-RP-C205 §2.3), realised as a sum of harmonics with seeded phases,
//! and its load on the vessel's windage.

use super::params::WindParams;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The NPD (Frøya) spectrum's exponent n.
const NPD_N: f64 = 0.468;

/// The NPD spectrum of the longitudinal gust, m²/s² per Hz, at frequency
/// `f_hz` for the one-hour mean speed `u0_m_s` at 10 m, at height `z_m`:
///
/// S(f) = 320 (U₀/10)² (z/10)^0.45 / (1 + f̃ⁿ)^(5/(3n)),
/// f̃ = 172 f (z/10)^(2/3) (U₀/10)^(−3/4), n = 0.468.
pub fn npd_spectrum(f_hz: f64, u0_m_s: f64, z_m: f64) -> f64 {
    let u = u0_m_s / 10.0;
    let z = z_m / 10.0;
    let ft = 172.0 * f_hz * libm::pow(z, 2.0 / 3.0) * libm::pow(u, -0.75);
    320.0 * u * u * libm::pow(z, 0.45) / libm::pow(1.0 + libm::pow(ft, NPD_N), 5.0 / (3.0 * NPD_N))
}

/// One realisation of the gust: `u(t) = Σ aₖ cos(2π fₖ t + φₖ)`, m/s, on
/// log-spaced frequencies across the band (the spectrum falls over four
/// decades), each component the spectrum's variance over its own band.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gust {
    /// Amplitude, m/s; frequency, rad/s; phase, rad.
    components: Vec<(f64, f64, f64)>,
}

impl Gust {
    pub fn new(u0_m_s: f64, p: &WindParams, seed: u64) -> Self {
        let n = p.gust_components;
        let [f_lo, f_hi] = p.gust_band_hz;
        let ratio = libm::pow(f_hi / f_lo, 1.0 / n as f64);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let components = (0..n)
            .map(|k| {
                let (a, b) = (
                    f_lo * libm::pow(ratio, k as f64),
                    f_lo * libm::pow(ratio, k as f64 + 1.0),
                );
                // the band's midpoint in log frequency, its variance by the midpoint rule
                let f = libm::sqrt(a * b);
                let variance = npd_spectrum(f, u0_m_s, p.reference_height_m) * (b - a);
                let phase = crate::math::random::uniform(&mut rng) * std::f64::consts::TAU;
                (libm::sqrt(2.0 * variance), std::f64::consts::TAU * f, phase)
            })
            .collect();
        Self { components }
    }

    /// The gust's speed along the mean wind at `t_s`, m/s.
    pub fn at(&self, t_s: f64) -> f64 {
        self.components
            .iter()
            .map(|(a, w, ph)| a * libm::cos(w * t_s + ph))
            .sum()
    }

    /// The realisation's variance, m²/s² (Σ aₖ²/2).
    pub fn variance(&self) -> f64 {
        self.components.iter().map(|(a, _, _)| a * a / 2.0).sum()
    }
}

/// The wind's load on the vessel, in its own axes (surge N, sway N, yaw N·m),
/// for a wind of `speed_m_s` coming from `from_rel_rad` off the bow
/// (positive to port): drag on the frontal and lateral windage, the yaw
/// moment the lateral force's centre gives.
pub fn load(p: &WindParams, speed_m_s: f64, from_rel_rad: f64) -> [f64; 3] {
    let q = 0.5 * p.air_density_kg_m3 * speed_m_s * speed_m_s;
    let x = -q * p.surge_coefficient * p.frontal_area_m2 * libm::cos(from_rel_rad);
    let y = -q * p.sway_coefficient * p.lateral_area_m2 * libm::sin(from_rel_rad);
    [x, y, y * p.lateral_centre_x_m]
}

/// The wind's drag on the gangway, in the world (N, horizontal), for a wind
/// of `speed_m_s` coming from `from_rad` (world, from +x, positive to +y) on a
/// boom pointing `boom_rad` (world): the component across the boom, squared,
/// on its side area; half of it, the equivalent at the tip.
pub fn on_gangway_tip(p: &WindParams, speed_m_s: f64, from_rad: f64, boom_rad: f64) -> [f64; 2] {
    let q = 0.5 * p.air_density_kg_m3 * speed_m_s * speed_m_s;
    let towards = [-libm::cos(from_rad), -libm::sin(from_rad)];
    let boom = [libm::cos(boom_rad), libm::sin(boom_rad)];
    let along = towards[0] * boom[0] + towards[1] * boom[1];
    let across = [towards[0] - along * boom[0], towards[1] - along * boom[1]];
    let size = libm::hypot(across[0], across[1]);
    let k = 0.5 * q * p.gangway_drag * p.gangway_area_m2 * size;
    [k * across[0], k * across[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> WindParams {
        super::super::params::StationParams::builtin().wind
    }

    #[test]
    fn the_npd_spectrum_has_its_low_frequency_value_and_kolmogorovs_slope() {
        // f → 0: 320 (U/10)² (z/10)^0.45
        let s0 = npd_spectrum(1e-16, 20.0, 10.0);
        assert!((s0 - 320.0 * 4.0).abs() < 1e-3 * s0, "{s0}");
        // high frequency: S ∝ f^(−5/3) (the inertial subrange)
        let (f, g) = (1000.0, 2000.0);
        let slope = libm::log(npd_spectrum(g, 15.0, 10.0) / npd_spectrum(f, 15.0, 10.0)) / libm::log(g / f);
        assert!((slope + 5.0 / 3.0).abs() < 0.01, "slope {slope}");
    }

    #[test]
    fn the_gusts_variance_is_the_spectrums_over_its_band() {
        let p = params();
        let gust = Gust::new(15.0, &p, 7);
        // the spectrum integrated over the band by a fine trapezoid in log f
        let [lo, hi] = p.gust_band_hz;
        let n = 20_000;
        let (l0, l1) = (libm::log(lo), libm::log(hi));
        let mut var = 0.0;
        for k in 0..n {
            let (a, b) = (
                libm::exp(l0 + (l1 - l0) * k as f64 / n as f64),
                libm::exp(l0 + (l1 - l0) * (k + 1) as f64 / n as f64),
            );
            var += 0.5 * (npd_spectrum(a, 15.0, 10.0) + npd_spectrum(b, 15.0, 10.0)) * (b - a);
        }
        let v = gust.variance();
        assert!((v - var).abs() / var < 0.02, "realised {v}, spectrum {var}");
        // the time series has that variance: over a long record (many of
        // the slowest component's periods) the sample variance is the sum
        let dt = 0.5;
        let n = (400_000.0 / dt) as usize;
        let (mut s1, mut s2) = (0.0, 0.0);
        for k in 0..n {
            let u = gust.at(k as f64 * dt);
            s1 += u;
            s2 += u * u;
        }
        let sample = s2 / n as f64 - (s1 / n as f64).powi(2);
        assert!((sample - v).abs() / v < 0.05, "sample {sample}, Σa²/2 {v}");
    }

    #[test]
    fn wind_from_ahead_pushes_astern_and_from_port_pushes_to_starboard() {
        let p = params();
        let [x, y, _] = load(&p, 15.0, 0.0);
        assert!(x < 0.0 && y.abs() < 1e-9 * x.abs());
        let [x, y, n] = load(&p, 15.0, std::f64::consts::FRAC_PI_2);
        assert!(y < 0.0 && x.abs() < 1e-9 * y.abs());
        // the windage centre ahead of midships turns the bow to starboard
        assert!(n < 0.0);
        // ½ ρ C A V²
        let want = 0.5 * p.air_density_kg_m3 * p.sway_coefficient * p.lateral_area_m2 * 225.0;
        assert!((y + want).abs() < 1e-6 * want);
    }

    #[test]
    fn the_gangways_drag_is_across_its_boom_and_goes_as_the_sine_squared() {
        let p = params();
        let full = 0.25 * p.air_density_kg_m3 * p.gangway_drag * p.gangway_area_m2 * 400.0;
        // boom forward, wind from port: all of it across, to starboard
        let [x, y] = on_gangway_tip(&p, 20.0, std::f64::consts::FRAC_PI_2, 0.0);
        assert!(x.abs() < 1e-9 && (y + full).abs() < 1e-9 * full, "{x} {y}");
        // along the boom: nothing
        let [x, y] = on_gangway_tip(&p, 20.0, 0.0, 0.0);
        assert!(x.abs() < 1e-9 && y.abs() < 1e-9);
        // at 30° off the boom: sin² 30° = 1/4 of it, across the boom
        let [x, y] = on_gangway_tip(&p, 20.0, 30f64.to_radians(), 0.0);
        assert!(x.abs() < 1e-9 && (y.abs() - 0.25 * full).abs() < 1e-9 * full, "{y}");
    }
}
