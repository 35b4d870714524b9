//! Triangle meshes for the renderer: the URDF primitives (unit box, cylinder and
//! sphere, scaled per visual; capsules built to size) and mesh files (STL, binary
//! or ASCII, and OBJ). Pure CPU code, tested without a GPU.

use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum MeshError {
    #[error("{path}: cannot read the mesh: {reason}")]
    Read { path: String, reason: String },
    #[error("{path}: unsupported mesh format (use .stl or .obj)")]
    Format { path: String },
    #[error("{path}: the mesh has no triangles")]
    Empty { path: String },
}

/// An indexed triangle mesh: positions and unit normals (m, in the mesh frame).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
}

impl Mesh {
    fn push(&mut self, p: [f32; 3], n: [f32; 3]) -> u32 {
        self.positions.push(p);
        self.normals.push(n);
        (self.positions.len() - 1) as u32
    }

    /// A unit cube centred on the origin (faces with their own normals).
    pub fn unit_box() -> Self {
        let mut m = Mesh::default();
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                let mut n = [0.0; 3];
                n[axis] = sign;
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let base = m.positions.len() as u32;
                for (a, b) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
                    let mut p = [0.0; 3];
                    p[axis] = 0.5 * sign;
                    p[u] = a;
                    p[v] = b;
                    m.push(p, n);
                }
                let quad = if sign > 0.0 {
                    [0, 1, 2, 0, 2, 3]
                } else {
                    [0, 2, 1, 0, 3, 2]
                };
                m.indices.extend(quad.iter().map(|i| base + i));
            }
        }
        m
    }

    /// A cylinder of radius 1 and length 1 along z, centred, with caps.
    pub fn unit_cylinder(segments: u32) -> Self {
        let mut m = Mesh::default();
        let ring = |k: u32| {
            let a = std::f32::consts::TAU * k as f32 / segments as f32;
            (a.cos(), a.sin())
        };
        for k in 0..segments {
            let (c0, s0) = ring(k);
            let (c1, s1) = ring(k + 1);
            let a = m.push([c0, s0, -0.5], [c0, s0, 0.0]);
            let b = m.push([c1, s1, -0.5], [c1, s1, 0.0]);
            let c = m.push([c1, s1, 0.5], [c1, s1, 0.0]);
            let d = m.push([c0, s0, 0.5], [c0, s0, 0.0]);
            m.indices.extend([a, b, c, a, c, d]);
            for (z, nz) in [(0.5f32, 1.0f32), (-0.5, -1.0)] {
                let o = m.push([0.0, 0.0, z], [0.0, 0.0, nz]);
                let p0 = m.push([c0, s0, z], [0.0, 0.0, nz]);
                let p1 = m.push([c1, s1, z], [0.0, 0.0, nz]);
                if nz > 0.0 {
                    m.indices.extend([o, p0, p1]);
                } else {
                    m.indices.extend([o, p1, p0]);
                }
            }
        }
        m
    }

    /// A sphere of radius 1.
    pub fn unit_sphere(rings: u32, segments: u32) -> Self {
        Self::capsule(1.0, 0.0, rings, segments)
    }

    /// A capsule along z: a cylinder of `length` between two hemispheres of `radius`
    /// (length 0: a sphere).
    pub fn capsule(radius: f32, length: f32, rings: u32, segments: u32) -> Self {
        let mut m = Mesh::default();
        let rings = rings.max(2) & !1; // even: the equator is a ring
        for i in 0..=rings {
            let theta = std::f32::consts::PI * i as f32 / rings as f32; // 0 at +z
            let (st, ct) = theta.sin_cos();
            let dz = if i <= rings / 2 { 0.5 * length } else { -0.5 * length };
            for k in 0..=segments {
                let phi = std::f32::consts::TAU * k as f32 / segments as f32;
                let n = [st * phi.cos(), st * phi.sin(), ct];
                m.push([radius * n[0], radius * n[1], radius * n[2] + dz], n);
            }
            if i == rings / 2 && length > 0.0 {
                // the lower edge of the cylinder: the same ring moved down
                for k in 0..=segments {
                    let phi = std::f32::consts::TAU * k as f32 / segments as f32;
                    let n = [phi.cos(), phi.sin(), 0.0];
                    m.push([radius * n[0], radius * n[1], -0.5 * length], n);
                }
            }
        }
        let rows = (m.positions.len() as u32) / (segments + 1);
        for r in 0..rows - 1 {
            for k in 0..segments {
                let a = r * (segments + 1) + k;
                let b = a + segments + 1;
                m.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
            }
        }
        m
    }

    /// Reads an STL (binary or ASCII) or OBJ file, scaled per axis.
    pub fn load(path: &Path, scale: [f32; 3]) -> Result<Self, MeshError> {
        let name = path.display().to_string();
        let read_err = |e: &dyn std::fmt::Display| MeshError::Read {
            path: name.clone(),
            reason: e.to_string(),
        };
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        let mut mesh = match ext.as_str() {
            "stl" => {
                let mut f = std::fs::File::open(path).map_err(|e| read_err(&e))?;
                let stl = stl_io::read_stl(&mut f).map_err(|e| read_err(&e))?;
                let mut m = Mesh::default();
                for face in &stl.faces {
                    let p: [[f32; 3]; 3] = face.vertices.map(|i| {
                        let v = stl.vertices.get(i).copied().unwrap_or_default();
                        [v[0], v[1], v[2]]
                    });
                    m.add_flat_triangle(p);
                }
                m
            }
            "obj" => {
                let (models, _) = tobj::load_obj(path, &OBJ_OPTIONS).map_err(|e| read_err(&e))?;
                from_obj_models(&models)
            }
            _ => return Err(MeshError::Format { path: name }),
        };
        if mesh.indices.is_empty() {
            return Err(MeshError::Empty { path: name });
        }
        mesh.scale(scale);
        Ok(mesh)
    }

    /// Parses OBJ text (`name` names it in errors), scaled per axis.
    pub fn from_obj_text(name: &str, text: &str, scale: [f32; 3]) -> Result<Self, MeshError> {
        let mut reader = std::io::BufReader::new(text.as_bytes());
        let (models, _) = tobj::load_obj_buf(&mut reader, &OBJ_OPTIONS, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| MeshError::Read {
                path: name.to_string(),
                reason: e.to_string(),
            })?;
        let mut mesh = from_obj_models(&models);
        if mesh.indices.is_empty() {
            return Err(MeshError::Empty { path: name.into() });
        }
        mesh.scale(scale);
        Ok(mesh)
    }

    fn add_flat_triangle(&mut self, p: [[f32; 3]; 3]) {
        let e1 = sub(p[1], p[0]);
        let e2 = sub(p[2], p[0]);
        let n = normalize(cross(e1, e2));
        for v in p {
            let i = self.push(v, n);
            self.indices.push(i);
        }
    }

    /// Scales positions per axis; normals follow the inverse transpose.
    pub fn scale(&mut self, s: [f32; 3]) {
        if s == [1.0; 3] {
            return;
        }
        for p in &mut self.positions {
            for k in 0..3 {
                p[k] *= s[k];
            }
        }
        for n in &mut self.normals {
            *n = normalize([n[0] / s[0], n[1] / s[1], n[2] / s[2]]);
        }
        if s[0] * s[1] * s[2] < 0.0 {
            for t in self.indices.chunks_exact_mut(3) {
                t.swap(1, 2);
            }
        }
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for p in &self.positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }
}

