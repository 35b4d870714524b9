//! Joint space ↔ actuator space (model equations §4): slew motor angle through the gear,
//! luffing cylinder length between its two mounts, telescopic cylinder length.
//!
//! The luffing cylinder's mounts are the URDF links `luff_cyl_base_mount` (on the
//! king) and `luff_cyl_rod_mount` (on the luffing boom), so the geometry has one
//! source; the source's a1, b1, a2, b2 closed form is the test oracle.

use super::{Frames, JointVector};
use crate::config::params::ActuatorParams;
use crate::model::{joint_from_child, Model, ModelError, LUFF, SLEW, TELESCOPE};
use nalgebra::{Matrix3, Point3, Vector3};

/// Actuator positions: motor angle (rad), luffing cylinder length (m), telescopic
/// cylinder length (m).
pub type ActuatorVector = Vector3<f64>;

/// The joint ↔ actuator maps of one model.
#[derive(Debug, Clone)]
pub struct ActuatorMap {
    /// Slew gear ratio r: motor angle = r · slew angle.
    pub gear_ratio: f64,
    /// Luffing cylinder barrel mount, in the luff joint's parent (king) body frame, m.
    pub luff_base_in_king: Point3<f64>,
    /// Luffing cylinder rod mount, in the luffing boom body frame, m.
    pub luff_rod_in_boom: Point3<f64>,
    /// Telescopic cylinder length at telescope = 0 (s_shortest), m.
    pub tele_shortest_m: f64,
    luff_joint: crate::model::Body,
}

impl ActuatorMap {
    /// Reads the cylinder mounts from the model; gear ratio and the shortest
    /// telescopic cylinder come from the parameter file.
    pub fn new(model: &Model, params: &ActuatorParams) -> Result<Self, ModelError> {
        let mount = |name: &str, body: usize| -> Result<Point3<f64>, ModelError> {
            let missing = || ModelError::Structure {
                file: model.source.clone(),
                reason: format!(
                    "no link named '{name}' (a luffing cylinder mount) below the {} joint",
                    crate::model::DOF_NAMES[body]
                ),
            };
            let mut i = model.link_index(name).ok_or_else(missing)?;
            let mut body_from_link = nalgebra::Isometry3::identity();
            while i != model.bodies[body].link {
                let l = &model.links[i];
                if l.dof.is_some() || l.parent.is_none() {
                    return Err(missing());
                }
                body_from_link = l.parent_from_joint * body_from_link;
                i = l.parent.expect("checked");
            }
            Ok(body_from_link * Point3::origin())
        };
        Ok(Self {
            gear_ratio: params.slew_gear_ratio,
            luff_base_in_king: mount("luff_cyl_base_mount", SLEW)?,
            luff_rod_in_boom: mount("luff_cyl_rod_mount", LUFF)?,
            tele_shortest_m: params.tele_cyl_shortest_m,
            luff_joint: model.bodies[LUFF].clone(),
        })
    }

    /// Luffing cylinder length (m) and its derivative ∂s/∂luff (m/rad).
    pub fn luff_cylinder(&self, luff_rad: f64) -> (f64, f64) {
        let joint = self.luff_joint.parent_from_joint * joint_from_child(&self.luff_joint.joint, luff_rad);
        self.luff_cylinder_at(&(joint * self.luff_rod_in_boom), &(joint * Point3::origin()), |axis| {
            joint * axis
        })
    }

    /// [`Self::luff_cylinder`] from the chain's frames at the pose (the
    /// luffing boom's frame in the king's): no trigonometry of its own.
    pub fn luff_cylinder_in(&self, frames: &Frames) -> (f64, f64) {
        let (rot, pivot) = (frames.parent_from_body[LUFF], frames.origin_in_parent[LUFF]);
        self.luff_cylinder_at(
            &Point3::from(pivot + rot * self.luff_rod_in_boom.coords),
            &Point3::from(pivot),
            |axis| rot * axis,
        )
    }

    /// Length and ∂s/∂luff from the rod mount and the luffing pin in the king's
    /// frame, with `in_king` turning the joint's axis into that frame.
    fn luff_cylinder_at(
        &self,
        rod: &Point3<f64>,
        pivot: &Point3<f64>,
        in_king: impl Fn(Vector3<f64>) -> Vector3<f64>,
    ) -> (f64, f64) {
        let axis = match self.luff_joint.joint {
            crate::model::JointKind::Revolute { axis } => in_king(axis),
            _ => Vector3::zeros(),
        };
        let d = rod - self.luff_base_in_king;
        let s = d.norm();
        let rod_velocity_per_rad = axis.cross(&(rod - pivot));
        (s, d.dot(&rod_velocity_per_rad) / s)
    }

    /// Actuator positions S and the diagonal of T(q) = ∂S/∂q, from one
    /// evaluation of the luffing geometry.
    pub fn positions_and_transmission(&self, q: &JointVector) -> (ActuatorVector, Vector3<f64>) {
        self.positions_and_transmission_with(q, self.luff_cylinder(q[LUFF]))
    }

    /// [`Self::positions_and_transmission`] at a pose whose frames are computed.
    pub fn positions_and_transmission_in(&self, frames: &Frames, q: &JointVector) -> (ActuatorVector, Vector3<f64>) {
        self.positions_and_transmission_with(q, self.luff_cylinder_in(frames))
    }

    fn positions_and_transmission_with(
        &self,
        q: &JointVector,
        (luff_len, luff_slope): (f64, f64),
    ) -> (ActuatorVector, Vector3<f64>) {
        (
            Vector3::new(self.gear_ratio * q[SLEW], luff_len, self.tele_shortest_m + q[TELESCOPE]),
            Vector3::new(self.gear_ratio, luff_slope, 1.0),
        )
    }

    /// Actuator positions S for joint values q.
    pub fn actuator_positions(&self, q: &JointVector) -> ActuatorVector {
        self.positions_and_transmission(q).0
    }

    /// T(q) = ∂S/∂q, diagonal: Ṡ = T q̇ and τ = T F (F = motor torque N·m,
    /// cylinder forces N).
    pub fn transmission(&self, q: &JointVector) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.positions_and_transmission(q).1)
    }

    /// Actuator rates Ṡ for joint rates q̇.
    pub fn actuator_rates(&self, q: &JointVector, qd: &JointVector) -> ActuatorVector {
        self.transmission(q) * qd
    }

    /// Joint values from actuator positions (the inverse map); the luff angle is
    /// found by Newton on the (monotonic) cylinder length.
    pub fn joint_positions(&self, s: &ActuatorVector) -> JointVector {
        let mut luff = 0.0;
        for _ in 0..30 {
            let (len, slope) = self.luff_cylinder(luff);
            let step = (s[LUFF] - len) / slope;
            luff += step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        Vector3::new(s[SLEW] / self.gear_ratio, luff, s[TELESCOPE] - self.tele_shortest_m)
    }
}
