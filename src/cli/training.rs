//! The training commands: `score` (a recording scored headless) and `report`
//! (the debrief report of a recording).

use super::Cli;
use crate::headless::open_recording;
use anyhow::{Context, Result};
use gangway_sim::drive::exercise::{score::score_recording, Exercise};
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone)]
pub struct ScoreArgs {
    /// A recording of an exercise (the window's `recordings/`, or `run --record`)
    pub file: PathBuf,
    /// The exercise to score against (a built-in name or a TOML file; default:
    /// the one the recording names)
    #[arg(long)]
    pub exercise: Option<String>,
    /// Score even if the URDF or parameter file differs from the recording's (with a warning)
    #[arg(long)]
    pub force: bool,
    /// Keep the new score in the training record's attempt of this recording
    #[arg(long)]
    pub update_record: bool,
    #[command(flatten)]
    pub records: crate::records::RecordsFile,
}

/// Prints the score as JSON; exit status 0 when it passed, 2 when it failed.
pub fn score(cli: &Cli, a: &ScoreArgs) -> Result<()> {
    let path = a.file.display().to_string();
    let (rec, scene) = open_recording(cli, &a.file, a.force, "scoring")?;
    let name = a
        .exercise
        .clone()
        .or_else(|| rec.header.exercise.clone())
        .with_context(|| format!("{path}: the recording is of no exercise; name one with --exercise"))?;
    let exercise = Exercise::load(&name)?;
    let report = score_recording(&rec, &path, &exercise, &scene)?;
    outln!("{}", gangway_sim::output::trace::to_json_pretty(&report)?);
    if a.update_record {
        let db = a.records.path()?;
        let records = gangway_sim::drive::records::Records::open(&db)?;
        let id = records.attempt_of_recording(&a.file)?.with_context(|| {
            format!(
                "{path}: no attempt in the training record {} was recorded into it",
                db.display()
            )
        })?;
        records.finish_attempt(id, &report)?;
        eprintln!(
            "{path}: attempt {} in {} now has this score ({:.1} of {:.0}, {})",
            id.0,
            db.display(),
            report.total,
            report.max,
            if report.pass { "passed" } else { "failed" }
        );
    }
    if !report.pass {
        std::process::exit(2);
    }
    Ok(())
}

#[derive(clap::Args, Debug, Clone)]
pub struct ReportArgs {
    /// A recording (the window's `recordings/`, or `run --record`)
    pub file: PathBuf,
    /// The HTML file to write
    #[arg(long, default_value = "report.html")]
    pub out: PathBuf,
    /// Score against this exercise (default: the one the recording names, if any)
    #[arg(long)]
    pub exercise: Option<String>,
    /// Report even if the URDF or parameter file differs from the recording's (with a warning)
    #[arg(long)]
    pub force: bool,
}

/// Writes the debrief report: one self-contained HTML file.
pub fn report(cli: &Cli, a: &ReportArgs) -> Result<()> {
    let path = a.file.display().to_string();
    let (rec, scene) = open_recording(cli, &a.file, a.force, "reporting")?;
    let exercise = match a.exercise.clone().or_else(|| rec.header.exercise.clone()) {
        Some(name) => Some(Exercise::load(&name)?),
        None => None,
    };
    let data = gangway_sim::drive::report::collect(&rec, &path, &scene, exercise.as_ref())?;
    let html = gangway_sim::drive::report::render_html(&data)?;
    std::fs::write(&a.out, html).with_context(|| format!("{}: cannot write the report", a.out.display()))?;
    outln!(
        "{}: debrief of {} ({:.1} s, {} timeline entries{})",
        a.out.display(),
        path,
        data.duration_s,
        data.timeline.len(),
        data.score.as_ref().map_or(String::new(), |s| format!(
            ", score {:.1} of {:.0}, {}",
            s.total,
            s.max,
            if s.pass { "pass" } else { "fail" }
        ))
    );
    Ok(())
}
