//! Rigid-body dynamics from the URDF against the closed forms of model equations §5, moving-base
//! physics, a finite-difference Coriolis check and energy conservation.

mod common;
use common::*;
use gangway_sim::config::params::Params;
use gangway_sim::model::kinematics::JointVector;
use gangway_sim::physics::dynamics::{spatial::spatial, BaseMotion, Dynamics};
use gangway_sim::physics::integrator::{rk4_step, MechState};
use nalgebra::{Matrix3, Vector3, Vector6};
use std::f64::consts::PI;

fn dynamics() -> Dynamics {
    Dynamics::new(&model(), G)
}

#[test]
fn mass_matrix_and_gravity_equal_the_closed_forms() {
    let dyn_ = dynamics();
    let mut rng = Rng::new(10);
    let (mut worst_d, mut worst_g): (f64, f64) = (0.0, 0.0);
    for _ in 0..5000 {
        let q = rng.joints();
        worst_d = worst_d.max(rel_err(&dyn_.mass_matrix(&q), &mass_matrix_closed_form(&q)));
        let g = dyn_.gravity_forces(&q);
        let g_cf = gravity_closed_form(&q, G);
        worst_g = worst_g.max((g - g_cf).abs().max() / g_cf.abs().max());
    }
    assert!(worst_d <= 1e-9, "mass matrix relative error {worst_d:e}");
    assert!(worst_g <= 1e-9, "gravity relative error {worst_g:e}");
}

#[test]
fn the_reference_load_case_counts_heave_acceleration() {
    // 1 m heave at 12 s peaks at 0.274 m/s²: at the bottom of the wave the boom
    // feels g + 0.274.
    let dyn_ = dynamics();
    let a = (2.0 * std::f64::consts::PI / 12.0f64).powi(2);
    assert!((a - 0.274).abs() < 5e-4);
    let q = JointVector::new(0.0, 0.0, 1.5);
    let base = BaseMotion {
        velocity: Vector6::zeros(),
        acceleration: spatial(&Vector3::zeros(), &Vector3::new(0.0, 0.0, a)),
        gravity_in_base: Vector3::new(0.0, 0.0, -G),
    };
    let tau = dyn_.bias_forces(&q, &JointVector::zeros(), &base);
    let want = gravity_closed_form(&q, G + a);
    assert!(
        (tau - want).abs().max() < 1e-9 * want.abs().max(),
        "{tau:?} vs {want:?}"
    );
}

#[test]
fn a_translating_base_acts_as_gravity_shifted_by_its_acceleration() {
    let dyn_ = dynamics();
    let mut rng = Rng::new(11);
    for _ in 0..500 {
        let q = rng.joints();
        let qd = JointVector::new(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.5, 0.5));
        let qdd = JointVector::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        let a = Vector3::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let v = Vector3::new(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
        let g = Vector3::new(0.0, 0.0, -G);
        // translating base: no rotation, so the spatial acceleration is the classical one
        let moving = BaseMotion {
            velocity: spatial(&Vector3::zeros(), &v),
            acceleration: spatial(&Vector3::zeros(), &a),
            gravity_in_base: g,
        };
        let still = BaseMotion {
            velocity: Vector6::zeros(),
            acceleration: Vector6::zeros(),
            gravity_in_base: g - a,
        };
        let t1 = dyn_.inverse_dynamics(&q, &qd, &qdd, &moving);
        let t2 = dyn_.inverse_dynamics(&q, &qd, &qdd, &still);
        assert!(
            (t1 - t2).abs().max() < 1e-9 * (1.0 + t2.abs().max()),
            "{t1:?} vs {t2:?}"
        );
    }
}

#[test]
fn a_base_turning_about_the_slew_axis_equals_slewing() {
    // Every body moves the same whether the vessel yaws at Ω (with Ω̇) or the king
    // slews at Ω (with Ω̇): the joint forces must agree, slew torque included.
    let dyn_ = dynamics();
    let mut rng = Rng::new(12);
    for _ in 0..300 {
        let q = rng.joints();
        let qd = JointVector::new(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.5, 0.5));
        let qdd = JointVector::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        let (w, wd) = (rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5));
        let yawing = BaseMotion::from_world(
            &nalgebra::Isometry3::identity(),
            &Vector3::zeros(),
            &Vector3::new(0.0, 0.0, w),
            &Vector3::zeros(),
            &Vector3::new(0.0, 0.0, wd),
            G,
        );
        let t1 = dyn_.inverse_dynamics(&q, &qd, &qdd, &yawing);
        let t2 = dyn_.inverse_dynamics(
            &q,
            &(qd + JointVector::new(w, 0.0, 0.0)),
            &(qdd + JointVector::new(wd, 0.0, 0.0)),
            &BaseMotion::at_rest(G),
        );
        assert!(
            (t1 - t2).abs().max() < 1e-9 * (1.0 + t2.abs().max()),
            "{t1:?} vs {t2:?}"
        );
    }
}

