//! Irregular sea: a JONSWAP spectrum split into harmonic components with seeded
//! random phases, turned into 6-DOF vessel motion through the RAO table.
//!
//! Long-crested: every component travels along the same heading. The spectrum is
//! discretised over [0.5 ωp, 3.5 ωp] into equal bins, each component at a random
//! frequency inside its bin (so the record does not repeat), and the amplitudes
//! are scaled so that 4 √m0 of the discrete spectrum equals Hs exactly.

use super::{Dof6, RaoError, RaoTable, VesselMotion, VesselState, SEA_LIMITS};
use crate::config::validate::{Checker, Invalid};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use std::f64::consts::TAU;

/// g used for the deep-water dispersion relation k = ω²/g, m/s².
pub const STANDARD_GRAVITY_M_S2: f64 = 9.81;

/// Sea state of an irregular-sea scenario.
#[derive(Debug, Clone, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct IrregularConfig {
    /// Significant wave height, m.
    pub hs_m: f64,
    /// Peak period, s.
    pub tp_s: f64,
    /// Peak enhancement factor γ (3.3 = the JONSWAP mean).
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Direction the waves travel towards, from the vessel's +x axis, deg
    /// (180 = head seas).
    #[serde(default = "default_heading")]
    pub heading_deg: f64,
    /// Seed of the random phases: the same seed gives the same sea.
    #[serde(default)]
    pub seed: u64,
    /// Number of harmonic components.
    #[serde(default = "default_components")]
    pub components: usize,
    /// The vessel's RAO file (absent: the built-in vessel).
    #[serde(default)]
    pub rao: Option<super::RaoFileConfig>,
}

fn default_gamma() -> f64 {
    3.3
}
fn default_heading() -> f64 {
    180.0
}
fn default_components() -> usize {
    120
}

impl IrregularConfig {
    /// A JONSWAP sea of `hs_m` and `tp_s` with the file format's defaults (γ, heading,
    /// seed 0, component count).
    pub fn new(hs_m: f64, tp_s: f64) -> Self {
        Self {
            hs_m,
            tp_s,
            gamma: default_gamma(),
            heading_deg: default_heading(),
            seed: 0,
            components: default_components(),
            rao: None,
        }
    }

    /// Checks the sea state; the message names the key.
    pub fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("vessel");
        SEA_LIMITS.check_hs(&mut c, "hs_m", self.hs_m);
        SEA_LIMITS.check_tp(&mut c, "tp_s", self.tp_s);
        SEA_LIMITS.check_gamma(&mut c, "gamma", self.gamma);
        crate::config::limits::HEADING_DEG.check(&mut c, "heading_deg", self.heading_deg);
        c.check_shown(
            "components",
            self.components,
            (8..=2000).contains(&self.components),
            "must be in [8, 2000]",
        );
        c.finish()
    }
}

/// The JONSWAP spectrum (DNV-RP-C205 form).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jonswap {
    pub hs_m: f64,
    pub tp_s: f64,
    pub gamma: f64,
}

impl Jonswap {
    /// Spectral density S(ω), m²·s/rad.
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let wp = TAU / self.tp_s;
        let sigma = if omega <= wp { 0.07 } else { 0.09 };
        let a_gamma = 1.0 - 0.287 * libm::log(self.gamma);
        let r = libm::exp(-0.5 * ((omega - wp) / (sigma * wp)).powi(2));
        a_gamma * 5.0 / 16.0
            * self.hs_m.powi(2)
            * wp.powi(4)
            * omega.powi(-5)
            * libm::exp(-1.25 * (omega / wp).powi(-4))
            * libm::pow(self.gamma, r)
    }
}

/// One wave component with its response in each DOF.
#[derive(Debug, Clone)]
struct Component {
    omega: f64,
    wavenumber: f64,
    amplitude_m: f64,
    phase_rad: f64,
    /// response amplitude × (cos, sin) of its phase, per DOF
    response: [(f64, f64); 6],
}

impl Component {
    /// A wave of `amplitude_m` at `omega` (deep water), and the vessel's
    /// response to it at `heading_deg` through `rao`.
    fn new(omega: f64, amplitude_m: f64, phase_rad: f64, rao: &RaoTable, heading_deg: f64) -> Self {
        let h = rao.at(omega, heading_deg);
        Component {
            omega,
            wavenumber: omega * omega / STANDARD_GRAVITY_M_S2,
            amplitude_m,
            phase_rad,
            response: std::array::from_fn(|j| (h[j].re, h[j].im)),
        }
    }
}

/// Wave components side by side, [`LANES`] at a time, for the vessel state:
/// the sum over components then runs on several lanes at once (the padding
/// components have zero amplitude).
const LANES: usize = 4;

