//! The sweep file: the axes (Hs, Tp, heading, seeds), the set-up every case
//! shares (mode, preset, tip load, duration) and the workability criteria.

use crate::config::limits;
use crate::config::validate::{read_text, Checker, Invalid};
use crate::drive::scenario::DURATION_MAX_S;
use crate::output::trace::SETTLE_S;
use crate::plant::vessel::{IrregularConfig, SEA_LIMITS};
use serde::{Deserialize, Serialize};

/// Why a sweep file was refused.
pub type SpecError = crate::config::validate::DataError;

/// What the gangway does in every case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepMode {
    /// AMC clear of the platform: the tip held still in the world.
    Amc,
    /// Bumper mode on the platform at the force target.
    Bumper,
}

/// When a case is workable.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Criteria {
    /// The tip's largest distance from its target after the settling time, m.
    pub max_tip_excursion_m: f64,
    /// Bumper mode: the contact force within ±this fraction of F_d after settling.
    #[serde(default = "default_force_band")]
    pub force_band_fraction: f64,
    /// The largest stroke usage of the luff and the telescope (0 at mid-stroke,
    /// 1 at an end stop).
    #[serde(default = "default_stroke")]
    pub max_stroke_usage: f64,
    /// No condition at alarm level after the settling time: neither the
    /// machine's alarms nor the safety system's conditions (the sea state,
    /// the strokes, the force, the fault detectors), counted when active at
    /// any step after it, whenever raised.
    #[serde(default = "yes")]
    pub no_alarm: bool,
    /// The largest share of the settled time the light may be yellow
    /// (prealarm: finish crossing, no new crossings). A red light (alarm,
    /// lift-off or E-stop) after the settling time always fails a case.
    #[serde(default = "default_prealarm_fraction")]
    pub max_prealarm_fraction: f64,
}

/// A crossing takes a minute or two, and a yellow light stops new ones: a
/// tenth of the time yellow is a working window with interruptions, more
/// is not one.
fn default_prealarm_fraction() -> f64 {
    0.1
}

fn default_force_band() -> f64 {
    0.25
}
fn default_stroke() -> f64 {
    0.9
}
fn yes() -> bool {
    true
}

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub name: String,
    pub mode: SweepMode,
    /// Controller preset (default: the parameter file's).
    #[serde(default)]
    pub preset: Option<String>,
    pub duration_s: f64,
    #[serde(default)]
    pub tip_mass_kg: f64,
    /// Bumper-mode force target, N (default: the parameter file's).
    #[serde(default)]
    pub force_target_n: Option<f64>,
    pub hs_m: Vec<f64>,
    pub tp_s: Vec<f64>,
    pub heading_deg: Vec<f64>,
    pub seeds: Vec<u64>,
    /// JONSWAP peak enhancement γ of every case (default 3.3).
    #[serde(default)]
    pub gamma: Option<f64>,
    /// The vessel's RAOs (`[vessel]`, as a scenario's `[vessel.rao]`;
    /// default: the default sea's table).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vessel: Option<crate::plant::vessel::RaoFileConfig>,
    /// `limits`: find each limiting Hs by search along the Hs axis;
    /// `grid` (the default): run every case.
    #[serde(default, skip_serializing_if = "Search::is_grid")]
    pub search: Search,
    /// The vessel on DP in this wind and current in every case (`[station]`,
    /// as a scenario's; its seed is each case's); absent: no station keeping.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station: Option<crate::plant::station::StationConfig>,
    pub criteria: Criteria,
}

/// How a sweep answers: every case of its grid, or the limits by search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Search {
    #[default]
    Grid,
    Limits,
}

impl Search {
    pub fn is_grid(&self) -> bool {
        *self == Search::Grid
    }
}

/// The built-in sweep files: (name, TOML).
pub const BUILTIN: [(&str, &str); 2] = [
    ("standard", include_str!("../../../assets/sweeps/standard.toml")),
    ("standard-sov", include_str!("../../../assets/sweeps/standard-sov.toml")),
];

