//! The chain at one pose as rotation matrices and origins, computed once per
//! evaluation and shared by the dynamics, the tip Jacobian and the luffing
//! cylinder's geometry: one `sin_cos` per revolute joint, where each of them
//! would otherwise build its own quaternions (the mechanics' RK4 stage runs
//! 2000 times a simulated second).
//!
//! The quaternion path ([`super::body_poses_in_base`], [`super::tip_jacobian_in_base`])
//! stays as the independent formulation the tests compare this one with.

use super::JointVector;
use crate::model::{JointKind, Model, NDOF, TELESCOPE};
use nalgebra::{Matrix3, Point3, Vector3};

/// The chain's constant joint data, read from the model once.
#[derive(Debug, Clone, Default)]
pub struct Chain {
    pub(crate) parent: [Option<usize>; NDOF],
    pub(crate) joint: [JointKind; NDOF],
    /// The joint frame's rotation J in its parent body.
    joint_rotation: [Matrix3<f64>; NDOF],
    /// J [a]× and J [a]×² of a revolute joint's axis a (zero otherwise): its
    /// parent-from-body rotation at q is J + sin q · J[a]× + (1 − cos q) · J[a]×²
    /// (Rodrigues).
    joint_rotation_sin: [Matrix3<f64>; NDOF],
    joint_rotation_versine: [Matrix3<f64>; NDOF],
    /// The joint frame's origin in its parent body, m.
    joint_origin: [Vector3<f64>; NDOF],
    /// The tip point in the telescopic body's frame, m.
    tip_in_tele: Vector3<f64>,
}

/// One pose of the chain: each body's frame in its parent's and in the base's.
#[derive(Debug, Clone, Copy)]
pub struct Frames {
    /// `parent_from_body` rotation of each body.
    pub parent_from_body: [Matrix3<f64>; NDOF],
    /// Each body's origin in its parent's frame, m.
    pub origin_in_parent: [Vector3<f64>; NDOF],
    /// `base_from_body` rotation of each body.
    pub base_from_body: [Matrix3<f64>; NDOF],
    /// Each body's origin in the base frame, m.
    pub origin_in_base: [Vector3<f64>; NDOF],
}

impl Chain {
    pub fn new(model: &Model) -> Self {
        let b = &model.bodies;
        let joint_rotation: [Matrix3<f64>; NDOF] =
            std::array::from_fn(|k| *b[k].parent_from_joint.rotation.to_rotation_matrix().matrix());
        let cross = |k: usize| match b[k].joint {
            JointKind::Revolute { axis } => axis.cross_matrix(),
            _ => Matrix3::zeros(),
        };
        Self {
            parent: std::array::from_fn(|k| b[k].parent_body),
            joint: std::array::from_fn(|k| b[k].joint),
            joint_rotation,
            joint_rotation_sin: std::array::from_fn(|k| joint_rotation[k] * cross(k)),
            joint_rotation_versine: std::array::from_fn(|k| joint_rotation[k] * cross(k) * cross(k)),
            joint_origin: std::array::from_fn(|k| b[k].parent_from_joint.translation.vector),
            tip_in_tele: model.tip_in_tele_body.translation.vector,
        }
    }

    /// The frames at joint values `q`.
    pub fn frames(&self, q: &JointVector) -> Frames {
        let mut f = Frames {
            parent_from_body: [Matrix3::identity(); NDOF],
            origin_in_parent: [Vector3::zeros(); NDOF],
            base_from_body: [Matrix3::identity(); NDOF],
            origin_in_base: [Vector3::zeros(); NDOF],
        };
        for k in 0..NDOF {
            let (rot, origin) = match self.joint[k] {
                JointKind::Revolute { .. } => {
                    let (s, c) = crate::math::trig::sin_cos(q[k]);
                    let rot = self.joint_rotation[k]
                        + self.joint_rotation_sin[k] * s
                        + self.joint_rotation_versine[k] * (1.0 - c);
                    (rot, self.joint_origin[k])
                }
                JointKind::Prismatic { axis } => (
                    self.joint_rotation[k],
                    self.joint_origin[k] + self.joint_rotation[k] * axis * q[k],
                ),
                JointKind::Fixed | JointKind::Floating => (self.joint_rotation[k], self.joint_origin[k]),
            };
            f.parent_from_body[k] = rot;
            f.origin_in_parent[k] = origin;
            (f.base_from_body[k], f.origin_in_base[k]) = match self.parent[k] {
                Some(p) => (
                    f.base_from_body[p] * rot,
                    f.origin_in_base[p] + f.base_from_body[p] * origin,
                ),
                None => (rot, origin),
            };
        }
        f
    }

