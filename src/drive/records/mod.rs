//! The training record: who trained, on which exercise, how it went, in a
//! SQLite database (the user's data folder by default, `--records PATH`
//! otherwise).
//!
//! An attempt's row is written when the exercise starts (`running`) and
//! completed when it ends: `passed` or `failed` with its score, `abandoned`
//! when the session ends first. A process killed in the middle leaves its row
//! `running`; the next process to open the record on the same machine finds
//! the process gone and marks the attempt `interrupted`. The database is in
//! WAL mode with a busy timeout, so a window and a server can write to one
//! record at once, and nothing committed is lost when a process dies.

mod people;
mod query;
pub mod schema;
#[cfg(test)]
mod tests;

pub use people::{Person, PersonError};
pub use query::{AttemptFilter, AttemptRow, Forgotten, RulePoints, TraineeSummary};

mod xapi;
pub use xapi::{statement, XapiContext};

use rusqlite::{params, Connection, OptionalExtension};
use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum RecordsError {
    #[error("{path}: {source}")]
    Sqlite {
        path: String,
        #[source]
        source: rusqlite::Error,
    },
    #[error("{path}: the record's schema is version {found}, newer than this build's {supported}: open it with a newer gangway-sim")]
    TooNew { path: String, found: i64, supported: usize },
    #[error("{path}: bringing the record's schema up to version {supported}: {source}")]
    Migrate {
        path: String,
        supported: usize,
        #[source]
        source: rusqlite_migration::Error,
    },
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("no trainee '{0}' in the record")]
    NoTrainee(String),
    #[error(transparent)]
    Person(#[from] PersonError),
}

/// What an attempt is at: the exercise, its scenario and sea, and the
/// recording it goes into.
#[derive(Debug, Clone, Default)]
pub struct AttemptStart {
    /// The exercise's name (built-in) or file, and its title.
    pub exercise: String,
    pub exercise_title: String,
    pub scenario: String,
    /// The sea state, as the debrief describes it.
    pub sea: String,
    pub recording: Option<PathBuf>,
}

/// One attempt's row, by its id.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AttemptId(pub i64);

/// An open training record.
pub struct Records {
    conn: Connection,
    path: PathBuf,
}

/// Where the record lives unless `--records` says: `$XDG_DATA_HOME/gangway-sim/`
/// or `~/.local/share/gangway-sim/records.sqlite` (`None`: no home to put it in).
pub fn default_path() -> Option<PathBuf> {
    let data = std::env::var_os("XDG_DATA_HOME")
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))?;
    Some(data.join("gangway-sim").join("records.sqlite"))
}

/// This machine's name (an attempt's process is looked for on the machine that ran it).
fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "localhost".into())
}

/// Whether process `pid` runs on this machine (`None`: cannot tell here).
fn process_alive(pid: u32) -> Option<bool> {
    if pid == std::process::id() {
        return Some(true);
    }
    cfg!(target_os = "linux").then(|| Path::new(&format!("/proc/{pid}")).exists())
}

impl Records {
    /// Opens (or creates) the record at `path`, brings its schema up to date,
    /// and marks the attempts of processes gone from this machine `interrupted`.
    pub fn open(path: &Path) -> Result<Self, RecordsError> {
        let shown = path.display().to_string();
        let sql = |source| RecordsError::Sqlite {
            path: shown.clone(),
            source,
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| RecordsError::Io {
                path: dir.display().to_string(),
                source,
            })?;
        }
        let mut conn = Connection::open(path).map_err(sql)?;
        conn.busy_timeout(std::time::Duration::from_secs(10)).map_err(sql)?;
        conn.pragma_update(None, "journal_mode", "WAL").map_err(sql)?;
        conn.pragma_update(None, "foreign_keys", "ON").map_err(sql)?;
        let found: i64 = conn
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .map_err(sql)?;
        if found > schema::VERSION as i64 {
            return Err(RecordsError::TooNew {
                path: shown,
                found,
                supported: schema::VERSION,
            });
        }
        schema::migrations()
            .to_latest(&mut conn)
            .map_err(|source| RecordsError::Migrate {
                path: shown.clone(),
                supported: schema::VERSION,
                source,
            })?;
        let records = Self {
            conn,
            path: path.to_path_buf(),
        };
        records.mark_interrupted()?;
        Ok(records)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    fn sql(&self, source: rusqlite::Error) -> RecordsError {
        RecordsError::Sqlite {
            path: self.path.display().to_string(),
            source,
        }
    }

    /// The schema version of the open record.
    pub fn version(&self) -> Result<i64, RecordsError> {
        self.conn
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .map_err(|e| self.sql(e))
    }

    /// Marks `running` the attempts whose process has gone from this machine
    /// `interrupted`; returns how many.
    fn mark_interrupted(&self) -> Result<usize, RecordsError> {
        let host = host_name();
        let mut stmt = self
            .conn
            .prepare("SELECT id, pid FROM attempts WHERE outcome = 'running' AND host = ?1")
            .map_err(|e| self.sql(e))?;
        let running: Vec<(i64, u32)> = stmt
            .query_map([&host], |r| Ok((r.get(0)?, r.get(1)?)))
            .and_then(|rows| rows.collect())
            .map_err(|e| self.sql(e))?;
        let mut n = 0;
        for (id, pid) in running {
            if process_alive(pid) == Some(false) {
                n += self
                    .conn
                    .execute(
                        "UPDATE attempts SET outcome = 'interrupted',
                             ended = strftime('%Y-%m-%dT%H:%M:%fZ', 'now')
                         WHERE id = ?1 AND outcome = 'running'",
                        [id],
                    )
                    .map_err(|e| self.sql(e))?;
            }
        }
        Ok(n)
    }

