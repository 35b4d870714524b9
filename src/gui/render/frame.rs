//! What one frame draws, computed on the CPU from the model and a snapshot: every
//! URDF visual at its link's world pose, the two hydraulic cylinders (barrel and
//! rod placed between their mounts), the AMC target marker, and the sea surface
//! from the vessel-motion model's wave elevation (the vessel rides that wave).

use super::builtin_meshes::BUILTIN_MESHES;
use super::convert::mat4_from_isometry;
use super::mesh::{resolve_mesh_path, Mesh, MeshError};
use crate::model::kinematics::{link_poses_in_world, JointVector};
use crate::model::{Geometry, Model};
use crate::plant::vessel::VesselMotion;
use glam::{Mat4, Vec3};
use nalgebra::{Isometry3, Point3, Vector3};
use std::path::Path;

pub const MESH_BOX: usize = 0;
pub const MESH_CYLINDER: usize = 1;
pub const MESH_SPHERE: usize = 2;

/// Still-water level in the world, m (the URDF's waterline is 4 m below the deck).
pub const STILL_WATER_Z_M: f64 = -4.0;

/// One mesh to draw with its placement and colour (linear RGBA).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawItem {
    pub mesh: usize,
    pub world_from_mesh: Mat4,
    pub rgba: [f32; 4],
    /// Lit from inside (a lamp): its colour is shown as it is, not shaded.
    pub emissive: bool,
}

#[derive(Debug, Clone)]
struct PlacedVisual {
    link: usize,
    link_from_mesh: Mat4,
    mesh: usize,
    rgba: [f32; 4],
}

/// A hydraulic cylinder drawn between two mount links.
#[derive(Debug, Clone, Copy)]
struct HydraulicCylinder {
    base_link: usize,
    rod_link: usize,
    barrel_length_m: f32,
    barrel_radius_m: f32,
    rod_length_m: f32,
    rod_radius_m: f32,
}

/// The meshes of a scene and where each goes.
#[derive(Debug, Clone)]
pub struct SceneGeometry {
    pub meshes: Vec<Mesh>,
    visuals: Vec<PlacedVisual>,
    cylinders: Vec<HydraulicCylinder>,
}

/// Linear colours of the drawn-in parts.
const STEEL: [f32; 4] = [0.26, 0.28, 0.31, 1.0];
const CHROME: [f32; 4] = [0.65, 0.68, 0.72, 1.0];
const TARGET_GREEN: [f32; 4] = [0.02, 0.75, 0.05, 1.0];
const LAMP_HOUSING: [f32; 4] = [0.05, 0.05, 0.05, 1.0];

/// The traffic light at the gangway root, in the frame of the slew body's
/// parent (the pedestal), m: beside the king, facing aft and outboard where
/// people queue to cross.
pub const TRAFFIC_LIGHT_IN_PEDESTAL_M: [f64; 3] = [-0.75, -1.2, 1.5];
/// The lamp's radius, m.
pub const TRAFFIC_LIGHT_RADIUS_M: f32 = 0.2;

/// The lamp's colour for a light (display values, bright: it is lit from inside).
pub fn traffic_light_rgba(light: crate::plant::safety::TrafficLight) -> [f32; 4] {
    use crate::plant::safety::TrafficLight::*;
    match light {
        Green => [0.1, 1.0, 0.2, 1.0],
        Yellow => [1.0, 0.85, 0.0, 1.0],
        Red => [1.0, 0.05, 0.02, 1.0],
    }
}

/// The lamp's colour at `t_s`: the light's, flashing white at 2 Hz while the
/// alarm horn sounds (the strobe for a scene without audio).
pub fn lamp_rgba(light: crate::plant::safety::TrafficLight, horn: bool, t_s: f64) -> [f32; 4] {
    if horn && (t_s * 2.0).fract() >= 0.5 {
        [1.0, 1.0, 1.0, 1.0]
    } else {
        traffic_light_rgba(light)
    }
}

/// Where the traffic light's lamp is in the world, m.
pub fn traffic_light_in_world(model: &Model, poses: &[Isometry3<f64>]) -> Point3<f64> {
    let king = model.bodies[0].link;
    let base = model.links[king].parent.unwrap_or(model.vessel_link);
    let [x, y, z] = TRAFFIC_LIGHT_IN_PEDESTAL_M;
    poses[base] * Point3::new(x, y, z)
}

