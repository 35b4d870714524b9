//! `gangway-sim serve` as a test's process: started in its own folder on a
//! free port with known tokens, reached over HTTP and the WebSocket.
#![allow(dead_code)]

use crate::scratch::{scratch, Scratch};
use serde_json::Value;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use tungstenite::{Message, WebSocket};

pub const BIN: &str = env!("CARGO_BIN_EXE_gangway-sim");
pub const TOKENS: [(&str, &str); 3] = [
    ("instructor", "instructor-0123456789abcdef"),
    ("operator", "operator-0123456789abcdef"),
    ("viewer", "viewer-0123456789abcdef"),
];

pub fn token(role: &str) -> &'static str {
    TOKENS.iter().find(|(r, _)| *r == role).map(|(_, t)| *t).unwrap()
}

/// `gangway-sim serve NAME` in its own folder, on a free port.
pub struct Served {
    child: Child,
    pub addr: String,
    pub dir: Scratch,
}

impl Served {
    pub fn start(name: &str, for_s: f64) -> Self {
        Self::start_with(name, for_s, &[])
    }

    /// As [`Self::start`], with more arguments for `serve`.
    pub fn start_with(name: &str, for_s: f64, more: &[&str]) -> Self {
        let dir = scratch("serve");
        let tokens: String = TOKENS.iter().map(|(r, t)| format!("{r} = \"{t}\"\n")).collect();
        std::fs::write(dir.join("tokens.toml"), tokens).unwrap();
        let mut child = Command::new(BIN)
            .args(["serve", name, "--serve", "127.0.0.1:0", "--token-file", "tokens.toml"])
            .args(["--for-s", &for_s.to_string()])
            .args(more)
            .current_dir(&*dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("gangway-sim starts");
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut addr = None;
        let mut line = String::new();
        while addr.is_none() && out.read_line(&mut line).unwrap_or(0) > 0 {
            if let Some(url) = line
                .split_whitespace()
                .find(|w| w.starts_with("http://") && w.contains("token="))
            {
                addr = url
                    .strip_prefix("http://")
                    .and_then(|u| u.split('/').next())
                    .map(String::from);
            }
            line.clear();
        }
        // the rest of stdout (the recording's name at the end) drains in the background
        std::thread::spawn(move || std::io::copy(&mut out, &mut std::io::sink()));
        let addr = addr.expect("the banner gives the console's address");
        Self { child, addr, dir }
    }

    /// Ends the server as a user does (SIGTERM) and waits for it.
    pub fn stop(mut self) -> (Scratch, String) {
        let pid = self.child.id().to_string();
        let _ = Command::new("kill").args(["-TERM", &pid]).status();
        let status = self.child.wait().expect("the server ends");
        let mut err = String::new();
        let _ = self.child.stderr.take().unwrap().read_to_string(&mut err);
        assert!(status.success(), "serve ended with {status}: {err}");
        (self.dir, err)
    }

    pub fn ws(&self, token: &str) -> Result<WebSocket<TcpStream>, tungstenite::Error> {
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
    pub fn get(&self, path: &str) -> (u16, String) {
        let mut s = TcpStream::connect(&self.addr).unwrap();
        write!(
            s,
            "GET {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\n\r\n",
            self.addr
        )
        .unwrap();
        let mut text = String::new();
        s.read_to_string(&mut text).unwrap();
        let code = text.split_whitespace().nth(1).and_then(|c| c.parse().ok()).unwrap_or(0);
        let body = text
            .split_once("\r\n\r\n")
            .map(|(_, b)| b.to_string())
            .unwrap_or_default();
        (code, body)
    }
}

/// The next message of `kind` (`hello`, `state`, `ok`, `refused`).
pub fn next(ws: &mut WebSocket<TcpStream>, kind: &str) -> Value {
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
pub fn reply(ws: &mut WebSocket<TcpStream>) -> Value {
    loop {
        if let Message::Text(t) = ws.read().expect("the connection stays open") {
            let v: Value = serde_json::from_str(t.as_str()).unwrap();
            if v["type"] == "ok" || v["type"] == "refused" {
                return v;
            }
        }
    }
}

pub fn send(ws: &mut WebSocket<TcpStream>, text: &str) {
    ws.send(Message::Text(text.into())).expect("sent");
}

pub const PUMP_TRIP: &str = r#"{"action": {"inject_fault": {"kind": "pump_trip", "axis": null, "rate": 0.0}}}"#;

/// The one recording a stopped server left in `dir/recordings/`.
pub fn recording_in(dir: &Path) -> PathBuf {
    std::fs::read_dir(dir.join("recordings"))
        .expect("a recordings folder")
        .next()
        .expect("a recording")
        .expect("its entry")
        .path()
}

/// When the recording's first injected fault reached the session: its step
/// × the recording's step, s.
pub fn fault_time_s(r: &gangway_sim::drive::record::Recording) -> f64 {
    let fault = r
        .records
        .iter()
        .find(|x| matches!(x.action, gangway_sim::drive::session::Action::InjectFault(_)))
        .expect("the fault is recorded");
    fault.step as f64 * r.header.dt_s.unwrap_or(0.002)
}

/// The session's pace over `window_s` from now: simulated seconds per wall
/// second, from a fresh instructor's first state frame at each end.
#[allow(dead_code)] // not every test file that shares this module uses it
pub fn pace(s: &Served, window_s: f64) -> f64 {
    let sample = || {
        let mut ws = s.ws(token("instructor")).unwrap();
        next(&mut ws, "hello");
        let t = next(&mut ws, "state")["frame"]["t_s"]
            .as_f64()
            .expect("the session's time");
        (t, Instant::now())
    };
    let (t0, w0) = sample();
    std::thread::sleep(Duration::from_secs_f64(window_s));
    let (t1, w1) = sample();
    (t1 - t0) / (w1 - w0).as_secs_f64()
}

/// Judges alternated pace windows: `with` the load, and each one's ratio
/// to the lone window before it. The medians must be within 1 % of wall
/// time and of the pace alone.
#[allow(dead_code)] // not every test file that shares this module uses it
pub fn judge_pace(mut with: Vec<f64>, mut ratios: Vec<f64>, load: &str) {
    with.sort_by(f64::total_cmp);
    ratios.sort_by(f64::total_cmp);
    let (pace, ratio) = (with[with.len() / 2], ratios[ratios.len() / 2]);
    eprintln!("{load}: the median pace {pace:.4}, the median ratio to alone {ratio:.4}");
    assert!(
        (pace - 1.0).abs() < 0.01,
        "with {load} the session ran at {pace:.4} of wall time (the median of {with:.4?})"
    );
    assert!(
        ratio > 0.99,
        "{load} cost {:.2} % of the pace (the median of {ratios:.4?})",
        100.0 * (1.0 - ratio)
    );
}
