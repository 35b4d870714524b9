//! The instructor console's server, as a user meets it: `gangway-sim serve`
//! started as a process, reached over HTTP and the WebSocket on localhost.
//! Tokens and roles are enforced, bad messages are refused one by one with
//! the session going on, an instructor's fault reaches the session within
//! 100 ms of session time, and the recording of a served session replays
//! bit for bit.

mod scratch;
use scratch::{scratch, Scratch};
use serde_json::Value;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use tungstenite::{Message, WebSocket};

const BIN: &str = env!("CARGO_BIN_EXE_gangway-sim");
const TOKENS: [(&str, &str); 3] = [
    ("instructor", "instructor-0123456789abcdef"),
    ("operator", "operator-0123456789abcdef"),
    ("viewer", "viewer-0123456789abcdef"),
];

fn token(role: &str) -> &'static str {
    TOKENS.iter().find(|(r, _)| *r == role).map(|(_, t)| *t).unwrap()
}

/// `gangway-sim serve NAME` in its own folder, on a free port.
struct Served {
    child: Child,
    addr: String,
    dir: Scratch,
}

impl Served {
    fn start(name: &str, for_s: f64) -> Self {
        let dir = scratch("serve");
        let tokens: String = TOKENS.iter().map(|(r, t)| format!("{r} = \"{t}\"\n")).collect();
        std::fs::write(dir.join("tokens.toml"), tokens).unwrap();
        let mut child = Command::new(BIN)
            .args(["serve", name, "--listen", "127.0.0.1:0", "--token-file", "tokens.toml"])
            .args(["--for-s", &for_s.to_string()])
            .current_dir(&*dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("gangway-sim starts");
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut addr = None;
        let mut line = String::new();
        while addr.is_none() && out.read_line(&mut line).unwrap_or(0) > 0 {
            if let Some(url) = line.split_whitespace().find(|w| w.starts_with("http://") && w.contains("token=")) {
                addr = url.strip_prefix("http://").and_then(|u| u.split('/').next()).map(String::from);
            }
            line.clear();
        }
        // the rest of stdout (the recording's name at the end) drains in the background
        std::thread::spawn(move || std::io::copy(&mut out, &mut std::io::sink()));
        let addr = addr.expect("the banner gives the console's address");
        Self { child, addr, dir }
    }

    /// Ends the server as a user does (SIGTERM) and waits for it.
    fn stop(mut self) -> (Scratch, String) {
        let pid = self.child.id().to_string();
        let _ = Command::new("kill").args(["-TERM", &pid]).status();
        let status = self.child.wait().expect("the server ends");
        let mut err = String::new();
        let _ = self.child.stderr.take().unwrap().read_to_string(&mut err);
        assert!(status.success(), "serve ended with {status}: {err}");
        (self.dir, err)
    }

    fn ws(&self, token: &str) -> Result<WebSocket<TcpStream>, tungstenite::Error> {
        let stream = TcpStream::connect(&self.addr).unwrap();
        stream.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        tungstenite::client(format!("ws://{}/ws?token={token}", self.addr), stream)
            .map(|(ws, _)| ws)
            .map_err(|e| match e {
                tungstenite::HandshakeError::Failure(e) => e,
                tungstenite::HandshakeError::Interrupted(_) => panic!("the handshake blocked"),
            })
    }

    /// `GET path`: the status code and the body.
    fn get(&self, path: &str) -> (u16, String) {
        let mut s = TcpStream::connect(&self.addr).unwrap();
        write!(s, "GET {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\n\r\n", self.addr).unwrap();
        let mut text = String::new();
        s.read_to_string(&mut text).unwrap();
        let code = text.split_whitespace().nth(1).and_then(|c| c.parse().ok()).unwrap_or(0);
        let body = text.split_once("\r\n\r\n").map(|(_, b)| b.to_string()).unwrap_or_default();
        (code, body)
    }
}

/// The next message of `kind` (`hello`, `state`, `ok`, `refused`).
fn next(ws: &mut WebSocket<TcpStream>, kind: &str) -> Value {
    let until = Instant::now() + Duration::from_secs(10);
    while Instant::now() < until {
        if let Message::Text(t) = ws.read().expect("the connection stays open") {
            let v: Value = serde_json::from_str(t.as_str()).expect("the server sends JSON");
            if v["type"] == kind {
                return v;
            }
        }
    }
    panic!("no {kind} message in 10 s");
}

/// The next reply to a message (`ok` or `refused`), frames skipped.
fn reply(ws: &mut WebSocket<TcpStream>) -> Value {
    loop {
        if let Message::Text(t) = ws.read().expect("the connection stays open") {
            let v: Value = serde_json::from_str(t.as_str()).unwrap();
            if v["type"] == "ok" || v["type"] == "refused" {
                return v;
            }
        }
    }
}

fn send(ws: &mut WebSocket<TcpStream>, text: &str) {
    ws.send(Message::Text(text.into())).expect("sent");
}

const PUMP_TRIP: &str = r#"{"action": {"inject_fault": {"kind": "pump_trip", "axis": null, "rate": 0.0}}}"#;

#[test]
fn the_console_refuses_every_request_without_a_valid_token() {
    let s = Served::start("amc", 30.0);
    assert_eq!(s.get("/").0, 401, "no token");
    assert_eq!(s.get("/?token=wrong-0123456789abcdef").0, 401, "a wrong token");
    assert_eq!(s.get("/state").0, 401);
    let (code, page) = s.get(&format!("/?token={}", token("viewer")));
    assert_eq!(code, 200);
    assert!(page.contains("instructor console") && page.contains("/console.js"), "{page}");
    let (code, js) = s.get("/console.js");
    assert!(code == 200 && js.contains("WebSocket"), "the script is served, compiled in");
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
    assert!(r["reason"].as_str().unwrap().contains("viewer may not send e_stop"), "{r}");
    let mut operator = s.ws(token("operator")).unwrap();
    assert_eq!(next(&mut operator, "hello")["role"], "operator");
    send(&mut operator, PUMP_TRIP);
    assert_eq!(reply(&mut operator)["type"], "refused", "an operator injects no fault");
    let mut instructor = s.ws(token("instructor")).unwrap();
    let hello = next(&mut instructor, "hello");
    assert_eq!(hello["faults"].as_array().unwrap().len(), 12, "the twelve faults are offered");
    // run past the first checkpoint, then trip the pump
    let mut frame = next(&mut instructor, "state");
    while frame["frame"]["t_s"].as_f64().unwrap() < 11.0 {
        frame = next(&mut instructor, "state");
    }
    let sent_at_s = frame["frame"]["t_s"].as_f64().unwrap();
    assert_eq!(frame["frame"]["light"], "green");
    send(&mut instructor, PUMP_TRIP);
    let wall = Instant::now();
    assert_eq!(reply(&mut instructor)["type"], "ok");
    let seen = loop {
        let f = next(&mut instructor, "state");
        if f["frame"]["faults"].as_array().unwrap().iter().any(|x| x["label"] == "pump_trip") {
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
    // a note for the debrief
    send(&mut instructor, r#"{"action": {"instructor_note": "pump tripped on purpose"}}"#);
    assert_eq!(reply(&mut instructor)["type"], "ok");
    std::thread::sleep(Duration::from_millis(300));
    let (dir, _) = s.stop();
    // the recording, closed whole: the fault at most 100 ms of session time after it was sent
    let rec = std::fs::read_dir(dir.join("recordings")).unwrap().next().unwrap().unwrap().path();
    let r = gangway_sim::record::Recording::read(&rec).expect("a whole recording");
    let dt = r.header.dt_s.unwrap_or(0.002);
    let fault = r
        .records
        .iter()
        .find(|x| matches!(x.action, gangway_sim::Action::InjectFault(_)))
        .expect("the fault is recorded");
    let lag_s = fault.step as f64 * dt - sent_at_s;
    assert!(
        (0.0..=0.1).contains(&lag_s),
        "in the session {lag_s:.3} s after the frame it was sent on"
    );
    assert!(r
        .records
        .iter()
        .any(|x| matches!(&x.action, gangway_sim::Action::InstructorNote(n) if n == "pump tripped on purpose")));
    assert!(
        r.records.iter().all(|x| !matches!(x.action, gangway_sim::Action::EStop)),
        "the refused E-stop never reached the session"
    );
    // and it replays bit for bit
    let out = Command::new(BIN)
        .args(["replay", rec.to_str().unwrap(), "--no-plots", "--out"])
        .arg(dir.join("replay"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && text.contains("bit for bit"), "{text}{}", String::from_utf8_lossy(&out.stderr));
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
    // a flood is held to the rate limit, each message over it refused
    for _ in 0..100 {
        send(&mut ws, r#"{"action": "acknowledge"}"#);
    }
    let replies: Vec<Value> = (0..100).map(|_| reply(&mut ws)).collect();
    let limited = replies.iter().filter(|r| r["reason"].as_str().is_some_and(|x| x.contains("too many"))).count();
    assert!((40..=80).contains(&limited), "{limited} of 100 limited");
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
    let rec = std::fs::read_dir(dir.join("recordings")).unwrap().next().unwrap().unwrap().path();
    let r = gangway_sim::record::Recording::read(&rec).unwrap();
    assert!(
        r.records.iter().all(|x| matches!(x.action, gangway_sim::Action::Acknowledge)),
        "{:?}",
        r.records
    );
}
