//! The operator's seat on localhost with the session at 1x: how long a
//! mode request takes from the remote window's WebSocket to the session
//! (seen in the simulation thread's own published state, polled at once),
//! against the controller's period of 2 ms; and the view stream's bytes
//! per second at its 30 Hz. Run: `cargo bench --bench seat`.

use criterion::{criterion_group, criterion_main, Criterion};
use gangway_sim::app::sim_thread;
use gangway_sim::control::Mode;
use gangway_sim::scenario::Scenario;
use gangway_sim::serve::remote::RemoteView;
use gangway_sim::serve::view::{encode, Seat, ViewFrame};
use gangway_sim::serve::{Link, Role, Server, Tokens};
use gangway_sim::Action;
use std::time::{Duration, Instant};

fn seat(c: &mut Criterion) {
    let sim = sim_thread::spawn(
        Default::default(),
        Scenario::load("amc").unwrap(),
        None,
        None,
        None,
        None,
    )
    .unwrap();
    let tokens = Tokens::random().unwrap();
    let server = Server::start(Link::of(&sim), "127.0.0.1:0".parse().unwrap(), tokens.clone()).unwrap();
    let addr = server.addr().to_string();
    let mut op = RemoteView::connect(&addr, tokens.token(Role::Operator), Seat::Operator).unwrap();
    // the stream's size: one frame's bytes × 30 Hz
    let frame = op.next_frame().unwrap();
    let bytes = encode(&ViewFrame { ..frame }).len();
    println!("view stream: {bytes} bytes a frame, {} bytes/s at 30 Hz", bytes * 30);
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
                // the reply and the frames meanwhile are read and dropped, and
                // the next request waits out the seat's 20 messages a second
                let paced = Instant::now() + Duration::from_millis(60);
                while Instant::now() < paced {
                    let _ = op.poll_frame(Duration::from_millis(5)).unwrap();
                }
            }
            total
        })
    });
    g.finish();
}

criterion_group!(benches, seat);
criterion_main!(benches);
