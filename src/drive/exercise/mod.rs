//! Training exercises: a briefing, the scenario the trainee starts
//! from (with the instructor's timed events and faults), objectives in order,
//! and scoring rules, all as data in `assets/exercises/NAME.toml`. The
//! [`score::Scorer`] follows a session step by step (live in the window, or a
//! recording replayed headless) and gives the score.

pub mod live;
pub mod score;

use crate::config::validate::{Checker, Invalid};
use crate::drive::scenario::{Scenario, ScenarioError};
use crate::plant::control::Mode;
use crate::plant::safety::SafetyState;
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

pub use score::{Metric, RuleScore, ScoreReport, Scorer};

/// The built-in exercises, by name.
pub const BUILTIN: [(&str, &str); 6] = [
    (
        "approach-and-connect",
        include_str!("../../../assets/exercises/approach-and-connect.toml"),
    ),
    (
        "hold-for-transfer",
        include_str!("../../../assets/exercises/hold-for-transfer.toml"),
    ),
    (
        "disconnect-and-stow",
        include_str!("../../../assets/exercises/disconnect-and-stow.toml"),
    ),
    ("emergency", include_str!("../../../assets/exercises/emergency.toml")),
    (
        "approach-and-connect-team",
        include_str!("../../../assets/exercises/approach-and-connect-team.toml"),
    ),
    ("drift-off", include_str!("../../../assets/exercises/drift-off.toml")),
];

#[derive(Debug, Error)]
pub enum ExerciseError {
    #[error("no exercise '{0}': the built-in ones are {1}, or give a path to a TOML file")]
    Unknown(String, String),
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: {message}")]
    Syntax { file: String, message: String },
    #[error("{file}: key {source}")]
    Invalid {
        file: String,
        #[source]
        source: Invalid,
    },
    #[error("{file}, [scenario]: {source}")]
    Scenario {
        file: String,
        #[source]
        source: Box<ScenarioError>,
    },
}

/// A condition on the session's state; every field given must hold.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// The control mode.
    pub mode: Option<Mode>,
    /// The bumper touches the platform (true) or is clear of it (false).
    pub contact: Option<bool>,
    /// The contact force is inside the exercise's force band around F_d.
    pub force_in_band: Option<bool>,
    /// The safety state (`normal`, `prealarm`, `alarm`, `lift_off`, `estop`).
    pub safety_state: Option<SafetyState>,
    /// The telescope is in to at most this, m.
    pub telescope_max_m: Option<f64>,
    /// The luffing boom is down to at most this, degrees.
    pub luff_max_deg: Option<f64>,
    /// The bumper is at most this far from the platform face, m.
    pub face_gap_max_m: Option<f64>,
    /// The bumper is at least this far from the platform face, m.
    pub face_gap_min_m: Option<f64>,
}

/// An objective: its condition held for `hold_s` seconds, after the one before it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objective {
    pub text: String,
    #[serde(flatten)]
    pub when: Condition,
    #[serde(default)]
    pub hold_s: f64,
}

/// A scoring rule on one metric (every metric is better lower): full points at
/// or below `full_at`, none at or above `zero_at`, linear between. Above
/// `fail_above` the exercise fails whatever the total.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    pub metric: Metric,
    pub points: f64,
    pub full_at: f64,
    pub zero_at: f64,
    pub fail_above: Option<f64>,
    /// Why the rule is there (shown in the score and the report).
    #[serde(default)]
    pub reason: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExerciseFile {
    title: String,
    briefing: String,
    pass_score: f64,
    #[serde(default = "default_band")]
    force_band_fraction: f64,
    scenario: toml::Table,
    objectives: Vec<Objective>,
    rules: Vec<Rule>,
    #[serde(default)]
    seats: Vec<String>,
    #[serde(default)]
    clear_to_land: bool,
}

/// The seats a team exercise can name: the operator's console, the deck
/// crew at the gangway's foot, the instructor.
pub const TEAM_SEATS: [&str; 3] = ["operator", "deck", "instructor"];

fn default_band() -> f64 {
    DEFAULT_FORCE_BAND_FRACTION
}

/// The force band an exercise judges unless it says otherwise, and the one a
/// debrief of a free session draws: F_d ± 25 % (the reference preset's
/// limit cycle, −37 %/+41 %, is outside it; the enhanced one's is inside).
pub const DEFAULT_FORCE_BAND_FRACTION: f64 = 0.25;

/// An exercise, loaded and checked.
#[derive(Debug, Clone)]
pub struct Exercise {
    pub name: String,
    /// How it was loaded: a built-in name or a file path (what a recording
    /// stores, so that `score` finds it again).
    pub source: String,
    pub title: String,
    pub briefing: String,
    /// Of the rules' points in all.
    pub pass_score: f64,
    /// The force band: F_d ± this fraction (0.25: the reference preset's
    /// limit cycle, −37 %/+41 %, is outside it; the enhanced one's is inside).
    pub force_band_fraction: f64,
    /// The scenario the trainee starts from (its duration is the time allowed).
    pub scenario: Scenario,
    pub objectives: Vec<Objective>,
    pub rules: Vec<Rule>,
    /// The seats the exercise needs connected before it starts (a team
    /// exercise served to remote windows; empty: none).
    pub seats: Vec<String>,
    /// Bumper mode needs the deck crew's clear to land first (engaged
    /// without it, it is an unsafe action).
    pub clear_to_land: bool,
}

