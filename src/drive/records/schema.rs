//! The training record's schema, one migration per version: an older
//! database is brought up to date when it is opened, a newer one refused.
//! The version is SQLite's `user_version`.

use rusqlite_migration::{Migrations, M};

/// The migrations in order; the schema's version is their count.
const STEPS: &[&str] = &[
    // 1: trainees and instructors, each attempt at an exercise, the
    // instructor's notes on an attempt (AUTOINCREMENT: an erased attempt's
    // id is never given to another)
    "CREATE TABLE trainees (
        id TEXT PRIMARY KEY,
        display_name TEXT NOT NULL,
        created TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
    );
    CREATE TABLE instructors (
        id TEXT PRIMARY KEY,
        display_name TEXT NOT NULL,
        created TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
    );
    CREATE TABLE attempts (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        uuid TEXT NOT NULL UNIQUE,
        trainee TEXT NOT NULL REFERENCES trainees(id) ON DELETE CASCADE,
        instructor TEXT REFERENCES instructors(id) ON DELETE SET NULL,
        exercise TEXT NOT NULL,
        exercise_title TEXT NOT NULL,
        scenario TEXT NOT NULL,
        sea TEXT NOT NULL,
        build TEXT NOT NULL,
        started TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
        ended TEXT,
        outcome TEXT NOT NULL DEFAULT 'running'
            CHECK (outcome IN ('running', 'passed', 'failed', 'abandoned', 'interrupted')),
        total REAL,
        max REAL,
        pass_score REAL,
        rules_json TEXT,
        recording_path TEXT,
        recording_fnv64 TEXT,
        report_json TEXT,
        host TEXT NOT NULL,
        pid INTEGER NOT NULL
    );
    CREATE INDEX attempts_by_trainee ON attempts (trainee, started);
    CREATE INDEX attempts_by_exercise ON attempts (exercise, started);
    CREATE TABLE notes (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        attempt INTEGER NOT NULL REFERENCES attempts(id) ON DELETE CASCADE,
        author TEXT,
        written TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
        text TEXT NOT NULL
    );",
];

/// This build's schema version.
pub const VERSION: usize = STEPS.len();

pub fn migrations() -> Migrations<'static> {
    Migrations::new(STEPS.iter().map(|s| M::up(s)).collect())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_migrations_are_valid() {
        assert!(super::migrations().validate().is_ok());
    }
}
