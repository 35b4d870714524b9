//! The instructor console's server, as a user meets it: `gangway-sim serve`
//! started as a process, reached over HTTP and the WebSocket on localhost.
//! Tokens and roles are enforced, bad messages are refused one by one with
//! the session going on, an instructor's fault reaches the session within
//! 100 ms of session time, and the recording of a served session replays
//! bit for bit.

#![cfg(feature = "server")]

mod scratch;
mod served;
use serde_json::Value;
use served::{fault_time_s, judge_pace, next, pace, recording_in, reply, send, token, Served, BIN, PUMP_TRIP};
use std::process::Command;
use std::time::{Duration, Instant};
use tungstenite::Message;

#[test]
fn the_console_refuses_every_request_without_a_valid_token() {
    let s = Served::start("amc", 30.0);
    assert_eq!(s.get("/").0, 401, "no token");
    assert_eq!(s.get("/?token=wrong-0123456789abcdef").0, 401, "a wrong token");
    assert_eq!(s.get("/state").0, 401);
    let (code, page) = s.get(&format!("/?token={}", token("viewer")));
    assert_eq!(code, 200);
    assert!(
        page.contains("instructor console") && page.contains("/console.js"),
        "{page}"
    );
    let (code, js) = s.get("/console.js");
    assert!(
        code == 200 && js.contains("WebSocket"),
        "the script is served, compiled in"
    );
    let (code, state) = s.get(&format!("/state?token={}", token("operator")));
    assert_eq!(code, 200);
    let v: Value = serde_json::from_str(&state).expect("a frame");
    assert_eq!(v["frame"]["scenario"], "amc");
    for bad in ["", "wrong-0123456789abcdef"] {
        match s.ws(bad) {
            Err(tungstenite::Error::Http(r)) => assert_eq!(r.status(), 401),
            Err(e) => panic!("refused otherwise: {e}"),
            Ok(_) => panic!("a WebSocket without a valid token was accepted"),
        }
    }
    let (_, err) = s.stop();
    assert!(err.contains("no valid token"), "the refusals are logged: {err}");
}

