//! Scenario files: initial state, vessel motion, tip load, platform and a
//! timeline of valve commands. Built-ins ship as `assets/scenarios/NAME.toml`.

use crate::vessel::VesselConfig;
use serde::Deserialize;
use std::path::Path;
use thiserror::Error;

/// Built-in scenarios, compiled in: (name, TOML).
pub const BUILTIN: [(&str, &str); 3] = [
    ("slew-test", include_str!("../assets/scenarios/slew-test.toml")),
    ("luff-test", include_str!("../assets/scenarios/luff-test.toml")),
    (
        "telescope-test",
        include_str!("../assets/scenarios/telescope-test.toml"),
    ),
];

#[derive(Debug, Error)]
pub enum ScenarioError {
    #[error("unknown scenario '{0}': give a path to a TOML file or one of the built-ins: {1}")]
    Unknown(String, String),
    #[error("{file}: cannot read the scenario: {error}")]
    Read { file: String, error: std::io::Error },
    #[error("{file}: {message}")]
    Syntax { file: String, message: String },
    #[error("{file}: `{key}`: {reason}")]
    Invalid { file: String, key: String, reason: String },
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub duration_s: f64,
    pub initial: Initial,
    #[serde(default = "still")]
    pub vessel: VesselConfig,
    #[serde(default)]
    pub load: Load,
    #[serde(default)]
    pub platform: Platform,
    #[serde(default)]
    pub events: Vec<Event>,
}

fn still() -> VesselConfig {
    VesselConfig::Still
}

/// Initial joint values (the gangway starts at rest).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    pub slew_deg: f64,
    pub luff_deg: f64,
    pub telescope_m: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// Live load at the tip, kg.
    #[serde(default)]
    pub tip_mass_kg: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Platform {
    /// Whether the bumper can touch the platform.
    #[serde(default = "yes")]
    pub contact: bool,
    /// World x of the platform face, m (default: the URDF's, 9.29 m).
    pub face_x_m: Option<f64>,
}

fn yes() -> bool {
    true
}

impl Default for Platform {
    fn default() -> Self {
        Self {
            contact: true,
            face_x_m: None,
        }
    }
}

/// A command at a time: each valve given is set from then on (spool, −1…1).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Event {
    pub t_s: f64,
    pub u_slew: Option<f64>,
    pub u_luff: Option<f64>,
    pub u_tele: Option<f64>,
}

impl Scenario {
    /// A built-in name or a path to a TOML file.
    pub fn load(name_or_path: &str) -> Result<Self, ScenarioError> {
        if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            let mut s = Self::from_toml(text, &format!("assets/scenarios/{name}.toml"))?;
            if s.name.is_empty() {
                s.name = name.to_string();
            }
            return Ok(s);
        }
        let path = Path::new(name_or_path);
        if !path.exists() {
            let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
            return Err(ScenarioError::Unknown(name_or_path.to_string(), names.join(", ")));
        }
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| ScenarioError::Read {
            file: file.clone(),
            error,
        })?;
        let mut s = Self::from_toml(&text, &file)?;
        if s.name.is_empty() {
            s.name = path
                .file_stem()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into());
        }
        Ok(s)
    }

    /// Parses and validates scenario TOML; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Syntax {
            file: file.into(),
            message: e.to_string(),
        })?;
        let bad = |key: &str, reason: String| ScenarioError::Invalid {
            file: file.into(),
            key: key.into(),
            reason,
        };
        if !(s.duration_s.is_finite() && s.duration_s > 0.0 && s.duration_s <= 86_400.0) {
            return Err(bad("duration_s", format!("{} s: must be in (0, 86400]", s.duration_s)));
        }
        let i = &s.initial;
        if !i.slew_deg.is_finite() {
            return Err(bad("initial.slew_deg", "must be finite".into()));
        }
        if !(-15.0..=25.0).contains(&i.luff_deg) {
            return Err(bad(
                "initial.luff_deg",
                format!("{}°: the boom luffs from −15° to +25°", i.luff_deg),
            ));
        }
        if !(0.0..=3.0).contains(&i.telescope_m) {
            return Err(bad(
                "initial.telescope_m",
                format!("{} m: the telescope extends 0 to 3 m", i.telescope_m),
            ));
        }
        if !(s.load.tip_mass_kg.is_finite() && (0.0..=1000.0).contains(&s.load.tip_mass_kg)) {
            return Err(bad(
                "load.tip_mass_kg",
                format!("{} kg: must be in [0, 1000]", s.load.tip_mass_kg),
            ));
        }
        if let Some(x) = s.platform.face_x_m {
            if !(x.is_finite() && x > 0.0) {
                return Err(bad("platform.face_x_m", format!("{x} m: must be a positive distance")));
            }
        }
        match &s.vessel {
            VesselConfig::Regular(c) => c.validate().map_err(|e| bad("vessel", e))?,
            VesselConfig::Irregular(c) => c.validate().map_err(|e| bad("vessel", e))?,
            VesselConfig::Still => {}
        }
        let mut last = 0.0;
        for (k, e) in s.events.iter().enumerate() {
            if !(e.t_s.is_finite() && e.t_s >= last && e.t_s <= s.duration_s) {
                return Err(bad(
                    &format!("events[{k}].t_s"),
                    format!("{} s: events must be in time order within [0, duration_s]", e.t_s),
                ));
            }
            last = e.t_s;
            for (key, v) in [("u_slew", e.u_slew), ("u_luff", e.u_luff), ("u_tele", e.u_tele)] {
                if let Some(v) = v {
                    if !(v.is_finite() && (-1.0..=1.0).contains(&v)) {
                        return Err(bad(
                            &format!("events[{k}].{key}"),
                            format!("{v}: a spool command is in [−1, 1]"),
                        ));
                    }
                }
            }
        }
        Ok(s)
    }
}
