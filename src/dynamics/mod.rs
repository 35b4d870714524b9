//! Rigid-body dynamics of the gangway on a moving vessel, computed from the URDF
//! inertials: mass matrix by the composite-rigid-body algorithm, bias forces by
//! recursive Newton–Euler, both with the vessel as a prescribed moving base.
//!
//! Equation of motion: D(q) q̈ + h(q, q̇, base) = τ, with h = C(q, q̇) q̇ + g(q)
//! plus every effect of the base's velocity and acceleration (and gravity).

pub mod spatial;

use crate::kinematics::{body_poses_in_base, Chain, Frames, JointVector};
use crate::model::{JointKind, Model, NDOF};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3, Vector6};
use spatial::{spatial, Force, Motion, RigidInertia, Transform};

/// The vessel's motion as the dynamics needs it, in the vessel (base) frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseMotion {
    /// Spatial velocity of the base (angular rad/s; linear m/s of its origin).
    pub velocity: Vector6<f64>,
    /// Spatial acceleration of the base (Featherstone's: the linear part is the
    /// classical acceleration of the origin minus ω × v).
    pub acceleration: Vector6<f64>,
    /// Gravity in the base frame, m/s².
    pub gravity_in_base: Vector3<f64>,
}

impl BaseMotion {
    /// A base at rest, upright, under gravity `g` (m/s², along −z).
    pub fn at_rest(gravity_m_s2: f64) -> Self {
        Self {
            velocity: Vector6::zeros(),
            acceleration: Vector6::zeros(),
            gravity_in_base: Vector3::new(0.0, 0.0, -gravity_m_s2),
        }
    }

    /// From the vessel's world-frame motion: pose, origin velocity, angular
    /// velocity, classical origin acceleration, angular acceleration.
    pub fn from_world(
        world_from_vessel: &Isometry3<f64>,
        velocity_in_world: &Vector3<f64>,
        angular_velocity_in_world: &Vector3<f64>,
        acceleration_in_world: &Vector3<f64>,
        angular_acceleration_in_world: &Vector3<f64>,
        gravity_m_s2: f64,
    ) -> Self {
        let inv = world_from_vessel.rotation.inverse();
        let w = inv * angular_velocity_in_world;
        let v = inv * velocity_in_world;
        let a = inv * acceleration_in_world;
        let alpha = inv * angular_acceleration_in_world;
        Self {
            velocity: spatial(&w, &v),
            acceleration: spatial(&alpha, &(a - w.cross(&v))),
            gravity_in_base: inv * Vector3::new(0.0, 0.0, -gravity_m_s2),
        }
    }
}

/// The mass matrix could not be inverted at this pose.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the mass matrix is singular at q = {q:?} (a link without mass or inertia?)")]
pub struct SingularMassMatrix {
    pub q: [f64; 3],
}

/// Precomputed rigid-body data of one model.
#[derive(Debug, Clone)]
pub struct Dynamics {
    inertia: [RigidInertia; NDOF],
    /// The joints' frames, for the transforms at each q.
    chain: Chain,
    /// Motion subspace S of each joint in its body frame.
    subspace: [Motion; NDOF],
    mass_kg: [f64; NDOF],
    com_in_body: [Point3<f64>; NDOF],
    /// Gravity magnitude, m/s².
    pub gravity_m_s2: f64,
    /// Reflected rotor inertia added to each joint's diagonal (kg·m² or kg): the
    /// slew motor spins r times faster than the king, so it adds J_m r².
    pub armature: [f64; NDOF],
}

impl Dynamics {
    pub fn new(model: &Model, gravity_m_s2: f64) -> Self {
        let b = &model.bodies;
        Self {
            inertia: std::array::from_fn(|k| RigidInertia::from_mass_properties(&b[k].mass)),
            chain: model.chain.clone(),
            subspace: std::array::from_fn(|k| match b[k].joint {
                JointKind::Revolute { axis } => Motion {
                    ang: axis,
                    lin: Vector3::zeros(),
                },
                JointKind::Prismatic { axis } => Motion {
                    ang: Vector3::zeros(),
                    lin: axis,
                },
                JointKind::Fixed | JointKind::Floating => Motion::default(),
            }),
            mass_kg: std::array::from_fn(|k| b[k].mass.mass_kg),
            com_in_body: std::array::from_fn(|k| b[k].mass.com_in_link),
            gravity_m_s2,
            armature: [0.0; NDOF],
        }
    }

    /// The chain whose frames the `*_in` functions take.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The parent-to-body transforms of a pose.
    fn transforms_in(frames: &Frames) -> [Transform; NDOF] {
        std::array::from_fn(|k| Transform {
            rot: frames.parent_from_body[k],
            r: frames.origin_in_parent[k],
        })
    }

    /// The parent-to-body transforms at q.
    fn transforms(&self, q: &JointVector) -> [Transform; NDOF] {
        Self::transforms_in(&self.chain.frames(q))
    }

    /// Joint-space mass matrix D(q) (composite rigid body algorithm). Units: kg·m²
    /// for rotations, kg for the telescope, kg·m for the cross terms.
    pub fn mass_matrix(&self, q: &JointVector) -> Matrix3<f64> {
        self.mass_matrix_with(&self.transforms(q))
    }