/// URDF colours are written as display (sRGB) values; the renderer lights in linear.
pub(crate) fn srgb_to_linear(c: [f32; 4]) -> [f32; 4] {
    let f = |v: f32| {
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    [f(c[0]), f(c[1]), f(c[2]), c[3]]
}

impl SceneGeometry {
    /// Meshes for every visual of `model`; mesh files are read relative to the URDF.
    pub fn new(model: &Model) -> Result<Self, MeshError> {
        let mut meshes = vec![Mesh::unit_box(), Mesh::unit_cylinder(32), Mesh::unit_sphere(12, 24)];
        // `source` is the directory the URDF was read from (empty: built in)
        let urdf_dir = if model.source.is_empty() {
            Path::new(".").to_path_buf()
        } else {
            Path::new(&model.source).to_path_buf()
        };
        let mut visuals = Vec::new();
        for (li, link) in model.links.iter().enumerate() {
            for v in &link.visuals {
                let place = mat4_from_isometry(&v.link_from_visual);
                let (mesh, scale) = match &v.geometry {
                    Geometry::Box { size_m } => (MESH_BOX, [size_m.x, size_m.y, size_m.z]),
                    Geometry::Cylinder { radius_m, length_m } => (MESH_CYLINDER, [*radius_m, *radius_m, *length_m]),
                    Geometry::Sphere { radius_m } => (MESH_SPHERE, [*radius_m; 3]),
                    Geometry::Capsule { radius_m, length_m } => {
                        meshes.push(Mesh::capsule(*radius_m as f32, *length_m as f32, 12, 24));
                        (meshes.len() - 1, [1.0; 3])
                    }
                    Geometry::Mesh { path, scale } => {
                        let scale = [scale.x as f32, scale.y as f32, scale.z as f32];
                        let builtin = model
                            .source
                            .is_empty()
                            .then(|| {
                                BUILTIN_MESHES
                                    .iter()
                                    .find(|(name, _)| Path::new(name) == path.as_path())
                            })
                            .flatten();
                        meshes.push(match builtin {
                            Some((name, text)) => Mesh::from_obj_text(&format!("assets/{name}"), text, scale)?,
                            None => Mesh::load(&resolve_mesh_path(path, &urdf_dir), scale)?,
                        });
                        (meshes.len() - 1, [1.0; 3])
                    }
                };
                let s = Mat4::from_scale(Vec3::new(scale[0] as f32, scale[1] as f32, scale[2] as f32));
                visuals.push(PlacedVisual {
                    link: li,
                    link_from_mesh: place * s,
                    mesh,
                    rgba: srgb_to_linear(v.rgba),
                });
            }
        }
        // Barrel and rod lengths from the mount distance at the joint limits: the
        // barrel is as long as the shortest cylinder, the rod covers the stroke.
        let lim = model.limits;
        let poses = |q: JointVector| link_poses_in_world(model, &Isometry3::identity(), &q);
        let lo = poses(JointVector::new(0.0, lim.lower[1], lim.lower[2]));
        let hi = poses(JointVector::new(0.0, lim.upper[1], lim.upper[2]));
        let mut cylinders = Vec::new();
        for (base, rod, barrel_r, rod_r) in [
            ("luff_cyl_base_mount", "luff_cyl_rod_mount", 0.13f32, 0.07f32),
            ("tele_cyl_base_mount", "tele_cyl_rod_mount", 0.10, 0.05),
        ] {
            if let (Some(b), Some(r)) = (model.link_index(base), model.link_index(rod)) {
                let len = |p: &[Isometry3<f64>]| (p[r].translation.vector - p[b].translation.vector).norm() as f32;
                let (short, long) = (len(&lo).min(len(&hi)), len(&lo).max(len(&hi)));
                cylinders.push(HydraulicCylinder {
                    base_link: b,
                    rod_link: r,
                    barrel_length_m: (short - 0.05).max(0.1),
                    barrel_radius_m: barrel_r,
                    rod_length_m: (long - short + 0.15).max(0.1),
                    rod_radius_m: rod_r,
                });
            }
        }
        Ok(Self {
            meshes,
            visuals,
            cylinders,
        })
    }

    /// The draw list for joint values `q` with the vessel at `world_from_vessel`;
    /// `target` adds the AMC target marker, `lamp` the traffic light's lamp in
    /// that colour (see [`lamp_rgba`]).
    pub fn draw_items(
        &self,
        model: &Model,
        world_from_vessel: &Isometry3<f64>,
        q: &JointVector,
        target: Option<&Point3<f64>>,
        lamp: Option<[f32; 4]>,
    ) -> Vec<DrawItem> {
        self.draw_items_at(model, &link_poses_in_world(model, world_from_vessel, q), target, lamp)
    }

    /// As [`Self::draw_items`], from the link poses in the world.
    pub fn draw_items_at(
        &self,
        model: &Model,
        poses: &[Isometry3<f64>],
        target: Option<&Point3<f64>>,
        lamp: Option<[f32; 4]>,
    ) -> Vec<DrawItem> {
        let mut items: Vec<DrawItem> = self
            .visuals
            .iter()
            .map(|v| DrawItem {
                mesh: v.mesh,
                world_from_mesh: mat4_from_isometry(&poses[v.link]) * v.link_from_mesh,
                rgba: v.rgba,
                emissive: false,
            })
            .collect();
        for c in &self.cylinders {
            let a = poses[c.base_link].translation.vector;
            let b = poses[c.rod_link].translation.vector;
            let axis = b - a;
            let len = axis.norm();
            if len < 1e-6 {
                continue;
            }
            let dir = axis / len;
            let rot = nalgebra::UnitQuaternion::rotation_between(&Vector3::z(), &dir)
                .unwrap_or_else(|| nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
            let place = |start: Vector3<f64>, length: f32, radius: f32| {
                let centre = start + dir * (length as f64 * 0.5);
                let iso = Isometry3::from_parts(nalgebra::Translation3::from(centre), rot);
                mat4_from_isometry(&iso) * Mat4::from_scale(Vec3::new(radius, radius, length))
            };
            let barrel = c.barrel_length_m.min(len as f32);
            let rod = c.rod_length_m.min(len as f32);
            items.push(DrawItem {
                mesh: MESH_CYLINDER,
                world_from_mesh: place(a, barrel, c.barrel_radius_m),
                rgba: STEEL,
                emissive: false,
            });
            items.push(DrawItem {
                mesh: MESH_CYLINDER,
                world_from_mesh: place(b - dir * rod as f64, rod, c.rod_radius_m),
                rgba: CHROME,
                emissive: false,
            });
        }
        if let Some(t) = target {
            let iso = Isometry3::translation(t.x, t.y, t.z);
            items.push(DrawItem {
                mesh: MESH_SPHERE,
                world_from_mesh: mat4_from_isometry(&iso) * Mat4::from_scale(Vec3::splat(0.12)),
                rgba: TARGET_GREEN,
                emissive: false,
            });
        }
        if let Some(rgba) = lamp {
            let p = traffic_light_in_world(model, poses);
            let rot = poses[model.vessel_link].rotation;
            let at = |dz: f64| Isometry3::from_parts(nalgebra::Translation3::new(p.x, p.y, p.z + dz), rot);
            // a dark housing on a post, the lamp in front of it
            items.push(DrawItem {
                mesh: MESH_CYLINDER,
                world_from_mesh: mat4_from_isometry(&at(-0.75)) * Mat4::from_scale(Vec3::new(0.05, 0.05, 1.5)),
                rgba: LAMP_HOUSING,
                emissive: false,
            });
            items.push(DrawItem {
                mesh: MESH_SPHERE,
                world_from_mesh: mat4_from_isometry(&at(0.0)) * Mat4::from_scale(Vec3::splat(TRAFFIC_LIGHT_RADIUS_M)),
                rgba,
                emissive: true,
            });
        }
        items
    }
}

/// The sea surface: a square grid around a centre, its heights from the wave model.
#[derive(Debug, Clone)]
pub struct SeaGrid {
    /// Vertices per side.
    pub n: usize,
    /// Side length, m.
    pub extent_m: f64,
    pub indices: Vec<u32>,
}

impl SeaGrid {
    pub fn new(n: usize, extent_m: f64) -> Self {
        let mut indices = Vec::with_capacity((n - 1) * (n - 1) * 6);
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let a = (j * n + i) as u32;
                let b = a + n as u32;
                indices.extend([a, a + 1, b + 1, a, b + 1, b]);
            }
        }
        Self { n, extent_m, indices }
    }

    /// The surface at time `t_s`, centred on (cx, cy). Within 70 % of the
    /// half-side of the centre the heights are the wave model's; beyond, they
    /// fade to still water at the edge, where the open sea's ring takes over.
    pub fn surface(&self, motion: &dyn VesselMotion, t_s: f64, cx: f64, cy: f64) -> SeaSurface {
        let n = self.n;
        let step = self.extent_m / (n - 1) as f64;
        // snap the centre to the grid so the surface does not swim as the view moves
        let (mx, my) = ((cx / step).round() * step, (cy / step).round() * step);
        let (ox, oy) = (mx - 0.5 * self.extent_m, my - 0.5 * self.extent_m);
        let xs: Vec<f64> = (0..n).map(|i| ox + i as f64 * step).collect();
        let ys: Vec<f64> = (0..n).map(|j| oy + j as f64 * step).collect();
        let half = 0.5 * self.extent_m;
        let fade = |x: f64, y: f64| {
            let r = ((x - mx).abs().max((y - my).abs()) / half - 0.7) / 0.3;
            let t = r.clamp(0.0, 1.0);
            1.0 - t * t * (3.0 - 2.0 * t)
        };
        let eta = motion.wave_elevation_grid_m(t_s, &xs, &ys);
        let heights: Vec<f64> = eta
            .iter()
            .enumerate()
            .map(|(k, h)| STILL_WATER_Z_M + h * fade(xs[k % n], ys[k / n]))
            .collect();
        let mut pos = Vec::with_capacity(n * n);
        let mut nor = Vec::with_capacity(n * n);
        for j in 0..n {
            for i in 0..n {
                let h = |ii: usize, jj: usize| heights[jj.min(n - 1) * n + ii.min(n - 1)];
                let dhdx =
                    (h(i + 1, j) - h(i.saturating_sub(1), j)) / (step * if i == 0 || i == n - 1 { 1.0 } else { 2.0 });
                let dhdy =
                    (h(i, j + 1) - h(i, j.saturating_sub(1))) / (step * if j == 0 || j == n - 1 { 1.0 } else { 2.0 });
                let nv = Vector3::new(-dhdx, -dhdy, 1.0).normalize();
                pos.push([
                    (ox + i as f64 * step) as f32,
                    (oy + j as f64 * step) as f32,
                    heights[j * n + i] as f32,
                ]);
                nor.push([nv.x as f32, nv.y as f32, nv.z as f32]);
            }
        }
        SeaSurface {
            positions: pos,
            normals: nor,
            centre: [mx as f32, my as f32],
            swell_dir: swell_direction(motion, t_s, &xs, &ys, &eta),
        }
    }
}

