//! The training commands: `score` (a recording scored headless) and, with the
//! window, `exercise` (the window opened on an exercise with its briefing).

use super::Cli;
use crate::headless::source;
use anyhow::{Context, Result};
use gangway_sim::exercise::{score::score_recording, Exercise};
use gangway_sim::record::Recording;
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
}

/// Prints the score as JSON; exit status 0 when it passed, 2 when it failed.
pub fn score(cli: &Cli, a: &ScoreArgs) -> Result<()> {
    let path = a.file.display().to_string();
    let rec = Recording::read(&a.file)?;
    if let Some(where_) = &rec.stopped {
        eprintln!(
            "warning: {path}: {where_}; scoring the {} records before it",
            rec.records.len()
        );
    }
    let name = a
        .exercise
        .clone()
        .or_else(|| rec.header.exercise.clone())
        .with_context(|| format!("{path}: the recording is of no exercise; name one with --exercise"))?;
    let exercise = Exercise::load(&name)?;
    let scene = source(cli);
    if let Err(e) = rec.check_model(&scene, &path) {
        if !a.force {
            return Err(e.into());
        }
        eprintln!("warning: {e} (scoring anyway: --force)");
    }
    let report = score_recording(&rec, &path, &exercise, &scene)?;
    println!("{}", serde_json::to_string_pretty(&report)?);
    if !report.pass {
        std::process::exit(2);
    }
    Ok(())
}
