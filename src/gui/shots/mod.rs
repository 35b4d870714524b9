//! Screenshot tests for anyone's CI: one render compared with its golden
//! (`screenshot --compare`), and a suite of shots from a file
//! (`screenshot --suite`) with a JUnit XML report and an HTML page of golden,
//! render and diff side by side.

pub mod html;
pub mod junit;
pub mod suite;

use crate::drive::scenario::Scenario;
use crate::gui::screenshot::{screenshot, ScreenshotError};
use crate::output::image_diff::{self, DiffError, Difference, Tolerance};
use image::RgbaImage;
use std::path::{Path, PathBuf};
use std::time::Instant;
pub use suite::{Suite, SuiteError, SuiteShot};

/// What a comparison found.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Within the tolerance.
    Passed(Difference),
    /// Outside it.
    Failed(Difference),
    /// The golden was written (`--update`).
    Updated,
    /// The shot could not be judged: its scenario, its golden or its render.
    Error(String),
}

impl Outcome {
    pub fn ok(&self) -> bool {
        matches!(self, Outcome::Passed(_) | Outcome::Updated)
    }
}

/// Compares `render` with the golden at `golden` and, where both could be
/// read and have one size, writes the diff image to `diff`; with `update`,
/// writes the golden instead.
pub fn check(
    render: &RgbaImage,
    golden: &Path,
    diff: &Path,
    tol: &Tolerance,
    update: bool,
) -> Result<Outcome, DiffError> {
    if update {
        image_diff::write_png(render, golden)?;
        return Ok(Outcome::Updated);
    }
    let gold = image_diff::read_golden(golden)?;
    let d = image_diff::difference(&gold, render, tol.threshold)?;
    image_diff::write_png(&image_diff::diff_image(&gold, render, tol.threshold)?, diff)?;
    Ok(if d.passes(tol) {
        Outcome::Passed(d)
    } else {
        Outcome::Failed(d)
    })
}

/// One shot's result in a suite.
#[derive(Debug, Clone)]
pub struct ShotResult {
    pub name: String,
    pub scenario: String,
    pub camera: &'static str,
    pub outcome: Outcome,
    pub tolerance: Tolerance,
    pub golden: PathBuf,
    /// The render and the diff image, where they were written.
    pub render: Option<PathBuf>,
    pub diff: Option<PathBuf>,
    /// Simulation, rendering and comparison, s.
    pub seconds: f64,
}

/// A suite's results, in the file's order.
#[derive(Debug, Clone)]
pub struct SuiteReport {
    pub suite: PathBuf,
    pub results: Vec<ShotResult>,
    pub seconds: f64,
}

impl SuiteReport {
    pub fn failures(&self) -> usize {
        self.results
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Failed(_)))
            .count()
    }
    pub fn errors(&self) -> usize {
        self.results
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Error(_)))
            .count()
    }
    pub fn ok(&self) -> bool {
        self.results.iter().all(|r| r.outcome.ok())
    }
}

/// Renders each shot of `suite` into `out_dir` (`NAME.png`, `NAME.diff.png`)
/// and compares it with its golden (or writes the golden, with `update`),
/// telling `on_shot` each result as it comes. A shot that cannot be judged is
/// an error in the report; the others still run.
pub fn run_suite(
    suite: &Suite,
    out_dir: &Path,
    update: bool,
    on_shot: &mut dyn FnMut(&ShotResult),
) -> Result<SuiteReport, DiffError> {
    std::fs::create_dir_all(out_dir).map_err(|e| DiffError::Write {
        path: out_dir.to_path_buf(),
        reason: e.to_string(),
    })?;
    let start = Instant::now();
    let mut results = Vec::new();
    for shot in &suite.shots {
        let t0 = Instant::now();
        let render_path = out_dir.join(format!("{}.png", shot.name));
        let diff_path = image_diff::diff_path(&render_path);
        // a diff of an earlier run must not stand beside this one's render
        let _ = std::fs::remove_file(&diff_path);
        let (outcome, rendered) = match render(shot) {
            Err(e) => (Outcome::Error(e.to_string()), false),
            Ok(image) => match image_diff::write_png(&image, &render_path) {
                Err(e) => (Outcome::Error(e.to_string()), false),
                Ok(()) => match check(&image, &shot.golden, &diff_path, &shot.tolerance, update) {
                    Ok(o) => (o, true),
                    Err(e) => (Outcome::Error(e.to_string()), true),
                },
            },
        };
        let result = ShotResult {
            name: shot.name.clone(),
            scenario: shot.scenario.clone(),
            camera: shot.options.camera.name(),
            outcome,
            tolerance: shot.tolerance,
            golden: shot.golden.clone(),
            render: rendered.then_some(render_path),
            diff: diff_path.exists().then_some(diff_path),
            seconds: t0.elapsed().as_secs_f64(),
        };
        on_shot(&result);
        results.push(result);
    }
    Ok(SuiteReport {
        suite: suite.file.clone(),
        results,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// Why a shot did not render.
#[derive(Debug, thiserror::Error)]
enum RenderError {
    #[error(transparent)]
    Scenario(#[from] crate::drive::scenario::ScenarioError),
    #[error(transparent)]
    Screenshot(#[from] ScreenshotError),
}

fn render(shot: &SuiteShot) -> Result<RgbaImage, RenderError> {
    let scenario = Scenario::load(&shot.scenario)?;
    Ok(screenshot(&scenario, &shot.options)?.image)
}

/// A one-line account of a result ("passed: 0.01 % of pixels …").
pub fn describe(r: &ShotResult) -> String {
    match &r.outcome {
        Outcome::Passed(d) => format!("passed: {}", d.describe(&r.tolerance)),
        Outcome::Failed(d) => format!("FAILED: {}", d.describe(&r.tolerance)),
        Outcome::Updated => format!("golden written to {}", r.golden.display()),
        Outcome::Error(e) => format!("ERROR: {e}"),
    }
}
