//! The window's simulation thread, without a window: commands change what it
//! publishes, pause holds the time, a single step advances exactly one step,
//! a reset starts over, and a refused mode shows its reason.
#![cfg(feature = "gui")]

mod scratch;
use gangway_sim::drive::live::sim_thread::{spawn, SimHandle};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::Action;
use gangway_sim::gui::ui::{Command, VesselChoice};
use gangway_sim::plant::control::Mode;
use scratch::scratch;
use std::time::{Duration, Instant};

/// Waits (up to 10 s) until the published status satisfies `ok`.
fn wait_for(h: &SimHandle, what: &str, ok: impl Fn(&gangway_sim::drive::live::sim_thread::Published) -> bool) {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(10) {
        if ok(&h.latest()) {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("timed out waiting for: {what}");
}

#[test]
fn commands_drive_the_simulation_thread() {
    let h = spawn(
        Default::default(),
        Scenario::load("demo").unwrap(),
        None,
        None,
        None,
        None,
        None,
    )
    .unwrap();
    wait_for(&h, "time to advance", |p| p.status.sample.t_s > 0.05);
    assert_eq!(h.latest().status.sample.control.mode, Mode::Amc, "demo starts in AMC");
    // pause: the time stops
    h.commands.send(Command::Pause(true)).unwrap();
    wait_for(&h, "paused", |p| p.status.paused);
    let t0 = h.latest().status.sample.t_s;
    std::thread::sleep(Duration::from_millis(100));
    assert_eq!(h.latest().status.sample.t_s, t0);
    // one step: exactly dt
    h.commands.send(Command::SingleStep).unwrap();
    wait_for(&h, "one step", |p| p.status.sample.t_s > t0);
    assert!((h.latest().status.sample.t_s - t0 - 0.002).abs() < 1e-9);
    // speed is clamped to 0.25–4
    h.commands.send(Command::Speed(10.0)).unwrap();
    wait_for(&h, "speed", |p| p.status.speed == 4.0);
    // bumper mode half a metre from the platform is refused, with the reason shown
    h.commands
        .send(Command::Session(Action::RequestMode(Mode::Bumper)))
        .unwrap();
    wait_for(&h, "refusal", |p| {
        p.status
            .refusal
            .as_deref()
            .is_some_and(|r| r.contains("bumper mode refused"))
    });
    assert_eq!(h.latest().status.sample.control.mode, Mode::Amc);
    // preset and joystick
    h.commands
        .send(Command::Session(Action::SetPreset("enhanced".into())))
        .unwrap();
    wait_for(&h, "preset", |p| p.status.preset == "enhanced");
    // reset onto another scenario and a still sea: time starts over, the epoch moves on
    let epoch = h.latest().epoch;
    h.commands
        .send(Command::Reset {
            scenario: "amc".into(),
            vessel: VesselChoice::Still,
        })
        .unwrap();
    wait_for(&h, "reset", |p| p.epoch == epoch + 1);
    let p = h.latest();
    assert_eq!(p.status.scenario, "amc");
    assert_eq!(p.status.preset, "enhanced", "the preset survives a reset");
    assert!(p.status.sample.t_s < 0.01);
    assert_eq!(p.vessel, gangway_sim::plant::vessel::VesselConfig::Still);
    // resume: plot samples arrive
    h.commands.send(Command::Pause(false)).unwrap();
    let start = Instant::now();
    let mut got = 0;
    while got < 3 && start.elapsed() < Duration::from_secs(10) {
        if h.samples.recv_timeout(Duration::from_millis(100)).is_ok() {
            got += 1;
        }
    }
    assert_eq!(got, 3, "plot samples");
}

#[test]
fn a_scenario_that_cannot_start_is_an_error_not_a_hang() {
    let text = "duration_s = 5.0\n[initial]\nslew_deg = 0.0\nluff_deg = 0.0\ntelescope_m = 1.5\n[control]\npreset = \"turbo\"\n";
    let sc = Scenario::from_toml(text, "bad.toml").unwrap();
    let err = spawn(Default::default(), sc, None, None, None, None, None)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("turbo"), "{err}");
}

#[test]
fn a_scenario_file_can_be_reset_to() {
    let text = "name = \"mine\"\nduration_s = 50.0\n[initial]\nslew_deg = 10.0\nluff_deg = 0.0\ntelescope_m = 1.0\n";
    let h = spawn(
        Default::default(),
        Scenario::from_toml(text, "mine.toml").unwrap(),
        None,
        None,
        None,
        None,
        None,
    )
    .unwrap();
    wait_for(&h, "time to advance", |p| p.status.sample.t_s > 0.05);
    assert!(h.latest().status.scenarios.contains(&"mine".to_string()));
    let epoch = h.latest().epoch;
    h.commands
        .send(Command::Reset {
            scenario: "mine".into(),
            vessel: VesselChoice::Scenario,
        })
        .unwrap();
    wait_for(&h, "reset", |p| p.epoch == epoch + 1);
    let p = h.latest();
    assert!(p.status.refusal.is_none(), "{:?}", p.status.refusal);
    assert!((p.status.sample.joints.position[0] - 10f64.to_radians()).abs() < 1e-6);
}

#[test]
fn the_window_records_every_live_action_into_its_recordings_folder() {
    use gangway_sim::drive::record::Recording;
    use gangway_sim::plant::safety::{Fault, FaultKind};
    let dir = scratch("window-rec");
    let h = spawn(
        Default::default(),
        Scenario::load("demo").unwrap(),
        None,
        Some(dir.to_path_buf()),
        None,
        None,
        None,
    )
    .unwrap();
    wait_for(&h, "time to advance", |p| p.status.sample.t_s > 0.05);
    h.commands
        .send(Command::Session(Action::Joystick([0.0, 0.2, 0.0])))
        .unwrap();
    h.commands
        .send(Command::Session(Action::InjectFault(Fault::new(FaultKind::PumpTrip))))
        .unwrap();
    h.commands.send(Command::Session(Action::Acknowledge)).unwrap();
    wait_for(&h, "the fault in effect", |p| {
        !p.status.sample.control.safety.faults.is_empty()
    });
    drop(h); // the window closes: the recording is flushed
    let files: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()).collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let name = files[0].file_name().unwrap().to_string_lossy().to_string();
    assert!(
        name.ends_with("-demo.jsonl") && name.len() == "YYYYMMDD-HHMMSS-demo.jsonl".len(),
        "{name}"
    );
    let rec = Recording::read(&files[0]).unwrap();
    assert_eq!(rec.header.scenario_name, "demo");
    assert!(rec.end_step.is_some_and(|n| n > 0), "the end noted: {:?}", rec.end_step);
    assert_eq!(rec.stopped, None);
    let actions: Vec<_> = rec.records.iter().map(|r| r.action.clone()).collect();
    assert_eq!(
        actions,
        vec![
            Action::Joystick([0.0, 0.2, 0.0]),
            Action::InjectFault(Fault::new(FaultKind::PumpTrip)),
            Action::Acknowledge
        ],
        "the live actions, not the scenario's timeline"
    );
}

