//! Time per dynamics evaluation. Run: `cargo bench --bench dynamics`.

use criterion::{criterion_group, criterion_main, Criterion};
use gangway_sim::model::kinematics::{inverse_kinematics, tip_jacobian_in_base, JointVector};
use gangway_sim::model::load_urdf_str;
use gangway_sim::physics::dynamics::{BaseMotion, Dynamics};
use gangway_sim::physics::integrator::{rk4_step, MechState};
use gangway_sim::plant::vessel::{RegularConfig, RegularMotion, VesselMotion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let model = load_urdf_str(gangway_sim::model::DEFAULT_URDF, "assets/gangway.urdf").unwrap();
    let dynamics = Dynamics::new(&model, 9.81);
    let vessel = RegularMotion::new(RegularConfig::reference());
    let base = vessel.state(1.3).base_motion(9.81);
    let q = JointVector::new(0.3, 0.1, 1.5);
    let qd = JointVector::new(0.02, -0.05, 0.1);
    let tau = JointVector::new(100.0, 4.0e4, 500.0);
    c.bench_function("mass_matrix (CRBA)", |b| b.iter(|| dynamics.mass_matrix(black_box(&q))));
    c.bench_function("mass_matrix (series)", |b| {
        b.iter(|| dynamics.mass_matrix_by_series(black_box(&q)).expect("a series"))
    });
    c.bench_function("bias_forces (RNEA, moving base)", |b| {
        b.iter(|| dynamics.bias_forces(black_box(&q), black_box(&qd), black_box(&base)))
    });
    c.bench_function("forward_dynamics (CRBA + RNEA + solve)", |b| {
        b.iter(|| dynamics.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau), black_box(&base)))
    });
    c.bench_function("rk4_step (4 forward dynamics + vessel)", |b| {
        let s = MechState { q, qd };
        b.iter(|| {
            rk4_step(black_box(&s), 1.0, 1e-3, |t, q, qd| {
                dynamics.forward_dynamics(q, qd, &tau, &vessel.state(t).base_motion(9.81))
            })
        })
    });
    c.bench_function("tip_jacobian", |b| {
        b.iter(|| tip_jacobian_in_base(&model, black_box(&q)))
    });
    let tip = gangway_sim::model::kinematics::tip_in_base(&model, &q);
    c.bench_function("inverse_kinematics", |b| {
        b.iter(|| inverse_kinematics(&model, black_box(&tip)))
    });
    let _ = BaseMotion::at_rest(9.81);
}

criterion_group!(benches, bench);
criterion_main!(benches);
