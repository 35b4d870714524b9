//! `assets/vessel/station.toml`: the vessel's slow-motion hull, its windage
//! and its DP, read and checked.

use crate::config::validate::{Checker, Invalid};
use serde::{Deserialize, Serialize};

pub const STATION_TOML: &str = include_str!("../../../assets/vessel/station.toml");
const STATION_FILE: &str = "assets/vessel/station.toml";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullParams {
    pub length_m: f64,
    pub beam_m: f64,
    pub draught_m: f64,
    pub surge_added_mass_fraction: f64,
    pub cross_flow_drag: f64,
    pub surge_drag: f64,
    /// Surge, sway, yaw, s.
    pub linear_damping_time_s: [f64; 3],
    pub drift_reflection: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindParams {
    pub air_density_kg_m3: f64,
    pub reference_height_m: f64,
    pub frontal_area_m2: f64,
    pub lateral_area_m2: f64,
    pub surge_coefficient: f64,
    pub sway_coefficient: f64,
    pub lateral_centre_x_m: f64,
    pub gust_components: usize,
    pub gust_band_hz: [f64; 2],
    pub gangway_area_m2: f64,
    pub gangway_drag: f64,
    /// Prealarm, alarm, action, m/s.
    pub gangway_limits_m_s: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DpParams {
    pub cycle_s: f64,
    /// Surge, sway, yaw, s.
    pub natural_period_s: [f64; 3],
    pub damping_ratio: f64,
    pub integral_time_s: f64,
    /// Surge N, sway N, yaw N·m.
    pub thrust_max: [f64; 3],
    pub wind_feedforward: bool,
    pub wind_filter_s: f64,
    pub reference_noise_m: f64,
    pub reference_noise_time_s: f64,
    pub footprint_yellow_m: f64,
    pub footprint_red_m: f64,
    pub reference_jump_m: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationParams {
    pub hull: HullParams,
    pub wind: WindParams,
    pub dp: DpParams,
}

/// Why a station file was refused.
pub type StationParamsError = crate::config::validate::DataError;

impl StationParams {
    /// The built-in vessel's (tested to load).
    pub fn builtin() -> Self {
        Self::from_toml(STATION_TOML, STATION_FILE).expect("the built-in station file is valid (tested)")
    }

    pub fn from_toml(text: &str, file: &str) -> Result<Self, StationParamsError> {
        crate::config::validate::parse_checked(text, file, Self::validate)
    }

    /// Each table's rules, the first failure named by its key.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.hull.validate()?;
        self.wind.validate(self.hull.length_m)?;
        self.dp.validate()
    }
}

impl HullParams {
    fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("hull");
        c.within("length_m", self.length_m, 5.0, 500.0, "m");
        c.within("beam_m", self.beam_m, 1.0, 100.0, "m");
        c.within("draught_m", self.draught_m, 0.5, 30.0, "m");
        c.within(
            "surge_added_mass_fraction",
            self.surge_added_mass_fraction,
            0.0,
            0.5,
            "",
        );
        c.within("cross_flow_drag", self.cross_flow_drag, 0.0, 3.0, "");
        c.within("surge_drag", self.surge_drag, 0.0, 3.0, "");
        for (i, t) in self.linear_damping_time_s.iter().enumerate() {
            c.within(&format!("linear_damping_time_s[{i}]"), *t, 1.0, 1e5, "s");
        }
        c.within("drift_reflection", self.drift_reflection, 0.0, 1.0, "");
        c.finish()
    }
}

impl WindParams {
    /// `length_m`: the hull's, which bounds the windage's centre.
    fn validate(&self, length_m: f64) -> Result<(), Invalid> {
        let mut c = Checker::new("wind");
        c.within("air_density_kg_m3", self.air_density_kg_m3, 0.5, 2.0, "kg/m³");
        c.within("reference_height_m", self.reference_height_m, 1.0, 200.0, "m");
        c.within("frontal_area_m2", self.frontal_area_m2, 0.0, 1e5, "m²");
        c.within("lateral_area_m2", self.lateral_area_m2, 0.0, 1e5, "m²");
        c.within("surge_coefficient", self.surge_coefficient, 0.0, 3.0, "");
        c.within("sway_coefficient", self.sway_coefficient, 0.0, 3.0, "");
        c.within("lateral_centre_x_m", self.lateral_centre_x_m, -length_m, length_m, "m");
        c.check_shown(
            "gust_components",
            self.gust_components,
            (1..=1000).contains(&self.gust_components),
            "must be in [1, 1000]",
        );
        let [lo, hi] = self.gust_band_hz;
        c.check(
            "gust_band_hz",
            lo,
            lo > 0.0 && hi > lo && hi <= 10.0,
            "must be [lo, hi] with 0 < lo < hi ≤ 10 Hz",
        );
        c.within("gangway_area_m2", self.gangway_area_m2, 0.0, 1000.0, "m²");
        c.within("gangway_drag", self.gangway_drag, 0.0, 3.0, "");
        let [p, a, x] = self.gangway_limits_m_s;
        c.check(
            "gangway_limits_m_s",
            p,
            p > 0.0 && a > p && x > a && x <= 60.0,
            "must be [prealarm, alarm, action], rising, above 0 and at most 60 m/s",
        );
        c.finish()
    }
}

impl DpParams {
    fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("dp");
        c.within("cycle_s", self.cycle_s, 0.01, 2.0, "s");
        for (i, t) in self.natural_period_s.iter().enumerate() {
            c.within(&format!("natural_period_s[{i}]"), *t, 5.0, 2000.0, "s");
        }
        c.within("damping_ratio", self.damping_ratio, 0.1, 3.0, "");
        c.within("integral_time_s", self.integral_time_s, 1.0, 1e5, "s");
        for (i, t) in self.thrust_max.iter().enumerate() {
            c.within(&format!("thrust_max[{i}]"), *t, 0.0, 1e9, "");
        }
        c.within("wind_filter_s", self.wind_filter_s, 0.0, 600.0, "s");
        c.within("reference_noise_m", self.reference_noise_m, 0.0, 10.0, "m");
        c.within("reference_noise_time_s", self.reference_noise_time_s, 0.1, 1e4, "s");
        c.within("footprint_yellow_m", self.footprint_yellow_m, 0.0, 100.0, "m");
        c.check(
            "footprint_red_m",
            self.footprint_red_m,
            self.footprint_red_m > self.footprint_yellow_m && self.footprint_red_m <= 100.0,
            "must be above footprint_yellow_m, at most 100 m",
        );
        c.within("reference_jump_m", self.reference_jump_m, 0.0, 100.0, "m");
        c.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_file_loads_and_a_bad_value_is_named() {
        let p = StationParams::builtin();
        assert_eq!(p.dp.cycle_s, 0.25);
        let bad = STATION_TOML.replace("footprint_red_m = 3.0", "footprint_red_m = 1.0");
        let e = StationParams::from_toml(&bad, "s.toml").unwrap_err().to_string();
        assert!(e.contains("s.toml") && e.contains("dp.footprint_red_m"), "{e}");
        let unknown = STATION_TOML.replace("[dp]\n", "[dp]\nthrusters = 4\n");
        let e = StationParams::from_toml(&unknown, "s.toml").unwrap_err().to_string();
        assert!(e.contains("thrusters"), "{e}");
    }
}
