//! Recordings: a session recorded with live operator and instructor
//! actions replays to a byte-identical `trace.csv` and the same `summary.json`
//! (but for wall time); a truncated or corrupt recording replays up to its last
//! whole record and says where it stopped; a recording of other model files is
//! refused; the reader survives mutation fuzzing. The checkpoints in a
//! recording are the recorded session's state, bit for bit: a playback seeks
//! from them as from a first pass, a replay checks that it passes through
//! them, and a corrupt one is named.

mod scratch;
use gangway_sim::drive::record::{Header, Recorder, Recording};
use gangway_sim::drive::runner::{run_with, RunOptions};
use gangway_sim::drive::session::Before;
use gangway_sim::plant::control::{Axis, Mode};
use gangway_sim::plant::safety::{Fault, FaultKind};
use gangway_sim::{drive::scenario::Scenario, drive::session::Action, drive::session::Session};
use scratch::{scratch, Scratch};
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn opts(out: &Path, duration_s: f64) -> RunOptions {
    RunOptions {
        out_dir: out.to_path_buf(),
        duration_s: Some(duration_s),
        dt_s: None,
        sample_hz: 50.0,
        progress: false,
        controller: None,
        scene: Default::default(),
        plots: false,
        exact_trace: false,
    }
}

fn tmp(name: &str) -> Scratch {
    scratch(&format!("record-{name}"))
}

/// An operator and an instructor at work: joystick moves, a mode request, a
/// fault injected and cleared, an acknowledgement, an Hs change.
fn live_input(step: u64) -> Vec<Action> {
    match step {
        1500 => vec![Action::Joystick([0.0, 0.3, 0.0])],
        2500 => vec![Action::JoystickAxis {
            axis: Axis::Slew,
            value: -0.4,
        }],
        3000 => vec![Action::RequestMode(Mode::Amc)],
        3500 => vec![Action::InjectFault(Fault {
            kind: FaultKind::DcvStuck,
            axis: Some(Axis::Luff),
            rate: 0.0,
        })],
        4200 => vec![Action::Acknowledge, Action::Joystick([0.0; 3])],
        5000 => vec![
            Action::ClearFault {
                kind: FaultKind::DcvStuck,
                axis: Some(Axis::Luff),
            },
            Action::SetSeaState {
                hs_m: 3.0,
                tp_s: None,
                heading_deg: None,
                ramp_s: 2.0,
            },
        ],
        _ => vec![],
    }
}

/// Runs `scenario` live with [`live_input`], recording into `rec`; the trace
/// and summary go to `out`.
fn live(scenario: &Scenario, out: &Path, rec: &Path, duration_s: f64) -> serde_json::Value {
    live_with(scenario, out, rec, duration_s, live_input)
}

fn live_with(
    scenario: &Scenario,
    out: &Path,
    rec: &Path,
    duration_s: f64,
    input: fn(u64) -> Vec<Action>,
) -> serde_json::Value {
    let o = opts(out, duration_s);
    let mut header = Header::new(scenario, &o.scene, None, None).unwrap();
    header.duration_s = Some(duration_s);
    header.sample_hz = Some(o.sample_hz);
    let mut recorder = Recorder::create(rec, &header).unwrap();
    let mut drive = Before(|s: &mut Session| {
        for a in input(s.steps()) {
            let _ = s.apply(a);
        }
    });
    let summary = run_with(
        scenario,
        &o,
        &AtomicBool::new(false),
        &mut |_| {},
        &mut [&mut drive, &mut recorder],
    )
    .unwrap();
    recorder.finish().unwrap();
    serde_json::to_value(summary).unwrap()
}

/// Replays `rec` into `out`, as `gangway-sim replay` does.
fn replay(rec: &Recording, out: &Path) -> serde_json::Value {
    let sc = rec.scenario("r.jsonl").unwrap();
    let mut o = opts(out, rec.header.duration_s.unwrap());
    o.sample_hz = rec.header.sample_hz.unwrap();
    let summary = run_with(
        &sc,
        &o,
        &AtomicBool::new(false),
        &mut |_| {},
        &mut [&mut rec.records_due()],
    )
    .unwrap();
    serde_json::to_value(summary).unwrap()
}

fn without_wall_time(mut v: serde_json::Value) -> serde_json::Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("wall_time_s");
        o.remove("real_time_factor");
    }
    v
}

