//! Scenario files: initial state, vessel motion, tip load, platform and a
//! timeline of valve commands. Built-ins ship as `assets/scenarios/NAME.toml`.

use crate::config::limits;
use crate::config::validate::{parse_toml, read_text, Checker, FileError, Invalid};
use crate::drive::session::{Action, Axis};
use crate::plant::control::{Mode, MruConfig};
use crate::plant::safety::{Fault, FaultKind};
use crate::plant::vessel::{IrregularConfig, VesselConfig, SEA_LIMITS};
use serde::Deserialize;
use std::path::Path;
use thiserror::Error;
mod parts;
pub use parts::{Event, Initial, Load, Platform, ScenarioControl, ScenarioFault, ScenarioSafety};

/// Built-in scenarios, compiled in: (name, TOML).
pub const BUILTIN: [(&str, &str); 9] = [
    ("demo", include_str!("../../assets/scenarios/demo.toml")),
    ("slew-test", include_str!("../../assets/scenarios/slew-test.toml")),
    ("luff-test", include_str!("../../assets/scenarios/luff-test.toml")),
    (
        "telescope-test",
        include_str!("../../assets/scenarios/telescope-test.toml"),
    ),
    ("amc", include_str!("../../assets/scenarios/amc.toml")),
    ("amc-loaded", include_str!("../../assets/scenarios/amc-loaded.toml")),
    ("amc-contact", include_str!("../../assets/scenarios/amc-contact.toml")),
    ("bumper", include_str!("../../assets/scenarios/bumper.toml")),
    (
        "amc-irregular",
        include_str!("../../assets/scenarios/amc-irregular.toml"),
    ),
];

#[derive(Debug, Error)]
pub enum ScenarioError {
    #[error("unknown scenario '{0}': give a path to a TOML file or one of the built-ins: {1}")]
    Unknown(String, String),
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{file}: {source}")]
    Invalid {
        file: String,
        #[source]
        source: Invalid,
    },
    #[error("{file}: cannot write it with another sea: {message}")]
    Rewrite { file: String, message: String },
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub name: String,
    /// The file it was read from, for messages (not part of the format).
    #[serde(skip)]
    pub file: String,
    /// The TOML text it was read from (a recording embeds it).
    #[serde(skip)]
    pub source_text: String,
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
    /// Instructor faults on the timeline.
    #[serde(default)]
    pub faults: Vec<ScenarioFault>,
    #[serde(default)]
    pub safety: ScenarioSafety,
    /// The vessel's station keeping: its DP and the wind and current it
    /// holds against (absent: the vessel moves only with the waves, about a
    /// fixed point).
    #[serde(default)]
    pub station: Option<crate::plant::station::StationConfig>,
}

fn still() -> VesselConfig {
    VesselConfig::Still
}

/// The longest scenario, s (a day: sessions longer than that are split).
pub const DURATION_MAX_S: f64 = 86_400.0;
/// The heaviest live load at the tip, kg (the source's rated SWL is well below).
pub const TIP_LOAD_MAX_KG: f64 = limits::TIP_MASS_KG.hi;
/// The joystick smoothing a scenario may set, s.
pub const JOYSTICK_TAU_MAX_S: f64 = 5.0;

