//! Exercises and their scoring: each built-in exercise
//! loads; a good scripted run of each (a recording in `tests/data/exercises/`,
//! made by `examples/exercise_runs.rs`) passes and a bad one fails with the
//! failing rules named; the rules score linearly between their marks; a bad
//! exercise file is refused naming the file and the key; `score` prints JSON
//! and says pass or fail in its exit status.

use gangway_sim::drive::exercise::score::{rule_score, score_recording};
use gangway_sim::drive::exercise::{Exercise, Metric, Rule, ScoreReport, BUILTIN};
use gangway_sim::drive::record::Recording;
use std::path::Path;

fn score(file: &str) -> ScoreReport {
    let path = Path::new("tests/data/exercises").join(file);
    let rec = Recording::read(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(rec.stopped, None, "{file} is whole");
    let name = rec.header.exercise.clone().expect("an exercise recording");
    let ex = Exercise::load(&name).unwrap();
    score_recording(&rec, file, &ex, &Default::default()).unwrap()
}

fn points(r: &ScoreReport, m: Metric) -> (Option<f64>, f64) {
    let rule = r.rules.iter().find(|x| x.metric == m).expect("the rule");
    (rule.value, rule.points)
}

#[test]
fn every_built_in_exercise_loads_with_its_briefing_objectives_and_rules() {
    for (name, _) in BUILTIN {
        let ex = Exercise::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(ex.briefing.len() > 100, "{name}");
        assert!(!ex.objectives.is_empty() && !ex.rules.is_empty(), "{name}");
        assert_eq!(ex.scenario.name, format!("exercise-{name}"));
        assert!(ex.pass_score > 0.0 && ex.pass_score <= ex.max_points(), "{name}");
    }
}

#[test]
fn approach_and_connect_good_passes_and_the_careless_one_fails() {
    let good = score("approach-and-connect-good.jsonl");
    assert!(good.pass && good.completed, "{:?}", good.failing);
    // a slow approach lands at about F_d, far under the rule's full marks
    let (peak, pts) = points(&good, Metric::LandingPeakForceN);
    assert!(peak.unwrap() < 8000.0 && pts == 30.0, "{peak:?}");
    assert!(good.objectives.iter().all(|o| o.met_at_s.is_some()));
    let bad = score("approach-and-connect-bad.jsonl");
    assert!(!bad.pass && !bad.completed);
    // full speed into the platform and a second of pushing: a harder landing,
    // alarms, and the connection never made
    let (bad_peak, _) = points(&bad, Metric::LandingPeakForceN);
    assert!(bad_peak.unwrap() > 2.0 * peak.unwrap(), "{bad_peak:?} vs {peak:?}");
    assert!(points(&bad, Metric::Alarms).0.unwrap() >= 1.0);
    assert!(
        bad.failing.iter().any(|f| f.contains("objective 3 not met")),
        "{:?}",
        bad.failing
    );
    assert!(bad.total < good.total);
}

#[test]
fn hold_for_transfer_fails_a_lift_off_on_green() {
    let good = score("hold-for-transfer-good.jsonl");
    assert!(good.pass, "{:?}", good.failing);
    // the rising sea raises a pre-alarm; the trainee acknowledged it in 2 s
    assert!(points(&good, Metric::Prealarms).0.unwrap() >= 1.0);
    let (reaction, _) = points(&good, Metric::ReactionTimeS);
    assert!((reaction.unwrap() - 2.0).abs() < 0.01, "{reaction:?}");
    let bad = score("hold-for-transfer-bad.jsonl");
    assert!(!bad.pass);
    assert_eq!(bad.unsafe_actions.len(), 1);
    assert!(bad.unsafe_actions[0].what.contains("green"), "{:?}", bad.unsafe_actions);
    assert!(
        bad.failing.iter().any(|f| f.starts_with("unsafe_actions")),
        "{:?}",
        bad.failing
    );
}

#[test]
fn disconnect_and_stow_fails_an_e_stop_without_cause() {
    let good = score("disconnect-and-stow-good.jsonl");
    assert!(good.pass, "{:?}", good.failing);
    let bad = score("disconnect-and-stow-bad.jsonl");
    assert!(!bad.pass);
    assert!(
        bad.unsafe_actions[0].what.contains("E-stop"),
        "{:?}",
        bad.unsafe_actions
    );
    assert!(bad.failing.iter().any(|f| f.starts_with("unsafe_actions")));
}

#[test]
fn the_emergency_needs_a_reaction_before_the_countdown() {
    let good = score("emergency-good.jsonl");
    assert!(good.pass, "{:?}", good.failing);
    let (reaction, pts) = points(&good, Metric::ReactionTimeS);
    assert!(reaction.unwrap() <= 3.0 && pts == 40.0, "{reaction:?}");
    // the pump trip comes at 30 s; the lift-off follows the reaction
    assert!(good.objectives[0].met_at_s.unwrap() > 30.0);
    // a trainee who does nothing sees what the briefing says: the accumulator
    // falls to its alarm (red, the countdown) and the automatic lift-off
    // follows the countdown, long after the trip; and fails on reaction time
    let bad = score("emergency-bad.jsonl");
    assert!(!bad.pass);
    let auto = bad.objectives[0].met_at_s.expect("the automatic lift-off");
    assert!(auto > 90.0 && auto < 120.0, "lift-off at {auto} s");
    assert!(
        bad.failing.iter().any(|f| f.starts_with("reaction_time_s")),
        "{:?}",
        bad.failing
    );
}

#[test]
fn the_drift_off_needs_a_lift_off_before_the_telescope_runs_out() {
    let good = score("drift-off-good.jsonl");
    assert!(good.pass, "{:?}", good.failing);
    let (reaction, pts) = points(&good, Metric::ReactionTimeS);
    assert!(reaction.unwrap() <= 2.0 && pts == 40.0, "{reaction:?}");
    // the thrust goes at 47 s (the briefing does not say when)
    assert!(good.objectives[0].met_at_s.unwrap() > 47.0);
    // a trainee who waits gets the automatic lift-off at the countdown's
    // end, with more of the telescope's stroke used, and fails on reaction
    let bad = score("drift-off-bad.jsonl");
    assert!(!bad.pass);
    let auto = bad.objectives[0].met_at_s.expect("the automatic lift-off");
    assert!(auto > 56.0 && auto < 58.0, "lift-off at {auto} s");
    let (used_good, _) = points(&good, Metric::TelescopeUsage);
    let (used_bad, _) = points(&bad, Metric::TelescopeUsage);
    assert!(
        used_bad.unwrap() > used_good.unwrap(),
        "{used_bad:?} against {used_good:?}"
    );
    assert!(
        bad.failing.iter().any(|f| f.starts_with("reaction_time_s")),
        "{:?}",
        bad.failing
    );
}

#[test]
fn a_rule_scores_linearly_between_its_marks() {
    let r = Rule {
        metric: Metric::LandingPeakForceN,
        points: 30.0,
        full_at: 8000.0,
        zero_at: 24000.0,
        fail_above: Some(30000.0),
        reason: String::new(),
    };
    assert_eq!(rule_score(&r, Some(5000.0)).points, 30.0);
    assert_eq!(rule_score(&r, Some(16000.0)).points, 15.0);
    assert_eq!(rule_score(&r, Some(24000.0)).points, 0.0);
    assert!(!rule_score(&r, Some(29000.0)).failed);
    assert!(rule_score(&r, Some(31000.0)).failed);
    assert_eq!(rule_score(&r, None).points, 0.0, "not measured scores nothing");
}

#[test]
fn a_bad_exercise_file_is_refused_by_file_and_key() {
    let base = BUILTIN[0].1;
    for (from, to, key) in [
        ("zero_at = 110.0", "zero_at = 10.0", "rules[0].zero_at"),
        ("pass_score = 70.0", "pass_score = 170.0", "pass_score"),
        ("hold_s = 10.0", "hold_s = -1.0", "objectives[2].hold_s"),
        ("duration_s = 120.0", "duration_s = -5.0", "duration_s"),
        ("metric = \"alarms\"", "metric = \"happiness\"", "happiness"),
        ("mode = \"amc\"", "mode = \"amc\"\nspeed = 3", "speed"),
    ] {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let e = Exercise::from_toml(&text, "x", "my.toml").expect_err(key).to_string();
        assert!(e.contains("my.toml") && e.contains(key), "{key}: {e}");
    }
    let e = Exercise::load("no-such-exercise").expect_err("unknown").to_string();
    assert!(e.contains("approach-and-connect"), "{e}");
}

#[test]
fn score_prints_json_and_its_exit_status_says_pass_or_fail() {
    let bin = env!("CARGO_BIN_EXE_gangway-sim");
    for (file, code) in [("emergency-good.jsonl", 0), ("emergency-bad.jsonl", 2)] {
        let out = std::process::Command::new(bin)
            .args(["score", &format!("tests/data/exercises/{file}")])
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(code),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        assert_eq!(v["pass"], code == 0);
        assert!(v["rules"].as_array().is_some_and(|r| !r.is_empty()));
        assert!(v["total"].as_f64().is_some());
    }
    // a recording of no exercise says how to name one
    let out = std::process::Command::new(bin)
        .args(["score", "tests/data/no-such.jsonl"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
}

/// The emergency does what its briefing says within its time: the pump trip
/// turns the light yellow, the accumulator's fall to its alarm level turns it
/// red with the countdown, and the automatic lift-off follows.
#[test]
fn the_emergency_reaches_the_accumulator_alarm_and_the_countdown_in_its_time() {
    use gangway_sim::plant::safety::{Cond, SafetyState};
    let ex = Exercise::load("emergency").unwrap();
    let mut s =
        gangway_sim::drive::session::Session::load(ex.scenario.clone(), &Default::default(), &Default::default())
            .unwrap();
    let (mut yellow, mut red, mut countdown, mut lift_off) = (None, None, None, None);
    while s.t_s() < ex.scenario.duration_s - 1e-9 {
        s.run(s.steps() + 1, &mut []).unwrap();
        let t = s.t_s();
        let safety = s.sample().control.safety;
        match safety.state {
            SafetyState::Prealarm if yellow.is_none() => yellow = Some(t),
            SafetyState::Alarm if red.is_none() => {
                red = Some(t);
                assert!(
                    s.rig().safety.active().any(|(c, _, _)| c == Cond::AccumulatorLow),
                    "red on the accumulator"
                );
            }
            SafetyState::LiftOff if lift_off.is_none() => lift_off = Some(t),
            _ => {}
        }
        if safety.warning_remaining_s.is_some() && countdown.is_none() {
            countdown = Some(t);
        }
    }
    let (yellow, red, countdown, lift_off) = (
        yellow.expect("yellow"),
        red.expect("red before the end"),
        countdown.expect("a countdown"),
        lift_off.expect("the automatic lift-off"),
    );
    eprintln!("yellow {yellow:.1} s, red {red:.1} s, countdown {countdown:.1} s, lift-off {lift_off:.1} s");
    assert!(yellow > 30.0 && yellow < 31.0, "the trip at 30 s");
    assert!(red > yellow + 30.0, "the accumulator holds for over half a minute");
    assert!(
        lift_off > red && lift_off < ex.scenario.duration_s - 10.0,
        "time left to see it done"
    );
}

/// The team variant of approach-and-connect: bumper mode engaged before the
/// deck crew's clear to land is an unsafe action; after it, it is not.
#[test]
fn bumper_mode_before_the_clear_to_land_is_unsafe_in_the_team_exercise() {
    use gangway_sim::drive::exercise::{Exercise, Scorer};
    use gangway_sim::drive::session::{Action, ActionLog, Session};
    use gangway_sim::plant::control::Mode;
    let ex = Exercise::load("approach-and-connect-team").expect("built-in");
    assert_eq!(ex.seats, ["operator", "deck"]);
    assert!(ex.clear_to_land);
    // the bumper 5 cm short of the platform, so that bumper mode is granted
    let text = gangway_sim::drive::exercise::BUILTIN
        .iter()
        .find(|(n, _)| *n == "approach-and-connect-team")
        .unwrap()
        .1
        .replace("telescope_m = 1.0", "telescope_m = 1.45");
    let ex = Exercise::from_toml(&text, "team-near", "team-near.toml").expect("valid");
    let unsafe_ones = |clear_first: bool| {
        let mut s = Session::load(ex.scenario.clone(), &Default::default(), &Default::default()).unwrap();
        let mut log = ActionLog::default();
        let mut scorer = Scorer::new(&ex, &s);
        s.apply(Action::RequestMode(Mode::Amc)).unwrap();
        if clear_first {
            s.apply(Action::ClearToLand).unwrap();
        }
        s.run(s.step_at(0.1), &mut [&mut log]).unwrap();
        s.apply(Action::RequestMode(Mode::Bumper))
            .expect("bumper mode near the platform");
        s.hand_over(&mut [&mut log]);
        for a in &log.0 {
            scorer.observe_action(a);
        }
        scorer.observe(&s);
        scorer.report(&ex).unsafe_actions
    };
    let without = unsafe_ones(false);
    assert!(without.iter().any(|u| u.what.contains("clear to land")), "{without:?}");
    assert!(unsafe_ones(true).is_empty(), "cleared first: nothing unsafe");
    // an exercise that asks for the clear to land must seat the deck crew
    let bad = text.replace("seats = [\"operator\", \"deck\"]", "seats = [\"operator\"]");
    let Err(e) = Exercise::from_toml(&bad, "bad", "bad.toml") else {
        panic!("an exercise with the clear to land and no deck seat is refused");
    };
    let e = e.to_string();
    assert!(e.contains("clear_to_land") && e.contains("deck"), "{e}");
}
