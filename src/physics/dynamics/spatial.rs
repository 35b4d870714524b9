//! Spatial (6-D) vector algebra in Featherstone's convention, kept structured
//! (3-D parts, never 6×6 matrices) because it runs in the innermost loop.
//! Motion and force vectors are (angular; linear), in a body frame at its origin.

use crate::model::{point_mass_inertia as parallel_axis, MassProperties};
use nalgebra::{Matrix3, Vector3, Vector6};

/// A spatial motion vector: angular velocity (rad/s) and the linear velocity of
/// the frame origin (m/s), or their accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    pub ang: Vector3<f64>,
    pub lin: Vector3<f64>,
}

/// A spatial force vector: moment about the frame origin (N·m) and force (N).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    pub ang: Vector3<f64>,
    pub lin: Vector3<f64>,
}

impl Motion {
    #[inline]
    pub fn from_vector6(v: &Vector6<f64>) -> Self {
        Self {
            ang: Vector3::new(v[0], v[1], v[2]),
            lin: Vector3::new(v[3], v[4], v[5]),
        }
    }
    /// Motion cross product self ×ₘ u.
    #[inline]
    pub fn cross_motion(&self, u: &Motion) -> Motion {
        Motion {
            ang: self.ang.cross(&u.ang),
            lin: self.ang.cross(&u.lin) + self.lin.cross(&u.ang),
        }
    }
    /// Force cross product self ×_f f.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
            lin: self.ang.cross(&f.lin),
        }
    }
    #[inline]
    pub fn scaled(&self, s: f64) -> Motion {
        Motion {
            ang: self.ang * s,
            lin: self.lin * s,
        }
    }
    #[inline]
    pub fn add(&self, o: &Motion) -> Motion {
        Motion {
            ang: self.ang + o.ang,
            lin: self.lin + o.lin,
        }
    }
    /// Power pairing ⟨self, f⟩.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }
}

impl Force {
    #[inline]
    pub fn add(&self, o: &Force) -> Force {
        Force {
            ang: self.ang + o.ang,
            lin: self.lin + o.lin,
        }
    }
}

/// The coordinate transform of spatial vectors between a parent frame and a
/// child frame: `rot` = the child's orientation in the parent
/// (`parent_from_child`; its transpose takes parent coordinates to the
/// child's), `r` = the child origin in parent coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub rot: Matrix3<f64>,
    pub r: Vector3<f64>,
}

impl Transform {
    /// A motion vector in parent coordinates → child coordinates.
    #[inline]
    pub fn motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.rot.tr_mul(&m.ang),
            lin: self.rot.tr_mul(&(m.lin - self.r.cross(&m.ang))),
        }
    }
    /// A force vector in child coordinates → parent coordinates.
    #[inline]
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let lin = self.rot * f.lin;
        Force {
            ang: self.rot * f.ang + self.r.cross(&lin),
            lin,
        }
    }
    /// A rigid-body inertia in child coordinates → parent coordinates.
    ///
    /// With h_R = R h and I_c the inertia about the centre of mass,
    /// I_o' = R I_c Rᵀ − m[(Rc + r)×]² = R I_o Rᵀ − [h_R×][r×] − [r×][h_R×] − m[r×]²,
    /// and [a×][b×] = b aᵀ − (a·b)·1: no division by the mass, so a massless
    /// body's rotational inertia carries over too.
    #[inline]
    pub fn inertia_to_parent(&self, i: &RigidInertia) -> RigidInertia {
        let h_r = self.rot * i.h;
        let r = self.r;
        let cross_terms = r * h_r.transpose() + h_r * r.transpose() + r * r.transpose() * i.mass;
        let diagonal = 2.0 * h_r.dot(&r) + i.mass * r.norm_squared();
        let mut about_origin = self.rot * i.about_origin * self.rot.transpose() - cross_terms;
        for k in 0..3 {
            about_origin[(k, k)] += diagonal;
        }
        RigidInertia {
            mass: i.mass,
            h: h_r + r * i.mass,
            about_origin,
        }
    }
}

/// Spatial inertia of a rigid body about a frame origin: mass (kg), first moment
/// h = m·c (kg·m), rotational inertia about the origin (kg·m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidInertia {
    pub mass: f64,
    pub h: Vector3<f64>,
    pub about_origin: Matrix3<f64>,
}

impl RigidInertia {
    #[inline]
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            h: Vector3::zeros(),
            about_origin: Matrix3::zeros(),
        }
    }
    #[inline]
    pub fn from_mass_properties(m: &MassProperties) -> Self {
        let c = m.com_in_link.coords;
        Self {
            mass: m.mass_kg,
            h: c * m.mass_kg,
            about_origin: m.inertia_about_com + parallel_axis(m.mass_kg, &c),
        }
    }
    /// Momentum I·v of a body moving with v.
    #[inline]
    pub fn apply(&self, v: &Motion) -> Force {
        Force {
            ang: self.about_origin * v.ang + self.h.cross(&v.lin),
            lin: v.lin * self.mass - self.h.cross(&v.ang),
        }
    }
    #[inline]
    pub fn add(&self, o: &RigidInertia) -> RigidInertia {
        RigidInertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            about_origin: self.about_origin + o.about_origin,
        }
    }
}

/// A spatial vector from its angular and linear parts.
#[inline]
pub fn spatial(angular: &Vector3<f64>, linear: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(angular.x, angular.y, angular.z, linear.x, linear.y, linear.z)
}
