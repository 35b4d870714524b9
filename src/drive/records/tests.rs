//! The training record's tests: attempts written and completed, the schema's
//! version, a killed process's attempt, two writers, and erasure.

use super::*;
use crate::drive::exercise::{score::score_recording, Exercise, ScoreReport};

fn scratch() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("gangway-records-").tempdir().unwrap()
}

/// The drift-off exercise's good recording, scored as `score` scores it.
fn scored() -> ScoreReport {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/exercises/drift-off-good.jsonl");
    let rec = crate::drive::record::Recording::read(std::path::Path::new(path)).unwrap();
    let exercise = Exercise::load("drift-off").unwrap();
    score_recording(&rec, path, &exercise, &Default::default()).unwrap()
}

/// An attempt at `exercise`, recorded into `recording`.
fn at(exercise: &str, recording: Option<&std::path::Path>) -> AttemptStart {
    AttemptStart {
        exercise: exercise.into(),
        exercise_title: format!("the {exercise} exercise"),
        scenario: format!("exercise-{exercise}"),
        sea: "regular swell".into(),
        recording: recording.map(|p| p.to_path_buf()),
    }
}

fn ada() -> Person {
    Person::new("T-001", Some("Ada Lovelace")).unwrap()
}

#[test]
fn an_attempt_is_running_from_its_start_and_keeps_its_score_at_its_end() {
    let dir = scratch();
    let db = dir.path().join("sub/records.sqlite");
    let r = Records::open(&db).unwrap();
    assert_eq!(r.version().unwrap(), schema::VERSION as i64);
    let boss = Person::new("I-7", Some("Grace")).unwrap();
    let id = r.start_attempt(&ada(), Some(&boss), &at("drift-off", None)).unwrap();
    let a = r.attempt(id).unwrap().unwrap();
    assert_eq!(
        (a.outcome.as_str(), a.total, a.ended.as_deref()),
        ("running", None, None)
    );
    assert_eq!(a.instructor.as_deref(), Some("I-7"));
    let report = scored();
    r.finish_attempt(id, &report).unwrap();
    r.add_note(id, Some("I-7"), "lifted off in good time").unwrap();
    // read back by another connection: what was committed is on disk
    let again = Records::open(&db).unwrap();
    let a = again.attempt(id).unwrap().unwrap();
    assert_eq!(a.outcome, if report.pass { "passed" } else { "failed" });
    assert_eq!(
        a.total.map(f64::to_bits),
        Some(report.total.to_bits()),
        "the score, bit for bit"
    );
    assert_eq!(a.rules.len(), report.rules.len());
    for (got, want) in a.rules.iter().zip(&report.rules) {
        assert_eq!(got.points.to_bits(), want.points.to_bits(), "{}", got.metric);
    }
    assert_eq!(a.notes, ["lifted off in good time"]);
    assert!(a.ended.is_some() && a.started <= a.ended.clone().unwrap());
    let t = again.trainees().unwrap();
    assert_eq!(t.len(), 1);
    assert_eq!((t[0].display_name.as_str(), t[0].attempts), ("Ada Lovelace", 1));
    assert_eq!(t[0].passed, i64::from(report.pass));
}

#[test]
fn a_newer_record_is_refused_with_its_version_and_an_empty_one_is_brought_up_to_date() {
    let dir = scratch();
    let db = dir.path().join("records.sqlite");
    {
        let conn = rusqlite::Connection::open(&db).unwrap();
        conn.pragma_update(None, "user_version", 99).unwrap();
    }
    let e = Records::open(&db).err().expect("refused").to_string();
    assert!(
        e.contains("version 99") && e.contains(&format!("this build's {}", schema::VERSION)),
        "{e}"
    );
    // an unversioned (new) file is migrated on open
    let fresh = dir.path().join("fresh.sqlite");
    rusqlite::Connection::open(&fresh).unwrap();
    assert_eq!(
        Records::open(&fresh).unwrap().version().unwrap(),
        schema::VERSION as i64
    );
}

