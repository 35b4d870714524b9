//! The instructor console's and the remote seats' figures, on localhost with
//! the session at 1x: how long an instructor's fault takes from the WebSocket
//! to the state stream that shows it (through the session), the stream's
//! frame interval; how long a mode request from the operator's seat takes to
//! reach the session (seen in the simulation thread's own published state,
//! polled at once) against the controller's 2 ms period, and the view
//! stream's bytes per second. Run: `cargo bench --bench console`.

use criterion::{criterion_group, criterion_main, Criterion};
use gangway_sim::drive::live::sim_thread;
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::Action;
use gangway_sim::plant::control::Mode;
use gangway_sim::serve::remote::RemoteView;
use gangway_sim::serve::view::{encode, Seat};
use gangway_sim::serve::{Role, Server, SessionLink, Tokens};
use serde_json::Value;
use std::net::TcpStream;
use std::time::{Duration, Instant};
use tungstenite::{Message, WebSocket};

const INJECT: &str = r#"{"action": {"inject_fault": {"kind": "pump_trip", "axis": null, "rate": 0.0}}}"#;
const CLEAR: &str = r#"{"action": {"clear_fault": {"kind": "pump_trip", "axis": null}}}"#;

/// The next state frame's "pump_trip in effect".
fn next_frame(ws: &mut WebSocket<TcpStream>) -> bool {
    loop {
        if let Ok(Message::Text(t)) = ws.read() {
            let v: Value = serde_json::from_str(t.as_str()).unwrap();
            if v["type"] == "state" {
                return v["frame"]["faults"]
                    .as_array()
                    .is_some_and(|f| f.iter().any(|x| x["label"] == "pump_trip"));
            }
        }
    }
}

fn until(ws: &mut WebSocket<TcpStream>, tripped: bool) {
    while next_frame(ws) != tripped {}
}

fn console(c: &mut Criterion) {
    let sim = sim_thread::spawn(
        Default::default(),
        Scenario::load("amc").unwrap(),
        None,
        None,
        None,
        None,
        None,
    )
    .unwrap();
    let tokens = Tokens::random().unwrap();
    let server = Server::start(SessionLink::of(&sim), "127.0.0.1:0".parse().unwrap(), tokens.clone()).unwrap();
    let stream = TcpStream::connect(server.addr()).unwrap();
    stream.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let url = format!("ws://{}/ws?token={}", server.addr(), tokens.token(Role::Instructor));
    let (mut ws, _) = tungstenite::client(url.as_str(), stream).unwrap();
    let mut g = c.benchmark_group("console");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("fault_to_state_stream", |b| {
        b.iter_custom(|n| {
            let mut total = Duration::ZERO;
            for _ in 0..n {
                let t0 = Instant::now();
                ws.send(Message::Text(INJECT.into())).unwrap();
                until(&mut ws, true);
                total += t0.elapsed();
                ws.send(Message::Text(CLEAR.into())).unwrap();
                until(&mut ws, false);
                // within the console's 20 messages a second
                std::thread::sleep(Duration::from_millis(60));
            }
            total
        })
    });
    g.bench_function("state_frame_interval", |b| {
        b.iter(|| {
            next_frame(&mut ws);
        })
    });
    g.finish();
    // the operator's seat of a remote window
    let addr = server.addr().to_string();
    let mut viewer = RemoteView::connect(&addr, tokens.token(Role::Viewer), Seat::Viewer).unwrap();
    let bytes = encode(&viewer.next_frame().unwrap()).len();
    println!(
        "view stream, a viewer's seat: {bytes} bytes a frame, {} bytes/s at 30 Hz",
        bytes * 30
    );
    viewer.close();
    let mut op = RemoteView::connect(&addr, tokens.token(Role::Operator), Seat::Operator).unwrap();
    let bytes = encode(&op.next_frame().unwrap()).len();
    println!(
        "view stream, the operator's seat (with its panels): {bytes} bytes a frame, {} bytes/s at 30 Hz",
        bytes * 30
    );
    let mut g = c.benchmark_group("seat");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    let mut next = Mode::Joint;
    g.bench_function("mode_request_to_session", |b| {
        b.iter_custom(|n| {
            let mut total = Duration::ZERO;
            for _ in 0..n {
                let t0 = Instant::now();
                op.send_action(&Action::RequestMode(next)).unwrap();
                while sim.latest().status.sample.control.mode != next {
                    std::hint::spin_loop();
                }
                total += t0.elapsed();
                next = if next == Mode::Joint { Mode::Amc } else { Mode::Joint };
                // the replies and frames meanwhile are read and dropped, and the
                // next request waits out the seat's 20 messages a second
                let paced = Instant::now() + Duration::from_millis(60);
                while Instant::now() < paced {
                    let _ = op.poll_frame(Duration::from_millis(5)).unwrap();
                }
            }
            total
        })
    });
    g.finish();
    drop(server);
    drop(sim);
}

criterion_group!(benches, console);
criterion_main!(benches);
