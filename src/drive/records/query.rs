//! The record, read: the trainees, their attempts, and the erasure of a
//! trainee's personal data.

use super::{AttemptId, Person, Records, RecordsError};
use rusqlite::{params, OptionalExtension};

/// A trainee and their attempts in short.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TraineeSummary {
    pub id: String,
    pub display_name: String,
    pub attempts: i64,
    pub passed: i64,
    /// When their last attempt started (UTC, ISO 8601).
    pub last_started: Option<String>,
}

/// One rule's score in an attempt.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RulePoints {
    pub metric: String,
    pub value: Option<f64>,
    pub unit: String,
    pub points: f64,
    pub max_points: f64,
}

/// One attempt at an exercise.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AttemptRow {
    pub id: i64,
    pub uuid: String,
    pub trainee: String,
    pub instructor: Option<String>,
    pub exercise: String,
    pub exercise_title: String,
    pub scenario: String,
    pub sea: String,
    /// The build that ran it (the crate version).
    pub build: String,
    pub started: String,
    pub ended: Option<String>,
    /// From its start to its end, s (`None`: still running).
    pub duration_s: Option<f64>,
    /// running, passed, failed, abandoned or interrupted
    pub outcome: String,
    pub total: Option<f64>,
    pub max: Option<f64>,
    pub pass_score: Option<f64>,
    pub rules: Vec<RulePoints>,
    pub recording_path: Option<String>,
    pub recording_fnv64: Option<String>,
    pub notes: Vec<String>,
}

/// Which attempts to list.
#[derive(Debug, Clone, Default)]
pub struct AttemptFilter {
    /// Only this attempt.
    pub id: Option<i64>,
    pub trainee: Option<String>,
    pub exercise: Option<String>,
    /// Started on or after this date or instant (UTC, `YYYY-MM-DD` or ISO 8601).
    pub since: Option<String>,
}

/// What erasing a trainee removed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Forgotten {
    pub trainee: String,
    pub attempts: i64,
    pub notes: i64,
    /// The recordings whose header no longer names them.
    pub recordings_scrubbed: Vec<String>,
    /// The recordings that could not be scrubbed, and why.
    pub recordings_not_scrubbed: Vec<String>,
}

/// A rule's points from the stored score report's rules.
fn rules_of(json: Option<String>) -> Vec<RulePoints> {
    let Some(Ok(serde_json::Value::Array(rules))) = json.map(|j| serde_json::from_str(&j)) else {
        return Vec::new();
    };
    rules
        .iter()
        .map(|r| RulePoints {
            metric: r["metric"].as_str().unwrap_or_default().to_string(),
            value: r["value"].as_f64(),
            unit: r["unit"].as_str().unwrap_or_default().to_string(),
            points: r["points"].as_f64().unwrap_or(0.0),
            max_points: r["max_points"].as_f64().unwrap_or(0.0),
        })
        .collect()
}

impl Records {
    /// Every trainee, by identifier.
    pub fn trainees(&self) -> Result<Vec<TraineeSummary>, RecordsError> {
        let mut stmt = self
            .conn
            .prepare(
                "SELECT t.id, t.display_name, count(a.id), count(CASE WHEN a.outcome = 'passed' THEN 1 END),
                        max(a.started)
                 FROM trainees t LEFT JOIN attempts a ON a.trainee = t.id
                 GROUP BY t.id ORDER BY t.id",
            )
            .map_err(|e| self.sql(e))?;
        let rows = stmt
            .query_map([], |r| {
                Ok(TraineeSummary {
                    id: r.get(0)?,
                    display_name: r.get(1)?,
                    attempts: r.get(2)?,
                    passed: r.get(3)?,
                    last_started: r.get(4)?,
                })
            })
            .and_then(|rows| rows.collect())
            .map_err(|e| self.sql(e));
        rows
    }

    /// A trainee by identifier.
    pub fn trainee(&self, id: &str) -> Result<Option<Person>, RecordsError> {
        self.conn
            .query_row("SELECT id, display_name FROM trainees WHERE id = ?1", [id], |r| {
                Ok(Person {
                    id: r.get(0)?,
                    display_name: r.get(1)?,
                })
            })
            .optional()
            .map_err(|e| self.sql(e))
    }

