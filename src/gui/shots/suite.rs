//! A screenshot suite file: the shots a CI job renders and compares with
//! their goldens, in one TOML file. Paths in it are relative to the file.
//!
//! ```toml
//! urdf = "my-gangway.urdf"        # optional: the scene's files
//! params = "my-params.toml"
//!
//! [tolerance]                      # optional: the defaults of every shot
//! threshold = 48                   # levels of 255 a channel may differ by
//! max_share = 0.0005               # share of pixels over the threshold
//! max_mean = 0.5                   # mean channel difference, levels
//!
//! [[shot]]
//! name = "overview"                # unique; the render is NAME.png
//! scenario = "demo"                # a built-in scenario or a TOML file
//! time_s = 0.0
//! camera = "overview"
//! size = "480x270"
//! panels = true
//! golden = "golden/overview.png"   # default golden/NAME.png
//! ```

use crate::gui::render::lighting::{Conditions, Floodlights, TimeOfDay, CLEAR_VISIBILITY_M};
use crate::gui::render::CameraPreset;
use crate::gui::screenshot::ShotOptions;
use crate::output::image_diff::Tolerance;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SuiteError {
    #[error("{}: cannot read the suite file: {reason}", file.display())]
    Read { file: PathBuf, reason: String },
    #[error("{}: {reason}", file.display())]
    Parse { file: PathBuf, reason: String },
    #[error("{}: shot '{shot}': {reason}", file.display())]
    Shot {
        file: PathBuf,
        shot: String,
        reason: String,
    },
}

#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ToleranceFile {
    threshold: Option<u8>,
    max_share: Option<f64>,
    max_mean: Option<f64>,
}

