//! Rigid-body dynamics of the gangway on a moving vessel, computed from the URDF
//! inertials: mass matrix by the composite-rigid-body algorithm, bias forces by
//! recursive Newton–Euler, both with the vessel as a prescribed moving base.
//!
//! Equation of motion: D(q) q̈ + h(q, q̇, base) = τ, with h = C(q, q̇) q̇ + g(q)
//! plus every effect of the base's velocity and acceleration (and gravity).

pub mod series;
pub mod spatial;

use crate::model::kinematics::{body_poses_in_base, Chain, Frames, JointVector};
use crate::model::{JointKind, Model, NDOF};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3, Vector6};
use series::MassSeries;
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
    /// D(q) as an exact finite series (the armature left out), where the
    /// chain has one: see [`series`].
    series: Option<MassSeries>,
}

impl Dynamics {
    pub fn new(model: &Model, gravity_m_s2: f64) -> Self {
        let b = &model.bodies;
        let mut dynamics = Self {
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
            series: None,
        };
        // (the armature is still zero here: the series leaves it out)
        dynamics.series = MassSeries::fit(&dynamics.chain.joint, &model.limits, |q| dynamics.mass_matrix(q));
        dynamics
    }

    /// Whether D is evaluated as its series (the chain has one).
    pub fn has_mass_series(&self) -> bool {
        self.series.is_some()
    }

    /// D(q) from its series, the armature added; `None` where the chain
    /// has no series.
    #[inline]
    pub fn mass_matrix_by_series(&self, q: &JointVector) -> Option<Matrix3<f64>> {
        self.series.as_ref().map(|series| {
            let mut d = series.mass_matrix(q);
            for k in 0..NDOF {
                d[(k, k)] += self.armature[k];
            }
            d
        })
    }

    /// The chain whose frames the `*_in` functions take.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Body `k`'s parent-to-body transform in a pose's frames.
    #[inline]
    fn transform_in(frames: &Frames, k: usize) -> Transform {
        Transform {
            rot: frames.parent_from_body[k],
            r: frames.origin_in_parent[k],
        }
    }

    /// The parent-to-body transforms of a pose.
    fn transforms_in(frames: &Frames) -> [Transform; NDOF] {
        std::array::from_fn(|k| Self::transform_in(frames, k))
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
        self.joint_space_inertia(|k| x[k], &ic)
    }

    /// D from the composite inertias `ic`: D_ii = Sᵢ·(Icᵢ Sᵢ) (+ armature),
    /// D_ij = S_j · (Icᵢ Sᵢ carried to body j).
    #[inline]
    fn joint_space_inertia(&self, x: impl Fn(usize) -> Transform, ic: &[RigidInertia; NDOF]) -> Matrix3<f64> {
        let mut d = Matrix3::zeros();
        for i in 0..NDOF {
            let mut f = ic[i].apply(&self.subspace[i]);
            d[(i, i)] = self.subspace[i].dot(&f) + self.armature[i];
            let mut j = i;
            while let Some(p) = self.chain.parent[j] {
                f = x(j).force_to_parent(&f);
                j = p;
                d[(i, j)] = self.subspace[j].dot(&f);
                d[(j, i)] = d[(i, j)];
            }
        }
        d
    }

