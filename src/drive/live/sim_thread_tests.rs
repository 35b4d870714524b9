//! The simulation thread's own tests (private access: a failure injected, a take-over).

use super::*;

/// A step that fails (here a hydraulic state made non-finite, as a
/// divergence would) stops the thread's stepping, publishes the reason for
/// the window's failure window, ends the recording, and a reset recovers.
#[test]
fn a_failed_step_is_shown_and_a_reset_recovers() {
    let (tx, _rx) = channel();
    let sc = Scenario::load("amc").expect("built-in");
    let mut t = SimThread::new(SceneSource::default(), sc, None, tx).expect("starts");
    let scratch = scratch("failure");
    let dir = scratch.path().to_path_buf();
    t.set_record_dir(Some(dir.clone()));
    for _ in 0..50 {
        t.step_once();
    }
    assert!(t.publish().status.failure.is_none());
    let recording = t.recording().expect("recording");
    t.session.rig_mut().plant.net.x[0] = f64::NAN;
    t.step_once();
    let failure = t.publish().status.failure.clone().expect("a failure is published");
    assert!(failure.contains("t = 0.1000"), "{failure}");
    // nothing steps until the reset, and the recording was ended and kept
    let steps = t.session.steps();
    t.step_once();
    t.advance();
    assert_eq!(t.session.steps(), steps);
    assert!(t.recording().is_none());
    let rec = crate::drive::record::Recording::read(&recording).expect("a readable recording");
    assert_eq!(rec.end_step, Some(steps));
    // the reset from the failure window starts over, stepping again
    t.handle(Command::Reset {
        scenario: "amc".into(),
        vessel: VesselChoice::Scenario,
    });
    assert!(t.publish().status.failure.is_none());
    t.step_once();
    assert_eq!(t.session.steps(), 1);
    t.stop_recording();
}

/// Records `demo` for `steps` steps with `live` actions at their steps into
/// DIR/original.jsonl; the recording, its path, and every sample from t = 0.
fn record_demo(
    dir: &std::path::Path,
    steps: u64,
    live: &[(u64, Action)],
) -> (crate::drive::record::Recording, std::path::PathBuf, Vec<Sample>) {
    use crate::drive::record::{Header, Recorder, Recording};
    let sc = Scenario::load("demo").unwrap();
    let source = SceneSource::default();
    let mut s = Session::load(sc.clone(), &source, &SessionOptions::default()).unwrap();
    let path = dir.join("original.jsonl");
    let mut rec = Recorder::create(&path, &Header::new(&sc, &source, None, None).unwrap()).unwrap();
    let mut samples = vec![s.sample()];
    let mut operator = crate::drive::session::Before(|s: &mut Session| {
        let now = s.steps();
        for (_, a) in live.iter().filter(|(k, _)| *k == now) {
            s.apply(a.clone()).unwrap();
        }
    });
    let mut sampled = crate::drive::session::Each(|s: &Session| {
        samples.push(s.sample());
        crate::drive::session::Flow::Continue
    });
    s.run(steps, &mut [&mut operator, &mut sampled, &mut rec]).unwrap();
    rec.end(s.steps());
    (Recording::read(&path).unwrap(), path, samples)
}

/// A fresh scratch folder, removed when the test ends (passed or failed).
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("gangway-{name}-"))
        .tempdir()
        .expect("a scratch folder")
}

