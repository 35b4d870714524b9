//! One simulated second of the full model at the default step: the open-loop
//! plant (dynamics + three hydraulic circuits), and the closed loop (plant, MRU,
//! controller and alarms) in AMC and bumper mode with each preset.
//! Run: `cargo bench --bench simulation`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use gangway_sim::control::Mode;
use gangway_sim::scene::Scene;
use gangway_sim::sim::{Rig, SimOptions, Simulation};
use gangway_sim::vessel::{RegularConfig, VesselConfig};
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

/// The spec §8 AMC / bumper set-up, 5 s into the run (past the start transient).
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
        b.iter_batched(
            || {
                let sc = gangway_sim::Scenario::load("amc").unwrap();
                let mut s = gangway_sim::Session::load(sc, &Default::default(), &Default::default()).unwrap();
                for _ in 0..2500 {
                    s.step().unwrap();
                }
                s
            },
            |mut s| {
                let steps = (1.0 / s.dt_s()).round() as usize;
                for _ in 0..steps {
                    s.step().unwrap();
                }
                s
            },
            BatchSize::LargeInput,
        )
    });
    // a recorded exercise replayed headless with its scorer (issue 11: at
    // least 100x real time): 90 s of the emergency exercise with its live
    // actions (acknowledge, lift-off) and the scenario's pump trip
    group.bench_function("replay and score emergency-good (90 simulated s)", |b| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/exercises/emergency-good.jsonl");
        let rec = gangway_sim::record::Recording::read(&path).unwrap();
        let ex = gangway_sim::exercise::Exercise::load("emergency").unwrap();
        b.iter(|| gangway_sim::exercise::score::score_recording(&rec, "bench", &ex, &Default::default()).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
