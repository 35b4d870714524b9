//! Station keeping: the vessel's slow motion in surge, sway and yaw beside
//! the waves' motion that the RAOs give (the two-time-scale ship model),
//! under the wind, the current and the wave drift (mean and slowly varying),
//! held by its DP.
//!
//! The slow motion is integrated on the DP's own cycle (RK4, thrust held
//! over a cycle), so it is the same whatever the gangway's step; between two
//! cycles the pose is the cubic through their positions and velocities. The
//! wave-frequency motion rides on it: the base frame is carried by the slow
//! pose, turned about the ship's origin.

pub mod dp;
mod hull_loads;
pub mod params;
mod pose;
pub mod wind;

pub use dp::{DpFaults, DpStatus};
pub use params::{StationParams, STATION_TOML};

use crate::config::validate::{Checker, Invalid};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A scenario's `[station]`: the weather and whether the DP holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationConfig {
    /// The DP holds station (false: the vessel drifts with the weather).
    #[serde(default = "yes")]
    pub dp: bool,
    /// One-hour mean wind at the reference height, m/s, and where it comes
    /// from, deg off the bow (positive to port: 0 from ahead, 90 from port).
    #[serde(default)]
    pub wind_m_s: f64,
    #[serde(default)]
    pub wind_from_deg: f64,
    /// A uniform current, m/s, and where it comes from, deg off the bow.
    #[serde(default)]
    pub current_m_s: f64,
    #[serde(default)]
    pub current_from_deg: f64,
    /// Seed of the gusts and of the position reference's noise.
    #[serde(default)]
    pub seed: u64,
}

fn yes() -> bool {
    true
}

impl StationConfig {
    pub fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("station");
        c.within("wind_m_s", self.wind_m_s, 0.0, 40.0, "m/s");
        crate::config::limits::HEADING_DEG.check(&mut c, "wind_from_deg", self.wind_from_deg);
        c.within("current_m_s", self.current_m_s, 0.0, 3.0, "m/s");
        crate::config::limits::HEADING_DEG.check(&mut c, "current_from_deg", self.current_from_deg);
        c.finish()
    }
}

/// The slow pose at one cycle: the ship's origin (x, y, m) and heading
/// (rad) in the world, and their rates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Knot {
    t_s: f64,
    eta: [f64; 3],
    eta_dot: [f64; 3],
}

/// What changes as the station keeping runs (a checkpoint's part).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationState {
    /// Cycles taken.
    cycles: u64,
    /// Position and heading in the world; velocities in the vessel's axes.
    eta: [f64; 3],
    nu: [f64; 3],
    integral: [f64; 3],
    /// The anemometer's speed through the feed-forward's filter, m/s.
    wind_filtered_m_s: f64,
    /// The position reference's noise (x, y), m, and its generator.
    noise_m: [f64; 2],
    rng: ChaCha8Rng,
    /// The thrust commanded over the current cycle (surge N, sway N, yaw N·m).
    thrust: [f64; 3],
    faults: DpFaults,
    /// From the last cycle at or before the plant's time to the first at or
    /// after the end of its step.
    knots: Vec<Knot>,
}

/// A heading's sine and cosine: what turns a vector in the vessel's axes
/// into the world's (x, y) and back.
#[derive(Debug, Clone, Copy)]
struct Turn {
    s: f64,
    c: f64,
}

impl Turn {
    fn of(heading_rad: f64) -> Self {
        Self {
            s: libm::sin(heading_rad),
            c: libm::cos(heading_rad),
        }
    }

    fn to_world(self, v: [f64; 2]) -> [f64; 2] {
        [self.c * v[0] - self.s * v[1], self.s * v[0] + self.c * v[1]]
    }

    fn to_body(self, v: [f64; 2]) -> [f64; 2] {
        [self.c * v[0] + self.s * v[1], -self.s * v[0] + self.c * v[1]]
    }

    /// η̇ = R(ψ) ν: the world rates of (x, y, ψ) for the velocities ν in the
    /// vessel's axes.
    fn eta_dot(self, nu: [f64; 3]) -> [f64; 3] {
        let [x, y] = self.to_world([nu[0], nu[1]]);
        [x, y, nu[2]]
    }
}

/// The running station keeping of one vessel.
#[derive(Debug, Clone)]
pub struct Station {
    params: Arc<StationParams>,
    config: StationConfig,
    /// Slow-motion inertia and linear damping per axis.
    inertia: [f64; 3],
    linear_damping: [f64; 3],
    gains: dp::Gains,
    rho_kg_m3: f64,
    /// The ship's origin in the world at rest (x, y), m: the point the slow
    /// heading turns the base frame about.
    pivot_m: [f64; 2],
    /// The wave drift, mean and slowly varying, of the sea's own waves.
    drift: hull_loads::WaveDrift,
    gust: wind::Gust,
    state: StationState,
}

