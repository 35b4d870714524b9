//! URDF → [`Model`]: parsing with urdf-rs, then every check of the URDF contract
//! (model equations §2) that would otherwise give a silently wrong machine.
//!
//! `mod.rs` reads the tree (names, parents, order, visuals); [`topology`] finds
//! the contract's chain in it; [`inertia`] checks inertias and merges fixed
//! links into the moving bodies; [`contract`] checks joint types, limits and
//! signs.

mod contract;
mod inertia;
mod topology;

use super::error::Location;
use super::{
    isometry_from_xyz_rpy, Envelope, Geometry, JointKind, Link, Model, ModelError, Visual, DOF_NAMES, TELESCOPE,
};
use nalgebra::Vector3;
use std::collections::HashMap;
use std::path::Path;

/// Reads and checks a URDF file.
pub fn load_urdf_file(path: &Path) -> Result<Model, ModelError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|error| ModelError::Read {
        file: file.clone(),
        error,
    })?;
    let base_dir = path.parent().map(|p| p.display().to_string()).unwrap_or_default();
    let mut model = load_urdf_str(&text, &file)?;
    model.source = base_dir;
    Ok(model)
}

/// Parses and checks URDF text; `file` names it in errors.
pub fn load_urdf_str(text: &str, file: &str) -> Result<Model, ModelError> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| ModelError::Xml {
        file: file.to_string(),
        error: e,
    })?;
    Builder {
        text,
        file,
        robot: &robot,
    }
    .build()
}

struct Builder<'a> {
    text: &'a str,
    file: &'a str,
    robot: &'a urdf_rs::Robot,
}

