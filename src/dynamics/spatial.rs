//! Spatial (6-D) vector algebra in Featherstone's convention, kept structured
//! (3-D parts, never 6×6 matrices) because it runs in the innermost loop.
//! Motion and force vectors are (angular; linear), in a body frame at its origin.

use crate::model::{point_mass_inertia as parallel_axis, MassProperties};
use nalgebra::{Matrix3, Vector3, Vector6};

/// Skew-symmetric cross-product matrix: `skew(a) * b == a × b`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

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

/// The coordinate transform of spatial vectors from a parent frame to a child
/// frame: `e` = child-from-parent rotation (Eᵀ of the child's orientation in the
/// parent), `r` = the child origin in parent coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub e: Matrix3<f64>,
    pub r: Vector3<f64>,
}

impl Transform {
    /// A motion vector in parent coordinates → child coordinates.
    #[inline]
    pub fn motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.e * m.ang,
            lin: self.e * (m.lin - self.r.cross(&m.ang)),
        }
    }
    /// A force vector in child coordinates → parent coordinates.
    #[inline]
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let lin = self.e.tr_mul(&f.lin);
        Force {
            ang: self.e.tr_mul(&f.ang) + self.r.cross(&lin),
            lin,
        }
    }
    /// A rigid-body inertia in child coordinates → parent coordinates.
    #[inline]
    pub fn inertia_to_parent(&self, i: &RigidInertia) -> RigidInertia {
        if i.mass <= 0.0 {
            return RigidInertia::zero();
        }
        let c = i.h / i.mass;
        let about_com = i.about_origin - parallel_axis(i.mass, &c);
        let c_p = self.e.tr_mul(&c) + self.r;
        RigidInertia {
            mass: i.mass,
            h: c_p * i.mass,
            about_origin: self.e.transpose() * about_com * self.e + parallel_axis(i.mass, &c_p),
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