#[test]
fn roles_hold_and_an_instructors_fault_reaches_the_session_within_100_ms() {
    let s = Served::start("amc", 60.0);
    let mut viewer = s.ws(token("viewer")).unwrap();
    assert_eq!(next(&mut viewer, "hello")["role"], "viewer");
    send(&mut viewer, r#"{"action": "e_stop"}"#);
    let r = reply(&mut viewer);
    assert_eq!(r["type"], "refused");
    assert!(
        r["reason"].as_str().unwrap().contains("viewer may not send e_stop"),
        "{r}"
    );
    let mut operator = s.ws(token("operator")).unwrap();
    assert_eq!(next(&mut operator, "hello")["role"], "operator");
    send(&mut operator, PUMP_TRIP);
    assert_eq!(reply(&mut operator)["type"], "refused", "an operator injects no fault");
    let mut instructor = s.ws(token("instructor")).unwrap();
    let hello = next(&mut instructor, "hello");
    let offered = hello["faults"].as_array().unwrap();
    assert_eq!(offered.len(), 15, "the fifteen faults are offered");
    let station: Vec<&str> = offered
        .iter()
        .filter(|f| f["needs_station_keeping"] == true)
        .map(|f| f["kind"].as_str().unwrap())
        .collect();
    assert_eq!(station, ["dp_drift_off", "dp_drive_off", "position_reference_jump"]);
    // run past the first checkpoint, then trip the pump
    let mut frame = next(&mut instructor, "state");
    while frame["frame"]["t_s"].as_f64().unwrap() < 11.0 {
        frame = next(&mut instructor, "state");
    }
    let sent_at_s = frame["frame"]["t_s"].as_f64().unwrap();
    // times at the trace's precision: ten significant digits at most, no
    // float noise from the summed steps (2.999999999999891)
    let text = frame["frame"]["t_s"].to_string();
    let digits: String = text
        .chars()
        .take_while(|c| *c != 'e')
        .filter(char::is_ascii_digit)
        .collect();
    assert!(digits.trim_start_matches('0').len() <= 10, "t_s {text}");
    assert_eq!(frame["frame"]["light"], "green");
    send(&mut instructor, PUMP_TRIP);
    let wall = Instant::now();
    assert_eq!(reply(&mut instructor)["type"], "ok");
    let seen = loop {
        let f = next(&mut instructor, "state");
        if f["frame"]["faults"]
            .as_array()
            .unwrap()
            .iter()
            .any(|x| x["label"] == "pump_trip")
        {
            break f;
        }
    };
    eprintln!(
        "fault seen in the state stream {:.0} ms (wall) after it was sent",
        wall.elapsed().as_secs_f64() * 1e3
    );
    // the trainee's frames never name it; the light leaves green
    let op = next(&mut operator, "state");
    assert!(op["frame"]["faults"].as_array().unwrap().is_empty(), "{op}");
    let mut f = seen;
    let until = Instant::now() + Duration::from_secs(5);
    while f["frame"]["light"] == "green" && Instant::now() < until {
        f = next(&mut instructor, "state");
    }
    assert_ne!(f["frame"]["light"], "green", "the pump's stop raises an alarm");
    // a console that joins late gets the current state and the last 60 s of plots at once
    let mut late = s.ws(token("viewer")).unwrap();
    let h = next(&mut late, "hello");
    let points = h["history"].as_array().unwrap();
    let span = points.last().unwrap()[0].as_f64().unwrap() - points[0][0].as_f64().unwrap();
    assert!(
        span > 10.0 && points.len() > 250,
        "{} points over {span:.1} s",
        points.len()
    );
    assert!(next(&mut late, "state")["frame"]["t_s"].as_f64().unwrap() > 11.0);
    // a note for the debrief
    send(
        &mut instructor,
        r#"{"action": {"instructor_note": "pump tripped on purpose"}}"#,
    );
    assert_eq!(reply(&mut instructor)["type"], "ok");
    std::thread::sleep(Duration::from_millis(300));
    let (dir, _) = s.stop();
    // the recording, closed whole: the fault at most 100 ms of session time after it was sent
    let rec = recording_in(&dir);
    let r = gangway_sim::drive::record::Recording::read(&rec).expect("a whole recording");
    // (the frame's time is summed step by step, the record's counted: a
    // rounding apart when no step ran between them)
    let lag_s = fault_time_s(&r) - sent_at_s;
    assert!(
        (-1e-9..=0.1).contains(&lag_s),
        "in the session {lag_s:.3} s after the frame it was sent on"
    );
    assert!(r
        .records
        .iter()
        .any(|x| matches!(&x.action, gangway_sim::drive::session::Action::InstructorNote(n) if n == "pump tripped on purpose")));
    assert!(
        r.records
            .iter()
            .all(|x| !matches!(x.action, gangway_sim::drive::session::Action::EStop)),
        "the refused E-stop never reached the session"
    );
    // and it replays bit for bit
    let out = Command::new(BIN)
        .args(["replay", rec.to_str().unwrap(), "--no-plots", "--out"])
        .arg(dir.join("replay"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("bit for bit"),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn bad_messages_are_refused_one_by_one_and_the_session_goes_on() {
    let s = Served::start("amc", 60.0);
    let mut ws = s.ws(token("instructor")).unwrap();
    next(&mut ws, "hello");
    let t0 = next(&mut ws, "state")["frame"]["t_s"].as_f64().unwrap();
    let note = format!(r#"{{"action": {{"instructor_note": "{}"}}}}"#, "x".repeat(5000));
    let bad = [
        "{",
        "null",
        "[1, 2, 3]",
        r#"{"action": "fly"}"#,
        r#"{"action": "e_stop", "extra": true}"#,
        r#"{"launch": "missiles"}"#,
        r#"{"action": {"joystick": [5.0, 0.0, 0.0]}}"#,
        r#"{"action": {"joystick": [0.0, 0.0]}}"#,
        r#"{"action": {"set_force_target": -4000.0}}"#,
        r#"{"action": {"set_sea_state": {"hs_m": 99.0, "tp_s": null, "heading_deg": null, "ramp_s": 0.0}}}"#,
        r#"{"action": {"inject_fault": {"kind": "dcv_stuck", "axis": null, "rate": 0.0}}}"#,
        r#"{"action": {"inject_fault": {"kind": "mru_drift", "axis": null, "rate": 1e300}}}"#,
        r#"{"action": {"instructor_note": ""}}"#,
        &note,
    ];
    for m in bad {
        send(&mut ws, m);
        let r = reply(&mut ws);
        assert_eq!(r["type"], "refused", "{m:.60}: {r}");
    }
    ws.send(Message::Binary(vec![0u8; 16].into())).unwrap();
    assert_eq!(reply(&mut ws)["type"], "refused");
    // a flood is held to the rate limit, each message over it refused: over
    // the time it actually took, no more get through than a full bucket and
    // its refill allow (however loaded the machine), and not none
    let flood = Instant::now();
    for _ in 0..100 {
        send(&mut ws, r#"{"action": "acknowledge"}"#);
    }
    let replies: Vec<Value> = (0..100).map(|_| reply(&mut ws)).collect();
    let took_s = flood.elapsed().as_secs_f64();
    let limited = replies
        .iter()
        .filter(|r| r["reason"].as_str().is_some_and(|x| x.contains("too many")))
        .count();
    let allowed = 100 - limited;
    let most = gangway_sim::serve::MESSAGE_BURST + gangway_sim::serve::MESSAGES_PER_S as f64 * took_s;
    assert!(
        allowed as f64 <= most.floor() && allowed >= 1,
        "{allowed} of 100 let through in {took_s:.3} s (the bucket allows {most:.1})"
    );
    // a frame past the limit closes that connection, and only it
    let _ = ws.send(Message::Text("y".repeat(200_000).into()));
    let closed = (0..1000).any(|_| ws.read().is_err());
    assert!(closed, "the connection of the huge frame is closed");
    let mut again = s.ws(token("instructor")).unwrap();
    next(&mut again, "hello");
    let t1 = next(&mut again, "state")["frame"]["t_s"].as_f64().unwrap();
    assert!(t1 > t0, "the session goes on: {t0} → {t1}");
    let (dir, err) = s.stop();
    assert!(err.contains("refused a message"), "each refusal is logged: {err}");
    // nothing refused reached the session: its recording holds only the
    // accepted acknowledgements, and it replays as the scenario itself
    let rec = recording_in(&dir);
    let r = gangway_sim::drive::record::Recording::read(&rec).unwrap();
    assert!(
        r.records
            .iter()
            .all(|x| matches!(x.action, gangway_sim::drive::session::Action::Acknowledge)),
        "{:?}",
        r.records
    );
}

/// Twenty viewers: the session keeps its pace, and every viewer gets the
/// stream at its rate. One measurement on a shared machine cannot judge 1 %,
/// so windows alone and with the viewers alternate three times, each with
/// the alone one just before it, and the medians are judged: the pace with
/// viewers within 1 % of wall time, and within 1 % of the pace alone.
#[test]
#[ignore = "a timing test: scripts/test.sh runs it on its own, after the suite"]
fn twenty_viewers_leave_the_sessions_pace_alone() {
    const VIEWERS: usize = 20;
    const PAIRS: usize = 3;
    const WINDOW_S: f64 = 20.0;
    let s = Served::start("amc", PAIRS as f64 * 2.0 * (WINDOW_S + 5.0) + 30.0);
    let (mut with, mut ratios, mut slowest) = (Vec::new(), Vec::new(), f64::INFINITY);
    for _ in 0..PAIRS {
        let alone = pace(&s, WINDOW_S);
        let viewers: Vec<_> = (0..VIEWERS)
            .map(|_| {
                let mut ws = s.ws(token("viewer")).unwrap();
                std::thread::spawn(move || {
                    next(&mut ws, "hello");
                    let start = Instant::now();
                    let mut frames = 0u32;
                    while start.elapsed().as_secs_f64() < WINDOW_S + 2.0 {
                        if let Ok(Message::Text(_)) = ws.read() {
                            frames += 1;
                        }
                    }
                    frames as f64 / start.elapsed().as_secs_f64()
                })
            })
            .collect();
        let served = pace(&s, WINDOW_S);
        for v in viewers {
            slowest = slowest.min(v.join().unwrap());
        }
        eprintln!("pace alone {alone:.4}, with {VIEWERS} viewers {served:.4}");
        with.push(served);
        ratios.push(served / alone);
    }
    eprintln!("{VIEWERS} viewers: the slowest got {slowest:.1} frames/s");
    judge_pace(with, ratios, &format!("{VIEWERS} viewers"));
    assert!(slowest > 0.9 * 30.0, "a viewer got {slowest:.1} frames/s of 30");
    s.stop();
}

/// The training centre's drill: `serve emergency`; the instructor starts the
/// exercise, trips the pump when they choose and notes it; the operator,
/// seeing only the machine's alarm, lifts off; the debrief of the recording
/// shows the instructor's fault, the note and the reaction time.
#[test]
fn a_served_drill_is_in_the_debrief_with_the_fault_the_note_and_the_reaction_time() {
    let s = Served::start("emergency", 60.0);
    let mut instructor = s.ws(token("instructor")).unwrap();
    next(&mut instructor, "hello");
    assert!(
        next(&mut instructor, "state")["frame"]["paused"] == true,
        "it waits on its briefing"
    );
    send(&mut instructor, r#"{"control": "resume"}"#);
    assert_eq!(reply(&mut instructor)["type"], "ok");
    let mut f = next(&mut instructor, "state");
    while f["frame"]["t_s"].as_f64().unwrap() < 4.0 {
        f = next(&mut instructor, "state");
    }
    send(&mut instructor, PUMP_TRIP);
    assert_eq!(reply(&mut instructor)["type"], "ok");
    send(
        &mut instructor,
        r#"{"action": {"instructor_note": "pump tripped for the drill"}}"#,
    );
    assert_eq!(reply(&mut instructor)["type"], "ok");
    let mut operator = s.ws(token("operator")).unwrap();
    next(&mut operator, "hello");
    let mut seen = next(&mut operator, "state");
    while seen["frame"]["light"] == "green" {
        seen = next(&mut operator, "state");
    }
    assert!(
        seen["frame"]["faults"].as_array().unwrap().is_empty(),
        "the operator is not told the fault"
    );
    std::thread::sleep(Duration::from_millis(500));
    send(&mut operator, r#"{"action": "lift_off"}"#);
    assert_eq!(reply(&mut operator)["type"], "ok");
    std::thread::sleep(Duration::from_millis(500));
    // the instructor ends it there: scored as it stands, the session holds
    send(&mut operator, r#"{"control": "end"}"#);
    assert_eq!(reply(&mut operator)["type"], "refused", "only the instructor ends it");
    send(&mut instructor, r#"{"control": "end"}"#);
    assert_eq!(reply(&mut instructor)["type"], "ok");
    let mut f = next(&mut instructor, "state");
    while f["frame"]["exercise"]["finished"].is_null() {
        f = next(&mut instructor, "state");
    }
    assert_eq!(f["frame"]["paused"], true, "{f}");
    let live_total = f["frame"]["exercise"]["finished"][0].as_f64().unwrap();
    let (dir, _) = s.stop();
    let rec = recording_in(&dir);
    let html = dir.join("debrief.html");
    let out = Command::new(BIN)
        .args(["report", rec.to_str().unwrap(), "--out", html.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("fault injected: pump_trip"), "the instructor's fault");
    assert!(page.contains("pump tripped for the drill"), "the note");
    assert!(page.contains("lift off"), "the operator's reaction");
    assert!(page.contains("reaction_time_s"), "the reaction time");
    // the reaction, as `score` gives it: from the alarm to the lift-off
    let out = Command::new(BIN)
        .args(["score", rec.to_str().unwrap()])
        .output()
        .unwrap();
    let score: Value = serde_json::from_slice(&out.stdout).expect("the score as JSON");
    let reaction = score["reaction_times_s"][0].as_f64().expect("a reaction time");
    assert!((0.3..5.0).contains(&reaction), "reaction {reaction} s: {score}");
    assert_eq!(
        score["total"].as_f64(),
        Some(live_total),
        "the score headless is the one shown live"
    );
}

/// Messages mutated at random from valid ones (bytes flipped, cut, doubled,
/// numbers made extreme): each gets an answer on its own connection, the
/// server never falls over, and the session goes on.
#[test]
fn fuzzed_messages_each_get_an_answer_and_the_session_goes_on() {
    use rand_chacha::rand_core::{RngCore, SeedableRng};
    let valid = [
        PUMP_TRIP,
        r#"{"action": {"set_sea_state": {"hs_m": 2.0, "tp_s": 8.0, "heading_deg": 180.0, "ramp_s": 30.0}}}"#,
        r#"{"action": {"joystick": [0.1, 0.0, -0.2]}}"#,
        r#"{"action": {"instructor_note": "a note"}}"#,
        r#"{"action": {"clear_fault": {"kind": "pump_trip", "axis": null}}}"#,
        r#"{"control": "pause"}"#,
        r#"{"action": "acknowledge"}"#,
    ];
    const EXTREMES: [&str; 6] = ["1e308", "-1e308", "NaN", "1e999", "-0", "99999999999999999999"];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut pick = |n: usize| (rng.next_u64() % n as u64) as usize;
    let s = Served::start("amc", 60.0);
    let mut ws = s.ws(token("instructor")).unwrap();
    next(&mut ws, "hello");
    let t0 = next(&mut ws, "state")["frame"]["t_s"].as_f64().unwrap();
    let (mut ok, mut refused) = (0, 0);
    for k in 0..150 {
        let base = valid[pick(valid.len())].to_string();
        let bytes = base.as_bytes();
        let m = match pick(5) {
            0 => {
                let mut b = bytes.to_vec();
                let i = pick(b.len());
                b[i] = b[i].wrapping_add(1 + pick(200) as u8);
                String::from_utf8_lossy(&b).to_string()
            }
            1 => base[..pick(base.len())].to_string(),
            2 => format!("{base}{base}"),
            3 => base.replacen(|c: char| c.is_ascii_digit(), EXTREMES[pick(EXTREMES.len())], 1),
            _ => base.replace("\"", ""),
        };
        send(&mut ws, &m);
        match reply(&mut ws)["type"].as_str() {
            Some("ok") => ok += 1,
            Some("refused") => refused += 1,
            other => panic!("message {k} {m:?}: {other:?}"),
        }
        // under the rate limit, so that each answer is the message's own
        std::thread::sleep(Duration::from_millis(55));
    }
    eprintln!("fuzzed messages: {ok} accepted, {refused} refused");
    assert!(refused > 75, "the mutations reach the checks: {refused} refused");
    send(&mut ws, r#"{"control": "resume"}"#);
    reply(&mut ws);
    let mut t1 = t0;
    for _ in 0..60 {
        t1 = next(&mut ws, "state")["frame"]["t_s"].as_f64().unwrap();
    }
    assert!(t1 > t0, "the session goes on: {t0} → {t1}");
    s.stop();
}