impl Builder<'_> {
    /// The line of `<element name="name"` in the source, 1-based.
    fn line_of(&self, element: &str, name: &str) -> Option<usize> {
        let quoted = [format!("name=\"{name}\""), format!("name='{name}'")];
        self.text
            .lines()
            .position(|l| l.contains(&format!("<{element}")) && quoted.iter().any(|q| l.contains(q.as_str())))
            .map(|i| i + 1)
    }

    fn invalid(&self, element: &'static str, name: &str, reason: impl Into<String>) -> ModelError {
        ModelError::Invalid {
            at: Location {
                file: self.file.to_string(),
                line: self.line_of(element, name),
            },
            element,
            name: name.to_string(),
            reason: reason.into(),
        }
    }

    fn structure(&self, reason: impl Into<String>) -> ModelError {
        ModelError::Structure {
            file: self.file.to_string(),
            reason: reason.into(),
        }
    }

    fn build(&self) -> Result<Model, ModelError> {
        let robot = self.robot;
        // Link names must be unique.
        let mut link_by_name: HashMap<&str, usize> = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_by_name.insert(l.name.as_str(), i).is_some() {
                return Err(self.invalid("link", &l.name, "a second link has this name"));
            }
        }
        if !link_by_name.contains_key("world") {
            return Err(self.structure("no link named 'world' (the root, frame {w}, is required)"));
        }
        // Joints: parent and child must exist, a child has one parent.
        let mut parent_joint: HashMap<&str, usize> = HashMap::new();
        let mut joint_names: HashMap<&str, ()> = HashMap::new();
        for (j, joint) in robot.joints.iter().enumerate() {
            if joint_names.insert(joint.name.as_str(), ()).is_some() {
                return Err(self.invalid("joint", &joint.name, "a second joint has this name"));
            }
            for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !link_by_name.contains_key(link.as_str()) {
                    return Err(self.invalid("joint", &joint.name, format!("its {role} link '{link}' does not exist")));
                }
            }
            if joint.child.link == "world" {
                return Err(self.invalid("joint", &joint.name, "'world' is the root and cannot be a child"));
            }
            if let Some(other) = parent_joint.insert(joint.child.link.as_str(), j) {
                return Err(self.invalid(
                    "joint",
                    &joint.name,
                    format!(
                        "link '{}' already hangs off joint '{}': a link has one parent",
                        joint.child.link, robot.joints[other].name
                    ),
                ));
            }
        }
        // Order links parents-first by walking down from `world`; what is not
        // reached sits on a cycle or is detached.
        let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
        for (j, joint) in robot.joints.iter().enumerate() {
            children.entry(joint.parent.link.as_str()).or_default().push(j);
        }
        let mut order: Vec<(&str, Option<(usize, usize)>)> = vec![("world", None)];
        let mut index_of: HashMap<&str, usize> = HashMap::from([("world", 0)]);
        let mut cursor = 0;
        while cursor < order.len() {
            let name = order[cursor].0;
            for &j in children.get(name).map(Vec::as_slice).unwrap_or(&[]) {
                let child = robot.joints[j].child.link.as_str();
                index_of.insert(child, order.len());
                order.push((child, Some((cursor, j))));
            }
            cursor += 1;
        }
        if let Some(l) = robot.links.iter().find(|l| !index_of.contains_key(l.name.as_str())) {
            let reason = if parent_joint.contains_key(l.name.as_str()) {
                "it lies on a cycle of joints: following its parents never reaches 'world'"
            } else {
                "it is not connected to 'world' by any joint"
            };
            return Err(self.invalid("link", &l.name, reason));
        }

        let materials: HashMap<&str, [f32; 4]> = robot
            .materials
            .iter()
            .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), rgba(&c.rgba.0))))
            .collect();

        let mut links = Vec::with_capacity(order.len());
        for (name, parent) in &order {
            let ulink = &robot.links[link_by_name[name]];
            let mass = self.mass_properties(ulink)?;
            let visuals = ulink
                .visual
                .iter()
                .enumerate()
                .map(|(k, v)| Visual {
                    name: v.name.clone().unwrap_or_else(|| format!("{name}#{k}")),
                    link_from_visual: isometry_from_xyz_rpy(v.origin.xyz.0, v.origin.rpy.0),
                    geometry: geometry(&v.geometry),
                    rgba: v
                        .material
                        .as_ref()
                        .and_then(|m| {
                            m.color
                                .as_ref()
                                .map(|c| rgba(&c.rgba.0))
                                .or_else(|| materials.get(m.name.as_str()).copied())
                        })
                        .unwrap_or([0.6, 0.6, 0.6, 1.0]),
                })
                .collect();
            let envelopes = ulink
                .collision
                .iter()
                .enumerate()
                .map(|(k, c)| Envelope {
                    name: c.name.clone().unwrap_or_else(|| format!("{name}#{k}")),
                    link_from_envelope: isometry_from_xyz_rpy(c.origin.xyz.0, c.origin.rpy.0),
                    geometry: geometry(&c.geometry),
                })
                .collect();
            let (parent, joint_name, joint, parent_from_joint, dof) = match parent {
                None => (
                    None,
                    String::new(),
                    JointKind::Fixed,
                    nalgebra::Isometry3::identity(),
                    None,
                ),
                Some((p, j)) => {
                    let uj = &robot.joints[*j];
                    let dof = DOF_NAMES.iter().position(|n| *n == uj.name);
                    (
                        Some(*p),
                        uj.name.clone(),
                        self.joint_kind(uj)?,
                        isometry_from_xyz_rpy(uj.origin.xyz.0, uj.origin.rpy.0),
                        dof,
                    )
                }
            };
            links.push(Link {
                name: name.to_string(),
                parent,
                joint_name,
                joint,
                parent_from_joint,
                dof,
                mass,
                visuals,
                envelopes,
            });
        }
        self.assemble(links, &index_of)
    }

    /// Finds the contract's chain, checks limits and signs, and merges fixed
    /// links into the moving bodies.
    fn assemble(&self, links: Vec<Link>, index_of: &HashMap<&str, usize>) -> Result<Model, ModelError> {
        let chain = self.chain(&links, index_of)?;
        let limits = self.limits()?;
        let bodies = self.bodies(&links, &chain)?;
        let tip_in_tele_body = topology::ancestor_from_link(&links, chain.dof_links[TELESCOPE], chain.tip_link);
        let mut model = Model {
            links,
            bodies,
            limits,
            vessel_link: chain.vessel_link,
            tip_link: chain.tip_link,
            tip_in_tele_body,
            platform_face_link: index_of.get("platform_face").copied(),
            source: String::new(),
            zero_pose: Default::default(),
            chain: Default::default(),
        };
        model.chain = crate::model::kinematics::Chain::new(&model);
        model.zero_pose = super::ZeroPose::of(&model);
        self.check_signs(&model)?;
        Ok(model)
    }
}

fn rgba(c: &[f64; 4]) -> [f32; 4] {
    c.map(|v| v as f32)
}

fn geometry(g: &urdf_rs::Geometry) -> Geometry {
    match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box {
            size_m: Vector3::from(size.0),
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius_m: *radius,
            length_m: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius_m: *radius,
            length_m: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius_m: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
            path: filename.into(),
            scale: scale
                .map(|s| Vector3::from(s.0))
                .unwrap_or_else(|| Vector3::repeat(1.0)),
        },
    }
}
