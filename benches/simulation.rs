//! One simulated second of the full model at the default step: the open-loop
//! plant (dynamics + three hydraulic circuits), and the closed loop (plant, MRU,
//! controller and alarms) in AMC and bumper mode with each preset.
//! Run: `cargo bench --bench simulation`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use gangway_sim::plant::control::Mode;
use gangway_sim::plant::scene::Scene;
use gangway_sim::plant::sim::{Rig, SimOptions, Simulation};
use gangway_sim::plant::vessel::{RegularConfig, VesselConfig};
use nalgebra::Vector3;

fn options(scene: &Scene, contact: bool) -> SimOptions {
    SimOptions {
        dt_s: scene.params.simulation.dt_s,
        tip_load_kg: 300.0,
        platform_face_x_m: Some(9.29),
        contact_enabled: contact,
    }
}

fn moving_gangway() -> Simulation {
    let scene = Scene::builtin(&VesselConfig::Regular(RegularConfig::reference())).unwrap();
    let opts = options(&scene, false);
    let mut sim = Simulation::new(scene, Vector3::new(0.0, 0.0, 1.0), opts).unwrap();
    // all three circuits flowing, the vessel heaving and surging
    sim.u = [0.6, 0.6, 0.6];
    for _ in 0..100 {
        sim.step().unwrap();
    }
    sim
}

/// The model equations §8 AMC / bumper set-up, 5 s into the run (past the start transient).
fn compensating(preset: &str, mode: Mode) -> Rig {
    let scene = Scene::builtin(&VesselConfig::Regular(RegularConfig::reference())).unwrap();
    let opts = options(&scene, mode == Mode::Bumper);
    let mut rig = Rig::new(scene, Vector3::new(0.0, 0.0, 1.5), opts, preset, Default::default()).unwrap();
    rig.request_mode(mode).unwrap();
    for _ in 0..2500 {
        rig.step().unwrap();
    }
    rig
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("full model");
    group.sample_size(20);
    group.bench_function("one simulated second", |b| {
        b.iter_batched(
            moving_gangway,
            |mut sim| {
                let steps = (1.0 / sim.options.dt_s).round() as usize;
                for _ in 0..steps {
                    sim.step().unwrap();
                }
                sim
            },
            BatchSize::LargeInput,
        )
    });
    for (preset, mode) in [
        ("reference", Mode::Amc),
        ("enhanced", Mode::Amc),
        ("reference", Mode::Bumper),
        ("enhanced", Mode::Bumper),
    ] {
        let name = format!("closed loop {} {preset}, one simulated second", mode.name());
        group.bench_function(&name, |b| {
            b.iter_batched(
                || compensating(preset, mode),
                |mut rig| {
                    let steps = (1.0 / rig.plant.options.dt_s).round() as usize;
                    for _ in 0..steps {
                        rig.step().unwrap();
                    }
                    rig
                },
                BatchSize::LargeInput,
            )
        });
    }
    // the same through a Session (scenario events, refusals, the action path)
    group.bench_function("session amc scenario, one simulated second", |b| {
        b.iter_batched(|| settled_session("amc", None), one_second, BatchSize::LargeInput)
    });
    // a recorded exercise replayed headless with its scorer (at
    // least 100x real time): 90 s of the emergency exercise with its live
    // actions (acknowledge, lift-off) and the scenario's pump trip
    group.bench_function("replay and score emergency-good (90 simulated s)", |b| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/exercises/emergency-good.jsonl");
        let rec = gangway_sim::drive::record::Recording::read(&path).unwrap();
        let ex = gangway_sim::drive::exercise::Exercise::load("emergency").unwrap();
        b.iter(|| {
            gangway_sim::drive::exercise::score::score_recording(&rec, "bench", &ex, &Default::default()).unwrap()
        })
    });
    group.finish();
}

/// A session of a built-in scenario, 5 s into its run.
fn settled_session(scenario: &str, preset: Option<&str>) -> gangway_sim::drive::session::Session {
    let sc = gangway_sim::drive::scenario::Scenario::load(scenario).unwrap();
    let opts = gangway_sim::drive::session::SessionOptions {
        controller: preset.map(Into::into),
        ..Default::default()
    };
    let mut s = gangway_sim::drive::session::Session::load(sc, &Default::default(), &opts).unwrap();
    s.run(2500, &mut []).unwrap();
    s
}

