//! The one place where the physics' nalgebra f64 becomes the graphics' glam
//! f32: where a snapshot becomes draw data.

use glam::{Mat4, Vec3};
use nalgebra::{Isometry3, Matrix4, Point3};

/// A world point (m) as a graphics vector.
pub(crate) fn vec3(p: &Point3<f64>) -> Vec3 {
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

/// A homogeneous f64 transform as a graphics matrix.
pub(crate) fn mat4(m: &Matrix4<f64>) -> Mat4 {
    // nalgebra stores column-major, as glam does
    let mut cols = [0.0f32; 16];
    for (c, v) in cols.iter_mut().zip(m.iter()) {
        *c = *v as f32;
    }
    Mat4::from_cols_array(&cols)
}

/// A rigid transform as a graphics matrix.
pub(crate) fn mat4_from_isometry(iso: &Isometry3<f64>) -> Mat4 {
    mat4(&iso.to_homogeneous())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn a_transform_maps_points_as_nalgebra_does() {
        let iso = Isometry3::new(Vector3::new(1.0, -2.0, 3.0), Vector3::new(0.3, -0.2, 0.9));
        let p = Point3::new(0.5, 4.0, -1.5);
        let want = vec3(&(iso * p));
        let got = mat4_from_isometry(&iso).transform_point3(vec3(&p));
        assert!((want - got).length() < 1e-5, "{want} vs {got}");
    }
}