    /// The attempts `filter` asks for, oldest first.
    pub fn attempts(&self, filter: &AttemptFilter) -> Result<Vec<AttemptRow>, RecordsError> {
        let mut stmt = self
            .conn
            .prepare(
                "SELECT id, uuid, trainee, instructor, exercise, started, ended, outcome, total, max,
                        pass_score, rules_json, recording_path, recording_fnv64, exercise_title, scenario, sea,
                        build, (julianday(ended) - julianday(started)) * 86400.0
                 FROM attempts
                 WHERE (?1 IS NULL OR trainee = ?1) AND (?2 IS NULL OR exercise = ?2)
                   AND (?3 IS NULL OR started >= ?3) AND (?4 IS NULL OR id = ?4)
                 ORDER BY started, id",
            )
            .map_err(|e| self.sql(e))?;
        let mut rows: Vec<AttemptRow> = stmt
            .query_map(params![filter.trainee, filter.exercise, filter.since, filter.id], |r| {
                Ok(AttemptRow {
                    id: r.get(0)?,
                    uuid: r.get(1)?,
                    trainee: r.get(2)?,
                    instructor: r.get(3)?,
                    exercise: r.get(4)?,
                    exercise_title: r.get(14)?,
                    scenario: r.get(15)?,
                    sea: r.get(16)?,
                    build: r.get(17)?,
                    started: r.get(5)?,
                    ended: r.get(6)?,
                    duration_s: r.get(18)?,
                    outcome: r.get(7)?,
                    total: r.get(8)?,
                    max: r.get(9)?,
                    pass_score: r.get(10)?,
                    rules: rules_of(r.get(11)?),
                    recording_path: r.get(12)?,
                    recording_fnv64: r.get(13)?,
                    notes: Vec::new(),
                })
            })
            .and_then(|rows| rows.collect())
            .map_err(|e| self.sql(e))?;
        let mut notes = self
            .conn
            .prepare("SELECT text FROM notes WHERE attempt = ?1 ORDER BY written, id")
            .map_err(|e| self.sql(e))?;
        for a in &mut rows {
            a.notes = notes
                .query_map([a.id], |r| r.get(0))
                .and_then(|n| n.collect())
                .map_err(|e| self.sql(e))?;
        }
        Ok(rows)
    }

    /// One attempt by id.
    pub fn attempt(&self, id: AttemptId) -> Result<Option<AttemptRow>, RecordsError> {
        let one = AttemptFilter {
            id: Some(id.0),
            ..Default::default()
        };
        Ok(self.attempts(&one)?.pop())
    }

    /// The attempt recorded into the file at `recording` (the same file,
    /// whichever path names it), the newest if several name it.
    pub fn attempt_of_recording(&self, recording: &std::path::Path) -> Result<Option<AttemptId>, RecordsError> {
        let want = std::fs::canonicalize(recording).ok();
        let mut stmt = self
            .conn
            .prepare("SELECT id, recording_path FROM attempts WHERE recording_path IS NOT NULL ORDER BY id DESC")
            .map_err(|e| self.sql(e))?;
        let rows: Vec<(i64, String)> = stmt
            .query_map([], |r| Ok((r.get(0)?, r.get(1)?)))
            .and_then(|rows| rows.collect())
            .map_err(|e| self.sql(e))?;
        Ok(rows
            .into_iter()
            .find(|(_, p)| {
                let same = std::path::Path::new(p) == recording;
                same || (want.is_some() && std::fs::canonicalize(p).ok() == want)
            })
            .map(|(id, _)| AttemptId(id)))
    }

    /// Erases trainee `id`'s personal data: their row, their attempts and
    /// the notes on them, and their name in their recordings' headers (the
    /// recordings themselves, the sessions' actions, stay).
    pub fn forget(&self, id: &str) -> Result<Forgotten, RecordsError> {
        if self.trainee(id)?.is_none() {
            return Err(RecordsError::NoTrainee(id.into()));
        }
        let recordings: Vec<String> = {
            let mut stmt = self
                .conn
                .prepare("SELECT recording_path FROM attempts WHERE trainee = ?1 AND recording_path IS NOT NULL")
                .map_err(|e| self.sql(e))?;
            let paths = stmt
                .query_map([id], |r| r.get(0))
                .and_then(|rows| rows.collect())
                .map_err(|e| self.sql(e))?;
            paths
        };
        let notes: i64 = self
            .conn
            .query_row(
                "SELECT count(*) FROM notes WHERE attempt IN (SELECT id FROM attempts WHERE trainee = ?1)",
                [id],
                |r| r.get(0),
            )
            .map_err(|e| self.sql(e))?;
        let attempts: i64 = self
            .conn
            .query_row("SELECT count(*) FROM attempts WHERE trainee = ?1", [id], |r| r.get(0))
            .map_err(|e| self.sql(e))?;
        // the attempts and their notes go with the trainee (ON DELETE CASCADE)
        self.conn
            .execute("DELETE FROM trainees WHERE id = ?1", [id])
            .map_err(|e| self.sql(e))?;
        let (mut scrubbed, mut not_scrubbed) = (Vec::new(), Vec::new());
        for path in recordings {
            match crate::drive::record::scrub_person(std::path::Path::new(&path), id) {
                Ok(true) => scrubbed.push(path),
                Ok(false) => {}
                Err(e) => not_scrubbed.push(format!("{path}: {e}")),
            }
        }
        Ok(Forgotten {
            trainee: id.into(),
            attempts,
            notes,
            recordings_scrubbed: scrubbed,
            recordings_not_scrubbed: not_scrubbed,
        })
    }
}
