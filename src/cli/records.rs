//! The training record on the command line: who trains (`--trainee` on
//! `exercise` and `serve`) and `records` (the trainees, their attempts, the
//! erasure of one).

use super::Cli;
use anyhow::{Context, Result};
use gangway_sim::drive::records::{AttemptFilter, AttemptRow, Records};
use std::path::PathBuf;

/// Who is at the controls of an exercise, and the record the attempt goes into.
#[derive(clap::Args, Debug, Clone, Default)]
pub(crate) struct TraineeFlags {
    /// The trainee at the controls: a short identifier the centre chooses
    /// (letters, digits, '.', '_', '-'); the attempt goes into the training record
    #[arg(long, value_name = "ID")]
    pub(crate) trainee: Option<String>,
    /// The trainee's name as the record and the debrief show it (default: the ID)
    #[arg(long, value_name = "NAME", requires = "trainee")]
    pub(crate) trainee_name: Option<String>,
    /// The instructor's identifier (with --trainee)
    #[arg(long, value_name = "ID", requires = "trainee")]
    pub(crate) instructor_id: Option<String>,
    /// The instructor's name (default: the ID)
    #[arg(long, value_name = "NAME", requires = "instructor_id")]
    pub(crate) instructor_name: Option<String>,
    #[command(flatten)]
    pub(crate) records: RecordsFile,
}

/// Where the training record is.
#[derive(clap::Args, Debug, Clone, Default)]
pub(crate) struct RecordsFile {
    /// The training record, an SQLite file (default: the user's data folder,
    /// $XDG_DATA_HOME/gangway-sim/records.sqlite)
    #[arg(long = "records", value_name = "PATH")]
    pub(crate) path: Option<PathBuf>,
}

impl RecordsFile {
    pub(crate) fn path(&self) -> Result<PathBuf> {
        self.path
            .clone()
            .or_else(gangway_sim::drive::records::default_path)
            .context("no home folder for the training record: name one with --records PATH")
    }

    pub(crate) fn open(&self) -> Result<Records> {
        Ok(Records::open(&self.path()?)?)
    }
}

// used by `exercise` (the window) and `serve` (the server): a build with neither has no use for it
#[cfg(any(feature = "gui", feature = "server"))]
impl TraineeFlags {
    /// The trainee and instructor, checked (`None`: no `--trainee`).
    pub(crate) fn trainee(&self) -> Result<Option<gangway_sim::drive::live::sim_thread::Trainee>> {
        use gangway_sim::drive::records::Person;
        let Some(id) = &self.trainee else { return Ok(None) };
        let trainee = Person::new(id, self.trainee_name.as_deref()).context("--trainee")?;
        let instructor = match &self.instructor_id {
            Some(i) => Some(Person::new(i, self.instructor_name.as_deref()).context("--instructor-id")?),
            None => None,
        };
        Ok(Some(gangway_sim::drive::live::sim_thread::Trainee {
            trainee,
            instructor,
            records: self.records.path()?,
        }))
    }
}

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct RecordsArgs {
    /// What to read or do (default: `trainees`)
    #[command(subcommand)]
    pub(crate) what: Option<RecordsCommand>,
    /// The training record, an SQLite file (default: the user's data folder,
    /// $XDG_DATA_HOME/gangway-sim/records.sqlite)
    #[arg(long = "records", value_name = "PATH", global = true)]
    pub(crate) file: Option<PathBuf>,
    /// Print JSON instead of a table
    #[arg(long, global = true)]
    pub(crate) json: bool,
}

#[derive(clap::Subcommand, Debug, Clone)]
pub(crate) enum RecordsCommand {
    /// Every trainee, with their attempts and passes
    Trainees,
    /// One trainee's attempts, each with its score, and each exercise's trend
    Show { id: String },
    /// The attempts, oldest first
    Attempts {
        /// Only this exercise's
        #[arg(long)]
        exercise: Option<String>,
        /// Only those started on or after this date (UTC, YYYY-MM-DD)
        #[arg(long, value_name = "DATE")]
        since: Option<String>,
    },
    /// Erase a trainee's personal data: their attempts, the notes on them, and
    /// their name in their recordings' headers
    Forget { id: String },
    /// Write every ended attempt as an xAPI statement (a JSON array) for the
    /// centre's learning record store
    Export {
        /// The file to write the statements into
        #[arg(long, value_name = "FILE")]
        xapi: PathBuf,
        /// The centre's home page: the trainees' accounts are on it, and the
        /// exercises' activity IRIs are under it (http:// or https://)
        #[arg(long, value_name = "URL")]
        home_page: String,
        /// Only this trainee's
        #[arg(long, value_name = "ID")]
        trainee: Option<String>,
    },
}

/// A `YYYY-MM-DD` date, checked.
fn date(s: &str) -> Result<String> {
    let b = s.as_bytes();
    let digits = |r: std::ops::Range<usize>| b[r].iter().all(u8::is_ascii_digit);
    let ok = b.len() == 10 && b[4] == b'-' && b[7] == b'-' && digits(0..4) && digits(5..7) && digits(8..10);
    let (m, d): (u32, u32) = if ok {
        (s[5..7].parse()?, s[8..10].parse()?)
    } else {
        (0, 0)
    };
    anyhow::ensure!(
        ok && (1..=12).contains(&m) && (1..=31).contains(&d),
        "--since {s}: a date as YYYY-MM-DD"
    );
    Ok(s.to_string())
}