#[derive(Debug, Clone)]
struct Lanes {
    omega: [f64; LANES],
    phase_rad: [f64; LANES],
    amplitude_m: [f64; LANES],
    /// a ω and a ω², m/s and m/s²
    aw: [f64; LANES],
    aww: [f64; LANES],
    /// response × (cos, sin) of its phase, per DOF
    hr: [[f64; LANES]; 6],
    hi: [[f64; LANES]; 6],
}

impl Lanes {
    fn pack(components: &[Component]) -> Vec<Lanes> {
        components
            .chunks(LANES)
            .map(|chunk| {
                let get = |f: &dyn Fn(&Component) -> f64| -> [f64; LANES] {
                    std::array::from_fn(|l| chunk.get(l).map_or(0.0, f))
                };
                Lanes {
                    omega: get(&|c| c.omega),
                    phase_rad: get(&|c| c.phase_rad),
                    amplitude_m: get(&|c| c.amplitude_m),
                    aw: get(&|c| c.amplitude_m * c.omega),
                    aww: get(&|c| c.amplitude_m * c.omega * c.omega),
                    hr: std::array::from_fn(|j| get(&|c| c.response[j].0)),
                    hi: std::array::from_fn(|j| get(&|c| c.response[j].1)),
                }
            })
            .collect()
    }
}

/// The vessel's 6-DOF position, rate and acceleration at `t_s`: the sum of
/// every component's response. On a CPU with AVX the same operations run on
/// four lanes instead of two; without FMA, so the bits are those of any other
/// x86-64 (and the sum's order is fixed by the lanes, not by the machine).
fn sum_components(lanes: &[Lanes], t_s: f64) -> (Dof6, Dof6, Dof6) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has just been seen to support AVX.
        return unsafe { sum_components_avx(lanes, t_s) };
    }
    sum_components_lanes(lanes, t_s)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn sum_components_avx(lanes: &[Lanes], t_s: f64) -> (Dof6, Dof6, Dof6) {
    sum_components_lanes(lanes, t_s)
}

#[inline(always)]
fn sum_components_lanes(lanes: &[Lanes], t_s: f64) -> (Dof6, Dof6, Dof6) {
    // per DOF and lane: position, rate, acceleration
    let mut v = [[0.0; LANES]; 6];
    let mut r = [[0.0; LANES]; 6];
    let mut a = [[0.0; LANES]; 6];
    for c in lanes {
        // Re{H a e^{i(ωt+ε)}} = a (Hr cos θ − Hi sin θ), θ = ωt + ε
        let mut s = [0.0; LANES];
        let mut co = [0.0; LANES];
        for l in 0..LANES {
            (s[l], co[l]) = crate::math::trig::sin_cos(c.omega[l] * t_s + c.phase_rad[l]);
        }
        for j in 0..6 {
            for l in 0..LANES {
                let (hr, hi) = (c.hr[j][l], c.hi[j][l]);
                let x = hr * co[l] - hi * s[l];
                let xd = -hr * s[l] - hi * co[l];
                v[j][l] += c.amplitude_m[l] * x;
                r[j][l] += c.aw[l] * xd;
                a[j][l] -= c.aww[l] * x;
            }
        }
    }
    let sum = |d: &[[f64; LANES]; 6]| -> Dof6 { std::array::from_fn(|j| d[j].iter().sum()) };
    (sum(&v), sum(&r), sum(&a))
}

/// Irregular sea state and the vessel's response to it.
#[derive(Debug, Clone)]
pub struct IrregularSea {
    components: Vec<Component>,
    lanes: Vec<Lanes>,
    heading_rad: f64,
    /// The vessel motion is interpolated between exact knots (`knots.rs`).
    knots: super::knots::Knots,
    /// What it was built from, where that was the built-in RAO table (so a
    /// checkpoint can name the sea and rebuild it).
    config: Option<IrregularConfig>,
}

impl IrregularSea {
    pub fn new(config: &IrregularConfig, rao: &RaoTable) -> Result<Self, RaoError> {
        let spectrum = Jonswap {
            hs_m: config.hs_m,
            tp_s: config.tp_s,
            gamma: config.gamma,
        };
        let wp = TAU / config.tp_s;
        let (w_lo, w_hi) = (0.5 * wp, 3.5 * wp);
        let n = config.components.max(1);
        let dw = (w_hi - w_lo) / n as f64;
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let mut uniform = move || crate::math::random::uniform(&mut rng);
        let mut components: Vec<Component> = (0..n)
            .map(|i| {
                let omega = w_lo + dw * (i as f64 + uniform());
                let phase_rad = TAU * uniform();
                let amplitude_m = (2.0 * spectrum.density(omega) * dw).sqrt();
                Component::new(omega, amplitude_m, phase_rad, rao, config.heading_deg)
            })
            .collect();
        // Scale to the exact Hs: m0 = Σ a²/2.
        let m0: f64 = components.iter().map(|c| c.amplitude_m.powi(2) / 2.0).sum();
        if m0 > 0.0 {
            let scale = config.hs_m / (4.0 * m0.sqrt());
            components.iter_mut().for_each(|c| c.amplitude_m *= scale);
        }
        Ok(Self::of(components, config.heading_deg))
    }