#[test]
fn the_attempt_of_a_process_that_died_is_marked_interrupted_when_the_record_is_next_opened() {
    let dir = scratch();
    let db = dir.path().join("records.sqlite");
    let r = Records::open(&db).unwrap();
    let mine = r.start_attempt(&ada(), None, &at("emergency", None)).unwrap();
    // an attempt of a process that has exited (its pid is free now)
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let dead_pid = child.id();
    child.wait().unwrap();
    let theirs = r.start_attempt(&ada(), None, &at("emergency", None)).unwrap();
    r.conn
        .execute(
            "UPDATE attempts SET pid = ?1 WHERE id = ?2",
            params![dead_pid, theirs.0],
        )
        .unwrap();
    let again = Records::open(&db).unwrap();
    assert_eq!(again.attempt(theirs).unwrap().unwrap().outcome, "interrupted");
    // this process's own attempt runs on
    assert_eq!(again.attempt(mine).unwrap().unwrap().outcome, "running");
    again.abandon_attempt(mine).unwrap();
    assert_eq!(again.attempt(mine).unwrap().unwrap().outcome, "abandoned");
}

#[test]
fn two_writers_on_one_record_each_see_the_others_attempts() {
    let dir = scratch();
    let db = dir.path().join("records.sqlite");
    let (a, b) = (Records::open(&db).unwrap(), Records::open(&db).unwrap());
    let grace = Person::new("T-002", None).unwrap();
    for k in 0..20 {
        let (w, p) = if k % 2 == 0 { (&a, ada()) } else { (&b, grace.clone()) };
        let id = w.start_attempt(&p, None, &at("emergency", None)).unwrap();
        w.abandon_attempt(id).unwrap();
    }
    for r in [&a, &b] {
        assert_eq!(r.attempts(&AttemptFilter::default()).unwrap().len(), 20);
    }
    let only = AttemptFilter {
        id: None,
        trainee: Some("T-002".into()),
        exercise: Some("emergency".into()),
        since: Some("2000-01-01".into()),
    };
    assert_eq!(a.attempts(&only).unwrap().len(), 10);
    let future = AttemptFilter {
        since: Some("2999-01-01".into()),
        ..Default::default()
    };
    assert!(a.attempts(&future).unwrap().is_empty());
}

#[test]
fn forgetting_a_trainee_removes_their_rows_and_their_name_from_their_recordings() {
    let dir = scratch();
    let db = dir.path().join("records.sqlite");
    let r = Records::open(&db).unwrap();
    // a recording whose header names the trainee (the good drift-off one, copied)
    let src = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/exercises/drift-off-good.jsonl");
    let text = std::fs::read_to_string(src).unwrap();
    let (first, rest) = text.split_once('\n').unwrap();
    let mut header: serde_json::Value = serde_json::from_str(first).unwrap();
    header["trainee"] = serde_json::to_value(ada()).unwrap();
    let rec = dir.path().join("attempt.jsonl");
    std::fs::write(&rec, format!("{header}\n{rest}")).unwrap();
    let read = crate::drive::record::Recording::read(&rec).unwrap();
    assert_eq!(read.header.trainee, Some(ada()));
    let id = r.start_attempt(&ada(), None, &at("drift-off", Some(&rec))).unwrap();
    r.add_note(id, None, "a note").unwrap();
    let other = r
        .start_attempt(&Person::new("T-003", None).unwrap(), None, &at("drift-off", None))
        .unwrap();
    let gone = r.forget("T-001").unwrap();
    assert_eq!((gone.attempts, gone.notes), (1, 1));
    assert_eq!(gone.recordings_scrubbed, [rec.display().to_string()]);
    assert!(r.trainee("T-001").unwrap().is_none() && r.attempt(id).unwrap().is_none());
    assert!(r.attempt(other).unwrap().is_some(), "another trainee's attempt stays");
    // the recording still reads and replays; its header names nobody
    let read = crate::drive::record::Recording::read(&rec).unwrap();
    assert_eq!(read.header.trainee, None);
    assert!(!std::fs::read_to_string(&rec).unwrap().contains("Lovelace"));
    assert!(matches!(r.forget("T-001"), Err(RecordsError::NoTrainee(_))));
    // an erased attempt's id is never given to another
    let next = r.start_attempt(&ada(), None, &at("drift-off", None)).unwrap();
    assert!(next.0 > other.0 && next.0 > id.0, "{next:?}");
}
