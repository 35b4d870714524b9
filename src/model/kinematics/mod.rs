//! Forward kinematics of every link from the tree, the tip Jacobian, inverse
//! kinematics (model equations §4, with the source's erratum) and the joint↔actuator maps.
//!
//! Frames: `world` is {w}; the base frame {0} is the vessel link's frame (pedestal
//! bottom centre). Joint vectors are `[slew_rad, luff_rad, telescope_m]`.

mod actuators;
mod frames;
mod ik;

pub use actuators::ActuatorMap;
pub use frames::{Chain, Frames};
pub use ik::{inverse_kinematics, inverse_kinematics_near, inverse_kinematics_with_near, IkError};

use crate::model::{joint_from_child, JointKind, Model, LUFF, NDOF};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

/// Joint vector: slew (rad), luff (rad), telescope (m).
pub type JointVector = Vector3<f64>;

/// The geometry of one pose that the forces and a control cycle read, from
/// one set of frames: the tip in the base frame {0} (m) with its Jacobian
/// ∂tip/∂q, the actuators' positions S (motor rad, cylinder lengths m) and the
/// diagonal of T = ∂S/∂q.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointGeometry {
    pub tip_in_base: Point3<f64>,
    pub tip_jacobian: Matrix3<f64>,
    pub actuator_positions: Vector3<f64>,
    pub transmission: Vector3<f64>,
}

impl JointGeometry {
    /// The geometry at joint values `q` whose frames are computed
    /// (`frames` = `chain.frames(q)`).
    pub fn in_frames(chain: &Chain, actuators: &ActuatorMap, frames: &Frames, q: &JointVector) -> Self {
        let (tip_in_base, tip_jacobian) = chain.tip_jacobian(frames);
        let (actuator_positions, transmission) = actuators.positions_and_transmission_in(frames, q);
        Self {
            tip_in_base,
            tip_jacobian,
            actuator_positions,
            transmission,
        }
    }
}

/// `world_from_link` for every link of the model, given the vessel's pose in the
/// world and the joint values.
pub fn link_poses_in_world(model: &Model, world_from_vessel: &Isometry3<f64>, q: &JointVector) -> Vec<Isometry3<f64>> {
    let mut poses: Vec<Isometry3<f64>> = Vec::with_capacity(model.links.len());
    for (i, link) in model.links.iter().enumerate() {
        let pose = match link.parent {
            None => Isometry3::identity(),
            Some(p) => {
                if i == model.vessel_link {
                    poses[p] * link.parent_from_joint * world_from_vessel
                } else {
                    let q_joint = link.dof.map(|k| q[k]).unwrap_or(0.0);
                    poses[p] * link.parent_from_joint * joint_from_child(&link.joint, q_joint)
                }
            }
        };
        poses.push(pose);
    }
    poses
}

/// `base_from_body` of the three moving bodies (base = vessel frame {0}).
pub fn body_poses_in_base(model: &Model, q: &JointVector) -> [Isometry3<f64>; NDOF] {
    let mut poses = [Isometry3::identity(); NDOF];
    for k in 0..NDOF {
        let b = &model.bodies[k];
        let parent = b.parent_body.map(|p| poses[p]).unwrap_or_else(Isometry3::identity);
        poses[k] = parent * b.parent_from_joint * joint_from_child(&b.joint, q[k]);
    }
    poses
}

/// The tip point in the base frame {0}, m.
pub fn tip_in_base(model: &Model, q: &JointVector) -> Point3<f64> {
    model.chain.tip(&model.chain.frames(q))
}

/// Unit joint axes in the base frame.
pub fn joint_axes_in_base(model: &Model, q: &JointVector) -> [Vector3<f64>; NDOF] {
    let poses = body_poses_in_base(model, q);
    std::array::from_fn(|k| match model.bodies[k].joint {
        JointKind::Revolute { axis } | JointKind::Prismatic { axis } => poses[k] * axis,
        JointKind::Fixed | JointKind::Floating => Vector3::zeros(),
    })
}

/// The luffing pin (the luff joint's origin) in the base frame, m.
pub fn luff_pivot_in_base(model: &Model, q: &JointVector) -> Point3<f64> {
    body_poses_in_base(model, q)[LUFF] * Point3::origin()
}

/// Tip position and linear tip Jacobian ∂p_tip/∂q in the base frame (columns:
/// slew m/rad, luff m/rad, telescope m/m).
pub fn tip_jacobian_in_base(model: &Model, q: &JointVector) -> (Point3<f64>, Matrix3<f64>) {
    model.chain.tip_jacobian(&model.chain.frames(q))
}

/// Whether each joint value lies within the URDF limits.
pub fn within_limits(model: &Model, q: &JointVector) -> bool {
    (0..NDOF).all(|k| q[k] >= model.limits.lower[k] && q[k] <= model.limits.upper[k])
}