    /// The tip point in the base frame at `frames`, m.
    pub fn tip(&self, frames: &Frames) -> Point3<f64> {
        Point3::from(frames.origin_in_base[TELESCOPE] + frames.base_from_body[TELESCOPE] * self.tip_in_tele)
    }

    /// Tip position and linear tip Jacobian ∂p_tip/∂q in the base frame at
    /// `frames` (columns: slew m/rad, luff m/rad, telescope m/m), as
    /// [`super::tip_jacobian_in_base`] gives them.
    pub fn tip_jacobian(&self, frames: &Frames) -> (Point3<f64>, Matrix3<f64>) {
        let tip = self.tip(frames).coords;
        let mut jac = Matrix3::zeros();
        for k in 0..NDOF {
            let col = match self.joint[k] {
                JointKind::Revolute { axis } => {
                    (frames.base_from_body[k] * axis).cross(&(tip - frames.origin_in_base[k]))
                }
                JointKind::Prismatic { axis } => frames.base_from_body[k] * axis,
                JointKind::Fixed | JointKind::Floating => Vector3::zeros(),
            };
            jac.set_column(k, &col);
        }
        (Point3::from(tip), jac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematics::body_poses_in_base;

    fn model() -> Model {
        crate::model::load_urdf_str(crate::model::DEFAULT_URDF, "assets/gangway.urdf").expect("the built-in URDF loads")
    }

    /// The matrix frames and the quaternion poses are two formulations of the
    /// same chain: they agree to rounding over the joints' whole range.
    #[test]
    fn frames_agree_with_the_quaternion_poses_and_jacobian() {
        let m = model();
        let chain = Chain::new(&m);
        // the slew is endless: a turn and a half either way
        let (lo, hi) = (m.limits.lower.map(|l| l.max(-9.0)), m.limits.upper.map(|u| u.min(9.0)));
        for i in 0..50 {
            let t = i as f64 / 49.0;
            let q = JointVector::from_fn(|k, _| lo[k] + (hi[k] - lo[k]) * ((t * (k + 2) as f64 * 0.37).fract()));
            let f = chain.frames(&q);
            let poses = body_poses_in_base(&m, &q);
            for k in 0..NDOF {
                let r = poses[k].rotation.to_rotation_matrix();
                assert!((r.matrix() - f.base_from_body[k]).amax() < 1e-14, "body {k} at {q:?}");
                assert!((poses[k].translation.vector - f.origin_in_base[k]).amax() < 1e-12);
            }
            // the quaternion path's tip and Jacobian
            let tip = poses[TELESCOPE] * m.tip_in_tele_body * Point3::origin();
            let jac = Matrix3::from_fn(|i, k| match m.bodies[k].joint {
                JointKind::Revolute { axis } => (poses[k] * axis).cross(&(tip - poses[k] * Point3::origin()))[i],
                JointKind::Prismatic { axis } => (poses[k] * axis)[i],
                JointKind::Fixed | JointKind::Floating => 0.0,
            });
            let (tip2, jac2) = chain.tip_jacobian(&f);
            assert!((tip - tip2).amax() < 1e-12 && (jac - jac2).amax() < 1e-12, "{q:?}");
        }
    }

    /// The luffing cylinder from the frames is the quaternion path's.
    #[test]
    fn the_luffing_cylinder_from_the_frames_is_the_direct_one() {
        let scene = crate::plant::scene::Scene::builtin(&crate::plant::vessel::VesselConfig::Still).expect("scene");
        let (m, act) = (&scene.model, &scene.actuators);
        let chain = Chain::new(m);
        for i in 0..40 {
            let luff = m.limits.lower[1] + (m.limits.upper[1] - m.limits.lower[1]) * i as f64 / 39.0;
            let q = JointVector::new(0.3, luff, 1.0);
            let (s, ds) = act.luff_cylinder(luff);
            let (s2, ds2) = act.luff_cylinder_in(&chain.frames(&q));
            assert!(
                (s - s2).abs() < 1e-12 && (ds - ds2).abs() < 1e-12,
                "{luff}: {s} {s2} {ds} {ds2}"
            );
        }
    }
}
