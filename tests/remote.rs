//! Remote views of a served session: a remote still equals a local
//! screenshot of the same instant; a viewer's seat takes no action, the
//! operator's seat moves the slew and shows the operator's panels, a second
//! operator's seat is refused; a window that comes and goes, or the
//! operator's that drops out mid-exercise and comes back, changes nothing in
//! the session.

#![cfg(feature = "server")]

mod images;
mod scratch;
mod served;

use gangway_sim::drive::session::Action;
use gangway_sim::plant::control::Mode;
use gangway_sim::serve::remote::{RemoteError, RemoteView};
use gangway_sim::serve::view::Seat;
use served::{token, Served, BIN};
use std::process::Command;

#[test]
fn a_remote_still_is_a_local_screenshot_of_the_same_instant() {
    let s = Served::start("amc", 60.0);
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let dir = scratch::scratch("remote-still");
    let remote = dir.join("remote.png");
    let out = Command::new(BIN)
        .args(["screenshot", "--connect", &s.addr, "--token", token("viewer")])
        .args(["--size", "480x270", "--msaa", "1", "--out"])
        .arg(&remote)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let said = String::from_utf8_lossy(&out.stdout);
    let t: f64 = said
        .split("at t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("the still names its instant: {said}"));
    assert!(t > 0.5, "the session runs: t = {t}");
    let local = dir.join("local.png");
    let out = Command::new(BIN)
        .args(["screenshot", "amc", "--time", &format!("{t:?}"), "--no-ui"])
        .args(["--size", "480x270", "--msaa", "1", "--out"])
        .arg(&local)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let a = image::open(&remote).expect("remote").to_rgba8();
    let b = image::open(&local).expect("local").to_rgba8();
    // the same renderer on the same instant's state: the same pixels
    assert!(a == b, "{:?}", images::difference(&a, &b));
    s.stop();
}

#[test]
fn seats_hold_a_viewer_acts_not_the_operator_slews_and_a_second_operator_is_refused() {
    let s = Served::start("amc", 60.0);
    // a viewer's seat: its action is refused, by name
    let mut viewer = RemoteView::connect(&s.addr, token("viewer"), Seat::Viewer).expect("a viewer's seat");
    viewer.send_action(&Action::Joystick([0.5, 0.0, 0.0])).expect("sent");
    let first = viewer.next_frame().expect("a frame");
    assert!(first.panels.is_none(), "a viewer gets none of the operator's panels");
    let start = first.sample;
    let until = std::time::Instant::now() + std::time::Duration::from_secs(5);
    while viewer.replies.is_empty() && std::time::Instant::now() < until {
        viewer.next_frame().expect("frames go on");
    }
    assert!(
        viewer
            .replies
            .iter()
            .any(|r| r.contains("refused") && r.contains("viewer seat")),
        "{:?}",
        viewer.replies
    );
    // a viewer's token cannot sit at the operator's seat
    match RemoteView::connect(&s.addr, token("viewer"), Seat::Operator) {
        Err(RemoteError::Refused { why, .. }) => assert!(why.contains("viewer's token"), "{why}"),
        other => panic!("a viewer at the operator's seat: {:?}", other.map(|_| ())),
    }
    // the operator's seat: joint mode, then the slew moves
    let mut op = RemoteView::connect(&s.addr, token("operator"), Seat::Operator).expect("the operator's seat");
    match RemoteView::connect(&s.addr, token("operator"), Seat::Operator) {
        Err(RemoteError::Refused { why, .. }) => assert!(why.contains("taken"), "{why}"),
        other => panic!("a second operator's seat: {:?}", other.map(|_| ())),
    }
    // its frames carry the operator's panels: the mode's refusal among them
    op.send_action(&Action::RequestMode(Mode::Bumper)).expect("sent");
    let until = std::time::Instant::now() + std::time::Duration::from_secs(5);
    let mut refusal = None;
    while refusal.is_none() && std::time::Instant::now() < until {
        let f = op.next_frame().expect("frames");
        let panels = f.panels.expect("the operator's seat gets its panels");
        assert_eq!(panels.preset, "reference");
        refusal = panels.refusal;
    }
    let refusal = refusal.expect("the refused bumper mode shows in the operator's panel");
    assert!(refusal.to_lowercase().contains("bumper"), "{refusal}");
    op.send_action(&Action::RequestMode(Mode::Joint)).expect("sent");
    op.send_action(&Action::Joystick([0.8, 0.0, 0.0])).expect("sent");
    let mut moved = 0.0f64;
    let until = std::time::Instant::now() + std::time::Duration::from_secs(10);
    while moved.abs() < 1e-3 && std::time::Instant::now() < until {
        let f = op.next_frame().expect("frames");
        moved = f.sample.joints.position[0] - start.joints.position[0];
    }
    assert!(moved > 1e-3, "the operator's joystick slews: {moved} rad");
    // the bumper request reached the session, which refused it (shown above)
    assert!(op.replies.iter().all(|r| r.contains("\"ok\"")), "{:?}", op.replies);
    // the seat is free again once its window leaves
    op.close();
    std::thread::sleep(std::time::Duration::from_millis(300));
    RemoteView::connect(&s.addr, token("operator"), Seat::Operator).expect("the seat is free");
    viewer.close();
    s.stop();
}

#[test]
fn a_window_that_comes_and_goes_changes_nothing_in_the_session() {
    let s = Served::start("amc", 4.0);
    for _ in 0..2 {
        let mut v = RemoteView::connect(&s.addr, token("viewer"), Seat::Viewer).expect("a seat");
        for _ in 0..10 {
            v.next_frame().expect("frames");
        }
        v.close();
        std::thread::sleep(std::time::Duration::from_millis(300));
    }
    let (dir, _) = s.stop();
    let rec = served::recording_in(&dir);
    let r = gangway_sim::drive::record::Recording::read(&rec).expect("the recording");
    assert!(r.records.is_empty(), "no action reached the session: {:?}", r.records);
    // its replay is the scenario's own run, byte for byte
    let replay = replayed(&dir);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(replay.join("summary.json")).unwrap()).unwrap();
    let duration = summary["simulated_s"].as_f64().expect("its length");
    let run = dir.join("run");
    let out = Command::new(BIN)
        .args([
            "run",
            "amc",
            "--no-plots",
            "--duration",
            &format!("{duration:?}"),
            "--out",
        ])
        .arg(&run)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let a = std::fs::read(replay.join("trace.csv")).unwrap();
    let b = std::fs::read(run.join("trace.csv")).unwrap();
    assert!(a.len() > 1000 && a == b, "the served session's trace is the scenario's");
}