#[test]
fn a_pitched_base_equals_a_lower_luff_angle() {
    // Pitching the vessel by β about +y tilts the boom down by β, exactly as luff − β.
    let dyn_ = dynamics();
    let mut rng = Rng::new(13);
    for _ in 0..300 {
        let q = JointVector::new(0.0, rng.uniform(-0.2, 0.4), rng.uniform(0.0, 3.0));
        let beta = rng.uniform(-0.1, 0.1);
        let pose = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::identity(),
            nalgebra::UnitQuaternion::from_euler_angles(0.0, beta, 0.0),
        );
        let pitched = BaseMotion::from_world(
            &pose,
            &Vector3::zeros(),
            &Vector3::zeros(),
            &Vector3::zeros(),
            &Vector3::zeros(),
            G,
        );
        let t1 = dyn_.bias_forces(&q, &JointVector::zeros(), &pitched);
        let t2 = gravity_closed_form(&JointVector::new(0.0, q[1] - beta, q[2]), G);
        assert!((t1 - t2).abs().max() < 1e-9 * t2.abs().max(), "{t1:?} vs {t2:?}");
    }
}

#[test]
fn coriolis_terms_match_the_mass_matrix_derivative() {
    // h(q, q̇) at zero gravity = Ḋ q̇ − ½ ∂(q̇ᵀ D q̇)/∂q, with ∂D/∂q by central differences.
    let dyn_ = Dynamics::new(&model(), 0.0);
    let mut rng = Rng::new(14);
    let eps = 1e-6;
    for _ in 0..300 {
        let q = rng.joints();
        let qd = JointVector::new(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5));
        let dd: Vec<Matrix3<f64>> = (0..3)
            .map(|k| {
                let mut e = JointVector::zeros();
                e[k] = eps;
                (dyn_.mass_matrix(&(q + e)) - dyn_.mass_matrix(&(q - e))) / (2.0 * eps)
            })
            .collect();
        let d_dot: Matrix3<f64> = (0..3).map(|k| dd[k] * qd[k]).sum();
        let grad = JointVector::from_fn(|k, _| 0.5 * qd.dot(&(dd[k] * qd)));
        let want = d_dot * qd - grad;
        let got = dyn_.bias_forces(&q, &qd, &BaseMotion::at_rest(0.0));
        assert!(
            (got - want).abs().max() < 1e-6 * (1.0 + want.abs().max()),
            "{got:?} vs {want:?}"
        );
    }
}