/// One simulated second of a session.
fn one_second(mut s: gangway_sim::drive::session::Session) -> gangway_sim::drive::session::Session {
    let steps = (1.0 / s.dt_s()).round() as u64;
    s.run(s.steps() + steps, &mut []).unwrap();
    s
}

/// The speed of each built-in closed-loop scenario and preset: one
/// simulated second through a `Session` (the scenario's events, the monitor,
/// the safety system), 5 s into the run.
fn scenarios(c: &mut Criterion) {
    let mut group = c.benchmark_group("scenario");
    group.sample_size(30);
    for scenario in ["amc", "amc-loaded", "amc-contact", "amc-irregular", "bumper"] {
        for preset in ["reference", "enhanced"] {
            let name = format!("{scenario} {preset}, one simulated second");
            group.bench_function(&name, |b| {
                b.iter_batched(
                    || settled_session(scenario, Some(preset)),
                    one_second,
                    BatchSize::LargeInput,
                )
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_group!(scenario_benches, scenarios);

/// Resident memory of this process, kB (Linux; 0 elsewhere).
fn rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse().ok()))
        })
        .unwrap_or(0)
}

/// Seeking in a 1-hour recording (under 1 s to any point). The
/// recording is made once by a live session with a recorder (checkpoints every
/// 10 s in the file); opening it from its checkpoints and, for comparison,
/// with a first pass (its checkpoints dropped) are timed once each, then a
/// seek to 35 min 59.998 s, the farthest past a checkpoint, is timed.
fn seek(c: &mut Criterion) {
    use gangway_sim::drive::record::{Header, Recorder, Recording};
    let sc = gangway_sim::drive::scenario::Scenario::load("amc-irregular").unwrap();
    let source = Default::default();
    let path = std::env::temp_dir().join(format!("gangway-bench-seek-{}.jsonl", std::process::id()));
    let mut header = Header::new(&sc, &source, None, None).unwrap();
    header.duration_s = Some(3600.0);
    let mut rec = Recorder::create(&path, &header).unwrap();
    let mut live = gangway_sim::drive::session::Session::load(sc.clone(), &source, &Default::default()).unwrap();
    while live.steps() < 1_800_000 {
        match live.steps() {
            1000 => live
                .apply(gangway_sim::drive::session::Action::Joystick([0.2, 0.0, 0.0]))
                .unwrap(),
            3000 => live
                .apply(gangway_sim::drive::session::Action::Joystick([0.0; 3]))
                .unwrap(),
            _ => {}
        }
        live.run(live.steps() + 1, &mut [&mut rec]).unwrap();
    }
    rec.end(live.steps());
    drop(live);
    let size_mb = std::fs::metadata(&path).map_or(0.0, |m| m.len() as f64 / 1e6);
    let before = rss_kb();
    let t0 = std::time::Instant::now();
    let recording = Recording::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    let start =
        gangway_sim::drive::session::Session::load(recording.scenario("bench").unwrap(), &source, &Default::default())
            .unwrap();
    let mut playback = gangway_sim::drive::playback::Playback::prepare(recording, "bench", &start).unwrap();
    let from_file_s = t0.elapsed().as_secs_f64();
    let resident_mb = rss_kb().saturating_sub(before) / 1024;
    let mut stripped = playback.recording.clone();
    stripped.checkpoints.clear();
    let t1 = std::time::Instant::now();
    let first_pass = gangway_sim::drive::playback::Playback::prepare(stripped, "bench", &start).unwrap();
    eprintln!(
        "playback of 1 h ({size_mb:.1} MB file, {} checkpoints): opened from its checkpoints in {from_file_s:.2} s (read included, +{resident_mb} MB resident); with a first pass instead {:.1} s",
        playback.checkpoints(),
        t1.elapsed().as_secs_f64()
    );
    drop(first_pass);
    let mut group = c.benchmark_group("playback");
    group.sample_size(10);
    group.bench_function("seek in a 1-hour recording (9.998 s past a checkpoint)", |b| {
        b.iter(|| playback.seek(1_079_999).unwrap())
    });
    group.finish();
}

criterion_group!(seeks, seek);
criterion_main!(benches, scenario_benches, seeks);
