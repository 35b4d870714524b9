//! The scene's meshes, generated from the URDF: each part is sized from the
//! link's `<collision>` envelopes and the joints (the luffing pin height, where
//! the telescope starts, the platform face), so a changed URDF gives meshes
//! that still fit. `gangway-sim meshes --out assets/meshes` writes them as OBJ;
//! the built-in URDF's `<visual>` tags reference those files, and a test checks
//! that the shipped files are what this code makes of the shipped URDF.

mod builder;
mod gangway;
mod turbine;
mod vessel;

pub use builder::{to_obj, MeshBuilder};

use crate::gui::render::mesh::Mesh;
use crate::model::{Geometry, Model};
use glam::Vec3;
use thiserror::Error;

#[derive(Debug, Error, PartialEq)]
pub enum MeshGenError {
    #[error("link `{link}` has no <collision name=\"{envelope}\"> (a {kind}); the {part} mesh is sized from it")]
    MissingEnvelope {
        link: String,
        envelope: String,
        kind: &'static str,
        part: &'static str,
    },
    #[error("the URDF has no link `{0}`, which the generated meshes need")]
    MissingLink(String),
    #[error("link `{link}` <collision name=\"{envelope}\">: {reason}")]
    BadEnvelope {
        link: String,
        envelope: String,
        reason: String,
    },
}

/// One generated mesh: the file the URDF references (relative to the URDF) and
/// the link whose frame it is in.
#[derive(Debug, Clone)]
pub struct GeneratedMesh {
    pub file: String,
    pub link: String,
    pub mesh: Mesh,
}

/// An axis-aligned box envelope in its link frame, m.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BoxEnv {
    pub lo: Vec3,
    pub hi: Vec3,
}

impl BoxEnv {
    pub fn size(&self) -> Vec3 {
        self.hi - self.lo
    }
}

/// A z-axis cylinder envelope: centre of its axis, radius, z range, m.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CylEnv {
    pub centre: Vec3,
    pub radius: f32,
    pub z0: f32,
    pub z1: f32,
}

/// Looks things up in the model for the part generators.
pub(crate) struct Dims<'a> {
    pub model: &'a Model,
}

impl Dims<'_> {
    fn link(&self, link: &str) -> Result<&crate::model::Link, MeshGenError> {
        self.model
            .link_index(link)
            .map(|i| &self.model.links[i])
            .ok_or_else(|| MeshGenError::MissingLink(link.into()))
    }

    fn envelope(
        &self,
        link: &str,
        name: &str,
        kind: &'static str,
        part: &'static str,
    ) -> Result<(&Geometry, Vec3), MeshGenError> {
        let l = self.link(link)?;
        let e = l
            .envelopes
            .iter()
            .find(|e| e.name == name)
            .ok_or_else(|| MeshGenError::MissingEnvelope {
                link: link.into(),
                envelope: name.into(),
                kind,
                part,
            })?;
        if e.link_from_envelope.rotation.angle() > 1e-9 {
            return Err(MeshGenError::BadEnvelope {
                link: link.into(),
                envelope: name.into(),
                reason: "must not be rotated (rpy=\"0 0 0\"): the mesh is built along the link's axes".into(),
            });
        }
        let t = e.link_from_envelope.translation.vector;
        Ok((&e.geometry, Vec3::new(t.x as f32, t.y as f32, t.z as f32)))
    }

    /// The box envelope `name` of `link`.
    pub fn boxed(&self, link: &str, name: &str, part: &'static str) -> Result<BoxEnv, MeshGenError> {
        match self.envelope(link, name, "box", part)? {
            (Geometry::Box { size_m }, c) => {
                let h = Vec3::new(size_m.x as f32, size_m.y as f32, size_m.z as f32) * 0.5;
                Ok(BoxEnv { lo: c - h, hi: c + h })
            }
            _ => Err(self.wrong_kind(link, name, "box")),
        }
    }

    /// The cylinder envelope `name` of `link` (its axis along z).
    pub fn cylinder(&self, link: &str, name: &str, part: &'static str) -> Result<CylEnv, MeshGenError> {
        match self.envelope(link, name, "cylinder", part)? {
            (Geometry::Cylinder { radius_m, length_m }, c) => Ok(CylEnv {
                centre: c,
                radius: *radius_m as f32,
                z0: c.z - *length_m as f32 * 0.5,
                z1: c.z + *length_m as f32 * 0.5,
            }),
            _ => Err(self.wrong_kind(link, name, "cylinder")),
        }
    }

    fn wrong_kind(&self, link: &str, name: &str, kind: &str) -> MeshGenError {
        MeshGenError::BadEnvelope {
            link: link.into(),
            envelope: name.into(),
            reason: format!("must be a <{kind}>"),
        }
    }

    /// Where `child`'s joint puts it in its parent's frame (joint value 0), m.
    pub fn joint_offset(&self, child: &str) -> Result<Vec3, MeshGenError> {
        let t = self.link(child)?.parent_from_joint.translation.vector;
        Ok(Vec3::new(t.x as f32, t.y as f32, t.z as f32))
    }
}

/// The walking surface's height in the king's frame with the boom level, m:
/// the luffing pin (the luff joint's origin) plus the telescopic section's
/// walkway ([`gangway`] builds it on top of that envelope). Without the
/// envelope (a user URDF of primitives) the walkway is taken 0.4 m above the pin.
pub fn walkway_in_king_z_m(model: &Model) -> f64 {
    let pin_z = model.bodies[crate::model::LUFF].parent_from_joint.translation.z;
    let walk = Dims { model }
        .boxed("tele_boom", "boom", "telescopic section")
        .map_or(0.4, |t| gangway::walk_z(t.hi.z) as f64);
    pin_z + walk
}

/// The operator's eye at the console, in the king's frame, m.
pub fn console_eye_in_king(model: &Model) -> nalgebra::Point3<f64> {
    let e = gangway::console_eye(walkway_in_king_z_m(model) as f32);
    nalgebra::Point3::new(e.x as f64, e.y as f64, e.z as f64)
}

/// Every generated mesh for `model`, in a fixed order.
pub fn generate(model: &Model) -> Result<Vec<GeneratedMesh>, MeshGenError> {
    let dims = Dims { model };
    let mut out = Vec::new();
    vessel::generate(&dims, &mut out)?;
    gangway::generate(&dims, &mut out)?;
    turbine::generate(&dims, &mut out)?;
    Ok(out)
}

/// Adds a finished mesh under `meshes/NAME.obj`.
pub(crate) fn push(out: &mut Vec<GeneratedMesh>, name: &str, link: &str, b: MeshBuilder) {
    out.push(GeneratedMesh {
        file: format!("meshes/{name}.obj"),
        link: link.into(),
        mesh: b.finish(),
    });
}

/// The OBJ text of a generated mesh, with a header saying where it came from.
pub fn obj_text(m: &GeneratedMesh) -> String {
    let header = format!(
        "{} (link `{}`): generated by `gangway-sim meshes` from the URDF's\n\
         collision envelopes and joints; regenerate rather than edit.\n\
         {} vertices, {} triangles",
        m.file,
        m.link,
        m.mesh.positions.len(),
        m.mesh.indices.len() / 3
    );
    to_obj(&m.mesh, &header)
}
