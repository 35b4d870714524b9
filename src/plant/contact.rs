//! The bumper contact (model equations §7, with the source's erratum): a one-sided spring, with
//! optional damping, between the `tip` and the platform face.
//!
//! The face is a plane through the `platform_face` link's origin whose +x axis is
//! its outward normal n (towards the vessel). Penetration δ = (p_face − p_tip)·n;
//! while δ > 0 the force on the tip is F·n with F = K_b δ + c δ̇, never pulling
//! (F ≥ 0). With the reference scene n = −x_world, so F = K_b (x_tip − 9.29 m).

use crate::config::params::ContactParams;
use crate::plant::vessel::VesselState;
use nalgebra::{Isometry3, Point3, Vector3};

/// Bumper spring and damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BumperContact {
    /// K_b, N/m
    pub stiffness_n_m: f64,
    /// N·s/m
    pub damping_n_s_m: f64,
}

/// The contact's state at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// Bumper compression, m (negative: the gap to the face).
    pub penetration_m: f64,
    /// Magnitude of the normal force, N (0 out of contact).
    pub force_n: f64,
    /// Force the platform exerts on the tip, world frame, N.
    pub force_on_tip_in_world: Vector3<f64>,
}

impl ContactForce {
    pub fn in_contact(&self) -> bool {
        self.force_n > 0.0
    }

    /// No face to touch: no force, the gap infinite.
    pub fn none() -> Self {
        Self {
            penetration_m: f64::NEG_INFINITY,
            force_n: 0.0,
            force_on_tip_in_world: Vector3::zeros(),
        }
    }
}

/// The platform face: its pose, and its outward normal and origin in the
/// world, taken from the pose once (the face does not move) rather than at
/// every contact evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactFace {
    pub world_from_face: Isometry3<f64>,
    normal_in_world: Vector3<f64>,
    origin_in_world: Point3<f64>,
}

impl ContactFace {
    pub fn new(world_from_face: Isometry3<f64>) -> Self {
        Self {
            world_from_face,
            normal_in_world: world_from_face * Vector3::x(),
            origin_in_world: world_from_face * Point3::origin(),
        }
    }
}

impl BumperContact {
    pub fn new(p: &ContactParams) -> Self {
        Self {
            stiffness_n_m: p.stiffness_n_m,
            damping_n_s_m: p.damping_n_s_m,
        }
    }

    /// Contact force for a tip at `tip_in_world` moving at `tip_velocity_in_world`
    /// against `face`.
    pub fn force(
        &self,
        face: &ContactFace,
        tip_in_world: &Point3<f64>,
        tip_velocity_in_world: &Vector3<f64>,
    ) -> ContactForce {
        let normal = face.normal_in_world;
        let penetration_m = (face.origin_in_world - tip_in_world).dot(&normal);
        let force_n = if penetration_m > 0.0 {
            let rate = -tip_velocity_in_world.dot(&normal);
            (self.stiffness_n_m * penetration_m + self.damping_n_s_m * rate).max(0.0)
        } else {
            0.0
        };
        ContactForce {
            penetration_m,
            force_n,
            force_on_tip_in_world: normal * force_n,
        }
    }

    /// Contact force for the tip at `tip_in_base` moving at `tip_rate_in_base`
    /// relative to the vessel (base frame {0}), with the vessel at `vessel`,
    /// against `face` (`None`: nothing to touch).
    pub fn tip_force(
        &self,
        face: Option<&ContactFace>,
        vessel: &VesselState,
        tip_in_base: &Point3<f64>,
        tip_rate_in_base: &Vector3<f64>,
    ) -> ContactForce {
        let Some(face) = face else {
            return ContactForce::none();
        };
        let pose = vessel.world_from_vessel;
        let tip = pose * tip_in_base;
        let velocity = vessel.velocity_in_world
            + vessel
                .angular_velocity_in_world
                .cross(&(tip.coords - pose.translation.vector))
            + pose.rotation * tip_rate_in_base;
        self.force(face, &tip, &velocity)
    }
}
