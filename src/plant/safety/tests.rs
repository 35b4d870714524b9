use super::*;

fn params() -> SafetyParams {
    crate::config::params::Params::builtin().safety
}

fn quiet(t_s: f64) -> Readings {
    Readings {
        t_s,
        compensating: true,
        mru1_ok: true,
        pump_running: true,
        accumulator_bar: 200.0,
        ..Default::default()
    }
}

fn raw(set: &[(Cond, Level)]) -> [(Cond, Option<Level>); Cond::COUNT] {
    Cond::ALL.map(|c| (c, set.iter().find(|(k, _)| *k == c).map(|(_, l)| *l)))
}

const DT: f64 = 0.002;

/// Runs the system from `t0` for `secs` with the same raw conditions.
fn run(s: &mut SafetySystem, t0: f64, secs: f64, set: &[(Cond, Level)]) -> (f64, Option<Demands>) {
    let n = (secs / DT).round() as usize;
    let mut t = t0;
    for _ in 0..n {
        t += DT;
        let d = s.update(&quiet(t), &raw(set), 25_000.0);
        if d.start_lift_off.is_some() {
            return (t, Some(d));
        }
    }
    (t, None)
}

#[test]
fn an_alarm_lifts_off_only_after_its_full_countdown() {
    let p = params();
    let mut s = SafetySystem::new(p.clone());
    let alarm = [(Cond::LoadCell, Level::Alarm)];
    let (t, d) = run(&mut s, 0.0, 30.0, &alarm);
    let d = d.expect("lifted off");
    assert_eq!(d.start_lift_off, Some(LiftOffCause::Countdown));
    let raised = s
        .log()
        .iter()
        .find(|e| e.name == LogSubject::State(SafetyState::Alarm))
        .expect("alarm state logged")
        .t_s;
    assert!(
        t - raised >= p.countdown_s - 1e-6,
        "lift-off {t} s after alarm at {raised} s: the countdown is {} s",
        p.countdown_s
    );
    assert!(raised >= p.confirm_s - 1e-6, "the detector confirms before raising");
    assert_eq!(s.state(), SafetyState::LiftOff);
}

#[test]
fn a_cleared_alarm_stops_the_countdown_and_one_extension_is_allowed() {
    let p = params();
    let mut s = SafetySystem::new(p.clone());
    let alarm = [(Cond::TipExcursion, Level::Alarm)];
    let (t, d) = run(&mut s, 0.0, 3.0, &alarm);
    assert!(d.is_none());
    assert_eq!(s.state(), SafetyState::Alarm);
    let left = s.warning_remaining_s().expect("counting");
    assert!(s.extend(t).is_ok());
    assert_eq!(s.warning_remaining_s(), Some(left + p.countdown_extension_s));
    assert_eq!(s.extend(t), Err(SafetyRefusal::AlreadyExtended));
    // the condition drops to a prealarm: no lift-off, yellow
    let (t, d) = run(&mut s, t, 30.0, &[(Cond::TipExcursion, Level::Prealarm)]);
    assert!(d.is_none());
    assert_eq!(s.state(), SafetyState::Prealarm);
    assert_eq!(s.state().light(), TrafficLight::Yellow);
    assert_eq!(s.warning_remaining_s(), None);
    run(&mut s, t, 1.0, &[]);
    assert_eq!(s.state(), SafetyState::Normal);
    let events: Vec<_> = s.log().iter().map(|e| (e.event.name(), e.name.name())).collect();
    assert!(events.contains(&("clear", "tip_excursion")), "{events:?}");
}

#[test]
fn an_action_limit_keeps_the_countdown_going_and_refuses_the_extension() {
    let mut s = SafetySystem::new(params());
    let (t, _) = run(&mut s, 0.0, 1.0, &[(Cond::SlewDeviation, Level::Action)]);
    assert_eq!(s.extend(t), Err(SafetyRefusal::ActionLimit));
    // the value comes back, but the countdown runs to the lift-off
    let (_, d) = run(&mut s, t, 20.0, &[]);
    assert_eq!(d.and_then(|d| d.start_lift_off), Some(LiftOffCause::Countdown));
}

#[test]
fn a_hard_limit_lifts_off_at_once_and_is_logged_as_such() {
    let mut s = SafetySystem::new(params());
    let mut r = quiet(0.1);
    r.telescope_usage = 0.9;
    r.telescope_usage_rate = 0.3; // 0.9 + 0.3 * 0.5 s ≥ 1: the end stop within the horizon
    let d = s.update(&r, &raw(&[]), 25_000.0);
    assert_eq!(d.start_lift_off, Some(LiftOffCause::HardLimit));
    assert!(s.log().iter().any(|e| e.severity.name() == "lift_off_hard_limit"));
    // the same usage standing still is no hard limit
    let mut s = SafetySystem::new(params());
    r.telescope_usage_rate = 0.0;
    assert_eq!(s.update(&r, &raw(&[]), 25_000.0).start_lift_off, None);
}

#[test]
fn acknowledging_silences_the_horn_and_estop_and_reset_follow_their_rules() {
    let mut s = SafetySystem::new(params());
    let (t, _) = run(&mut s, 0.0, 1.0, &[(Cond::MruDisagree, Level::Alarm)]);
    assert!(s.horn());
    s.acknowledge(t);
    assert!(!s.horn());
    assert!(s
        .log()
        .iter()
        .any(|e| e.event == LogEvent::Acknowledge && e.name == LogSubject::Cond(Cond::MruDisagree)));
    assert_eq!(s.reset(t, true), Err(SafetyRefusal::NothingToReset(SafetyState::Alarm)));
    s.press_estop(t, true);
    let d = s.update(&quiet(t + DT), &raw(&[(Cond::MruDisagree, Level::Alarm)]), 25_000.0);
    assert!(d.estop && d.start_lift_off.is_none(), "an E-stop holds: no lift-off");
    assert_eq!(s.state(), SafetyState::Estop);
    assert!(s.reset(t + 2.0 * DT, false).is_ok());
    assert_eq!(s.state(), SafetyState::Normal);
}