impl SweepSpec {
    /// A built-in name or a path.
    pub fn load(name_or_path: &str) -> Result<(Self, String), SpecError> {
        if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            let spec = Self::from_toml(text, &format!("assets/sweeps/{name}.toml"))?;
            return Ok((spec, text.to_string()));
        }
        let path = std::path::Path::new(name_or_path);
        let text = read_text(path, "sweep file")?;
        let mut spec = Self::from_toml(&text, name_or_path)?;
        // a vessel's RAO file is named from the sweep file's folder
        if let Some(vessel) = spec.vessel.as_mut() {
            vessel.resolve_from(path.parent().unwrap_or(std::path::Path::new(".")));
        }
        Ok((spec, text))
    }

    pub fn from_toml(text: &str, file: &str) -> Result<Self, SpecError> {
        crate::config::validate::parse_checked(text, file, SweepSpec::validate)
    }

    fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("");
        c.check_shown("name", &self.name, !self.name.trim().is_empty(), "must not be empty");
        c.check(
            "duration_s",
            self.duration_s,
            self.duration_s > SETTLE_S && self.duration_s <= DURATION_MAX_S,
            format!("must be in ({SETTLE_S}, {DURATION_MAX_S}] s (the figures start after {SETTLE_S} s)"),
        );
        limits::TIP_MASS_KG.check(&mut c, "tip_mass_kg", self.tip_mass_kg);
        if let Some(s) = &self.station {
            c.nested(s.validate());
        }
        if let Some(f) = self.force_target_n {
            limits::FORCE_TARGET_N.check(&mut c, "force_target_n", f);
        }
        for (key, n) in [
            ("hs_m", self.hs_m.len()),
            ("tp_s", self.tp_s.len()),
            ("heading_deg", self.heading_deg.len()),
            ("seeds", self.seeds.len()),
        ] {
            c.check_shown(key, "[]", n > 0, "an axis must list at least one value");
        }
        // every sea state must be one the spectrum and the RAO table can represent
        for (k, hs) in self.hs_m.iter().enumerate() {
            SEA_LIMITS.check_hs(&mut c, &format!("hs_m[{k}]"), *hs);
        }
        for (k, tp) in self.tp_s.iter().enumerate() {
            SEA_LIMITS.check_tp(&mut c, &format!("tp_s[{k}]"), *tp);
        }
        for (k, h) in self.heading_deg.iter().enumerate() {
            limits::HEADING_DEG.check(&mut c, &format!("heading_deg[{k}]"), *h);
        }
        if let Some(g) = self.gamma {
            SEA_LIMITS.check_gamma(&mut c, "gamma", g);
        }
        for (key, v) in [
            ("criteria.max_tip_excursion_m", self.criteria.max_tip_excursion_m),
            ("criteria.force_band_fraction", self.criteria.force_band_fraction),
            ("criteria.max_stroke_usage", self.criteria.max_stroke_usage),
        ] {
            c.positive(key, v);
        }
        c.within(
            "criteria.max_prealarm_fraction",
            self.criteria.max_prealarm_fraction,
            0.0,
            1.0,
            "",
        );
        c.finish()
    }

    /// Every case, in the sweep's fixed order (Hs, then Tp, heading, seed).
    pub fn cases(&self) -> Vec<Case> {
        let mut out = Vec::new();
        for &hs_m in &self.hs_m {
            for &tp_s in &self.tp_s {
                for &heading_deg in &self.heading_deg {
                    for &seed in &self.seeds {
                        out.push(Case {
                            index: out.len(),
                            hs_m,
                            tp_s,
                            heading_deg,
                            seed,
                        });
                    }
                }
            }
        }
        out
    }

    /// The sea of a case.
    pub fn sea(&self, case: &Case) -> IrregularConfig {
        IrregularConfig {
            heading_deg: case.heading_deg,
            seed: case.seed,
            gamma: self.gamma.unwrap_or(IrregularConfig::new(1.0, 8.0).gamma),
            rao: self.vessel.clone(),
            ..IrregularConfig::new(case.hs_m, case.tp_s)
        }
    }

    /// A fingerprint of the parsed spec (FNV-1a over its canonical JSON): shards
    /// and resumed runs must carry the same one.
    pub fn fingerprint(&self) -> String {
        fnv64_hex(&serde_json::to_string(self).unwrap_or_default())
    }

    /// A fingerprint of the sweep but its criteria and its search: two specs with the same
    /// one run the same cases under the same name, so a folder of one can
    /// be judged again by the other's criteria.
    pub fn cases_fingerprint(&self) -> String {
        let mut v = serde_json::to_value(self).unwrap_or_default();
        if let Some(o) = v.as_object_mut() {
            // the cases are the same whichever way the limits are found
            o.remove("criteria");
            o.remove("search");
        }
        fnv64_hex(&v.to_string())
    }

    /// The top-level keys whose values differ between two specs, in the
    /// file's order (`criteria` for any criterion).
    pub fn differences(&self, other: &SweepSpec) -> Vec<String> {
        let (a, b) = (serde_json::to_value(self), serde_json::to_value(other));
        let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) = (a, b) else {
            return Vec::new();
        };
        a.iter()
            .filter(|(k, v)| b.get(*k) != Some(*v))
            .map(|(k, _)| k.clone())
            .collect()
    }
}

fn fnv64_hex(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// One case of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Case {
    pub index: usize,
    pub hs_m: f64,
    pub tp_s: f64,
    pub heading_deg: f64,
    pub seed: u64,
}
