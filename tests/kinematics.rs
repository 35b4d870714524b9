//! Forward and inverse kinematics, Jacobian and actuator maps against model equations §4.

mod common;
use common::*;
use gangway_sim::config::params::Params;
use gangway_sim::model::kinematics::*;
use gangway_sim::model::{LUFF, SLEW, TELESCOPE};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

#[test]
fn reference_amc_pose_puts_the_tip_at_9_30_0_1_82() {
    let m = model();
    let tip = tip_in_base(&m, &JointVector::new(0.0, 0.0, 1.5));
    assert!((tip - Point3::new(9.30, 0.0, 1.82)).norm() < 1e-12, "{tip}");
    // fully retracted: 7.80 m from the luffing pin
    let pivot = luff_pivot_in_base(&m, &JointVector::zeros());
    let tip0 = tip_in_base(&m, &JointVector::zeros());
    assert!(((tip0 - pivot).norm() - 7.80).abs() < 1e-12);
}

#[test]
fn forward_kinematics_matches_the_closed_form_everywhere() {
    let m = model();
    let mut rng = Rng::new(1);
    for _ in 0..2000 {
        let q = rng.joints();
        let tip = tip_in_base(&m, &q);
        assert!((tip.coords - tip_closed_form(&q)).norm() < 1e-12, "q = {q:?}");
    }
}

#[test]
fn link_poses_follow_the_vessel_and_the_tip_link_is_the_tip() {
    let m = model();
    let q = JointVector::new(0.7, 0.2, 2.1);
    let vessel = Isometry3::from_parts(
        Translation3::new(1.0, -2.0, 0.5),
        UnitQuaternion::from_euler_angles(0.05, -0.03, 0.4),
    );
    let poses = link_poses_in_world(&m, &vessel, &q);
    let tip_world = poses[m.tip_link] * Point3::origin();
    assert!((tip_world - vessel * tip_in_base(&m, &q)).norm() < 1e-12);
    // The tower does not move with the vessel; the platform face is at x = 9.29 m.
    let face = poses[m.platform_face_link.expect("scene has a platform face")] * Point3::origin();
    assert!((face.x - 9.29).abs() < 1e-12 && (face.z - 1.82).abs() < 1e-12, "{face}");
    let normal = poses[m.platform_face_link.unwrap()] * Vector3::x();
    assert!(
        (normal + Vector3::x()).norm() < 1e-12,
        "face normal points to the vessel: {normal}"
    );
}

#[test]
fn jacobian_matches_closed_form_and_finite_differences() {
    let m = model();
    let mut rng = Rng::new(2);
    for _ in 0..500 {
        let q = rng.joints();
        let (_, jac) = tip_jacobian_in_base(&m, &q);
        assert!(rel_err(&jac, &jacobian_closed_form(&q)) < 1e-12, "q = {q:?}");
        let h = 1e-6;
        for k in 0..3 {
            let mut dq = JointVector::zeros();
            dq[k] = h;
            let fd = (tip_in_base(&m, &(q + dq)) - tip_in_base(&m, &(q - dq))) / (2.0 * h);
            assert!((fd - jac.column(k)).norm() < 1e-7, "column {k} at {q:?}");
        }
        // The columns are orthogonal (model equations §4), so J⁻¹ = diag(1/(ℓ² s2²), 1/ℓ², 1) Jᵀ.
        let jtj = jac.transpose() * jac;
        assert!(jtj[(0, 1)].abs() + jtj[(0, 2)].abs() + jtj[(1, 2)].abs() < 1e-9);
    }
}

#[test]
fn inverse_kinematics_round_trips_over_the_whole_workspace() {
    let m = model();
    let mut rng = Rng::new(3);
    let mut worst: f64 = 0.0;
    for _ in 0..5000 {
        let q = rng.joints();
        let tip = tip_in_base(&m, &q);
        let back = inverse_kinematics(&m, &tip).expect("reachable");
        worst = worst.max((back - q).abs().max());
        assert!((tip_in_base(&m, &back) - tip).norm() < 1e-10);
    }
    assert!(worst < 1e-9, "joint error {worst}");
    // The errata case: c1 < 0 (slewed past ±90°) gives the right luff and telescope.
    let q = JointVector::new(2.5, -0.2, 0.4);
    let back = inverse_kinematics(&m, &tip_in_base(&m, &q)).unwrap();
    assert!((back - q).abs().max() < 1e-9, "{back:?}");
}

