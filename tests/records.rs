//! The training record from the command line: a served exercise with a
//! trainee killed in the middle leaves an `interrupted` attempt in a
//! readable record; `records` lists, shows and forgets.
#![cfg(feature = "server")]

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gangway-sim"))
}

fn records_json(db: &std::path::Path, args: &[&str]) -> serde_json::Value {
    let out = bin()
        .arg("records")
        .args(args)
        .args(["--json", "--records"])
        .arg(db)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn a_served_exercise_killed_in_the_middle_leaves_an_interrupted_attempt_in_a_readable_record() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("records.sqlite");
    let mut child = bin()
        .current_dir(dir.path())
        .args(["serve", "emergency", "--serve", "127.0.0.1:0", "--no-record"])
        .args([
            "--trainee",
            "T-7",
            "--trainee-name",
            "Grace Hopper",
            "--instructor-id",
            "I-2",
        ])
        .arg("--records")
        .arg(&db)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // the attempt is written when the exercise starts
    let t0 = Instant::now();
    let running = loop {
        if db.exists() {
            let a = records_json(&db, &["attempts"]);
            if a.as_array().is_some_and(|a| !a.is_empty()) {
                break a;
            }
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no attempt after 60 s");
        std::thread::sleep(Duration::from_millis(200));
    };
    assert_eq!(running[0]["outcome"], "running");
    assert_eq!(running[0]["trainee"], "T-7");
    assert_eq!(running[0]["instructor"], "I-2");
    child.kill().unwrap(); // SIGKILL: no chance to write anything more
    child.wait().unwrap();
    let after = records_json(&db, &["attempts", "--exercise", "emergency", "--since", "2000-01-01"]);
    assert_eq!(after.as_array().map(Vec::len), Some(1));
    assert_eq!(after[0]["outcome"], "interrupted", "{after}");
    assert!(after[0]["ended"].is_string());
    let trainees = records_json(&db, &["trainees"]);
    assert_eq!(trainees[0]["display_name"], "Grace Hopper");
    let shown = records_json(&db, &["show", "T-7"]);
    assert_eq!(shown["attempts"].as_array().map(Vec::len), Some(1));
    // erased on request, and said what went
    let gone = records_json(&db, &["forget", "T-7"]);
    assert_eq!(gone["attempts"], 1);
    assert_eq!(records_json(&db, &["trainees"]), serde_json::json!([]));
}

#[test]
fn a_bad_trainee_identifier_or_date_is_refused_with_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("records.sqlite");
    let out = bin()
        .args([
            "serve",
            "emergency",
            "--serve",
            "127.0.0.1:0",
            "--no-record",
            "--for-s",
            "1",
        ])
        .args(["--trainee", "ada@centre.example", "--records"])
        .arg(&db)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("not an e-mail address"), "{err}");
    let out = bin()
        .args(["records", "attempts", "--since", "yesterday", "--records"])
        .arg(&db)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("YYYY-MM-DD"), "{err}");
    // a scenario is no exercise: no attempt to record
    let out = bin()
        .args([
            "serve",
            "amc",
            "--serve",
            "127.0.0.1:0",
            "--no-record",
            "--trainee",
            "T-1",
            "--records",
        ])
        .arg(&db)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("not an exercise"), "{err}");
}

/// The folder where `scripts/test.sh` installs the npm package `xapi-validation`.
fn xapi_node() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/xapi-node/node_modules")
}

