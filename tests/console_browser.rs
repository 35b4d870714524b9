//! The instructor console in a real headless Chromium, driven through the
//! DevTools protocol: the instructor's page connects, a click on "pump trip"
//! puts the fault in the session within 100 ms of session time, and a
//! screenshot shows the traffic light gone from green.

mod scratch;
mod served;
use scratch::scratch;
use serde_json::{json, Value};
use served::{fault_time_s, recording_in, token, Served};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use tungstenite::{Message, WebSocket};

/// A headless Chromium on a page, and its DevTools connection.
struct Browser {
    child: Child,
    devtools: WebSocket<TcpStream>,
    next_id: u64,
    _profile: scratch::Scratch,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Browser {
    fn open(url: &str) -> Self {
        let profile = scratch("chromium");
        let mut child = Command::new("chromium")
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--no-first-run",
                "--remote-debugging-port=0",
                "--window-size=1400,1000",
            ])
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg(url)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("chromium starts");
        // "DevTools listening on ws://127.0.0.1:PORT/devtools/browser/…"
        let mut err = BufReader::new(child.stderr.take().unwrap());
        let mut line = String::new();
        let mut port = None;
        while port.is_none() && err.read_line(&mut line).unwrap_or(0) > 0 {
            if let Some(rest) = line.trim().strip_prefix("DevTools listening on ws://127.0.0.1:") {
                port = rest.split('/').next().map(String::from);
            }
            line.clear();
        }
        std::thread::spawn(move || std::io::copy(&mut err, &mut std::io::sink()));
        let port = port.expect("chromium gives its DevTools port");
        // the page's own DevTools endpoint, from the target list
        let until = Instant::now() + Duration::from_secs(10);
        let page = loop {
            let text = http_get(&format!("127.0.0.1:{port}"), "/json/list");
            let body = text.split_once("\r\n\r\n").map(|(_, b)| b).unwrap_or("[]");
            let targets: Value = serde_json::from_str(body).unwrap_or(json!([]));
            let found = targets.as_array().and_then(|t| {
                t.iter()
                    .find(|x| x["type"] == "page")
                    .and_then(|x| x["webSocketDebuggerUrl"].as_str().map(String::from))
            });
            match found {
                Some(u) => break u,
                None if Instant::now() < until => std::thread::sleep(Duration::from_millis(100)),
                None => panic!("no page target: {body}"),
            }
        };
        let stream = TcpStream::connect(format!("127.0.0.1:{port}")).unwrap();
        stream.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
        let (devtools, _) = tungstenite::client(page.as_str(), stream).expect("the DevTools socket opens");
        Self {
            child,
            devtools,
            next_id: 1,
            _profile: profile,
        }
    }

    /// A DevTools command's result.
    fn call(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        let msg = json!({"id": id, "method": method, "params": params}).to_string();
        self.devtools.send(Message::Text(msg.into())).unwrap();
        loop {
            if let Message::Text(t) = self.devtools.read().expect("DevTools answers") {
                let v: Value = serde_json::from_str(t.as_str()).unwrap();
                if v["id"] == id {
                    assert!(v.get("error").is_none(), "{method}: {v}");
                    return v["result"].clone();
                }
            }
        }
    }

    /// The value of a JavaScript expression in the page.
    fn eval(&mut self, expression: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expression, "returnByValue": true}),
        );
        r["result"]["value"].clone()
    }

    /// Waits until `expression` is true in the page.
    fn wait_for(&mut self, expression: &str, what: &str) {
        let until = Instant::now() + Duration::from_secs(15);
        while self.eval(expression) != json!(true) {
            assert!(Instant::now() < until, "timed out waiting for {what}");
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

/// `GET path` over HTTP/1.1: the whole response, as far as its
/// `Content-Length` (DevTools keeps the connection open after it).
fn http_get(addr: &str, path: &str) -> String {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    write!(s, "GET {path} HTTP/1.1\r\nHost: {addr}\r\n\r\n").unwrap();
    let mut buf = Vec::new();
    let mut chunk = [0u8; 8192];
    loop {
        let text = String::from_utf8_lossy(&buf).to_string();
        if let Some((head, body)) = text.split_once("\r\n\r\n") {
            let length = head
                .lines()
                .find_map(|l| {
                    l.to_ascii_lowercase()
                        .strip_prefix("content-length:")
                        .map(|v| v.trim().to_string())
                })
                .and_then(|v| v.parse::<usize>().ok());
            if length.is_some_and(|n| body.len() >= n) {
                return text;
            }
        }
        match s.read(&mut chunk) {
            Ok(0) | Err(_) => return text,
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
        }
    }
}

/// Standard base64 (a DevTools screenshot's encoding).
fn base64(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let mut out = Vec::new();
    let (mut acc, mut bits) = (0u32, 0);
    for v in text.bytes().filter_map(value) {
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
        }
    }
    out
}

/// Pixels of the page's lit lamp colours: (red, yellow, green).
fn lit_lamps(png: &[u8]) -> (usize, usize, usize) {
    let img = image::load_from_memory(png).expect("a PNG").to_rgb8();
    let near = |p: &image::Rgb<u8>, c: [u8; 3]| p.0.iter().zip(c).all(|(a, b)| (*a as i32 - b as i32).abs() < 12);
    let mut n = (0, 0, 0);
    for p in img.pixels() {
        n.0 += near(p, [0xe5, 0x46, 0x3b]) as usize;
        n.1 += near(p, [0xf0, 0xc4, 0x19]) as usize;
        n.2 += near(p, [0x4c, 0xc4, 0x6a]) as usize;
    }
    n
}

#[test]
#[ignore = "needs Chromium: scripts/test.sh runs it where it is, and fails in CI where it is not"]
fn a_click_on_pump_trip_in_the_browser_trips_the_pump_within_100_ms_and_the_light_leaves_green() {
    assert!(
        Command::new("chromium").arg("--version").output().is_ok(),
        "chromium is not installed"
    );
    let s = Served::start("amc", 60.0);
    let url = format!("http://{}/?token={}", s.addr, token("instructor"));
    let mut b = Browser::open(&url);
    b.wait_for(
        "document.body.className === 'role-instructor' && document.querySelector('button[data-fault=pump_trip]') !== null",
        "the instructor's page",
    );
    b.wait_for(
        "lastT > 3 && document.getElementById('light').dataset.light === 'green'",
        "the session to run",
    );
    let before = b.call("Page.captureScreenshot", json!({"format": "png"}));
    let (_, _, green_before) = lit_lamps(&base64(before["data"].as_str().unwrap()));
    // the click, and the session time the page showed when it was made
    let clicked_at_s = b
        .eval("document.querySelector('button[data-fault=pump_trip]').click(); lastT")
        .as_f64()
        .unwrap();
    b.wait_for(
        "document.getElementById('light').dataset.light !== 'green'",
        "the light to leave green",
    );
    std::thread::sleep(Duration::from_millis(300));
    let after = b.call("Page.captureScreenshot", json!({"format": "png"}));
    let png = base64(after["data"].as_str().unwrap());
    std::fs::write(s.dir.join("console.png"), &png).unwrap();
    let (red, yellow, green) = lit_lamps(&png);
    assert!(green_before > 500, "the green lamp was lit before: {green_before} px");
    assert!(
        red + yellow > 500 && green < green_before / 4,
        "after the trip: red {red}, yellow {yellow}, green {green} px (before: green {green_before})"
    );
    drop(b);
    let (dir, _) = s.stop();
    let rec = recording_in(&dir);
    let r = gangway_sim::drive::record::Recording::read(&rec).unwrap();
    let lag_s = fault_time_s(&r) - clicked_at_s;
    eprintln!(
        "the click's fault is in the session {:.0} ms of session time after the page's time",
        lag_s * 1e3
    );
    // the page shows a frame the session has passed, so the fault comes at
    // or after the page's time, never before it
    assert!((0.0..=0.1).contains(&lag_s), "{lag_s:.3} s after the click");
}

#[test]
#[ignore = "needs Chromium: scripts/test.sh runs it where it is, and fails in CI where it is not"]
fn the_instructors_records_page_shows_a_trainees_attempts_their_debriefs_and_each_rules_points() {
    use gangway_sim::drive::exercise::{score::score_recording, Exercise};
    use gangway_sim::drive::records::{AttemptStart, Person, Records};
    assert!(
        Command::new("chromium").arg("--version").output().is_ok(),
        "chromium is not installed"
    );
    // a record with two scored attempts of one trainee, each with its recording
    let d = scratch("records");
    let db = d.join("records.sqlite");
    let r = Records::open(&db).unwrap();
    let exercise = Exercise::load("drift-off").unwrap();
    let ada = Person::new("T-042", Some("Ada Lovelace")).unwrap();
    let mut outcomes = Vec::new();
    for which in ["bad", "good"] {
        let rec = d.join(format!("{which}.jsonl"));
        std::fs::copy(
            format!(
                "{}/tests/data/exercises/drift-off-{which}.jsonl",
                env!("CARGO_MANIFEST_DIR")
            ),
            &rec,
        )
        .unwrap();
        let read = gangway_sim::drive::record::Recording::read(&rec).unwrap();
        let report = score_recording(&read, &rec.display().to_string(), &exercise, &Default::default()).unwrap();
        let what = AttemptStart {
            exercise: "drift-off".into(),
            exercise_title: exercise.title.clone(),
            recording: Some(rec),
            ..Default::default()
        };
        let id = r.start_attempt(&ada, None, &what).unwrap();
        r.finish_attempt(id, &report).unwrap();
        outcomes.push(if report.pass { "passed" } else { "failed" });
    }
    let db_arg = db.display().to_string();
    let s = Served::start_with("amc", 60.0, &["--records", &db_arg]);
    // the record is the instructor's: another role is refused
    let refused = http_get(&s.addr, &format!("/records?token={}", token("viewer")));
    assert!(refused.starts_with("HTTP/1.1 403"), "{refused}");
    let url = format!("http://{}/?token={}", s.addr, token("instructor"));
    let mut b = Browser::open(&url);
    b.wait_for(
        "document.querySelectorAll('#records-attempts tbody tr').length === 2",
        "the trainee's two attempts",
    );
    let trainee = b.eval("document.getElementById('records-trainee').selectedOptions[0].textContent");
    assert!(trainee.as_str().unwrap().contains("Ada Lovelace (T-042)"), "{trainee}");
    let shown = b
        .eval("[...document.querySelectorAll('#records-attempts tbody tr td:nth-child(3)')].map(td => td.textContent)");
    assert_eq!(shown, json!(outcomes));
    // one line per rule over the two attempts
    let lines = b.eval(
        "[...document.querySelectorAll('#records-plot polyline')].map(l => l.getAttribute('points').split(' ').length)",
    );
    let lines = lines.as_array().unwrap();
    assert_eq!(lines.len(), exercise.rules.len(), "{lines:?}");
    assert!(lines.iter().all(|n| n == &json!(2)), "{lines:?}");
    // each attempt's debrief, from its recording
    let link = b.eval("document.querySelector('#records-attempts tbody tr a').getAttribute('href')");
    let page = http_get(&s.addr, link.as_str().unwrap());
    assert!(page.starts_with("HTTP/1.1 200"), "{}", &page[..page.len().min(300)]);
    assert!(
        page.contains("Debrief") && page.contains(&exercise.title),
        "not the debrief"
    );
    drop(b);
    s.stop();
}