#[test]
fn inverse_kinematics_keeps_slew_on_the_nearest_branch() {
    let m = model();
    let q = JointVector::new(3.0, 0.1, 1.0);
    let tip = tip_in_base(&m, &q);
    let near = inverse_kinematics_near(&m, &tip, 3.0 + 4.0 * std::f64::consts::PI).unwrap();
    assert!((near[SLEW] - (3.0 + 4.0 * std::f64::consts::PI)).abs() < 1e-9);
    assert!(
        inverse_kinematics(&m, &Point3::new(0.0, 0.0, 5.0)).is_err(),
        "a point on the slew axis is refused"
    );
    assert!(inverse_kinematics(&m, &Point3::new(f64::NAN, 0.0, 5.0)).is_err());
}

#[test]
fn desired_joint_rates_from_the_orthogonal_inverse() {
    let m = model();
    let mut rng = Rng::new(4);
    for _ in 0..200 {
        let q = rng.joints();
        let (_, jac) = tip_jacobian_in_base(&m, &q);
        let (_, t2, d3) = thesis(&q);
        let l = d3 + L4;
        let inv = nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0 / (l * l * t2.sin().powi(2)), 1.0 / (l * l), 1.0))
            * jac.transpose();
        assert!((inv * jac - nalgebra::Matrix3::identity()).abs().max() < 1e-12);
    }
}

#[test]
fn luffing_cylinder_matches_the_spec_check_values_and_closed_form() {
    let m = model();
    let map = ActuatorMap::new(&m, &Params::builtin().actuators).unwrap();
    for (deg, want) in [(-15.0f64, 1.818), (0.0, 2.180), (25.0, 2.802)] {
        let (s, _) = map.luff_cylinder(deg.to_radians());
        assert!((s - want).abs() < 0.0015, "{deg}°: {s} m, spec {want} m");
    }
    let mut rng = Rng::new(5);
    for _ in 0..500 {
        let luff = rng.uniform(-0.3, 0.5);
        let (s, ds) = map.luff_cylinder(luff);
        let (s_cf, ds_cf) = luff_cylinder_closed_form(luff);
        assert!((s - s_cf).abs() < 1e-12 && (ds - ds_cf).abs() < 1e-12, "{luff}");
        let h = 1e-6;
        let fd = (map.luff_cylinder(luff + h).0 - map.luff_cylinder(luff - h).0) / (2.0 * h);
        assert!((fd - ds).abs() < 1e-8);
    }
}

#[test]
fn actuator_maps_round_trip_and_rates_follow_the_transmission() {
    let m = model();
    let map = ActuatorMap::new(&m, &Params::builtin().actuators).unwrap();
    let mut rng = Rng::new(6);
    for _ in 0..500 {
        let q = rng.joints();
        let s = map.actuator_positions(&q);
        assert!((s[SLEW] - 500.0 * q[SLEW]).abs() < 1e-12);
        assert!(
            (s[TELESCOPE] - (3.30 + q[TELESCOPE])).abs() < 1e-12,
            "s_tele = s_shortest + d3 + L4 − Lmin"
        );
        let back = map.joint_positions(&s);
        assert!((back - q).abs().max() < 1e-12);
        let qd = JointVector::new(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.3, 0.3));
        let h = 1e-6;
        let fd = (map.actuator_positions(&(q + qd * h)) - map.actuator_positions(&(q - qd * h))) / (2.0 * h);
        let rates = map.actuator_rates(&q, &qd);
        // the motor angle is ~10³ rad, so its difference quotient carries ~1e-7 of
        // round-off: check its (linear) rate exactly and the others by differences
        assert_eq!(rates[SLEW], 500.0 * qd[SLEW]);
        assert!((fd[LUFF] - rates[LUFF]).abs() < 1e-8 && (fd[TELESCOPE] - rates[TELESCOPE]).abs() < 1e-8);
    }
}