/// One frame's sea: the grid's vertices, its centre and the swell's direction.
#[derive(Debug, Clone)]
pub struct SeaSurface {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub centre: [f32; 2],
    /// Unit (x, y) direction the waves travel in; `None` on still water.
    pub swell_dir: Option<[f32; 2]>,
}

/// The direction the waves travel in, from the surface itself: for a
/// travelling wave η = A cos(k·x − ωt), −∇η ∂η/∂t = A²ωk sin²(…), so its mean
/// over the inner part of the grid points along k. ∂η/∂t by a 0.05 s step on
/// every fourth point (a sixteenth of the grid's cost).
fn swell_direction(motion: &dyn VesselMotion, t_s: f64, xs: &[f64], ys: &[f64], eta: &[f64]) -> Option<[f32; 2]> {
    let n = xs.len();
    let dt = 0.05;
    let pick: Vec<usize> = (n / 4..3 * n / 4).step_by(4).collect();
    let (sx, sy): (Vec<f64>, Vec<f64>) = (
        pick.iter().map(|&i| xs[i]).collect(),
        pick.iter().map(|&j| ys[j]).collect(),
    );
    let later = motion.wave_elevation_grid_m(t_s + dt, &sx, &sy);
    let step = xs[1] - xs[0];
    let (mut kx, mut ky, mut power) = (0.0, 0.0, 0.0);
    for (b, &j) in pick.iter().enumerate() {
        for (a, &i) in pick.iter().enumerate() {
            let at = |ii: usize, jj: usize| eta[jj * n + ii];
            let dhdt = (later[b * pick.len() + a] - at(i, j)) / dt;
            let gx = (at(i + 1, j) - at(i - 1, j)) / (2.0 * step);
            let gy = (at(i, j + 1) - at(i, j - 1)) / (2.0 * step);
            kx -= gx * dhdt;
            ky -= gy * dhdt;
            power += dhdt * dhdt;
        }
    }
    let norm = (kx * kx + ky * ky).sqrt();
    (power > 1e-12 && norm > 1e-12).then(|| [(kx / norm) as f32, (ky / norm) as f32])
}

#[cfg(test)]
mod lamp_tests {
    use super::*;
    use crate::plant::safety::TrafficLight;

    #[test]
    fn the_lamp_strobes_only_while_the_horn_sounds() {
        let red = traffic_light_rgba(TrafficLight::Red);
        assert_eq!(lamp_rgba(TrafficLight::Red, false, 0.3), red);
        assert_eq!(lamp_rgba(TrafficLight::Red, true, 0.1), red);
        assert_eq!(lamp_rgba(TrafficLight::Red, true, 0.3), [1.0; 4]);
    }
}