    /// Starts an attempt of `trainee` (with `instructor`) at `what`: its
    /// row, `running`, committed now.
    pub fn start_attempt(
        &self,
        trainee: &Person,
        instructor: Option<&Person>,
        what: &AttemptStart,
    ) -> Result<AttemptId, RecordsError> {
        let upsert = |table: &str, p: &Person| {
            self.conn.execute(
                &format!(
                    "INSERT INTO {table} (id, display_name) VALUES (?1, ?2)
                     ON CONFLICT (id) DO UPDATE SET display_name = excluded.display_name"
                ),
                params![p.id, p.display_name],
            )
        };
        upsert("trainees", trainee).map_err(|e| self.sql(e))?;
        if let Some(i) = instructor {
            upsert("instructors", i).map_err(|e| self.sql(e))?;
        }
        self.conn
            .execute(
                "INSERT INTO attempts (uuid, trainee, instructor, exercise, exercise_title, scenario, sea, build,
                                       recording_path, host, pid)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)",
                params![
                    people::new_uuid(),
                    trainee.id,
                    instructor.map(|i| &i.id),
                    what.exercise,
                    what.exercise_title,
                    what.scenario,
                    what.sea,
                    env!("CARGO_PKG_VERSION"),
                    what.recording.as_ref().map(|p| p.display().to_string()),
                    host_name(),
                    std::process::id(),
                ],
            )
            .map_err(|e| self.sql(e))?;
        Ok(AttemptId(self.conn.last_insert_rowid()))
    }

    /// Completes an attempt with its score: `passed` or `failed`.
    pub fn finish_attempt(
        &self,
        id: AttemptId,
        report: &crate::drive::exercise::ScoreReport,
    ) -> Result<(), RecordsError> {
        let rules = serde_json::to_string(&report.rules).unwrap_or_default();
        let whole = serde_json::to_string(report).unwrap_or_default();
        self.conn
            .execute(
                "UPDATE attempts SET outcome = ?2, total = ?3, max = ?4, pass_score = ?5,
                     rules_json = ?6, report_json = ?7,
                     ended = strftime('%Y-%m-%dT%H:%M:%fZ', 'now')
                 WHERE id = ?1",
                params![
                    id.0,
                    if report.pass { "passed" } else { "failed" },
                    report.total,
                    report.max,
                    report.pass_score,
                    rules,
                    whole,
                ],
            )
            .map_err(|e| self.sql(e))?;
        Ok(())
    }

    /// Ends an attempt that is still running as `abandoned` (the session
    /// ended before the exercise did).
    pub fn abandon_attempt(&self, id: AttemptId) -> Result<(), RecordsError> {
        self.conn
            .execute(
                "UPDATE attempts SET outcome = 'abandoned', ended = strftime('%Y-%m-%dT%H:%M:%fZ', 'now')
                 WHERE id = ?1 AND outcome = 'running'",
                [id.0],
            )
            .map_err(|e| self.sql(e))?;
        Ok(())
    }

    /// Removes an attempt that is still running and never began: its
    /// trainee was replaced in the briefing, before the exercise started.
    pub fn discard_attempt(&self, id: AttemptId) -> Result<(), RecordsError> {
        self.conn
            .execute("DELETE FROM attempts WHERE id = ?1 AND outcome = 'running'", [id.0])
            .map_err(|e| self.sql(e))?;
        Ok(())
    }

    /// Keeps the fingerprint (FNV-1a, 64 bits) of the attempt's recording as
    /// it stands now, once it has ended.
    pub fn seal_recording(&self, id: AttemptId) -> Result<(), RecordsError> {
        let path: Option<String> = self
            .conn
            .query_row("SELECT recording_path FROM attempts WHERE id = ?1", [id.0], |r| {
                r.get(0)
            })
            .optional()
            .map_err(|e| self.sql(e))?
            .flatten();
        let Some(path) = path else { return Ok(()) };
        let bytes = std::fs::read(&path).map_err(|source| RecordsError::Io {
            path: path.clone(),
            source,
        })?;
        self.conn
            .execute(
                "UPDATE attempts SET recording_fnv64 = ?2 WHERE id = ?1",
                params![id.0, crate::drive::record::fnv64_bytes(&bytes)],
            )
            .map_err(|e| self.sql(e))?;
        Ok(())
    }

    /// Adds an instructor's note to an attempt.
    pub fn add_note(&self, id: AttemptId, author: Option<&str>, text: &str) -> Result<(), RecordsError> {
        self.conn
            .execute(
                "INSERT INTO notes (attempt, author, text) VALUES (?1, ?2, ?3)",
                params![id.0, author, text],
            )
            .map_err(|e| self.sql(e))?;
        Ok(())
    }
}