/// What the panels show of the station keeping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DpView {
    pub status: DpStatus,
    /// The ship's distance from its set point, m.
    pub offset_m: f64,
    /// The wind at the reference height now, m/s.
    pub wind_m_s: f64,
    /// The largest axis's thrust over its capacity (0 to 1).
    pub thrust_fraction: f64,
}

/// The wind at one instant: what a wind sock shows.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WindSample {
    /// At the reference height, mean and gust, m/s (≥ 0).
    pub speed_m_s: f64,
    /// The direction it comes from in the world, from +x towards +y, rad.
    pub from_rad: f64,
}

impl WindSample {
    /// The horizontal unit vector the wind blows towards, world (x, y).
    pub fn towards_in_world(&self) -> [f64; 2] {
        [-libm::cos(self.from_rad), -libm::sin(self.from_rad)]
    }
}

/// The vessel's mass properties the slow motion needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hull {
    pub mass_kg: f64,
    pub yaw_inertia_kg_m2: f64,
    pub water_density_kg_m3: f64,
    /// The base frame's place in the ship's axes (x, y), m.
    pub pedestal_m: [f64; 2],
}

impl Hull {
    /// The built-in vessel's.
    pub fn builtin() -> Self {
        let s = crate::plant::vessel::ship::Ship::builtin().spec;
        let mass_kg = s.displacement_t * 1000.0;
        Self {
            mass_kg,
            yaw_inertia_kg_m2: mass_kg * s.radii_of_gyration_m[2] * s.radii_of_gyration_m[2],
            water_density_kg_m3: s.water_density_kg_m3,
            pedestal_m: [s.pedestal_m[0], s.pedestal_m[1]],
        }
    }
}

impl Station {
    /// The station keeping at t = 0, on station; `sea` is the sea whose
    /// waves drift the hull (`None`: no wave drift).
    pub fn new(
        params: Arc<StationParams>,
        config: StationConfig,
        hull: Hull,
        sea: Option<&crate::plant::vessel::IrregularSea>,
    ) -> Self {
        let rho = hull.water_density_kg_m3;
        let inertia = hull_loads::inertia(&params.hull, hull.mass_kg, hull.yaw_inertia_kg_m2, rho);
        let linear_damping = std::array::from_fn(|i| inertia[i] / params.hull.linear_damping_time_s[i]);
        let gains = dp::Gains::new(&params.dp, inertia, linear_damping);
        let drift = sea.map_or_else(hull_loads::WaveDrift::default, |sea| {
            hull_loads::WaveDrift::new(&params.hull, rho, sea.travel_rad(), sea.waves())
        });
        let gust = wind::Gust::new(config.wind_m_s, &params.wind, config.seed);
        let state = StationState {
            cycles: 0,
            eta: [0.0; 3],
            nu: [0.0; 3],
            integral: [0.0; 3],
            wind_filtered_m_s: config.wind_m_s + gust.at(0.0),
            noise_m: [0.0; 2],
            rng: ChaCha8Rng::seed_from_u64(config.seed ^ 0x0064_706e_6f69_7365),
            thrust: [0.0; 3],
            faults: DpFaults::default(),
            knots: vec![Knot {
                t_s: 0.0,
                eta: [0.0; 3],
                eta_dot: [0.0; 3],
            }],
        };
        let mut s = Self {
            params,
            config,
            inertia,
            linear_damping,
            gains,
            rho_kg_m3: rho,
            pivot_m: [-hull.pedestal_m[0], -hull.pedestal_m[1]],
            drift,
            gust,
            state,
        };
        s.settle();
        s
    }

    /// Starts the DP settled on station, as an operation starts: its
    /// integral holds the steady loads the feed-forward does not (the
    /// current, the mean drift, the mean wind without feed-forward), so the
    /// first minutes are no start-up transient.
    fn settle(&mut self) {
        if !self.config.dp {
            return;
        }
        let p = &self.params;
        let (_, nu_dot) = self.rates_in(self.config.wind_m_s, self.drift.mean(), [0.0; 3], [0.0; 3], [0.0; 3]);
        let mut steady: [f64; 3] = std::array::from_fn(|i| nu_dot[i] * self.inertia[i]);
        if p.dp.wind_feedforward {
            let w = wind::load(&p.wind, self.config.wind_m_s, self.config.wind_from_deg.to_radians());
            for i in 0..3 {
                steady[i] -= w[i];
            }
        }
        for i in 0..3 {
            // −Ki I = −steady: the integral's thrust balances it
            if self.gains.ki[i] > 0.0 {
                let limit = p.dp.thrust_max[i];
                self.state.integral[i] = steady[i].clamp(-limit, limit) / self.gains.ki[i];
            }
        }
    }