    /// RNEA's forward pass: each body's net force I a + v ×* I v for joint
    /// accelerations `qdd` (none: zero, the bias), in body coordinates.
    #[inline]
    fn body_forces(
        &self,
        x: impl Fn(usize) -> Transform,
        qd: &JointVector,
        qdd: Option<&JointVector>,
        base: &BaseMotion,
    ) -> [Force; NDOF] {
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
            let xk = x(k);
            let vj = self.subspace[k].scaled(qd[k]);
            v[k] = xk.motion(&vp).add(&vj);
            let carried = match qdd {
                Some(qdd) => xk.motion(&ap).add(&self.subspace[k].scaled(qdd[k])),
                None => xk.motion(&ap),
            };
            a[k] = carried.add(&v[k].cross_motion(&vj));
            f[k] = self.inertia[k]
                .apply(&a[k])
                .add(&v[k].cross_force(&self.inertia[k].apply(&v[k])));
        }
        f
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
        let mut f = self.body_forces(|k| x[k], qd, Some(qdd), base);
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
        let (d, bias) = self.mass_matrix_and_bias_in(frames, qd, base);
        let rhs = tau - bias;
        solve_spd3(&d, &rhs)
            .or_else(|| d.lu().solve(&rhs))
            .ok_or(SingularMassMatrix { q: [q[0], q[1], q[2]] })
    }

    /// D(q) and h(q, q̇, base) at a pose whose frames are `frames`: D from
    /// its series where the chain has one (within about 1e-15 of the
    /// algorithm's, for about a fifth of its arithmetic), else in one pass
    /// with the bias ([`Self::mass_matrix_and_bias_in`]).
    pub fn mass_matrix_and_bias_at(
        &self,
        frames: &Frames,
        q: &JointVector,
        qd: &JointVector,
        base: &BaseMotion,
    ) -> (Matrix3<f64>, JointVector) {
        match self.mass_matrix_by_series(q) {
            Some(d) => (d, self.bias_in(frames, qd, base)),
            None => self.mass_matrix_and_bias_in(frames, qd, base),
        }
    }

    /// D(q) and h(q, q̇, base) in one pass over the chain: the same
    /// operations as [`Self::mass_matrix`] and [`Self::bias_forces`] (so the
    /// same bits), with the composite inertias gathered in the bias's
    /// backward pass and the joint transforms read from `frames` in place.
    pub fn mass_matrix_and_bias_in(
        &self,
        frames: &Frames,
        qd: &JointVector,
        base: &BaseMotion,
    ) -> (Matrix3<f64>, JointVector) {
        let x = |k: usize| Self::transform_in(frames, k);
        let mut f = self.body_forces(x, qd, None, base);
        // backward: joint bias forces and composite inertias together
        let mut bias = JointVector::zeros();
        let mut ic = self.inertia;
        for k in (0..NDOF).rev() {
            bias[k] = self.subspace[k].dot(&f[k]);
            if let Some(p) = self.chain.parent[k] {
                let xk = x(k);
                f[p] = f[p].add(&xk.force_to_parent(&f[k]));
                ic[p] = ic[p].add(&xk.inertia_to_parent(&ic[k]));
            }
        }
        (self.joint_space_inertia(x, &ic), bias)
    }

    /// h(q, q̇, base) at a pose whose frames are computed: RNEA with q̈ = 0
    /// (the operations of [`Self::mass_matrix_and_bias_in`]'s bias, without
    /// the composite inertias).
    pub fn bias_in(&self, frames: &Frames, qd: &JointVector, base: &BaseMotion) -> JointVector {
        let x = |k: usize| Self::transform_in(frames, k);
        let mut f = self.body_forces(x, qd, None, base);
        let mut bias = JointVector::zeros();
        for k in (0..NDOF).rev() {
            bias[k] = self.subspace[k].dot(&f[k]);
            if let Some(p) = self.chain.parent[k] {
                f[p] = f[p].add(&x(k).force_to_parent(&f[k]));
            }
        }
        bias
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

/// A symmetric positive definite 3 × 3 D factorised as D = L Lᵀ (Cholesky,
/// written out): the lower triangle row by row, l00, l10, l11, l20, l21, l22.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cholesky3 {
    l: [f64; 6],
}

impl Cholesky3 {
    /// The factor of `d`; `None` where `d` is not positive definite (or not finite).
    #[inline]
    pub fn new(d: &Matrix3<f64>) -> Option<Self> {
        let l00 = d[(0, 0)].sqrt();
        let l10 = d[(1, 0)] / l00;
        let l20 = d[(2, 0)] / l00;
        let s11 = d[(1, 1)] - l10 * l10;
        let l11 = s11.sqrt();
        let l21 = (d[(2, 1)] - l20 * l10) / l11;
        let s22 = d[(2, 2)] - l20 * l20 - l21 * l21;
        let l22 = s22.sqrt();
        // NaN fails every comparison: a non-finite D is rejected too
        if !(d[(0, 0)] > 0.0 && s11 > 0.0 && s22 > 0.0) {
            return None;
        }
        Some(Self {
            l: [l00, l10, l11, l20, l21, l22],
        })
    }

    /// x with D x = b.
    #[inline]
    pub fn solve(&self, b: &JointVector) -> JointVector {
        let [l00, l10, l11, l20, l21, l22] = self.l;
        let y0 = b[0] / l00;
        let y1 = (b[1] - l10 * y0) / l11;
        let y2 = (b[2] - l20 * y0 - l21 * y1) / l22;
        let x2 = y2 / l22;
        let x1 = (y1 - l21 * x2) / l11;
        let x0 = (y0 - l10 * x1 - l20 * x2) / l00;
        JointVector::new(x0, x1, x2)
    }
}

/// Solves D x = b for a symmetric positive definite 3 × 3 D by Cholesky;
/// `None` where D is not positive definite.
#[inline]
fn solve_spd3(d: &Matrix3<f64>, b: &JointVector) -> Option<JointVector> {
    Cholesky3::new(d).map(|c| c.solve(b))
}