impl ToleranceFile {
    fn over(&self, base: Tolerance) -> Tolerance {
        Tolerance {
            threshold: self.threshold.unwrap_or(base.threshold),
            max_share: self.max_share.unwrap_or(base.max_share),
            max_mean: self.max_mean.unwrap_or(base.max_mean),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SuiteFile {
    urdf: Option<PathBuf>,
    params: Option<PathBuf>,
    #[serde(default)]
    tolerance: ToleranceFile,
    #[serde(default)]
    shot: Vec<ShotFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShotFile {
    name: String,
    scenario: String,
    #[serde(default)]
    time_s: f64,
    #[serde(default = "default_camera")]
    camera: String,
    #[serde(default = "default_size")]
    size: String,
    #[serde(default = "yes")]
    panels: bool,
    #[serde(default = "yes")]
    cctv: bool,
    controller: Option<String>,
    #[serde(default = "default_msaa")]
    msaa: u32,
    #[serde(default = "default_time_of_day")]
    time_of_day: String,
    #[serde(default = "default_floodlights")]
    floodlights: String,
    visibility_m: Option<f64>,
    golden: Option<PathBuf>,
    #[serde(default)]
    tolerance: ToleranceFile,
}

fn default_camera() -> String {
    "overview".into()
}
fn default_size() -> String {
    "1280x720".into()
}
fn yes() -> bool {
    true
}
fn default_msaa() -> u32 {
    4
}
fn default_time_of_day() -> String {
    "day".into()
}
fn default_floodlights() -> String {
    "auto".into()
}

/// One shot of a suite, resolved: what to render and what to compare it with.
#[derive(Debug, Clone)]
pub struct SuiteShot {
    pub name: String,
    /// A built-in scenario's name or a scenario file's path.
    pub scenario: String,
    pub options: ShotOptions,
    pub golden: PathBuf,
    pub tolerance: Tolerance,
}

/// A suite file, read and checked.
#[derive(Debug, Clone)]
pub struct Suite {
    pub file: PathBuf,
    pub shots: Vec<SuiteShot>,
}

impl Suite {
    /// Reads and checks `file`; the scene's files default to `scene` (the
    /// command line's) unless the suite names its own.
    pub fn load(file: &Path, scene: &crate::plant::scene::SceneSource) -> Result<Self, SuiteError> {
        let text = std::fs::read_to_string(file).map_err(|e| SuiteError::Read {
            file: file.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::parse(&text, file, scene)
    }

    /// [`Suite::load`] of text already read.
    pub fn parse(text: &str, file: &Path, scene: &crate::plant::scene::SceneSource) -> Result<Self, SuiteError> {
        let parse_err = |reason: String| SuiteError::Parse {
            file: file.to_path_buf(),
            reason,
        };
        let raw: SuiteFile = toml::from_str(text).map_err(|e| parse_err(e.to_string().trim_end().to_string()))?;
        if raw.shot.is_empty() {
            return Err(parse_err("no [[shot]] in the suite".into()));
        }
        let dir = file.parent().unwrap_or(Path::new("")).to_path_buf();
        let scene = crate::plant::scene::SceneSource {
            urdf: raw.urdf.map(|p| dir.join(p)).or_else(|| scene.urdf.clone()),
            params: raw.params.map(|p| dir.join(p)).or_else(|| scene.params.clone()),
        };
        let base = raw.tolerance.over(Tolerance::default());
        base.validate().map_err(|r| parse_err(format!("[tolerance]: {r}")))?;
        let mut shots: Vec<SuiteShot> = Vec::new();
        for s in raw.shot {
            let name = s.name.clone();
            let shot_err = |reason: String| SuiteError::Shot {
                file: file.to_path_buf(),
                shot: name.clone(),
                reason,
            };
            if name.is_empty()
                || !name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
            {
                return Err(shot_err("a name is letters, digits, '-', '_' and '.' only".into()));
            }
            if shots.iter().any(|o| o.name == name) {
                return Err(shot_err("a second shot of that name".into()));
            }
            let shot = resolve(s, &dir, &scene, base).map_err(|e| shot_err(e.to_string()))?;
            shots.push(shot);
        }
        Ok(Self {
            file: file.to_path_buf(),
            shots,
        })
    }
}

/// Why a shot of a suite file cannot be taken as written: the key and what
/// is wrong with its value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShotFieldError {
    #[error("camera '{given}': the presets are {presets}")]
    Camera { given: String, presets: String },
    #[error("size {0}")]
    Size(#[from] SizeError),
    #[error("msaa {0}: the 3-D view draws 1 or 4 samples per pixel")]
    Msaa(u32),
    #[error("time_of_day '{0}': it is one of day, dusk, night")]
    TimeOfDay(String),
    #[error("floodlights '{0}': it is one of auto, emergency, off")]
    Floodlights(String),
    #[error("visibility_m {value}: must be {lo} to {hi} m")]
    Visibility { value: f64, lo: f64, hi: f64 },
    #[error("time_s {0}: must be 0 or more")]
    Time(f64),
    #[error("tolerance: {0}")]
    Tolerance(#[from] crate::output::image_diff::ToleranceError),
}

/// A size that is not `WIDTHxHEIGHT` in whole pixels.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SizeError {
    #[error("{0}: write it as WIDTHxHEIGHT, e.g. 1280x720")]
    Form(String),
    #[error("{given}: width '{part}' is not a whole number")]
    Width { given: String, part: String },
    #[error("{given}: height '{part}' is not a whole number")]
    Height { given: String, part: String },
}

fn resolve(
    s: ShotFile,
    dir: &Path,
    scene: &crate::plant::scene::SceneSource,
    base: Tolerance,
) -> Result<SuiteShot, ShotFieldError> {
    let camera = CameraPreset::parse(&s.camera).ok_or_else(|| {
        let names: Vec<&str> = CameraPreset::ALL.iter().map(|p| p.name()).collect();
        ShotFieldError::Camera {
            given: s.camera.clone(),
            presets: names.join(", "),
        }
    })?;
    let size = parse_size(&s.size)?;
    if !matches!(s.msaa, 1 | 4) {
        return Err(ShotFieldError::Msaa(s.msaa));
    }
    let time_of_day =
        TimeOfDay::parse(&s.time_of_day).ok_or_else(|| ShotFieldError::TimeOfDay(s.time_of_day.clone()))?;
    let floodlights =
        Floodlights::parse(&s.floodlights).ok_or_else(|| ShotFieldError::Floodlights(s.floodlights.clone()))?;
    let visibility_m = s.visibility_m.unwrap_or(CLEAR_VISIBILITY_M);
    let (lo, hi) = Conditions::VISIBILITY_RANGE_M;
    if !(lo..=hi).contains(&visibility_m) {
        return Err(ShotFieldError::Visibility {
            value: visibility_m,
            lo,
            hi,
        });
    }
    if !(s.time_s.is_finite() && s.time_s >= 0.0) {
        return Err(ShotFieldError::Time(s.time_s));
    }
    let tolerance = s.tolerance.over(base);
    tolerance.validate()?;
    // a scenario file beside the suite, or a built-in name
    let local = dir.join(&s.scenario);
    let scenario = if s.scenario.ends_with(".toml") || local.exists() {
        local.display().to_string()
    } else {
        s.scenario.clone()
    };
    let golden = dir.join(
        s.golden
            .unwrap_or_else(|| PathBuf::from("golden").join(format!("{}.png", s.name))),
    );
    Ok(SuiteShot {
        name: s.name,
        scenario,
        options: ShotOptions {
            time_s: s.time_s,
            camera,
            size,
            ui: s.panels,
            controller: s.controller,
            msaa: s.msaa,
            scene: scene.clone(),
            conditions: Conditions {
                time_of_day,
                floodlights,
                visibility_m,
                ripples: true,
            },
            cctv_inset: s.cctv,
        },
        golden,
        tolerance,
    })
}

/// `WIDTHxHEIGHT` in pixels.
pub fn parse_size(s: &str) -> Result<(u32, u32), SizeError> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| SizeError::Form(s.to_string()))?;
    let part = |p: &str, bad: fn(String, String) -> SizeError| {
        p.trim().parse::<u32>().map_err(|_| bad(s.to_string(), p.to_string()))
    };
    let w = part(w, |given, part| SizeError::Width { given, part })?;
    let h = part(h, |given, part| SizeError::Height { given, part })?;
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Suite, SuiteError> {
        Suite::parse(text, Path::new("ci/suite.toml"), &Default::default())
    }

    #[test]
    fn a_shot_takes_its_defaults_and_paths_from_the_file() {
        let s = parse("[tolerance]\nmax_share = 0.01\n[[shot]]\nname = \"a\"\nscenario = \"demo\"\n").unwrap();
        let shot = &s.shots[0];
        assert_eq!(shot.golden, PathBuf::from("ci/golden/a.png"));
        assert_eq!(shot.scenario, "demo");
        assert_eq!(shot.options.size, (1280, 720));
        assert_eq!(shot.tolerance.max_share, 0.01);
        assert_eq!(shot.tolerance.threshold, 48);
        let s = parse("[[shot]]\nname = \"b\"\nscenario = \"mine.toml\"\n").unwrap();
        assert_eq!(s.shots[0].scenario, "ci/mine.toml");
    }

    #[test]
    fn bad_entries_are_named_with_their_shot() {
        let cases = [
            (
                "[[shot]]\nname = \"a\"\nscenario = \"demo\"\ncamera = \"drone\"\n",
                "camera 'drone'",
            ),
            (
                "[[shot]]\nname = \"a\"\nscenario = \"demo\"\nsize = \"12 by 3\"\n",
                "size 12 by 3",
            ),
            (
                "[[shot]]\nname = \"a\"\nscenario = \"demo\"\n[[shot]]\nname = \"a\"\nscenario = \"demo\"\n",
                "a second shot",
            ),
            ("[[shot]]\nname = \"a/b\"\nscenario = \"demo\"\n", "shot 'a/b'"),
            (
                "[[shot]]\nname = \"a\"\nscenario = \"demo\"\n[shot.tolerance]\nmax_share = 2.0\n",
                "max share 2",
            ),
        ];
        for (text, expect) in cases {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.starts_with("ci/suite.toml: ") && e.contains(expect), "{e}");
        }
    }

    #[test]
    fn an_unknown_key_is_a_parse_error_with_its_line() {
        let e = parse("[[shot]]\nname = \"a\"\nscenario = \"demo\"\ncolour = 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("colour") && e.contains("line 4"), "{e}");
        assert!(parse("").unwrap_err().to_string().contains("no [[shot]]"));
    }
}