#[test]
fn energy_is_conserved_over_600_s_at_the_default_step() {
    // No actuators, no friction: gravity, plus conservative springs on luff and
    // telescope so the motion stays in the workspace (a falling boom would leave it).
    let m = model();
    let dyn_ = Dynamics::new(&m, G);
    let dt = Params::builtin().simulation.dt_s;
    let (k_luff, luff0, k_tele, tele0) = (2.0e5, 0.30, 3.0e3, 1.5);
    let spring = |q: &JointVector| JointVector::new(0.0, -k_luff * (q[1] - luff0), -k_tele * (q[2] - tele0));
    let energy = |s: &MechState| {
        dyn_.kinetic_energy(&s.q, &s.qd)
            + dyn_.potential_energy(&m, &s.q)
            + 0.5 * k_luff * (s.q[1] - luff0).powi(2)
            + 0.5 * k_tele * (s.q[2] - tele0).powi(2)
    };
    let base = BaseMotion::at_rest(G);
    let mut s = MechState {
        q: JointVector::new(0.0, 0.05, 0.6),
        qd: JointVector::new(0.3, 0.2, 0.4),
    };
    let e0 = energy(&s);
    let (mut drift, mut ke_max, mut luff_range, mut tele_range) =
        (0.0f64, 0.0f64, (f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
    let steps = (600.0 / dt).round() as usize;
    for i in 0..steps {
        s = rk4_step(&s, i as f64 * dt, dt, |_, q, qd| {
            dyn_.forward_dynamics(q, qd, &spring(q), &base)
        })
        .expect("the mass matrix is regular");
        if i % 100 == 0 {
            drift = drift.max((energy(&s) - e0).abs());
            ke_max = ke_max.max(dyn_.kinetic_energy(&s.q, &s.qd));
            luff_range = (luff_range.0.min(s.q[1]), luff_range.1.max(s.q[1]));
            tele_range = (tele_range.0.min(s.q[2]), tele_range.1.max(s.q[2]));
        }
    }
    drift = drift.max((energy(&s) - e0).abs());
    // the motion is real: all joints move over a good part of their range
    assert!(
        luff_range.1 - luff_range.0 > 0.1 && tele_range.1 - tele_range.0 > 0.3,
        "{luff_range:?} {tele_range:?}"
    );
    eprintln!(
        "energy drift {drift:e} J, max kinetic {ke_max:e} J, E0 {e0:e} J, luff {luff_range:?}, tele {tele_range:?}"
    );
    // relative to the energy that flows between kinetic and potential, and to E0
    assert!(drift / ke_max <= 1e-6, "drift {drift:e} J of {ke_max:e} J kinetic");
    assert!(drift / e0.abs() <= 1e-6, "drift {drift:e} J of {e0:e} J total");
}

/// Joint rates and a moving, tilted base, drawn from `rng`.
fn random_motion(rng: &mut Rng) -> (JointVector, BaseMotion) {
    let qd = JointVector::new(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5));
    let base = BaseMotion {
        velocity: Vector6::from_fn(|_, _| rng.uniform(-0.5, 0.5)),
        acceleration: Vector6::from_fn(|_, _| rng.uniform(-2.0, 2.0)),
        gravity_in_base: Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), -G),
    };
    (qd, base)
}

#[test]
fn the_mass_matrix_series_is_the_algorithms_to_rounding() {
    // the step's D (the exact series in luff and telescope, the armature
    // added) against the composite-rigid-body algorithm, at poses across
    // the joints' ranges and past them; the bias is the same computation
    let mut dyn_ = dynamics();
    dyn_.armature = [123.0, 0.0, 0.0];
    assert!(dyn_.has_mass_series(), "the gangway's chain has a series");
    let mut rng = Rng::new(32);
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        let q = JointVector::new(rng.uniform(-PI, PI), rng.uniform(-1.5, 1.5), rng.uniform(-1.0, 12.0));
        let (qd, base) = random_motion(&mut rng);
        let frames = dyn_.chain().frames(&q);
        let (d, h) = dyn_.mass_matrix_and_bias_at(&frames, &q, &qd, &base);
        let (d_crba, h_rnea) = dyn_.mass_matrix_and_bias_in(&frames, &qd, &base);
        worst = worst.max((d - d_crba).abs().max() / d_crba.abs().max());
        assert_eq!(d, d.transpose(), "symmetric at {q:?}");
        assert_eq!(h, h_rnea, "h at {q:?}");
    }
    assert!(worst <= 1e-13, "the series is {worst:e} of D off the algorithm");
}

#[test]
fn the_one_pass_dynamics_equals_crba_and_rnea() {
    // the fused pass (the forward dynamics') against the two separate
    // algorithms, and its 3 × 3 Cholesky against the inverse dynamics:
    // q̈ = D⁻¹(τ − h) must give back τ
    let dyn_ = dynamics();
    let mut rng = Rng::new(31);
    for _ in 0..2000 {
        let q = rng.joints();
        let (qd, base) = random_motion(&mut rng);
        let frames = dyn_.chain().frames(&q);
        let (d, h) = dyn_.mass_matrix_and_bias_in(&frames, &qd, &base);
        assert_eq!(d, dyn_.mass_matrix(&q), "D at {q:?}");
        assert!(
            (h - dyn_.bias_forces(&q, &qd, &base)).abs().max() <= 1e-9 * h.abs().max(),
            "h at {q:?}"
        );
        let tau = JointVector::new(rng.uniform(-1e5, 1e5), rng.uniform(-1e6, 1e6), rng.uniform(-1e5, 1e5));
        let qdd = dyn_.forward_dynamics(&q, &qd, &tau, &base).expect("positive definite");
        let back = dyn_.inverse_dynamics(&q, &qd, &qdd, &base);
        assert!(
            (back - tau).abs().max() <= 1e-9 * tau.abs().max(),
            "τ {tau:?} came back {back:?}"
        );
    }
}