    /// Its wave components: (ω rad/s, amplitude m, phase rad), each
    /// elevation a cos(ω t + ε − k·x) along the direction of travel.
    pub fn waves(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.components.iter().map(|c| (c.omega, c.amplitude_m, c.phase_rad))
    }

    /// The waves' direction of travel in the world, rad.
    pub fn travel_rad(&self) -> f64 {
        self.heading_rad
    }

    /// The sea of these components along `heading_deg`.
    fn of(components: Vec<Component>, heading_deg: f64) -> Self {
        let omega_max = components.iter().map(|c| c.omega).fold(0.0, f64::max);
        Self {
            knots: super::knots::Knots::for_max_frequency(omega_max),
            lanes: Lanes::pack(&components),
            components,
            heading_rad: heading_deg.to_radians(),
            config: None,
        }
    }

    /// The sea of `config` on its vessel (the default sea's table, or the
    /// vessel `[vessel.rao]` names), which knows its config. A named vessel's
    /// table is refused where it does not hold the sea's peak period or
    /// heading; the default table serves every sea the limits allow, its
    /// end values beyond its frequencies, as it always has.
    pub fn from_config(config: &IrregularConfig) -> Result<Self, RaoError> {
        let table = match &config.rao {
            None => RaoTable::builtin(),
            Some(file) => {
                let table = file.load()?;
                table.check_covers(TAU / config.tp_s, config.heading_deg)?;
                table
            }
        };
        let mut sea = Self::new(config, &table)?;
        sea.config = Some(config.clone());
        Ok(sea)
    }

    /// One regular wave, a cos(ωt) at the world origin (the pedestal at
    /// rest), travelling along `heading_deg`, and the vessel's response to it.
    pub fn regular_wave(amplitude_m: f64, omega_rad_s: f64, heading_deg: f64, rao: &RaoTable) -> Self {
        let wave = Component::new(omega_rad_s, amplitude_m, 0.0, rao, heading_deg);
        Self::of(vec![wave], heading_deg)
    }

    /// Significant wave height of the discrete spectrum, 4 √m0, m.
    pub fn discrete_hs_m(&self) -> f64 {
        4.0 * self
            .components
            .iter()
            .map(|c| c.amplitude_m.powi(2) / 2.0)
            .sum::<f64>()
            .sqrt()
    }
}

impl VesselMotion for IrregularSea {
    fn config(&self) -> Option<super::VesselConfig> {
        self.config.clone().map(super::VesselConfig::Irregular)
    }

    /// Interpolated between exact knots (see `knots.rs`: within 1e-7 of
    /// the exact sum's acceleration, tested).
    fn state(&self, t_s: f64) -> VesselState {
        let (v, r, a) = self.knots.motion(t_s, |t| sum_components(&self.lanes, t));
        VesselState::from_dofs(v, r, a)
    }

    fn wave_elevation_m(&self, t_s: f64, x_m: f64, y_m: f64) -> f64 {
        let (sb, cb) = self.heading_rad.sin_cos();
        let along = x_m * cb + y_m * sb;
        self.components
            .iter()
            .map(|c| c.amplitude_m * (c.omega * t_s + c.phase_rad - c.wavenumber * along).cos())
            .sum()
    }

