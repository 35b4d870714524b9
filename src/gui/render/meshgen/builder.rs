//! A small mesh builder for the generated scene parts: oriented boxes, beams and
//! tubes between two points, lofts through cross-sections and convex fills, and
//! the OBJ text the URDF's visuals reference. Positions in m, in the link frame.

use crate::gui::render::mesh::Mesh;
use glam::Vec3;
use std::fmt::Write as _;

/// Builds one mesh (one colour) out of parts.
#[derive(Debug, Default, Clone)]
pub struct MeshBuilder {
    pub mesh: Mesh,
}

fn v(p: Vec3) -> [f32; 3] {
    p.to_array()
}

impl MeshBuilder {
    pub fn new() -> Self {
        Self::default()
    }

    fn vertex(&mut self, p: Vec3, n: Vec3) -> u32 {
        self.mesh.positions.push(v(p));
        self.mesh.normals.push(v(n.normalize_or_zero()));
        (self.mesh.positions.len() - 1) as u32
    }

    /// A flat quad a-b-c-d (either winding: the scene is drawn two-sided).
    pub fn quad(&mut self, a: Vec3, b: Vec3, c: Vec3, d: Vec3) {
        let n = (b - a).cross(d - a).normalize_or_zero();
        let i = [a, b, c, d].map(|p| self.vertex(p, n));
        self.mesh.indices.extend([i[0], i[1], i[2], i[0], i[2], i[3]]);
    }

    /// A flat triangle.
    pub fn triangle(&mut self, a: Vec3, b: Vec3, c: Vec3) {
        let n = (b - a).cross(c - a).normalize_or_zero();
        let i = [a, b, c].map(|p| self.vertex(p, n));
        self.mesh.indices.extend(i);
    }

    /// A box centred on `c` with half extents `h` along the axes `x`, `y`, `z` (unit, orthogonal).
    pub fn oriented_box(&mut self, c: Vec3, [x, y, z]: [Vec3; 3], h: Vec3) {
        let corner = |sx: f32, sy: f32, sz: f32| c + x * (sx * h.x) + y * (sy * h.y) + z * (sz * h.z);
        let p = |i: usize| corner([-1.0, 1.0][i & 1], [-1.0, 1.0][(i >> 1) & 1], [-1.0, 1.0][(i >> 2) & 1]);
        for [a, b, cc, d] in [
            [0, 1, 3, 2],
            [4, 6, 7, 5],
            [0, 4, 5, 1],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 5, 7, 3],
        ] {
            let (a, b, cc, d) = (p(a), p(b), p(cc), p(d));
            // wound so that the normal points out of the box
            if (b - a).cross(d - a).dot(a + cc - 2.0 * c) >= 0.0 {
                self.quad(a, b, cc, d);
            } else {
                self.quad(a, d, cc, b);
            }
        }
    }

    /// An axis-aligned box from `lo` to `hi`.
    pub fn aabb(&mut self, lo: Vec3, hi: Vec3) {
        self.oriented_box((lo + hi) * 0.5, [Vec3::X, Vec3::Y, Vec3::Z], (hi - lo).abs() * 0.5);
    }

    /// A rectangular beam from `a` to `b`, `w` wide and `h` high; its height
    /// lies in the plane of the beam and `up`.
    pub fn beam(&mut self, a: Vec3, b: Vec3, w: f32, h: f32, up: Vec3) {
        let axis = b - a;
        let len = axis.length();
        if len < 1e-6 {
            return;
        }
        let x = axis / len;
        let mut y = up.cross(x);
        if y.length() < 1e-4 {
            y = Vec3::Y.cross(x);
        }
        let y = y.normalize();
        let z = x.cross(y);
        self.oriented_box((a + b) * 0.5, [x, y, z], Vec3::new(len * 0.5, w * 0.5, h * 0.5));
    }

    /// A round tube of radius `r` from `a` to `b` with `segments` sides, open ends.
    pub fn tube(&mut self, a: Vec3, b: Vec3, r: f32, segments: u32) {
        let axis = b - a;
        if axis.length() < 1e-6 {
            return;
        }
        let x = axis.normalize();
        let u = x.any_orthonormal_vector();
        let w = x.cross(u);
        let base = self.mesh.positions.len() as u32;
        for k in 0..=segments {
            let t = std::f32::consts::TAU * k as f32 / segments as f32;
            let n = u * t.cos() + w * t.sin();
            self.vertex(a + n * r, n);
            self.vertex(b + n * r, n);
        }
        for k in 0..segments {
            let i = base + 2 * k;
            self.mesh.indices.extend([i, i + 2, i + 3, i, i + 3, i + 1]);
        }
    }

    /// A closed vertical cylinder (axis z) of radius `r` from `z0` to `z1` at (`cx`, `cy`).
    pub fn cylinder_z(&mut self, cx: f32, cy: f32, r: f32, z0: f32, z1: f32, segments: u32) {
        let (a, b) = (Vec3::new(cx, cy, z0), Vec3::new(cx, cy, z1));
        self.tube(a, b, r, segments);
        let ring: Vec<Vec3> = (0..segments)
            .map(|k| {
                let t = std::f32::consts::TAU * k as f32 / segments as f32;
                Vec3::new(cx + r * t.cos(), cy + r * t.sin(), 0.0)
            })
            .collect();
        for z in [z0, z1] {
            let pts: Vec<Vec3> = ring.iter().map(|p| Vec3::new(p.x, p.y, z)).collect();
            self.fan(&pts);
        }
    }

    /// Fills a convex polygon (a fan from its centroid).
    pub fn fan(&mut self, pts: &[Vec3]) {
        if pts.len() < 3 {
            return;
        }
        let c = pts.iter().copied().sum::<Vec3>() / pts.len() as f32;
        let n = (pts[1] - pts[0]).cross(pts[2] - pts[0]).normalize_or_zero();
        let ci = self.vertex(c, n);
        let idx: Vec<u32> = pts.iter().map(|p| self.vertex(*p, n)).collect();
        for k in 0..idx.len() {
            self.mesh.indices.extend([ci, idx[k], idx[(k + 1) % idx.len()]]);
        }
    }

    /// A smooth surface through `sections` (each the same number of points):
    /// quads between neighbouring sections, vertex normals averaged from the faces.
    pub fn loft(&mut self, sections: &[Vec<Vec3>]) {
        let Some(m) = sections.first().map(Vec::len) else {
            return;
        };
        if sections.len() < 2 || m < 2 || sections.iter().any(|s| s.len() != m) {
            return;
        }
        let base = self.mesh.positions.len() as u32;
        let at = |s: usize, k: usize| sections[s][k];
        let mut normals = vec![Vec3::ZERO; sections.len() * m];
        for s in 0..sections.len() - 1 {
            for k in 0..m - 1 {
                let n = (at(s + 1, k) - at(s, k)).cross(at(s, k + 1) - at(s, k));
                for (ss, kk) in [(s, k), (s + 1, k), (s, k + 1), (s + 1, k + 1)] {
                    normals[ss * m + kk] += n;
                }
            }
        }
        for (s, section) in sections.iter().enumerate() {
            for (k, p) in section.iter().enumerate() {
                self.vertex(*p, normals[s * m + k]);
            }
        }
        for s in 0..sections.len() as u32 - 1 {
            for k in 0..m as u32 - 1 {
                let a = base + s * m as u32 + k;
                let b = a + m as u32;
                self.mesh.indices.extend([a, b, b + 1, a, b + 1, a + 1]);
            }
        }
    }

    pub fn finish(self) -> Mesh {
        self.mesh
    }
}

