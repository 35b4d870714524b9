//! The tests of `mod.rs`.

use super::*;
use crate::plant::control::Mode;

const TOML: &str = r#"
name = "t"
duration_s = 2.0
[initial]
slew_deg = 0.0
luff_deg = 0.0
telescope_m = 1.5
[vessel]
kind = "regular"
[platform]
contact = false
[[events]]
t_s = 0.0
mode = "amc"
[[events]]
t_s = 0.5
tip_vel_m_s = [0.0, 0.0, 0.05]
[[events]]
t_s = 1.0
mode = "bumper"
"#;

fn scenario() -> Scenario {
    Scenario::from_toml(TOML, "t.toml").expect("test scenario")
}

fn session(sc: Scenario) -> Session {
    Session::load(sc, &SceneSource::default(), &SessionOptions::default()).expect("starts")
}

#[test]
fn events_arrive_as_actions_at_their_step_and_refusals_are_kept() {
    let mut s = session(scenario());
    assert_eq!(s.rig().controller.mode(), Mode::Amc, "the t = 0 event applied at start");
    let mut log = ActionLog::default();
    s.run(s.step_at(1.2), &mut [&mut log]).expect("steps");
    let log = log.0;
    let dt = s.dt_s();
    assert_eq!(log.len(), 2, "{log:?}");
    assert_eq!(log[0].action, Action::TipVelocity([0.0, 0.0, 0.05]));
    assert_eq!(log[0].step, (0.5 / dt).round() as u64);
    assert_eq!(log[1].action, Action::RequestMode(Mode::Bumper));
    // no platform in this scenario: the interlock refuses, and the refusal is kept with its time
    let r = log[1].outcome.clone().unwrap_err();
    assert_eq!(s.refusals().len(), 1);
    assert!((s.refusals()[0].t_s - 1.0).abs() < 1e-9, "{}", s.refusals()[0]);
    assert_eq!(s.refusals()[0].refusal, r);
    assert_eq!(s.rig().controller.mode(), Mode::Amc, "a refusal changes nothing");
}

/// Every sink on the driver is handed each action once, in the order it was
/// applied, whoever applied it: of the session's start nothing (its t = 0
/// events are its own), an action applied between runs with the next run or
/// a hand-over, a sink's and the timeline's as the driver steps.
#[test]
fn every_sink_is_handed_each_action_once_in_order() {
    let mut s = session(scenario());
    let (mut a, mut b) = (ActionLog::default(), ActionLog::default());
    s.apply(Action::Joystick([0.1, 0.0, 0.0])).expect("between runs");
    let mut fed = Before(|s: &mut Session| {
        if s.steps() == 100 {
            s.apply(Action::Joystick([0.2, 0.0, 0.0])).expect("a sink's");
        }
    });
    s.run(s.step_at(0.6), &mut [&mut fed, &mut a, &mut b]).expect("steps");
    s.apply(Action::Acknowledge).expect("after the run");
    s.hand_over(&mut [&mut a, &mut b]);
    let steps_of = |l: &ActionLog| l.0.iter().map(|x| (x.step, x.live)).collect::<Vec<_>>();
    let half = (0.5 / s.dt_s()).round() as u64;
    let at = s.steps();
    assert_eq!(steps_of(&a), [(0, true), (100, true), (half, false), (at, true)]);
    assert_eq!(steps_of(&a), steps_of(&b), "every sink sees the same");
    // handed over once: another run with the same logs adds only what is new
    s.run(at, &mut [&mut a]).expect("no step");
    assert_eq!(a.0.len(), 4);
}

#[test]
fn a_refused_action_is_logged_with_its_reason() {
    let mut sc = scenario();
    sc.events.clear();
    let mut s = session(sc);
    let r = s.apply(Action::RequestMode(Mode::Bumper)).unwrap_err();
    assert_eq!(r, Refusal::Mode(crate::plant::control::ModeRefusal::NoPlatform));
    assert_eq!(s.refusals()[0].to_string(), format!("t = 0.000 s: {r}"));
    assert!(s.apply(Action::SetPreset("turbo".into())).is_err());
    assert_eq!(s.refusals().len(), 2);
}