fn score_text(a: &AttemptRow) -> String {
    match (a.total, a.max) {
        (Some(t), Some(m)) => format!("{t:.1} of {m:.0}"),
        _ => "–".into(),
    }
}

fn print_attempts(rows: &[AttemptRow]) {
    outln!(
        "{:<6} {:<20} {:<10} {:<28} {:<11} {:>12}",
        "id",
        "started (UTC)",
        "trainee",
        "exercise",
        "outcome",
        "score"
    );
    for a in rows {
        outln!(
            "{:<6} {:<20} {:<10} {:<28} {:<11} {:>12}",
            a.id,
            a.started,
            a.trainee,
            a.exercise,
            a.outcome,
            score_text(a)
        );
    }
}

pub(crate) fn records(_cli: &Cli, a: &RecordsArgs) -> Result<()> {
    let r = RecordsFile { path: a.file.clone() }.open()?;
    match a.what.as_ref().unwrap_or(&RecordsCommand::Trainees) {
        RecordsCommand::Trainees => {
            let t = r.trainees()?;
            if a.json {
                return print_json(&t);
            }
            outln!(
                "{:<12} {:<32} {:>8} {:>7}  last started (UTC)",
                "id",
                "name",
                "attempts",
                "passed"
            );
            for p in &t {
                outln!(
                    "{:<12} {:<32} {:>8} {:>7}  {}",
                    p.id,
                    p.display_name,
                    p.attempts,
                    p.passed,
                    p.last_started.as_deref().unwrap_or("–")
                );
            }
        }
        RecordsCommand::Show { id } => {
            let person = r
                .trainee(id)?
                .with_context(|| format!("no trainee '{id}' in {}", r.path().display()))?;
            let rows = r.attempts(&AttemptFilter {
                trainee: Some(id.clone()),
                ..Default::default()
            })?;
            if a.json {
                return print_json(&serde_json::json!({ "trainee": person, "attempts": rows }));
            }
            outln!("{} ({}): {} attempts", person.display_name, person.id, rows.len());
            print_attempts(&rows);
            // each exercise's scores in order: the trend
            let mut exercises: Vec<&str> = rows.iter().map(|a| a.exercise.as_str()).collect();
            exercises.sort_unstable();
            exercises.dedup();
            for e in exercises {
                let scores: Vec<String> = rows
                    .iter()
                    .filter(|a| a.exercise == e)
                    .filter_map(|a| a.total.map(|t| format!("{t:.1}")))
                    .collect();
                outln!(
                    "{e}: {}",
                    if scores.is_empty() {
                        "no score yet".into()
                    } else {
                        scores.join(" → ")
                    }
                );
            }
        }
        RecordsCommand::Attempts { exercise, since } => {
            let rows = r.attempts(&AttemptFilter {
                exercise: exercise.clone(),
                since: since.as_deref().map(date).transpose()?,
                ..Default::default()
            })?;
            if a.json {
                return print_json(&rows);
            }
            print_attempts(&rows);
        }
        RecordsCommand::Export {
            xapi,
            home_page,
            trainee,
        } => {
            anyhow::ensure!(
                (home_page.starts_with("https://") || home_page.starts_with("http://"))
                    && home_page.len() > "https://".len()
                    && !home_page.contains(char::is_whitespace),
                "--home-page {home_page}: the centre's home page as an http:// or https:// address"
            );
            let rows = r.attempts(&AttemptFilter {
                trainee: trainee.clone(),
                ..Default::default()
            })?;
            let ctx = gangway_sim::drive::records::XapiContext {
                home_page: home_page.clone(),
            };
            let statements: Vec<serde_json::Value> = rows
                .iter()
                .filter_map(|a| gangway_sim::drive::records::statement(a, &ctx))
                .collect();
            let text = serde_json::to_string_pretty(&statements)?;
            std::fs::write(xapi, text + "\n")
                .with_context(|| format!("{}: cannot write the statements", xapi.display()))?;
            outln!(
                "{}: {} xAPI statements ({} attempts still running are not in it)",
                xapi.display(),
                statements.len(),
                rows.len() - statements.len()
            );
        }
        RecordsCommand::Forget { id } => {
            let gone = r.forget(id)?;
            if a.json {
                return print_json(&gone);
            }
            outln!(
                "forgot trainee {}: {} attempts and {} notes removed from {}; their name taken out of {} recordings",
                gone.trainee,
                gone.attempts,
                gone.notes,
                r.path().display(),
                gone.recordings_scrubbed.len()
            );
            for p in &gone.recordings_scrubbed {
                outln!("  {p}");
            }
            for p in &gone.recordings_not_scrubbed {
                eprintln!("not scrubbed: {p}");
            }
        }
    }
    Ok(())
}

/// What a `--json` command prints: the rows, pretty.
fn print_json(v: &impl serde::Serialize) -> Result<()> {
    outln!("{}", serde_json::to_string_pretty(v)?);
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_date_is_checked() {
        assert_eq!(super::date("2026-12-24").unwrap(), "2026-12-24");
        for bad in ["2026-13-01", "26-12-24", "2026/12/24", "yesterday", "2026-12-2x"] {
            assert!(super::date(bad).is_err(), "{bad}");
        }
    }
}