#[test]
fn an_exercise_waits_for_its_briefing_scores_live_and_its_recording_scores_the_same() {
    use gangway_sim::drive::exercise::{score::score_recording, Exercise};
    use gangway_sim::drive::record::Recording;
    let dir = scratch("window-ex");
    // a short exercise: engage AMC, then hold it for a second, in 3 s
    let file = dir.join("short.toml");
    let text = include_str!("../assets/exercises/approach-and-connect.toml")
        .replace("duration_s = 120.0", "duration_s = 3.0")
        .replace("hold_s = 10.0", "hold_s = 1.0");
    std::fs::write(&file, text).unwrap();
    let ex = Exercise::load(file.to_str().unwrap()).unwrap();
    let h = spawn(
        Default::default(),
        ex.scenario.clone(),
        None,
        Some(dir.join("rec")),
        Some(ex.clone()),
        None,
        None,
    )
    .unwrap();
    // paused at the start, with the briefing's exercise published
    let p = h.latest();
    assert!(p.status.paused);
    let view = p.status.exercise.clone().expect("the exercise view");
    assert_eq!(view.title, "Approach and connect");
    assert!(view.finished.is_none());
    // begin, engage AMC, and run at 4x to the end
    h.commands.send(Command::Pause(false)).unwrap();
    h.commands.send(Command::Speed(4.0)).unwrap();
    h.commands
        .send(Command::Session(Action::RequestMode(Mode::Amc)))
        .unwrap();
    wait_for(&h, "the objective met", |p| {
        p.status.exercise.as_ref().is_some_and(|e| e.objectives[0].1.is_some())
    });
    wait_for(&h, "the time up", |p| {
        p.status.exercise.as_ref().is_some_and(|e| e.finished.is_some())
    });
    let p = h.latest();
    assert!(p.status.paused, "the session holds once the time is up");
    let live = p.status.exercise.clone().unwrap().finished.unwrap();
    assert!(!live.pass && !live.completed, "no landing in 3 s");
    drop(h);
    // the recording names the exercise file and scores the same headless
    let recs: Vec<_> = std::fs::read_dir(dir.join("rec"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    assert_eq!(recs.len(), 1);
    let rec = Recording::read(&recs[0]).unwrap();
    assert_eq!(rec.header.exercise.as_deref(), file.to_str());
    let again = score_recording(&rec, "r", &ex, &Default::default()).unwrap();
    assert_eq!(again.total, live.total);
    assert_eq!(again.failing, live.failing);
    assert_eq!(
        again.objectives.iter().map(|o| o.met_at_s).collect::<Vec<_>>(),
        live.objectives.iter().map(|o| o.met_at_s).collect::<Vec<_>>()
    );
}