#[test]
#[ignore = "needs Node.js and the npm package xapi-validation 2.1.4 (scripts/test.sh installs it into target/xapi-node)"]
fn every_exported_statement_passes_xapi_validation() {
    use gangway_sim::drive::exercise::{score::score_recording, Exercise};
    use gangway_sim::drive::records::{AttemptStart, Person, Records};
    assert!(
        xapi_node().join("xapi-validation").is_dir(),
        "xapi-validation is not in {}",
        xapi_node().display()
    );
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("records.sqlite");
    let r = Records::open(&db).unwrap();
    let exercise = Exercise::load("drift-off").unwrap();
    let what = AttemptStart {
        exercise: "drift-off".into(),
        exercise_title: exercise.title.clone(),
        scenario: exercise.scenario.name.clone(),
        sea: "regular swell: heave 1.00 m at 12 s".into(),
        recording: None,
    };
    let trainee = Person::new("T-042", Some("Ada Lovelace")).unwrap();
    let instructor = Person::new("I-1", Some("Grace Hopper")).unwrap();
    // a pass, a fail (the good and the bad recordings' scores), one abandoned, one running
    for (file, with_instructor) in [("good", true), ("bad", false)] {
        let path = format!(
            "{}/tests/data/exercises/drift-off-{file}.jsonl",
            env!("CARGO_MANIFEST_DIR")
        );
        let rec = gangway_sim::drive::record::Recording::read(std::path::Path::new(&path)).unwrap();
        let report = score_recording(&rec, &path, &exercise, &Default::default()).unwrap();
        let id = r
            .start_attempt(&trainee, with_instructor.then_some(&instructor), &what)
            .unwrap();
        r.finish_attempt(id, &report).unwrap();
    }
    let abandoned = r.start_attempt(&trainee, None, &what).unwrap();
    r.abandon_attempt(abandoned).unwrap();
    r.start_attempt(&trainee, None, &what).unwrap();
    let out_file = dir.path().join("statements.json");
    let out = bin()
        .args([
            "records",
            "export",
            "--home-page",
            "https://training.example.org",
            "--xapi",
        ])
        .arg(&out_file)
        .arg("--records")
        .arg(&db)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let statements: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    let verbs: Vec<&str> = statements
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["verb"]["display"]["en-US"].as_str().unwrap())
        .collect();
    assert_eq!(
        verbs,
        ["passed", "failed", "attempted"],
        "the running attempt has no statement yet"
    );
    assert_eq!(statements[0]["actor"]["account"]["name"], "T-042");
    assert!(
        !statements.to_string().contains("Lovelace"),
        "the actor is an account, not a name"
    );
    // the Learning Locker project's validator: no warning for any statement
    let script = "const v = require('xapi-validation').default; \
        const all = JSON.parse(require('fs').readFileSync(process.argv[1], 'utf8')); \
        const warnings = all.map(s => v(s)); \
        console.log(JSON.stringify(warnings)); \
        process.exit(warnings.every(w => w.length === 0) ? 0 : 1);";
    let out = Command::new("node")
        .env("NODE_PATH", xapi_node())
        .args(["-e", script])
        .arg(&out_file)
        .output()
        .expect("node runs");
    assert!(
        out.status.success(),
        "xapi-validation: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    // and it does judge: a statement whose score is out of range is refused
    let mut broken = statements.clone();
    broken[0]["result"]["score"]["scaled"] = serde_json::json!(1.5);
    let broken_file = dir.path().join("broken.json");
    std::fs::write(&broken_file, broken.to_string()).unwrap();
    let out = Command::new("node")
        .env("NODE_PATH", xapi_node())
        .args(["-e", script])
        .arg(&broken_file)
        .output()
        .expect("node runs");
    assert!(
        !out.status.success(),
        "a scaled score of 1.5 passed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn rescoring_a_recording_updates_its_attempt_and_says_so() {
    use gangway_sim::drive::records::{AttemptStart, Person, Records};
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("records.sqlite");
    let rec = dir.path().join("attempt.jsonl");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/exercises/drift-off-good.jsonl"),
        &rec,
    )
    .unwrap();
    let r = Records::open(&db).unwrap();
    let what = AttemptStart {
        exercise: "drift-off".into(),
        recording: Some(rec.clone()),
        ..Default::default()
    };
    let id = r
        .start_attempt(&Person::new("T-5", None).unwrap(), None, &what)
        .unwrap();
    r.abandon_attempt(id).unwrap();
    let out = bin()
        .current_dir(dir.path())
        .args(["score", "attempt.jsonl", "--update-record", "--records"])
        .arg(&db)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("now has this score"), "{err}");
    let score: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let a = Records::open(&db).unwrap().attempt(id).unwrap().unwrap();
    assert_eq!(a.outcome, if score["pass"] == true { "passed" } else { "failed" });
    assert_eq!(a.total, score["total"].as_f64());
    // a recording no attempt names is said to be so
    let other = dir.path().join("other.jsonl");
    std::fs::copy(&rec, &other).unwrap();
    let out = bin()
        .args(["score", "--update-record", "--records"])
        .arg(&db)
        .arg(&other)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("no attempt in the training record"),
        "{err}"
    );
}