/// The mesh as OBJ text (`v`, `vn`, `f v//vn`), millimetre precision, with a
/// header comment.
pub fn to_obj(mesh: &Mesh, header: &str) -> String {
    let mut s = String::with_capacity(mesh.positions.len() * 60);
    for line in header.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let r = |x: f32| {
        let x = (x * 1000.0).round() / 1000.0;
        if x == 0.0 {
            0.0
        } else {
            x
        }
    };
    for p in &mesh.positions {
        let _ = writeln!(s, "v {} {} {}", r(p[0]), r(p[1]), r(p[2]));
    }
    for n in &mesh.normals {
        let _ = writeln!(s, "vn {} {} {}", r(n[0]), r(n[1]), r(n[2]));
    }
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
        let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_has_twelve_outward_triangles() {
        let mut b = MeshBuilder::new();
        b.aabb(Vec3::ZERO, Vec3::new(2.0, 1.0, 1.0));
        let m = b.finish();
        assert_eq!(m.indices.len(), 36);
        let (lo, hi) = m.bounds();
        assert_eq!((lo, hi), ([0.0; 3], [2.0, 1.0, 1.0]));
        // every face normal points away from the centre
        for t in m.indices.chunks_exact(3) {
            let p = Vec3::from(m.positions[t[0] as usize]);
            let n = Vec3::from(m.normals[t[0] as usize]);
            assert!(n.dot(p - Vec3::new(1.0, 0.5, 0.5)) > 0.0);
        }
    }

    #[test]
    fn a_beam_spans_its_end_points() {
        let mut b = MeshBuilder::new();
        b.beam(Vec3::ZERO, Vec3::new(3.0, 4.0, 0.0), 0.2, 0.2, Vec3::Z);
        let (lo, hi) = b.finish().bounds();
        assert!((hi[1] - 4.0).abs() < 0.1 && lo[0] > -0.1 && (hi[2] - 0.1).abs() < 1e-5);
    }
}