    pub fn config(&self) -> &StationConfig {
        &self.config
    }

    pub fn params(&self) -> &StationParams {
        &self.params
    }

    pub fn state(&self) -> &StationState {
        &self.state
    }

    /// Takes a checkpoint's state (of a station of the same config).
    pub fn restore(&mut self, state: StationState) {
        self.state = state;
    }

    pub fn faults(&self) -> &DpFaults {
        &self.state.faults
    }

    /// The instructor's faults, from the next cycle on.
    pub fn set_faults(&mut self, faults: DpFaults) {
        self.state.faults = faults;
    }

    /// The wind at the reference height at `t_s`, m/s (mean and gust).
    pub fn wind_m_s(&self, t_s: f64) -> f64 {
        (self.config.wind_m_s + self.gust.at(t_s)).max(0.0)
    }

    /// The wind at `t_s` as the scene shows it: its speed at the reference
    /// height (mean and gust) and the world direction it comes from.
    pub fn wind_at(&self, t_s: f64) -> WindSample {
        WindSample {
            speed_m_s: self.wind_m_s(t_s),
            from_rad: self.config.wind_from_deg.to_radians(),
        }
    }

    /// The wind's drag on the gangway at `t_s`, as the equivalent force at
    /// its tip in the world (x, y, N), for a boom pointing `boom_rad` in the
    /// world (the vessel's heading plus the slew).
    pub fn gangway_wind_on_tip_n(&self, t_s: f64, boom_rad: f64) -> [f64; 2] {
        // the wind's direction is the world's: the scenario gives it off the
        // bow at the set point
        wind::on_gangway_tip(
            &self.params.wind,
            self.wind_m_s(t_s),
            self.config.wind_from_deg.to_radians(),
            boom_rad,
        )
    }

    /// The thrust commanded now (surge N, sway N, yaw N·m).
    pub fn thrust(&self) -> [f64; 3] {
        self.state.thrust
    }

    /// The ship's origin (x, y, m) and heading (rad) in the world at the
    /// last DP cycle (its set point is the origin and 0).
    pub fn pose(&self) -> [f64; 3] {
        self.state.eta
    }

    /// The ship's distance from its set point at the last DP cycle, m.
    pub fn offset_m(&self) -> f64 {
        libm::hypot(self.state.eta[0], self.state.eta[1])
    }

    /// The offset the DP senses (through its position reference), m.
    pub fn sensed_offset_m(&self) -> f64 {
        let [x, y] = self.sensed_xy();
        libm::hypot(x, y)
    }

    fn sensed_xy(&self) -> [f64; 2] {
        let s = &self.state;
        [
            s.eta[0] + s.noise_m[0] + s.faults.reference_offset_m[0],
            s.eta[1] + s.noise_m[1] + s.faults.reference_offset_m[1],
        ]
    }

    /// The panels' view at `t_s`.
    pub fn view(&self, t_s: f64) -> DpView {
        let max = &self.params.dp.thrust_max;
        DpView {
            status: self.status(),
            offset_m: self.offset_m(),
            wind_m_s: self.wind_m_s(t_s),
            thrust_fraction: (0..3)
                .map(|i| {
                    if max[i] > 0.0 {
                        self.state.thrust[i].abs() / max[i]
                    } else {
                        0.0
                    }
                })
                .fold(0.0, f64::max),
        }
    }

    pub fn status(&self) -> DpStatus {
        dp::status(&self.params.dp, self.sensed_offset_m(), &self.state.faults)
    }

    /// The rates of (η, ν) at `t_s`: [`Self::rates_in`] the wind and the
    /// wave drift then.
    fn rates(&self, t_s: f64, eta: [f64; 3], nu: [f64; 3], thrust: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        self.rates_in(self.wind_m_s(t_s), self.drift.at(t_s), eta, nu, thrust)
    }

    /// The slow pose's environment and hull loads in a wind of `wind_m_s`
    /// and a wave drift of `drift_n` (world x, y, N), plus `thrust`, in the
    /// vessel's axes, and the resulting rates of (η, ν).
    fn rates_in(
        &self,
        wind_m_s: f64,
        drift_n: [f64; 2],
        eta: [f64; 3],
        nu: [f64; 3],
        thrust: [f64; 3],
    ) -> ([f64; 3], [f64; 3]) {
        let psi = eta[2];
        let turn = Turn::of(psi);
        // the current in the vessel's axes, and the hull's speed through the water
        let from_c = self.config.current_from_deg.to_radians();
        let vc = [
            -self.config.current_m_s * libm::cos(from_c),
            -self.config.current_m_s * libm::sin(from_c),
        ];
        let vc_body = turn.to_body(vc);
        let rel = [nu[0] - vc_body[0], nu[1] - vc_body[1], nu[2]];
        let drag = hull_loads::drag(&self.params.hull, self.rho_kg_m3, rel);
        let wind = wind::load(
            &self.params.wind,
            wind_m_s,
            self.config.wind_from_deg.to_radians() - psi,
        );
        let [dx, dy] = turn.to_body(drift_n);
        let drift = [dx, dy, 0.0];
        // the linear damping stands for the wave-drift damping and acts on the
        // speed over the ground; the current's load is the quadratic drag's
        let nu_dot = std::array::from_fn(|i| {
            (thrust[i] + drag[i] - self.linear_damping[i] * nu[i] + wind[i] + drift[i]) / self.inertia[i]
        });
        (turn.eta_dot(nu), nu_dot)
    }