    /// Separable: cos(θ − k·(x cos β + y sin β)) = Re(e^{iθ} e^{−ik x cos β} e^{−ik y sin β}),
    /// so one sine and cosine per component per row and per column, then a
    /// multiply-add per component per point (instead of a cosine).
    fn wave_elevation_grid_m(&self, t_s: f64, xs: &[f64], ys: &[f64]) -> Vec<f64> {
        let (sb, cb) = self.heading_rad.sin_cos();
        let nc = self.components.len();
        // per column i and component c: a e^{iθ} e^{−ik x cos β}
        let mut p = vec![(0.0, 0.0); xs.len() * nc];
        for (i, x) in xs.iter().enumerate() {
            for (k, c) in self.components.iter().enumerate() {
                let (s, co) = (c.omega * t_s + c.phase_rad - c.wavenumber * x * cb).sin_cos();
                p[i * nc + k] = (c.amplitude_m * co, c.amplitude_m * s);
            }
        }
        // per row j: e^{−ik y sin β}
        let mut q = vec![(0.0, 0.0); ys.len() * nc];
        for (j, y) in ys.iter().enumerate() {
            for (k, c) in self.components.iter().enumerate() {
                let (s, co) = (-c.wavenumber * y * sb).sin_cos();
                q[j * nc + k] = (co, s);
            }
        }
        let mut out = Vec::with_capacity(xs.len() * ys.len());
        for j in 0..ys.len() {
            let row = &q[j * nc..(j + 1) * nc];
            for i in 0..xs.len() {
                let col = &p[i * nc..(i + 1) * nc];
                out.push(col.iter().zip(row).map(|(a, b)| a.0 * b.0 - a.1 * b.1).sum());
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sea() -> IrregularSea {
        IrregularSea::new(&IrregularConfig::new(2.5, 8.0), &RaoTable::builtin()).expect("builds")
    }

    #[test]
    fn the_interpolated_motion_is_within_its_bound_of_the_exact_sum() {
        // an hour of three seas, the shortest with the fastest components:
        // every DOF's position within 1e-12 of its amplitude scale (Σ a ω^n |H|
        // over the components), its rate within 1e-9 and its acceleration
        // within 1e-7 (measured: 3e-13, 5e-11 and 9e-9 at worst)
        for (hs, tp) in [(2.5, 8.0), (1.0, 4.0), (4.0, 14.0)] {
            let sea = IrregularSea::new(&IrregularConfig::new(hs, tp), &RaoTable::builtin()).expect("builds");
            let scale = |n: i32| -> Dof6 {
                std::array::from_fn(|j| {
                    sea.components
                        .iter()
                        .map(|c| c.amplitude_m * c.omega.powi(n) * libm::hypot(c.response[j].0, c.response[j].1))
                        .sum::<f64>()
                })
            };
            let (sp, sr, sa) = (scale(0), scale(1), scale(2));
            let mut worst = [0.0f64; 3];
            for i in 0..20_000 {
                let t = i as f64 * 0.1801 + 1e-3 * (i % 7) as f64;
                let got = sea.knots.motion(t, |t| sum_components(&sea.lanes, t));
                let want = sum_components(&sea.lanes, t);
                for j in 0..6 {
                    worst[0] = worst[0].max((got.0[j] - want.0[j]).abs() / sp[j]);
                    worst[1] = worst[1].max((got.1[j] - want.1[j]).abs() / sr[j]);
                    worst[2] = worst[2].max((got.2[j] - want.2[j]).abs() / sa[j]);
                }
            }
            eprintln!("Hs {hs} Tp {tp}: worst relative errors {worst:?}");
            assert!(
                worst[0] < 1e-12 && worst[1] < 1e-9 && worst[2] < 1e-7,
                "Hs {hs} Tp {tp}: relative errors {worst:?}"
            );
        }
    }

    #[test]
    fn every_lane_width_gives_the_same_bits() {
        // the dispatcher's path (AVX where the CPU has it) against the plain one
        let sea = sea();
        for i in 0..500 {
            let t = i as f64 * 0.731 + 1e-3;
            assert_eq!(
                sum_components(&sea.lanes, t),
                sum_components_lanes(&sea.lanes, t),
                "at t = {t} s"
            );
        }
    }

    #[test]
    fn the_lanes_sum_what_the_components_say() {
        // component by component with libm's sin and cos, in plain order
        let sea = sea();
        assert_eq!(sea.lanes.len(), sea.components.len().div_ceil(LANES));
        for i in 0..200 {
            let t = i as f64 * 7.3;
            let (v, r, a) = sum_components(&sea.lanes, t);
            let mut want = ([0.0; 6], [0.0; 6], [0.0; 6]);
            for c in &sea.components {
                let (s, co) = libm::sincos(c.omega * t + c.phase_rad);
                for j in 0..6 {
                    let (hr, hi) = c.response[j];
                    want.0[j] += c.amplitude_m * (hr * co - hi * s);
                    want.1[j] += c.amplitude_m * c.omega * (-hr * s - hi * co);
                    want.2[j] -= c.amplitude_m * c.omega * c.omega * (hr * co - hi * s);
                }
            }
            for j in 0..6 {
                for (got, want, what) in [
                    (v[j], want.0[j], "position"),
                    (r[j], want.1[j], "rate"),
                    (a[j], want.2[j], "acceleration"),
                ] {
                    assert!(
                        (got - want).abs() < 1e-12,
                        "{what} of DOF {j} at t = {t}: {got} vs {want}"
                    );
                }
            }
        }
    }
}