/// Take over at t = 30 s (step 15,000, where the recording has a
/// checkpoint) of a recording whose live actions all come before it: the
/// state there is the recorded one bit for bit, and with no new input the
/// session goes on exactly as the recorded one did. The new
/// recording references the original, carries its records, and replays
/// alone to the same end.
#[test]
fn a_take_over_goes_on_from_the_exact_recorded_state() {
    use crate::drive::record::Recording;
    let scratch = scratch("takeover");
    let dir = scratch.path().to_path_buf();
    // the original: demo (AMC, regular swell) with live joystick input
    let live = [
        (500, Action::Joystick([0.2, 0.0, -0.3])),
        (1500, Action::Joystick([0.0; 3])),
    ];
    let (recording, path, samples) = record_demo(&dir, 17_500, &live);
    assert_eq!(recording.checkpoints.len(), 3, "at 10, 20 and 30 s");
    // samples[k] is the state after k steps
    let original = &samples[1..];
    let (sc, source) = (recording.scenario("r").unwrap(), SceneSource::default());
    // take over at 15,000 (30 s)
    let (tx, _rx) = channel();
    let mut t = SimThread::new(source, sc, None, tx).unwrap();
    t.record_dir = Some(dir.join("new"));
    t.take_over(&recording, &path.display().to_string(), 15_000).unwrap();
    assert_eq!(t.session.steps(), 15_000);
    assert_eq!(t.session.sample(), original[14_999], "the recorded state, bit for bit");
    for k in 15_000..17_500 {
        t.step_once();
        assert_eq!(t.session.sample(), original[k], "step {}", k + 1);
    }
    let new_path = t.recording().expect("recording again");
    t.stop_recording();
    let new = Recording::read(&new_path).unwrap();
    assert_eq!(
        new.header.references.as_deref(),
        Some(path.display().to_string().as_str())
    );
    assert_eq!(new.records, recording.records, "the original's records before 15,000");
    assert_eq!(new.end_step, Some(17_500));
    // the new recording replays alone to the same end
    let mut last = None;
    new.replay_observed("new", &SceneSource::default(), |r| {
        if let crate::drive::record::Replayed::Step(s) = r {
            last = Some(s.sample());
        }
    })
    .unwrap();
    assert_eq!(last, Some(original[17_499]));
}

/// Playback: the recording's checkpoints every 10 s and the alarm marks; a
/// seek anywhere (forward or back) gives the recorded state bit for bit, play
/// goes on as recorded, it holds at the end, and "Take over" goes on live
/// into a new recording that carries the records before it.
#[test]
fn a_replay_seeks_to_the_recorded_state_and_takes_over() {
    use crate::drive::record::Recording;
    let scratch = scratch("playback");
    let dir = scratch.path().to_path_buf();
    let live = [
        (2000, Action::Joystick([0.3, 0.0, 0.0])),
        (6000, Action::Joystick([0.0; 3])),
        (9000, Action::Acknowledge),
    ];
    let (recording, path, original) = record_demo(&dir, 15_000, &live);
    let (sc, source) = (recording.scenario("r").unwrap(), SceneSource::default());
    let (tx, _rx) = channel();
    let mut t = SimThread::new(source, sc, None, tx).unwrap();
    t.record_dir = Some(dir.join("new"));
    t.open_replay(recording.clone(), &path.display().to_string()).unwrap();
    assert!(t.paused && t.recording().is_none(), "paused at 0, nothing recorded");
    assert_eq!(t.playback.as_ref().unwrap().checkpoints(), 4, "0, 10, 20 and 30 s");
    assert!(t.playback.as_ref().unwrap().from_file(), "the recording's own");
    let view = t.publish().status.replay.clone().expect("the timeline");
    assert!((view.duration_s - 30.0).abs() < 1e-9);
    // seek forward, then back: the recorded state each time
    for (t_s, step) in [(15.0, 7500), (3.0, 1500), (29.99, 14_995)] {
        t.handle(Command::Seek(t_s));
        assert_eq!(t.session.steps(), step);
        assert_eq!(t.session.sample(), original[step as usize], "seek to {t_s} s");
    }
    // play from 3 s on: as recorded, across the joystick records
    t.handle(Command::Seek(3.0));
    for k in 1501..=2600 {
        t.step_once();
        assert_eq!(t.session.sample(), original[k], "step {k}");
    }
    // live input is refused while it plays
    t.handle(Command::Session(Action::Joystick([1.0, 0.0, 0.0])));
    assert!(t.publish().status.refusal.clone().unwrap().contains("take over"));
    // the end holds
    t.handle(Command::Seek(30.0));
    t.paused = false;
    t.step_once();
    assert_eq!(t.session.steps(), 15_000);
    assert!(t.paused);
    // take over at 12.5 s: live, recorded, with the records before it (a
    // record at the very step taken over at is the future: not carried)
    t.handle(Command::Seek(12.5));
    t.handle(Command::TakeOver);
    assert!(t.publish().status.replay.is_none());
    t.step_once();
    assert_eq!(t.session.sample(), original[6251]);
    let new_path = t.recording().expect("recording");
    t.stop_recording();
    let new = Recording::read(&new_path).unwrap();
    assert_eq!(
        new.header.references.as_deref(),
        Some(path.display().to_string().as_str())
    );
    assert_eq!(
        new.records,
        recording.records[..2].to_vec(),
        "the two joystick records before 12.5 s"
    );
}