#[test]
fn record_then_replay_is_byte_identical_for_every_built_in_scenario() {
    for (name, _) in gangway_sim::drive::scenario::BUILTIN {
        let d = tmp(name);
        let sc = Scenario::load(name).unwrap();
        let rec_path = d.join("r.jsonl");
        let live_summary = live(&sc, &d.join("live"), &rec_path, 12.0);
        let rec = Recording::read(&rec_path).unwrap();
        assert_eq!(rec.stopped, None);
        assert!(
            rec.records.len() >= 8,
            "{name}: {} live actions recorded",
            rec.records.len()
        );
        rec.check_model(&Default::default(), "r.jsonl")
            .expect("same model files");
        let replay_summary = replay(&rec, &d.join("replay"));
        let a = std::fs::read(d.join("live/trace.csv")).unwrap();
        let b = std::fs::read(d.join("replay/trace.csv")).unwrap();
        assert!(a == b, "{name}: the replayed trace differs from the live one");
        assert_eq!(
            without_wall_time(live_summary),
            without_wall_time(replay_summary),
            "{name}"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn a_truncated_recording_replays_up_to_its_last_whole_record_and_says_where() {
    let d = tmp("truncated");
    let sc = Scenario::load("bumper").unwrap();
    let rec_path = d.join("r.jsonl");
    live(&sc, &d.join("live"), &rec_path, 12.0);
    let text = std::fs::read_to_string(&rec_path).unwrap();
    let whole = text.lines().count() - 1;
    let checkpoints = text.lines().filter(|l| l.starts_with("{\"checkpoint\"")).count();
    assert_eq!(checkpoints, 1, "at 10 s");
    // cut in the middle of the last record, as a crash would
    let cut = &text[..text.trim_end().len() - 7];
    let r = Recording::from_reader(cut.as_bytes(), "cut.jsonl").unwrap();
    assert_eq!(r.records.len(), whole - checkpoints - 1);
    let stopped = r.stopped.clone().expect("says where it stopped");
    assert!(
        stopped.contains(&format!("line {}", whole + 1)) && stopped.contains("truncated"),
        "{stopped}"
    );
    // and what it has replays
    replay(&r, &d.join("replay"));
    // a broken header is an error naming the file
    let e = Recording::from_reader("{\"format\": \"gangway".as_bytes(), "bad.jsonl")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.jsonl") && e.contains("line 1"), "{e}");
}

#[test]
fn a_recording_of_other_model_files_is_refused_with_what_differs() {
    let d = tmp("mismatch");
    let sc = Scenario::load("amc").unwrap();
    let rec_path = d.join("r.jsonl");
    live(&sc, &d.join("live"), &rec_path, 2.0);
    let rec = Recording::read(&rec_path).unwrap();
    let other = d.join("params.toml");
    std::fs::write(
        &other,
        gangway_sim::config::params::DEFAULT_PARAMS_TOML.replace("force_target_n = 4000.0", "force_target_n = 4500.0"),
    )
    .unwrap();
    let source = gangway_sim::plant::scene::SceneSource {
        urdf: None,
        params: Some(other),
    };
    let e = rec.check_model(&source, "r.jsonl").unwrap_err().to_string();
    assert!(
        e.contains("r.jsonl") && e.contains("parameter file") && e.contains("--force"),
        "{e}"
    );
}

#[test]
fn mutated_recordings_are_read_or_refused_never_a_panic() {
    use rand_chacha::rand_core::{RngCore, SeedableRng};
    let d = tmp("fuzz");
    let sc = Scenario::load("bumper").unwrap();
    let rec_path = d.join("r.jsonl");
    live(&sc, &d.join("live"), &rec_path, 12.0);
    let base = std::fs::read_to_string(&rec_path).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
    let cases: usize = std::env::var("GANGWAY_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1500);
    for case in 0..cases {
        let mut bytes = base.as_bytes().to_vec();
        for _ in 0..1 + rng.next_u64() % 4 {
            if bytes.is_empty() {
                break;
            }
            // half the mutations spare the header, to reach the records
            let header = base.find('\n').unwrap_or(0) + 1;
            let k = if rng.next_u64() % 2 == 0 && bytes.len() > header {
                header + (rng.next_u64() % (bytes.len() - header) as u64) as usize
            } else {
                (rng.next_u64() % bytes.len() as u64) as usize
            };
            match rng.next_u64() % 3 {
                0 => {
                    const SET: &[u8] = b"{}[]\":,0123456789-e.nax \n";
                    bytes[k] = SET[(rng.next_u64() % SET.len() as u64) as usize];
                }
                1 => {
                    bytes.remove(k);
                }
                _ => bytes.truncate(k.max(1)),
            }
        }
        let outcome = std::panic::catch_unwind(|| Recording::from_reader(&bytes[..], "m.jsonl"));
        match outcome {
            Ok(Ok(r)) => {
                // what was read is in step order and replays its actions
                assert!(r.records.windows(2).all(|w| w[0].step <= w[1].step), "case {case}");
            }
            Ok(Err(e)) => assert!(e.to_string().contains("m.jsonl"), "case {case}: {e}"),
            Err(_) => panic!("case {case}: the reader panicked"),
        }
    }
}

/// The instructor changes Tp at 8 s over a 20 s ramp (a fade from one sea to
/// another, under way at the 10 s checkpoint and done by the 30 s one), and
/// trips the pump for a while; the operator acknowledges.
fn sea_change_input(step: u64) -> Vec<Action> {
    match step {
        4000 => vec![Action::SetSeaState {
            hs_m: 2.0,
            tp_s: Some(10.0),
            heading_deg: Some(200.0),
            ramp_s: 20.0,
        }],
        6000 => vec![Action::InjectFault(Fault {
            kind: FaultKind::PumpTrip,
            axis: None,
            rate: 0.0,
        })],
        7000 => vec![Action::Acknowledge],
        9000 => vec![Action::ClearFault {
            kind: FaultKind::PumpTrip,
            axis: None,
        }],
        _ => vec![],
    }
}

/// The recorded session at `step`, run from its start (no checkpoint).
fn run_to(rec: &Recording, step: u64) -> Session {
    let mut s = rec.session("r.jsonl", &Default::default()).unwrap();
    s.run(step, &mut [&mut rec.records_due()]).unwrap();
    s
}

/// Replays `rec` for its duration, comparing with its checkpoints.
fn checked_replay(rec: &Recording) -> gangway_sim::drive::record::CheckpointCheck {
    let mut records = rec.checked_records();
    let mut s = rec.session("r.jsonl", &Default::default()).unwrap();
    let end = s.step_at(rec.header.duration_s.unwrap());
    s.run(end, &mut [&mut records]).unwrap();
    records.check
}

#[test]
fn the_checkpoints_in_a_recording_are_the_recorded_session_bit_for_bit() {
    use gangway_sim::drive::playback::Playback;
    use gangway_sim::drive::record::CheckpointCheck;
    let d = tmp("checkpoints");
    let sc = Scenario::load("amc-irregular").unwrap();
    let rec_path = d.join("r.jsonl");
    live_with(&sc, &d.join("live"), &rec_path, 34.0, sea_change_input);
    let mut rec = Recording::read(&rec_path).unwrap();
    assert_eq!(rec.stopped, None);
    // as a window's recording ends (a headless run's has its duration instead)
    rec.end_step = Some(17_000);
    let steps: Vec<u64> = rec.checkpoints.iter().map(|c| c.step).collect();
    assert_eq!(steps, [5000, 10000, 15000], "a checkpoint every 10 s");
    assert_eq!(
        rec.checkpoints.iter().map(|c| c.next_record).collect::<Vec<_>>(),
        [1, 4, 4],
        "the records before each"
    );
    // each checkpoint is the state of the session run from the start
    for c in &rec.checkpoints {
        let s = run_to(&rec, c.step);
        assert!(s.state_bytes().unwrap() == c.state, "checkpoint at step {}", c.step);
    }
    // a replay passes through all of them
    let check = checked_replay(&rec);
    assert_eq!(
        check,
        CheckpointCheck {
            checked: 3,
            first_divergence: None
        }
    );
    // a playback seeks from the file's checkpoints (no first pass) to the
    // state the session had, mid-fade, after the pump trip and after the end
    // of the fade, and its marks are the first pass's
    let start = rec.session("r.jsonl", &Default::default()).unwrap();
    let mut from_file = Playback::prepare(rec.clone(), "r.jsonl", &start).unwrap();
    assert!(from_file.from_file());
    let mut stripped = rec.clone();
    stripped.checkpoints.clear();
    let mut first_pass = Playback::prepare(stripped, "r.jsonl", &start).unwrap();
    assert!(!first_pass.from_file());
    assert_eq!(from_file.view(0.002), first_pass.view(0.002));
    assert!(
        from_file.view(0.002).marks.iter().any(|m| m.text.contains("pump")),
        "the pump trip is marked: {:?}",
        from_file.view(0.002).marks
    );
    assert_eq!(from_file.notice, None);
    // checkpoints this build does not reach (here the first one holds the
    // second's state: another build's layout would look the same) are not
    // trusted: a first pass makes them again, and the notice says why
    let mut forged = rec.clone();
    forged.checkpoints[0].state = forged.checkpoints[1].state.clone();
    let mut distrusted = Playback::prepare(forged, "r.jsonl", &start).unwrap();
    assert!(!distrusted.from_file());
    let notice = distrusted.notice.clone().expect("a notice");
    assert!(
        notice.contains("first checkpoint") && notice.contains("step 5000"),
        "{notice}"
    );
    for step in [3000, 5000, 7321, 12345, 16999] {
        let a = from_file.seek(step).unwrap();
        let b = first_pass.seek(step).unwrap();
        let c = distrusted.seek(step).unwrap();
        assert!(
            c.state_bytes().unwrap() == b.state_bytes().unwrap(),
            "seek to {step}, distrusted"
        );
        assert_eq!(a.steps(), step);
        let reference = run_to(&rec, step).state_bytes().unwrap();
        assert!(a.state_bytes().unwrap() == reference, "seek to {step} from the file");
        assert!(
            b.state_bytes().unwrap() == reference,
            "seek to {step} from a first pass"
        );
    }
}

#[test]
fn a_replay_that_leaves_the_recorded_session_is_caught_at_the_next_checkpoint() {
    use gangway_sim::drive::record::CheckpointCheck;
    let d = tmp("divergence");
    let sc = Scenario::load("amc").unwrap();
    let rec_path = d.join("r.jsonl");
    live(&sc, &d.join("live"), &rec_path, 21.0);
    let mut rec = Recording::read(&rec_path).unwrap();
    assert_eq!(rec.checkpoints.len(), 2);
    // drop the live action at step 1500 (a joystick move of the AMC target):
    // the replay is then another session from 3 s on
    let before = rec.records.len();
    rec.records.retain(|r| r.step != 1500);
    assert_eq!(rec.records.len(), before - 1);
    let check = checked_replay(&rec);
    assert_eq!(
        check,
        CheckpointCheck {
            checked: 2,
            first_divergence: Some(5000)
        }
    );
}

#[test]
fn a_corrupt_checkpoint_stops_the_reader_there_and_is_named() {
    let d = tmp("corrupt-checkpoint");
    let sc = Scenario::load("bumper").unwrap();
    let rec_path = d.join("r.jsonl");
    live(&sc, &d.join("live"), &rec_path, 21.0);
    let text = std::fs::read_to_string(&rec_path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let k = lines
        .iter()
        .position(|l| l.starts_with("{\"checkpoint\""))
        .expect("a checkpoint line");
    // one hex digit of the state changed: the line still parses, its
    // fingerprint does not match
    let line = lines[k];
    let at = line.find("\"state\":\"").unwrap() + 100;
    let digit = if &line[at..at + 1] == "0" { "1" } else { "0" };
    let bad = format!("{}{digit}{}", &line[..at], &line[at + 1..]);
    let mut mutated: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    mutated[k] = bad;
    let r = Recording::from_reader(mutated.join("\n").as_bytes(), "m.jsonl").unwrap();
    let stopped = r.stopped.expect("says where it stopped");
    assert!(
        stopped.contains(&format!("line {}", k + 1))
            && stopped.contains("checkpoint")
            && stopped.contains("fingerprint"),
        "{stopped}"
    );
    assert!(r.checkpoints.is_empty());
    assert_eq!(r.records.len(), lines[1..k].len(), "the records before it are kept");
    // a state of the right fingerprint that does not decode is an error
    // naming the file and the step, not a panic
    let good = Recording::read(&rec_path).unwrap();
    let mut broken = good.clone();
    broken.checkpoints[0].state.truncate(100);
    let start = good.session("r.jsonl", &Default::default()).unwrap();
    let e = broken
        .session_at(0, &start, "r.jsonl")
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("r.jsonl") && e.contains("step 5000"), "{e}");
}

/// The instructor gives a prescribed motion (the `amc` scenario's harmonic
/// one) a sea state: it fades into an irregular sea over the ramp, with no
/// reset; the recording's checkpoints, one of them mid-fade, are the session
/// bit for bit, and the sea is in effect at the end.
#[test]
fn a_prescribed_motion_fades_into_an_irregular_sea_and_replays_bit_for_bit() {
    let d = tmp("prescribed-sea");
    let sc = Scenario::load("amc").unwrap();
    let rec_path = d.join("r.jsonl");
    let input = |step: u64| match step {
        3000 => vec![Action::SetSeaState {
            hs_m: 1.5,
            tp_s: Some(9.0),
            heading_deg: Some(190.0),
            ramp_s: 10.0,
        }],
        _ => vec![],
    };
    live_with(&sc, &d.join("live"), &rec_path, 24.0, input);
    let rec = Recording::read(&rec_path).unwrap();
    assert_eq!(rec.checkpoints.len(), 2, "at 10 s (mid-fade) and 20 s");
    for c in &rec.checkpoints {
        let s = run_to(&rec, c.step);
        assert!(s.state_bytes().unwrap() == c.state, "checkpoint at step {}", c.step);
    }
    let s = run_to(&rec, 12_000);
    assert!(s.refusals().is_empty(), "{:?}", s.refusals());
    let sea = s.rig().sea_state().expect("an irregular sea now");
    assert_eq!((sea.hs_m, sea.tp_s, sea.heading_deg), (1.5, 9.0, 190.0));
    assert_eq!(s.rig().hs_m(), Some(1.5));
}