const OBJ_OPTIONS: tobj::LoadOptions = tobj::LoadOptions {
    triangulate: true,
    single_index: true,
    ignore_points: true,
    ignore_lines: true,
};

/// One mesh of every object in an OBJ file; flat normals where it has none.
fn from_obj_models(models: &[tobj::Model]) -> Mesh {
    let mut m = Mesh::default();
    for model in models {
        let mm = &model.mesh;
        let vertex = |i: u32| {
            let i = i as usize * 3;
            [mm.positions[i], mm.positions[i + 1], mm.positions[i + 2]]
        };
        if mm.normals.len() == mm.positions.len() {
            let base = m.positions.len() as u32;
            for i in 0..(mm.positions.len() / 3) as u32 {
                let j = i as usize * 3;
                m.push(
                    vertex(i),
                    normalize([mm.normals[j], mm.normals[j + 1], mm.normals[j + 2]]),
                );
            }
            m.indices.extend(mm.indices.iter().map(|i| base + i));
        } else {
            for t in mm.indices.chunks_exact(3) {
                m.add_flat_triangle([vertex(t[0]), vertex(t[1]), vertex(t[2])]);
            }
        }
    }
    m
}

/// Resolves a URDF mesh file name against the URDF's directory: `package://PKG/rest`
/// and `file://` prefixes are accepted; a relative path is relative to the URDF.
pub fn resolve_mesh_path(filename: &Path, urdf_dir: &Path) -> PathBuf {
    let s = filename.to_string_lossy();
    if let Some(rest) = s.strip_prefix("file://") {
        return PathBuf::from(rest);
    }
    if let Some(rest) = s.strip_prefix("package://") {
        let rest = rest.split_once('/').map_or(rest, |(_, r)| r);
        let here = urdf_dir.join(rest);
        return if here.exists() {
            here
        } else {
            urdf_dir.join("..").join(rest)
        };
    }
    if filename.is_absolute() {
        filename.to_path_buf()
    } else {
        urdf_dir.join(filename)
    }
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn normalize(v: [f32; 3]) -> [f32; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if n > 0.0 {
        [v[0] / n, v[1] / n, v[2] / n]
    } else {
        [0.0, 0.0, 1.0]
    }
}