/// A reset during a playback or after a take-over starts the scenario afresh
/// and live: the playback is over, and the new recording references nothing.
#[test]
fn a_reset_ends_a_playback_and_forgets_the_original() {
    use crate::drive::record::Recording;
    let scratch = scratch("reset-playback");
    let dir = scratch.path().to_path_buf();
    let (recording, path, _) = record_demo(&dir, 3000, &[(500, Action::Joystick([0.2, 0.0, 0.0]))]);
    let (tx, _rx) = channel();
    let sc = recording.scenario("r").unwrap();
    let mut t = SimThread::new(SceneSource::default(), sc, None, tx).unwrap();
    t.record_dir = Some(dir.join("new"));
    t.open_replay(recording.clone(), &path.display().to_string()).unwrap();
    t.handle(Command::Seek(4.0));
    t.handle(Command::Reset {
        scenario: "demo".into(),
        vessel: VesselChoice::Scenario,
    });
    assert!(t.publish().status.replay.is_none(), "the playback is over");
    assert_eq!(t.session.steps(), 0);
    t.take_over(&recording, &path.display().to_string(), 1000).unwrap();
    t.handle(Command::Reset {
        scenario: "demo".into(),
        vessel: VesselChoice::Scenario,
    });
    let fresh = t.recording().expect("recording the reset session");
    t.stop_recording();
    let rec = Recording::read(&fresh).unwrap();
    assert_eq!(rec.header.references, None, "a reset is no take-over");
    assert!(rec.records.is_empty());
}

/// A reset onto another sea during a recorded session goes on recording: the
/// first file is ended at the reset, a second one follows it (its header
/// names the first), says where in the panel, and replays the new sea.
#[test]
fn a_reset_onto_another_sea_goes_on_recording_into_a_linked_file() {
    use crate::drive::record::Recording;
    let scratch = scratch("reset-record");
    let dir = scratch.path().to_path_buf();
    let (tx, _rx) = channel();
    let sc = Scenario::load("demo").expect("built-in");
    let mut t = SimThread::new(SceneSource::default(), sc, None, tx).expect("starts");
    t.set_record_dir(Some(dir.clone()));
    let first = t.recording().expect("recording");
    for _ in 0..100 {
        t.step_once();
    }
    let sea = VesselChoice::Irregular { hs_m: 2.0, tp_s: 9.0 };
    t.handle(Command::Reset {
        scenario: "demo".into(),
        vessel: sea,
    });
    let second = t.recording().expect("still recording after the reset");
    assert_ne!(first, second);
    let note = t.publish().status.recording.clone().expect("the panel says where");
    assert!(note.contains(&second.display().to_string()), "{note}");
    t.handle(Command::Session(Action::InstructorNote("after the reset".into())));
    for _ in 0..50 {
        t.step_once();
    }
    t.stop_recording();
    let a = Recording::read(&first).expect("the first file");
    assert_eq!(a.end_step, Some(100), "ended at the reset");
    let b = Recording::read(&second).expect("the second file");
    assert_eq!(b.header.follows.as_deref(), Some(first.display().to_string().as_str()));
    assert_eq!(b.end_step, Some(50));
    assert!(b
        .records
        .iter()
        .any(|r| r.action == Action::InstructorNote("after the reset".into())));
    // its scenario is the new sea, so it replays what was lived
    let scenario = b.scenario(&second.display().to_string()).expect("its scenario");
    assert_eq!(scenario.name, "demo");
    assert_eq!(scenario.vessel, vessel_config(sea, &VesselConfig::Still));
}