/// The folder where the served session's recording in `dir` is replayed.
fn replayed(dir: &std::path::Path) -> std::path::PathBuf {
    let rec = served::recording_in(dir);
    let replay = dir.join("replay");
    let out = Command::new(BIN)
        .args(["replay", rec.to_str().unwrap(), "--no-plots", "--out"])
        .arg(&replay)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    replay
}

/// The trace's rows of a served session's recording, replayed.
fn replayed_trace(dir: &std::path::Path) -> Vec<String> {
    let replay = replayed(dir);
    let trace = std::fs::read_to_string(replay.join("trace.csv")).expect("a trace");
    trace.lines().map(String::from).collect()
}

#[test]
fn the_operators_window_dropping_out_mid_exercise_changes_nothing_in_the_session() {
    // the exercise served twice: once with the operator's window that drops
    // out and comes back while the pump trip plays, once with no window
    let traces: Vec<Vec<String>> = [true, false]
        .into_iter()
        .map(|with_window| {
            let s = Served::start("emergency", 8.0);
            let mut instructor = s.ws(token("instructor")).expect("the console");
            served::next(&mut instructor, "hello");
            served::send(&mut instructor, r#"{"control": "resume"}"#);
            let r = served::reply(&mut instructor);
            assert_eq!(r["type"], "ok", "{r}");
            if with_window {
                for _ in 0..2 {
                    let mut op =
                        RemoteView::connect(&s.addr, token("operator"), Seat::Operator).expect("the operator's seat");
                    let f = op.next_frame().expect("a frame");
                    let panels = f.panels.expect("the operator's panels");
                    let ex = panels.exercise.expect("the exercise shows at the operator's seat");
                    assert_eq!(ex.name, "emergency");
                    for _ in 0..20 {
                        op.next_frame().expect("frames");
                    }
                    op.close();
                    std::thread::sleep(std::time::Duration::from_millis(1000));
                }
            } else {
                std::thread::sleep(std::time::Duration::from_millis(3000));
            }
            let (dir, _) = s.stop();
            replayed_trace(&dir)
        })
        .collect();
    // the same steps, byte for byte, over the time both ran (each trace's
    // last row is its recording's end, off the rows' grid)
    let n = traces[0].len().min(traces[1].len()) - 1;
    assert!(
        n > 200,
        "both ran for seconds: {} and {} rows",
        traces[0].len(),
        traces[1].len()
    );
    for (i, (a, b)) in traces[0][..n].iter().zip(&traces[1][..n]).enumerate() {
        assert_eq!(a, b, "row {i} of the trace differs with the operator's window");
    }
}

#[test]
fn a_team_exercise_waits_for_its_seats_and_the_deck_crew_gives_one_action() {
    let s = Served::start("approach-and-connect-team", 60.0);
    let mut instructor = s.ws(token("instructor")).expect("the console");
    served::next(&mut instructor, "hello");
    served::send(&mut instructor, r#"{"control": "resume"}"#);
    let r = served::reply(&mut instructor);
    assert_eq!(r["type"], "refused", "{r}");
    let why = r["reason"].as_str().unwrap_or_default();
    assert!(why.contains("operator") && why.contains("deck"), "{why}");
    let mut op = RemoteView::connect(&s.addr, token("operator"), Seat::Operator).expect("the operator's seat");
    let mut deck = RemoteView::connect(&s.addr, token("viewer"), Seat::Deck).expect("the deck seat");
    std::thread::sleep(std::time::Duration::from_millis(300));
    served::send(&mut instructor, r#"{"control": "resume"}"#);
    let r = served::reply(&mut instructor);
    assert_eq!(r["type"], "ok", "the seats are taken: {r}");
    // the deck crew: its clear to land, and nothing else
    deck.send_action(&Action::Joystick([0.5, 0.0, 0.0])).unwrap();
    deck.send_action(&Action::ClearToLand).unwrap();
    let until = std::time::Instant::now() + std::time::Duration::from_secs(5);
    while deck.replies.len() < 2 && std::time::Instant::now() < until {
        deck.next_frame().expect("frames");
    }
    assert!(deck.replies[0].contains("refused"), "{:?}", deck.replies);
    assert!(deck.replies[1].contains("\"ok\""), "{:?}", deck.replies);
    op.next_frame().expect("frames");
    op.close();
    deck.close();
    std::thread::sleep(std::time::Duration::from_millis(300));
    let (dir, _) = s.stop();
    let rec = served::recording_in(&dir);
    let r = gangway_sim::drive::record::Recording::read(&rec).expect("the recording");
    let seats: Vec<String> = r
        .records
        .iter()
        .filter_map(|x| match &x.action {
            Action::Seat { seat, taken, .. } => Some(format!("{seat} {taken}")),
            _ => None,
        })
        .collect();
    // each team seat taken, then left (the two windows' order is theirs)
    for seat in ["operator", "deck"] {
        let mine: Vec<&String> = seats.iter().filter(|x| x.starts_with(seat)).collect();
        assert_eq!(
            mine,
            [&format!("{seat} true"), &format!("{seat} false")],
            "who sat where: {seats:?}"
        );
    }
    assert!(r.records.iter().any(|x| x.action == Action::ClearToLand));
    // the debrief lists who sat where
    let html = dir.join("report.html");
    let out = Command::new(BIN)
        .args(["report", rec.to_str().unwrap(), "--out"])
        .arg(&html)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(
        page.contains("deck seat taken") && page.contains("operator seat taken"),
        "the report names the seats"
    );
    assert!(page.contains("clear to land"));
}