#[test]
fn the_actions_a_session_received_replay_it_bit_for_bit() {
    // live: the scenario's events plus an operator's joystick input
    let mut live = session(scenario());
    let mut log = ActionLog::default();
    let mut samples = Vec::new();
    let mut operator = Before(|s: &mut Session| {
        if s.steps() == 300 {
            s.apply(Action::Joystick([0.0, 0.2, 0.0])).expect("joystick");
        }
    });
    let mut sampled = Each(|s: &Session| {
        samples.push(s.sample());
        Flow::Continue
    });
    live.run(800, &mut [&mut operator, &mut sampled, &mut log])
        .expect("steps");
    // replay: the same scenario without its timeline, fed the logged actions
    let mut sc = scenario();
    sc.events.retain(|e| e.t_s == 0.0);
    let mut replay = session(sc);
    let log = log.0;
    let mut next = 0;
    let mut logged = Before(|s: &mut Session| {
        while next < log.len() && log[next].step == s.steps() {
            let _ = s.apply(log[next].action.clone());
            next += 1;
        }
    });
    let mut compared = Each(|s: &Session| {
        let want = &samples[s.steps() as usize - 1];
        assert_eq!(&s.sample(), want, "t = {}", want.t_s);
        Flow::Continue
    });
    replay
        .run(samples.len() as u64, &mut [&mut logged, &mut compared])
        .expect("steps");
    assert_eq!(next, log.len());
}

#[test]
fn initial_joints_are_checked_against_the_loaded_model() {
    let mut sc = scenario();
    sc.initial.luff_deg = 40.0;
    let e = Session::load(sc, &SceneSource::default(), &SessionOptions::default())
        .err()
        .expect("refused");
    let text = e.to_string();
    assert!(text.contains("t.toml") && text.contains("initial.luff_deg"), "{text}");
}

#[test]
fn a_lost_joystick_centres_the_valves_and_stands_as_an_alarm_until_it_is_back() {
    let mut sc = scenario();
    sc.events.clear();
    let mut s = session(sc);
    let mut log = ActionLog::default();
    s.apply(Action::Joystick([0.8, 0.0, 0.0])).expect("joystick");
    s.run(s.step_at(1.0), &mut [&mut log]).expect("steps");
    assert!(s.sample().valve_signals[0] > 0.5, "the slew valve opens");
    let lost = Action::OperatorInput {
        connected: false,
        device: "Test Stick".into(),
    };
    s.apply(lost.clone()).expect("taken");
    assert_eq!(s.input_lost(), Some("Test Stick"));
    s.run(s.step_at(3.0), &mut [&mut log]).expect("steps");
    let smp = s.sample();
    assert!(smp
        .control
        .alarms
        .contains(crate::plant::control::Alarm::OperatorInputLost));
    assert!(
        smp.valve_signals[0].abs() < 1e-3,
        "the valve closes: {}",
        smp.valve_signals[0]
    );
    // the state travels in a checkpoint, and one written before it decodes
    let bytes = s.state_bytes().expect("encodes");
    let mut other = session(scenario());
    other.restore_state(&bytes).expect("decodes");
    assert_eq!(other.input_lost(), Some("Test Stick"));
    assert_eq!(other.sample(), s.sample());
    s.apply(Action::OperatorInput {
        connected: true,
        device: "Test Stick".into(),
    })
    .expect("taken");
    assert!(!s
        .sample()
        .control
        .alarms
        .contains(crate::plant::control::Alarm::OperatorInputLost));
    let without = s.state_bytes().expect("encodes");
    let mut back = session(scenario());
    back.restore_state(&without).expect("decodes");
    assert_eq!(back.input_lost(), None);
    // a checkpoint cut short is refused, and the session left as it was
    let before = back.state_bytes().expect("encodes");
    assert!(back.restore_state(&without[..without.len() - 1]).is_err());
    assert_eq!(back.state_bytes().expect("encodes"), before);
    assert!(log.0.iter().any(|a| a.action == lost), "recorded as an action");
}