/// A take-over from a recording of an exercise goes on as that exercise:
/// scored from the recording's start, paused at the briefing, and recorded
/// under the exercise's name, so that `score` takes the new file.
#[test]
fn a_take_over_from_an_exercise_recording_keeps_the_exercise() {
    use crate::drive::record::Recording;
    let scratch = scratch("takeover-exercise");
    let dir = scratch.path().to_path_buf();
    let (tx, _rx) = channel();
    let ex = crate::drive::exercise::Exercise::load("emergency").expect("built-in");
    let mut t = SimThread::new(SceneSource::default(), ex.scenario.clone(), None, tx).expect("starts");
    t.set_exercise(Some(ex.clone()));
    t.set_record_dir(Some(dir.join("original")));
    let original = t.recording().expect("recording");
    for _ in 0..1000 {
        t.step_once();
    }
    t.stop_recording();
    let rec = Recording::read(&original).expect("readable");
    assert_eq!(rec.header.exercise.as_deref(), Some("emergency"));
    let (tx, _rx) = channel();
    let mut t = SimThread::new(SceneSource::default(), Scenario::load("demo").unwrap(), None, tx).expect("starts");
    t.record_dir = Some(dir.join("new"));
    t.take_over(&rec, &original.display().to_string(), 600)
        .expect("takes over");
    let view = t.publish().status.exercise.clone().expect("the exercise goes on");
    assert_eq!(view.name, "emergency");
    assert!((view.t_s - 1.2).abs() < 1e-9, "scored from the start: {}", view.t_s);
    assert!(t.paused, "the briefing waits for Begin");
    let new = t.recording().expect("recording the take-over");
    t.stop_recording();
    let b = Recording::read(&new).expect("readable");
    assert_eq!(b.header.exercise.as_deref(), Some("emergency"));
    assert_eq!(
        b.header.references.as_deref(),
        Some(original.display().to_string().as_str())
    );
}

/// An exercise with a trainee is an attempt from its start, and its end
/// keeps the score that `score` gives its recording, bit for bit.
#[test]
fn an_exercise_with_a_trainee_is_an_attempt_scored_as_its_recording_is() {
    use crate::drive::records::{Person, Records};
    let scratch = scratch("attempt");
    let dir = scratch.path().to_path_buf();
    let db = dir.join("records.sqlite");
    let (tx, _rx) = channel();
    let ex = crate::drive::exercise::Exercise::load("emergency").expect("built-in");
    let mut t = SimThread::new(SceneSource::default(), ex.scenario.clone(), None, tx).expect("starts");
    t.set_exercise(Some(ex.clone()));
    t.set_trainee(Some(Trainee {
        trainee: Person::new("T-042", Some("Ada Lovelace")).unwrap(),
        instructor: Some(Person::new("I-1", None).unwrap()),
        records: db.clone(),
    }));
    t.set_record_dir(Some(dir.join("recordings")));
    let id = t.attempt().expect("an attempt from the start");
    let running = Records::open(&db).unwrap().attempt(id).unwrap().unwrap();
    assert_eq!(
        (running.outcome.as_str(), running.exercise.as_str()),
        ("running", "emergency")
    );
    let recording = t.recording().expect("recording");
    t.run_until(u64::MAX);
    assert!(t
        .publish()
        .status
        .exercise
        .as_ref()
        .is_some_and(|e| e.finished.is_some()));
    t.stop_recording();
    let rec = crate::drive::record::Recording::read(&recording).unwrap();
    assert_eq!(
        rec.header.trainee.as_ref().map(|p| p.display_name.as_str()),
        Some("Ada Lovelace")
    );
    assert_eq!(rec.header.instructor.as_ref().map(|p| p.id.as_str()), Some("I-1"));
    // the debrief names them
    let data = crate::drive::report::collect(
        &rec,
        &recording.display().to_string(),
        &SceneSource::default(),
        Some(&ex),
    )
    .unwrap();
    let html = crate::drive::report::render_html(&data).unwrap();
    assert!(html.contains("Ada Lovelace (T-042)") && html.contains("I-1 (I-1)"));
    let want = crate::drive::exercise::score::score_recording(
        &rec,
        &recording.display().to_string(),
        &ex,
        &SceneSource::default(),
    )
    .unwrap();
    let a = Records::open(&db).unwrap().attempt(id).unwrap().unwrap();
    assert_eq!(a.outcome, if want.pass { "passed" } else { "failed" });
    assert_eq!(
        a.total.map(f64::to_bits),
        Some(want.total.to_bits()),
        "{:?} against {}",
        a.total,
        want.total
    );
    assert_eq!(
        a.recording_path.as_deref(),
        Some(recording.display().to_string().as_str())
    );
    let bytes = std::fs::read(&recording).unwrap();
    assert_eq!(a.recording_fnv64, Some(crate::drive::record::fnv64_bytes(&bytes)));
    // a session that ends before its exercise does leaves it abandoned
    let name = t.original.name.clone();
    t.reset(&name, VesselChoice::Scenario);
    let again = t.attempt().expect("the next attempt");
    assert_ne!(again, id);
    t.stop_recording();
    let b = Records::open(&db).unwrap().attempt(again).unwrap().unwrap();
    assert_eq!(b.outcome, "abandoned");
}