impl Exercise {
    /// A built-in exercise by name, or a file by path.
    pub fn load(name_or_path: &str) -> Result<Self, ExerciseError> {
        if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            return Self::from_toml(text, name, &format!("assets/exercises/{name}.toml"));
        }
        let mut ex = Self::load_file(name_or_path)?;
        ex.source = name_or_path.into();
        Ok(ex)
    }

    fn load_file(name_or_path: &str) -> Result<Self, ExerciseError> {
        let path = Path::new(name_or_path);
        if !path.exists() {
            let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
            return Err(ExerciseError::Unknown(name_or_path.into(), names.join(", ")));
        }
        let text = std::fs::read_to_string(path).map_err(|source| ExerciseError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("exercise");
        Self::from_toml(&text, name, &path.display().to_string())
    }

    pub fn from_toml(text: &str, name: &str, file: &str) -> Result<Self, ExerciseError> {
        let raw: ExerciseFile = toml::from_str(text).map_err(|e| ExerciseError::Syntax {
            file: file.into(),
            message: e.to_string(),
        })?;
        let scenario_text = toml::to_string(&raw.scenario).map_err(|e| ExerciseError::Syntax {
            file: file.into(),
            message: format!("[scenario]: {e}"),
        })?;
        let mut scenario = Scenario::from_toml(&scenario_text, &format!("{file} [scenario]")).map_err(|e| {
            ExerciseError::Scenario {
                file: file.into(),
                source: Box::new(e),
            }
        })?;
        scenario.name = format!("exercise-{name}");
        let ex = Self {
            name: name.into(),
            source: name.into(),
            title: raw.title,
            briefing: raw.briefing,
            pass_score: raw.pass_score,
            force_band_fraction: raw.force_band_fraction,
            scenario,
            objectives: raw.objectives,
            rules: raw.rules,
            seats: raw.seats,
            clear_to_land: raw.clear_to_land,
        };
        ex.validate().map_err(|source| ExerciseError::Invalid {
            file: file.into(),
            source,
        })?;
        Ok(ex)
    }

    fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("");
        for (k, seat) in self.seats.iter().enumerate() {
            c.check_shown(
                &format!("seats[{k}]"),
                seat,
                TEAM_SEATS.contains(&seat.as_str()) && !self.seats[..k].contains(seat),
                format!("a seat is one of {} and is named once", TEAM_SEATS.join(", ")),
            );
        }
        c.check_shown(
            "clear_to_land",
            self.clear_to_land,
            !self.clear_to_land || self.seats.iter().any(|s| s == "deck"),
            "the deck crew's clear to land needs the deck seat in seats",
        );
        let total: f64 = self.rules.iter().map(|r| r.points).sum();
        c.check(
            "pass_score",
            self.pass_score,
            self.pass_score >= 0.0 && self.pass_score <= total,
            format!("must lie in [0, {total}], the rules' points in all"),
        );
        c.check(
            "force_band_fraction",
            self.force_band_fraction,
            self.force_band_fraction > 0.0 && self.force_band_fraction < 1.0,
            "must lie in (0, 1): a fraction of F_d",
        );
        c.check(
            "objectives",
            self.objectives.len() as f64,
            !self.objectives.is_empty(),
            "an exercise needs at least one objective",
        );
        for (i, o) in self.objectives.iter().enumerate() {
            c.check(
                &format!("objectives[{i}].hold_s"),
                o.hold_s,
                o.hold_s.is_finite() && o.hold_s >= 0.0 && o.hold_s < self.scenario.duration_s,
                "must be ≥ 0 and shorter than the scenario",
            );
            c.check(
                &format!("objectives[{i}]"),
                0.0,
                o.when != Condition::default(),
                "an objective needs a condition (mode, contact, force_in_band, safety_state, …)",
            );
        }
        for (i, r) in self.rules.iter().enumerate() {
            c.check(
                &format!("rules[{i}].points"),
                r.points,
                r.points.is_finite() && r.points > 0.0,
                "must be positive",
            );
            c.check(
                &format!("rules[{i}].zero_at"),
                r.zero_at,
                r.zero_at.is_finite() && r.full_at.is_finite() && r.zero_at > r.full_at,
                format!("must be above full_at ({}): every metric is better lower", r.full_at),
            );
            if let Some(f) = r.fail_above {
                c.check(
                    &format!("rules[{i}].fail_above"),
                    f,
                    f.is_finite() && f >= r.full_at,
                    "must be finite and at least full_at",
                );
            }
        }
        c.finish()
    }

    /// The rules' points in all.
    pub fn max_points(&self) -> f64 {
        self.rules.iter().map(|r| r.points).sum()
    }
}