impl Scenario {
    /// Every field's range (the initial joints are checked against the loaded
    /// model when a session starts, not here). Keys are as written in the file.
    pub fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("");
        c.above_up_to("duration_s", self.duration_s, 0.0, DURATION_MAX_S, "s");
        c.finite("initial.slew_deg", self.initial.slew_deg);
        c.finite("initial.luff_deg", self.initial.luff_deg);
        c.finite("initial.telescope_m", self.initial.telescope_m);
        limits::TIP_MASS_KG.check(&mut c, "load.tip_mass_kg", self.load.tip_mass_kg);
        if let Some(x) = self.platform.face_x_m {
            c.check("platform.face_x_m", x, x > 0.0, "must be a positive distance");
        }
        if let Some(g) = self.platform.face_gap_m {
            c.within("platform.face_gap_m", g, -1.0, 1.0, "m");
            c.check(
                "platform.face_gap_m",
                g,
                self.platform.face_x_m.is_none(),
                "give face_x_m or face_gap_m, not both: each places the platform face",
            );
        }
        c.nested(self.mru.validate());
        if let Some(t) = self.control.joystick_tau_s {
            c.within("control.joystick_tau_s", t, 0.0, JOYSTICK_TAU_MAX_S, "s");
        }
        if let Some(f) = self.control.force_target_n {
            limits::FORCE_TARGET_N.check(&mut c, "control.force_target_n", f);
        }
        c.nested(self.vessel.validate());
        if let Some(s) = &self.station {
            c.nested(s.validate());
        }
        let mut last = 0.0;
        for (k, e) in self.events.iter().enumerate() {
            let key = |f: &str| format!("events[{k}].{f}");
            c.check(
                &key("t_s"),
                e.t_s,
                e.t_s >= last && e.t_s <= self.duration_s,
                "events must be in time order within [0, duration_s]",
            );
            last = e.t_s;
            if let Some(m) = &e.mode {
                c.check_shown(
                    &key("mode"),
                    m,
                    Mode::parse(m).is_some(),
                    "the modes are joint, amc and bumper",
                );
            }
            if let Some(v) = e.tip_vel_m_s {
                let r = limits::TIP_VELOCITY_M_S;
                c.check_shown(
                    &key("tip_vel_m_s"),
                    format!("{v:?}"),
                    v.iter().all(|x| r.contains(*x)),
                    format!("each component must be in {}", r.text()),
                );
            }
            for (f, v) in [("u_slew", e.u_slew), ("u_luff", e.u_luff), ("u_tele", e.u_tele)] {
                if let Some(v) = v {
                    limits::JOYSTICK.check(&mut c, &key(f), v);
                }
            }
            // (on a prescribed motion the event fades an irregular sea in)
            if let Some(h) = e.hs_m {
                SEA_LIMITS.check_hs(&mut c, &key("hs_m"), h);
            }
            for (f, v) in [("tp_s", e.tp_s), ("heading_deg", e.heading_deg)] {
                if let Some(v) = v {
                    c.check(
                        &key(f),
                        v,
                        e.hs_m.is_some(),
                        "give it with hs_m (the sea state's height)",
                    );
                }
            }
            if let Some(t) = e.tp_s {
                SEA_LIMITS.check_tp(&mut c, &key("tp_s"), t);
            }
            if let Some(h) = e.heading_deg {
                limits::HEADING_DEG.check(&mut c, &key("heading_deg"), h);
            }
            if let Some(r) = e.hs_ramp_s {
                c.within(&key("hs_ramp_s"), r, 0.0, self.duration_s, "s (at most the run)");
            }
        }
        for (k, f) in self.faults.iter().enumerate() {
            self.validate_fault(&mut c, k, f);
        }
        c.finish()
    }

    /// A built-in name or a path to a TOML file.
    fn validate_fault(&self, c: &mut Checker, k: usize, f: &ScenarioFault) {
        let key = |n: &str| format!("faults[{k}].{n}");
        let names: Vec<&str> = FaultKind::ALL.iter().map(|k| k.name()).collect();
        let kind = FaultKind::parse(&f.kind);
        c.check_shown(
            &key("kind"),
            &f.kind,
            kind.is_some(),
            format!("unknown fault; the faults are {}", names.join(", ")),
        );
        c.check_shown(
            &key("kind"),
            &f.kind,
            !kind.is_some_and(|k| k.needs_station_keeping()) || self.station.is_some(),
            "a station-keeping fault needs the vessel on station keeping: add a [station] table",
        );
        c.check(
            &key("t_s"),
            f.t_s,
            f.t_s >= 0.0 && f.t_s <= self.duration_s,
            format!("a fault must come within the run, [0, {}] s", self.duration_s),
        );
        if let Some(t) = f.clear_t_s {
            c.check(
                &key("clear_t_s"),
                t,
                t > f.t_s && t <= self.duration_s,
                format!("must come after t_s and within the run (≤ {} s)", self.duration_s),
            );
        }
        let Some(kind) = kind else { return };
        match (&f.axis, kind.needs_axis()) {
            (None, true) => c.check_shown(
                &key("axis"),
                "(missing)",
                false,
                format!(
                    "{} hits one axis: give axis = \"slew\", \"luff\" or \"telescope\"",
                    kind.name()
                ),
            ),
            (Some(a), true) => c.check_shown(
                &key("axis"),
                a,
                Axis::parse(a).is_some(),
                "the axes are slew, luff and telescope",
            ),
            (Some(a), false) => c.check_shown(&key("axis"), a, false, format!("{} has no axis", kind.name())),
            (None, false) => {}
        }
        match (kind.rate_range(), f.rate) {
            (Some(range), Some(r)) => c.check(
                &key("rate"),
                r,
                r != 0.0 && range.contains(r),
                format!("a drift's rate, non-zero, must be in {}", range.text()),
            ),
            (Some(range), None) => c.check_shown(
                &key("rate"),
                "(missing)",
                false,
                format!("{} needs a rate in {}", kind.name(), range.unit),
            ),
            (None, Some(r)) => c.check(&key("rate"), r, false, format!("{} has no rate", kind.name())),
            (None, None) => {}
        }
    }

    /// The timeline's actions in time order: the events' and the faults'.
    pub fn timeline(&self) -> Vec<(f64, Action)> {
        let mut out: Vec<(f64, Action)> = self
            .events
            .iter()
            .flat_map(|e| e.actions().into_iter().map(move |a| (e.t_s, a)))
            .collect();
        for f in &self.faults {
            if let Some(fault) = f.fault() {
                out.push((f.t_s, Action::InjectFault(fault)));
                if let Some(t) = f.clear_t_s {
                    out.push((
                        t,
                        Action::ClearFault {
                            kind: fault.kind,
                            axis: fault.axis,
                        },
                    ));
                }
            }
        }
        // stable: at one time, events before faults, each in file order
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out
    }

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
        let text = read_text(path, "scenario")?;
        let mut s = Self::from_toml(&text, &file)?;
        // a vessel's RAO file is named from the scenario's folder
        if let VesselConfig::Irregular(IrregularConfig { rao: Some(rao), .. }) = &mut s.vessel {
            rao.resolve_from(path.parent().unwrap_or(Path::new(".")));
        }
        if s.name.is_empty() {
            s.name = path
                .file_stem()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into());
        }
        Ok(s)
    }

    /// Whether `other` starts the same session: every field alike but the
    /// name, the file and the text it was read from.
    pub fn same_session_as(&self, other: &Scenario) -> bool {
        let bare = |s: &Scenario| Scenario {
            name: String::new(),
            file: String::new(),
            source_text: String::new(),
            description: String::new(),
            ..s.clone()
        };
        bare(self) == bare(other)
    }

    /// The same scenario on another sea, with a source text of its own (its
    /// `[vessel]` table replaced, its name kept), so that a recording of a
    /// session whose sea was chosen in the window replays from its header.
    pub fn with_vessel(&self, vessel: VesselConfig) -> Result<Self, ScenarioError> {
        if vessel == self.vessel {
            return Ok(self.clone());
        }
        let rewrite = |message: String| ScenarioError::Rewrite {
            file: self.file.clone(),
            message,
        };
        let mut table: toml::Table = toml::from_str(&self.source_text).map_err(|e| rewrite(e.to_string()))?;
        table.insert("name".into(), toml::Value::String(self.name.clone()));
        table.insert(
            "vessel".into(),
            toml::Value::try_from(&vessel).map_err(|e| rewrite(e.to_string()))?,
        );
        let text = format!(
            "# '{}' on the sea chosen in the window\n{}",
            self.name,
            toml::to_string(&table).map_err(|e| rewrite(e.to_string()))?
        );
        Self::from_toml(&text, &self.file)
    }

    /// Parses and validates scenario TOML; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        let mut s: Scenario = parse_toml(text, file)?;
        s.file = file.to_string();
        s.source_text = text.to_string();
        s.validate().map_err(|source| ScenarioError::Invalid {
            file: file.into(),
            source,
        })?;
        Ok(s)
    }
}