/// The briefing names the trainee before "Begin": the recording starts again
/// with them in its header (one file, the actions so far carried), and the
/// attempt starts; once the exercise runs, a trainee is no longer named.
#[test]
fn a_trainee_named_in_the_briefing_is_in_the_recording_and_the_record() {
    use crate::drive::records::Records;
    let scratch = scratch("briefing-trainee");
    let dir = scratch.path().to_path_buf();
    let db = dir.join("records.sqlite");
    let (tx, _rx) = channel();
    let ex = crate::drive::exercise::Exercise::load("emergency").expect("built-in");
    let mut t = SimThread::new(SceneSource::default(), ex.scenario.clone(), None, tx).expect("starts");
    t.set_exercise(Some(ex));
    // a trainee named on the command line, then another in the briefing
    t.set_trainee(Some(Trainee {
        trainee: crate::drive::records::Person::new("T-1", None).unwrap(),
        instructor: None,
        records: db.clone(),
    }));
    t.set_record_dir(Some(dir.join("recordings")));
    let first = t.attempt().expect("the command line's trainee's attempt");
    t.handle(Command::Session(Action::RequestMode(crate::plant::control::Mode::Amc)));
    t.handle(Command::Trainee {
        id: "T-9".into(),
        name: "Ada".into(),
    });
    let id = t.attempt().expect("the attempt starts");
    let files: Vec<_> = std::fs::read_dir(dir.join("recordings")).unwrap().collect();
    assert_eq!(files.len(), 1, "one recording: {files:?}");
    let path = t.recording().unwrap();
    t.step_once();
    t.handle(Command::Trainee {
        id: "T-10".into(),
        name: String::new(),
    });
    assert!(t
        .notice
        .as_deref()
        .is_some_and(|n| n.contains("before the exercise begins")));
    t.stop_recording();
    let rec = crate::drive::record::Recording::read(&path).unwrap();
    assert_eq!(rec.header.trainee.as_ref().map(|p| p.id.as_str()), Some("T-9"));
    assert_eq!(rec.records.len(), 1, "the mode request made before the name is carried");
    let r = Records::open(&db).unwrap();
    let a = r.attempt(id).unwrap().unwrap();
    assert_eq!((a.trainee.as_str(), a.outcome.as_str()), ("T-9", "abandoned"));
    assert_eq!(a.recording_path.as_deref(), Some(path.display().to_string().as_str()));
    assert_ne!(first, id);
    assert!(
        r.attempt(first).unwrap().is_none(),
        "the replaced trainee's attempt never began"
    );
}