    /// One DP cycle: the controller's thrust from what it senses, held over
    /// the cycle while RK4 carries the slow motion to its end.
    fn cycle(&mut self) {
        let params = self.params.clone();
        let p = &params.dp;
        let h = p.cycle_s;
        let t0 = self.state.cycles as f64 * h;
        let thrust = self.controller_thrust(t0);
        self.state.thrust = thrust;
        let (eta, nu) = (self.state.eta, self.state.nu);
        let add = |a: [f64; 3], b: [f64; 3], k: f64| -> [f64; 3] { std::array::from_fn(|i| a[i] + k * b[i]) };
        let (e1, n1) = self.rates(t0, eta, nu, thrust);
        let (e2, n2) = self.rates(t0 + h / 2.0, add(eta, e1, h / 2.0), add(nu, n1, h / 2.0), thrust);
        let (e3, n3) = self.rates(t0 + h / 2.0, add(eta, e2, h / 2.0), add(nu, n2, h / 2.0), thrust);
        let (e4, n4) = self.rates(t0 + h, add(eta, e3, h), add(nu, n3, h), thrust);
        let step = |x: [f64; 3], k1: [f64; 3], k2: [f64; 3], k3: [f64; 3], k4: [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        };
        self.state.eta = step(eta, e1, e2, e3, e4);
        self.state.nu = step(nu, n1, n2, n3, n4);
        self.state.cycles += 1;
        // the position reference's noise, first-order Gauss-Markov
        let decay = libm::exp(-h / p.reference_noise_time_s);
        let kick = p.reference_noise_m * libm::sqrt(1.0 - decay * decay);
        for i in 0..2 {
            let n = crate::math::random::gaussian(&mut self.state.rng);
            self.state.noise_m[i] = decay * self.state.noise_m[i] + kick * n;
        }
        let (eta, nu) = (self.state.eta, self.state.nu);
        self.state.knots.push(Knot {
            t_s: self.state.cycles as f64 * h,
            eta,
            eta_dot: Turn::of(eta[2]).eta_dot(nu),
        });
    }

    /// The thrust the DP (or a fault) gives over the cycle from `t0_s`.
    fn controller_thrust(&mut self, t0_s: f64) -> [f64; 3] {
        let params = self.params.clone();
        let p = &params.dp;
        let f = self.state.faults;
        let u = self.wind_m_s(t0_s);
        let alpha = if p.wind_filter_s > 0.0 {
            1.0 - libm::exp(-p.cycle_s / p.wind_filter_s)
        } else {
            1.0
        };
        self.state.wind_filtered_m_s += alpha * (u - self.state.wind_filtered_m_s);
        if f.thrust_lost {
            return [0.0; 3];
        }
        if f.drive_off {
            return dp::drive_off(p);
        }
        if !self.config.dp {
            return [0.0; 3];
        }
        let psi = self.state.eta[2];
        let [x, y] = Turn::of(psi).to_body(self.sensed_xy());
        let error = [x, y, psi];
        let ff = if p.wind_feedforward {
            let w = wind::load(
                &self.params.wind,
                self.state.wind_filtered_m_s,
                self.config.wind_from_deg.to_radians() - psi,
            );
            [-w[0], -w[1], -w[2]]
        } else {
            [0.0; 3]
        };
        let (thrust, limited) = dp::command(&self.gains, p, error, self.state.nu, self.state.integral, ff);
        for i in 0..3 {
            // the integral holds while its axis is at the limit (no wind-up)
            if !limited[i] {
                self.state.integral[i] += error[i] * p.cycle_s;
            }
        }
        thrust
    }

    /// Takes cycles until the slow pose is known to `t_s`, and lets go of
    /// those before `keep_from_s` (the plant's time).
    pub fn advance(&mut self, keep_from_s: f64, t_s: f64) {
        while self.state.knots.last().is_some_and(|k| k.t_s < t_s) {
            self.cycle();
        }
        let k = &mut self.state.knots;
        let first_kept = k.iter().rposition(|n| n.t_s <= keep_from_s).unwrap_or(0);
        if first_kept > 0 {
            k.drain(..first_kept);
        }
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