    fn mass_matrix_with(&self, x: &[Transform; NDOF]) -> Matrix3<f64> {
        let mut ic = self.inertia;
        for k in (0..NDOF).rev() {
            if let Some(p) = self.chain.parent[k] {
                ic[p] = ic[p].add(&x[k].inertia_to_parent(&ic[k]));
            }
        }
        let mut d = Matrix3::zeros();
        for i in 0..NDOF {
            let mut f = ic[i].apply(&self.subspace[i]);
            d[(i, i)] = self.subspace[i].dot(&f) + self.armature[i];
            let mut j = i;
            while let Some(p) = self.chain.parent[j] {
                f = x[j].force_to_parent(&f);
                j = p;
                d[(i, j)] = self.subspace[j].dot(&f);
                d[(j, i)] = d[(i, j)];
            }
        }
        d
    }

    /// Inverse dynamics (recursive Newton–Euler): the joint forces τ that give
    /// joint accelerations q̈ with the base moving as `base`. Units: N·m for
    /// slew and luff, N for the telescope.
    pub fn inverse_dynamics(
        &self,
        q: &JointVector,
        qd: &JointVector,
        qdd: &JointVector,
        base: &BaseMotion,
    ) -> JointVector {
        self.inverse_dynamics_with(&self.transforms(q), qd, qdd, base)
    }

    fn inverse_dynamics_with(
        &self,
        x: &[Transform; NDOF],
        qd: &JointVector,
        qdd: &JointVector,
        base: &BaseMotion,
    ) -> JointVector {
        let v_base = Motion::from_vector6(&base.velocity);
        let mut a_base = Motion::from_vector6(&base.acceleration);
        a_base.lin -= base.gravity_in_base;
        let mut v = [Motion::default(); NDOF];
        let mut a = [Motion::default(); NDOF];
        let mut f = [Force::default(); NDOF];
        for k in 0..NDOF {
            let (vp, ap) = match self.chain.parent[k] {
                Some(p) => (v[p], a[p]),
                None => (v_base, a_base),
            };
            let vj = self.subspace[k].scaled(qd[k]);
            v[k] = x[k].motion(&vp).add(&vj);
            a[k] = x[k]
                .motion(&ap)
                .add(&self.subspace[k].scaled(qdd[k]))
                .add(&v[k].cross_motion(&vj));
            f[k] = self.inertia[k]
                .apply(&a[k])
                .add(&v[k].cross_force(&self.inertia[k].apply(&v[k])));
        }
        let mut tau = JointVector::zeros();
        for k in (0..NDOF).rev() {
            tau[k] = self.subspace[k].dot(&f[k]);
            if let Some(p) = self.chain.parent[k] {
                f[p] = f[p].add(&x[k].force_to_parent(&f[k]));
            }
        }
        tau
    }

    /// Bias forces h(q, q̇, base) = inverse dynamics at q̈ = 0: Coriolis,
    /// centrifugal, gravity and base-motion terms.
    pub fn bias_forces(&self, q: &JointVector, qd: &JointVector, base: &BaseMotion) -> JointVector {
        self.inverse_dynamics(q, qd, &JointVector::zeros(), base)
    }

    /// Gravity vector g(q) = ∂P/∂q for a base at rest.
    pub fn gravity_forces(&self, q: &JointVector) -> JointVector {
        self.bias_forces(q, &JointVector::zeros(), &BaseMotion::at_rest(self.gravity_m_s2))
    }

    /// Forward dynamics: q̈ = D⁻¹ (τ − h). D is symmetric positive definite
    /// for any model with positive masses (Cholesky); one that is not — a
    /// degenerate inertia — is an error, never a silent zero acceleration.
    pub fn forward_dynamics(
        &self,
        q: &JointVector,
        qd: &JointVector,
        tau: &JointVector,
        base: &BaseMotion,
    ) -> Result<JointVector, SingularMassMatrix> {
        self.forward_dynamics_in(&self.chain.frames(q), q, qd, tau, base)
    }

    /// [`Self::forward_dynamics`] at a pose whose frames are already computed
    /// (`frames` = `self.chain().frames(q)`).
    pub fn forward_dynamics_in(
        &self,
        frames: &Frames,
        q: &JointVector,
        qd: &JointVector,
        tau: &JointVector,
        base: &BaseMotion,
    ) -> Result<JointVector, SingularMassMatrix> {
        // one set of joint transforms for both (the same values either computes)
        let x = Self::transforms_in(frames);
        let d = self.mass_matrix_with(&x);
        let rhs = tau - self.inverse_dynamics_with(&x, qd, &JointVector::zeros(), base);
        d.cholesky()
            .map(|c| c.solve(&rhs))
            .or_else(|| d.lu().solve(&rhs))
            .ok_or(SingularMassMatrix { q: [q[0], q[1], q[2]] })
    }

    /// Kinetic energy of the three bodies relative to the base (J): ½ q̇ᵀ D q̇.
    pub fn kinetic_energy(&self, q: &JointVector, qd: &JointVector) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
    }

    /// Gravitational potential energy of the three bodies with the base at rest
    /// (J, zero at the base origin's height).
    pub fn potential_energy(&self, model: &Model, q: &JointVector) -> f64 {
        let poses = body_poses_in_base(model, q);
        (0..NDOF)
            .map(|k| self.mass_kg[k] * self.gravity_m_s2 * (poses[k] * self.com_in_body[k]).z)
            .sum()
    }
}
