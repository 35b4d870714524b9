//! One simulated second of the full model (dynamics + three hydraulic circuits)
//! at the default step. Run: `cargo bench --bench simulation`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use gangway_sim::scene::Scene;
use gangway_sim::sim::{SimOptions, Simulation};
use gangway_sim::vessel::{RegularConfig, VesselConfig};
use nalgebra::Vector3;

fn moving_gangway() -> Simulation {
    let scene = Scene::builtin(&VesselConfig::Regular(RegularConfig::reference())).unwrap();
    let dt = scene.params.simulation.dt_s;
    let opts = SimOptions {
        dt_s: dt,
        tip_load_kg: 300.0,
        platform_face_x_m: None,
        contact_enabled: false,
    };
    let mut sim = Simulation::new(scene, Vector3::new(0.0, 0.0, 1.0), opts).unwrap();
    // all three circuits flowing, the vessel heaving and surging
    sim.u = [0.6, 0.6, 0.6];
    for _ in 0..100 {
        sim.step().unwrap();
    }
    sim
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
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
