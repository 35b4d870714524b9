//! Scenario files: initial state, vessel motion, tip load, platform and a
//! timeline of valve commands. Built-ins ship as `assets/scenarios/NAME.toml`.

use crate::control::{Mode, MruConfig};
use crate::vessel::VesselConfig;
use serde::Deserialize;
use std::path::Path;
use thiserror::Error;

/// Built-in scenarios, compiled in: (name, TOML).
pub const BUILTIN: [(&str, &str); 9] = [
    ("demo", include_str!("../assets/scenarios/demo.toml")),
    ("slew-test", include_str!("../assets/scenarios/slew-test.toml")),
    ("luff-test", include_str!("../assets/scenarios/luff-test.toml")),
    (
        "telescope-test",
        include_str!("../assets/scenarios/telescope-test.toml"),
    ),
    ("amc", include_str!("../assets/scenarios/amc.toml")),
    ("amc-loaded", include_str!("../assets/scenarios/amc-loaded.toml")),
    ("amc-contact", include_str!("../assets/scenarios/amc-contact.toml")),
    ("bumper", include_str!("../assets/scenarios/bumper.toml")),
    ("amc-irregular", include_str!("../assets/scenarios/amc-irregular.toml")),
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
    pub control: ScenarioControl,
    #[serde(default)]
    pub mru: MruConfig,
    #[serde(default)]
    pub events: Vec<Event>,
}

/// Controller settings of a scenario (the rest comes from `[control]` in the
/// parameter file).
#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ScenarioControl {
    /// Gain preset (`reference`, `enhanced`); default: the parameter file's.
    pub preset: Option<String>,
    /// Joint-mode joystick smoothing, s (0: the valve tests' step commands).
    pub joystick_tau_s: Option<f64>,
    /// Bumper-mode force target F_d, N.
    pub force_target_n: Option<f64>,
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

/// An operator action at a time; each field given holds from then on.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Event {
    pub t_s: f64,
    /// Joystick axes, −1…1: the valves in joint mode.
    pub u_slew: Option<f64>,
    pub u_luff: Option<f64>,
    pub u_tele: Option<f64>,
    /// Mode request: "joint", "amc" or "bumper" (a refusal is logged in the summary).
    pub mode: Option<String>,
    /// The tip target's world velocity in AMC and bumper mode, m/s (bounded by
    /// the controller's speed limit).
    pub tip_vel_m_s: Option<[f64; 3]>,
}

impl Event {
    /// The requested mode, if any (validated when the scenario is loaded).
    pub fn mode(&self) -> Option<Mode> {
        self.mode.as_deref().and_then(Mode::parse)
    }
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
        s.mru.validate().map_err(|e| bad("mru", e))?;
        if let Some(t) = s.control.joystick_tau_s {
            if !(t.is_finite() && (0.0..=5.0).contains(&t)) {
                return Err(bad("control.joystick_tau_s", format!("{t} s: must be in [0, 5]")));
            }
        }
        if let Some(f) = s.control.force_target_n {
            if !(f.is_finite() && f > 0.0 && f <= 50_000.0) {
                return Err(bad("control.force_target_n", format!("{f} N: must be in (0, 50000]")));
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
            if let Some(m) = &e.mode {
                if Mode::parse(m).is_none() {
                    return Err(bad(
                        &format!("events[{k}].mode"),
                        format!("'{m}': the modes are joint, amc and bumper"),
                    ));
                }
            }
            if let Some(v) = e.tip_vel_m_s {
                if !v.iter().all(|c| c.is_finite() && c.abs() <= 1.0) {
                    return Err(bad(
                        &format!("events[{k}].tip_vel_m_s"),
                        format!("{v:?}: each component within ±1 m/s"),
                    ));
                }
            }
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
