//! URDF → [`Model`]: parsing with urdf-rs, then every check of the URDF contract
//! (spec §2) that would otherwise give a silently wrong machine.

use super::error::Location;
use super::{
    isometry_from_xyz_rpy, Body, Geometry, JointKind, JointLimits, Link, MassProperties, Model, ModelError, Visual,
    DOF_NAMES, LUFF, NDOF, SLEW, TELESCOPE,
};
use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// Boom elevation range of the contract, rad: [−15°, +25°].
const LUFF_RANGE_RAD: [f64; 2] = [
    -15.0 * std::f64::consts::PI / 180.0,
    25.0 * std::f64::consts::PI / 180.0,
];
/// Telescope extension range of the contract, m: d3 ∈ [2.15, 5.15].
const TELESCOPE_RANGE_M: [f64; 2] = [0.0, 3.0];
/// How far a limit may stray from the contract: tight enough that a limit
/// written to four decimals (0.2618 for 15°) is refused, as spec §2 asks.
const LIMIT_TOLERANCE: f64 = 1e-9;
/// Relative tolerance of the inertia checks (positive definite, triangle inequality).
const INERTIA_TOLERANCE: f64 = 1e-9;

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
        message: e.to_string(),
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
            });
        }
        self.assemble(links, &index_of)
    }

    fn mass_properties(&self, l: &urdf_rs::Link) -> Result<MassProperties, ModelError> {
        let m = l.inertial.mass.value;
        let i = &l.inertial.inertia;
        if !m.is_finite() || m < 0.0 {
            return Err(self.invalid("link", &l.name, format!("mass {m} kg is not a non-negative number")));
        }
        // URDF products of inertia are already −∫xy dm, so they go in as written.
        let tensor = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        if m == 0.0 {
            if tensor.iter().any(|v| *v != 0.0) {
                return Err(self.invalid(
                    "link",
                    &l.name,
                    "an inertia without mass: give a positive mass or a zero inertia",
                ));
            }
            return Ok(MassProperties::zero());
        }
        if tensor.iter().any(|v| !v.is_finite()) {
            return Err(self.invalid("link", &l.name, "the inertia has a non-finite entry"));
        }
        let eig = SymmetricEigen::new(tensor).eigenvalues;
        let scale = eig.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(f64::MIN_POSITIVE);
        if eig.iter().any(|v| *v <= INERTIA_TOLERANCE * scale) {
            return Err(self.invalid(
                "link",
                &l.name,
                format!(
                    "the inertia is not positive definite (principal moments {:.6?} kg·m²)",
                    eig.as_slice()
                ),
            ));
        }
        for k in 0..3 {
            let (a, b, c) = (eig[k], eig[(k + 1) % 3], eig[(k + 2) % 3]);
            if a + b < c * (1.0 - INERTIA_TOLERANCE) {
                return Err(self.invalid(
                    "link",
                    &l.name,
                    format!(
                        "the principal moments {:.6?} kg·m² break the triangle inequality ({a:.6} + {b:.6} < {c:.6})",
                        eig.as_slice()
                    ),
                ));
            }
        }
        // `<inertial><origin rpy>` rotates the tensor only; the COM is `xyz`.
        let rot = nalgebra::UnitQuaternion::from_euler_angles(
            l.inertial.origin.rpy.0[0],
            l.inertial.origin.rpy.0[1],
            l.inertial.origin.rpy.0[2],
        )
        .to_rotation_matrix();
        Ok(MassProperties {
            mass_kg: m,
            com_in_link: Point3::from(l.inertial.origin.xyz.0),
            inertia_about_com: rot.matrix() * tensor * rot.matrix().transpose(),
        })
    }

    fn joint_kind(&self, j: &urdf_rs::Joint) -> Result<JointKind, ModelError> {
        let axis = || {
            let a = Vector3::from(j.axis.xyz.0);
            let n = a.norm();
            if !(n.is_finite() && n > 1e-12) {
                return Err(self.invalid("joint", &j.name, "its axis has zero length"));
            }
            Ok(a / n)
        };
        use urdf_rs::JointType as T;
        Ok(match j.joint_type {
            T::Fixed => JointKind::Fixed,
            T::Revolute | T::Continuous => JointKind::Revolute { axis: axis()? },
            T::Prismatic => JointKind::Prismatic { axis: axis()? },
            T::Floating => JointKind::Floating,
            T::Planar | T::Spherical => {
                return Err(self.invalid(
                    "joint",
                    &j.name,
                    format!("joint type {:?} is not supported", j.joint_type),
                ))
            }
        })
    }

    /// Finds the contract's joints and links, checks their types, limits and
    /// signs, and merges fixed links into the moving bodies.
    fn assemble(&self, links: Vec<Link>, index_of: &HashMap<&str, usize>) -> Result<Model, ModelError> {
        let robot = self.robot;
        let joint_of = |name: &str| robot.joints.iter().find(|j| j.name == name);
        let mut dof_links = [0usize; NDOF];
        for (k, name) in DOF_NAMES.iter().enumerate() {
            let j = joint_of(name).ok_or_else(|| {
                self.structure(format!(
                    "no joint named '{name}': the contract needs slew, luff and telescope"
                ))
            })?;
            use urdf_rs::JointType as T;
            let ok = match k {
                SLEW => matches!(j.joint_type, T::Revolute | T::Continuous),
                LUFF => j.joint_type == T::Revolute,
                _ => j.joint_type == T::Prismatic,
            };
            if !ok {
                let expected = ["revolute or continuous", "revolute", "prismatic"][k];
                return Err(self.invalid(
                    "joint",
                    name,
                    format!("type {:?}, but the contract needs {expected}", j.joint_type),
                ));
            }
            dof_links[k] = index_of[j.child.link.as_str()];
        }
        let tip_link = *index_of
            .get("tip")
            .ok_or_else(|| self.structure("no link named 'tip' (the bumper contact point)"))?;
        // Other moving joints are outside the contract.
        for l in &links {
            if matches!(l.joint, JointKind::Revolute { .. } | JointKind::Prismatic { .. }) && l.dof.is_none() {
                return Err(self.invalid(
                    "joint",
                    &l.joint_name,
                    "only slew, luff and telescope may move: make it fixed",
                ));
            }
        }
        // Exactly one floating joint, world → vessel.
        let floating: Vec<&Link> = links.iter().filter(|l| l.joint == JointKind::Floating).collect();
        let vessel_link = match floating.as_slice() {
            [v] if v.parent == Some(0) => index_of[v.name.as_str()],
            [v] => {
                return Err(self.invalid(
                    "joint",
                    &v.joint_name,
                    "the vessel's floating joint must hang off 'world'",
                ))
            }
            _ => {
                return Err(self.structure(format!(
                    "{} floating joints: the contract has exactly one, world → vessel",
                    floating.len()
                )))
            }
        };
        // Chain: vessel ⊃ slew ⊃ luff ⊃ telescope ⊃ tip.
        let ancestors = |mut i: usize| {
            let mut v = vec![];
            while let Some(p) = links[i].parent {
                v.push(p);
                i = p;
            }
            v
        };
        let chain = [
            vessel_link,
            dof_links[SLEW],
            dof_links[LUFF],
            dof_links[TELESCOPE],
            tip_link,
        ];
        let chain_names = ["vessel", "slew", "luff", "telescope", "tip"];
        for w in 1..chain.len() {
            if !ancestors(chain[w]).contains(&chain[w - 1]) {
                let (element, name) = if w == 4 {
                    ("link", "tip")
                } else {
                    ("joint", chain_names[w])
                };
                return Err(self.invalid(
                    element,
                    name,
                    format!(
                        "must sit below {} in the tree (vessel → slew → luff → telescope → tip)",
                        chain_names[w - 1]
                    ),
                ));
            }
        }
        // Limits.
        let mut limits = JointLimits {
            lower: [0.0; NDOF],
            upper: [0.0; NDOF],
        };
        for (k, name) in DOF_NAMES.iter().enumerate() {
            let j = joint_of(name).expect("found above");
            let (lo, hi) = (j.limit.lower, j.limit.upper);
            let bad = |want: &str| {
                self.invalid(
                    "joint",
                    name,
                    format!("limits [{lo}, {hi}] are outside the contract: {want}"),
                )
            };
            match k {
                SLEW if j.joint_type == urdf_rs::JointType::Continuous => {
                    limits.lower[k] = f64::NEG_INFINITY;
                    limits.upper[k] = f64::INFINITY;
                }
                SLEW => {
                    if !(lo <= -std::f64::consts::PI && hi >= std::f64::consts::PI) {
                        return Err(bad("slew must turn at least ±π rad"));
                    }
                    (limits.lower[k], limits.upper[k]) = (lo, hi);
                }
                _ => {
                    let want = if k == LUFF { LUFF_RANGE_RAD } else { TELESCOPE_RANGE_M };
                    if (lo - want[0]).abs() > LIMIT_TOLERANCE || (hi - want[1]).abs() > LIMIT_TOLERANCE {
                        return Err(bad(&format!(
                            "{name} must span [{:.16}, {:.16}] (written to full precision)",
                            want[0], want[1]
                        )));
                    }
                    (limits.lower[k], limits.upper[k]) = (lo, hi);
                }
            }
        }
        // Moving bodies with merged fixed descendants.
        let body_of_link = |mut i: usize| -> Option<usize> {
            loop {
                if let Some(k) = links[i].dof {
                    return Some(k);
                }
                if i == vessel_link {
                    return None;
                }
                i = links[i].parent?;
            }
        };
        let mut masses = [MassProperties::zero(); NDOF];
        for (i, l) in links.iter().enumerate() {
            if let Some(k) = body_of_link(i) {
                // link frame in the body frame: compose fixed joints up to the body link
                let mut body_from_link = nalgebra::Isometry3::identity();
                let mut j = i;
                while j != dof_links[k] {
                    body_from_link = links[j].parent_from_joint * body_from_link;
                    j = links[j].parent.expect("below the body link");
                }
                masses[k] = masses[k].combined(&l.mass.transformed(&body_from_link));
            }
        }
        let make_body = |k: usize| -> Result<Body, ModelError> {
            let link = dof_links[k];
            if masses[k].mass_kg <= 0.0 {
                return Err(self.invalid(
                    "link",
                    &links[link].name,
                    format!("joint '{}' moves no mass: its link needs a positive mass", DOF_NAMES[k]),
                ));
            }
            // compose fixed joints from the parent body (or the vessel) to this joint
            let mut parent_from_joint = links[link].parent_from_joint;
            let mut j = links[link].parent.expect("has a parent");
            let parent_body = loop {
                if let Some(p) = links[j].dof {
                    break Some(p);
                }
                if j == vessel_link {
                    break None;
                }
                parent_from_joint = links[j].parent_from_joint * parent_from_joint;
                j = links[j].parent.expect("below the vessel");
            };
            Ok(Body {
                parent_body,
                parent_from_joint,
                joint: links[link].joint,
                mass: masses[k],
                link,
            })
        };
        let bodies = [make_body(SLEW)?, make_body(LUFF)?, make_body(TELESCOPE)?];
        let mut tip_in_tele_body = nalgebra::Isometry3::identity();
        let mut j = tip_link;
        while j != dof_links[TELESCOPE] {
            tip_in_tele_body = links[j].parent_from_joint * tip_in_tele_body;
            j = links[j].parent.expect("below telescope");
        }
        let platform_face_link = index_of.get("platform_face").copied();
        let model = Model {
            links,
            bodies,
            limits,
            vessel_link,
            tip_link,
            tip_in_tele_body,
            platform_face_link,
            source: String::new(),
        };
        self.check_signs(&model)?;
        Ok(model)
    }

    /// The sign pitfalls the mass matrix cannot see (spec §2): slew axis up,
    /// positive luff raises the tip, positive telescope lengthens the boom.
    fn check_signs(&self, model: &Model) -> Result<(), ModelError> {
        use crate::kinematics::tip_in_base;
        let q0 = nalgebra::Vector3::new(0.0, 0.0, 0.0);
        let up = crate::kinematics::joint_axes_in_base(model, &q0)[SLEW];
        if up.z < 1.0 - 1e-9 {
            return Err(self.invalid(
                "joint",
                "slew",
                format!(
                    "its axis points {:.6?} in the base frame; the contract needs +z (up)",
                    up.as_slice()
                ),
            ));
        }
        let h = 1e-6;
        let tip = |q: nalgebra::Vector3<f64>| tip_in_base(model, &q);
        let dz = tip(nalgebra::Vector3::new(0.0, h, 0.0)).z - tip(q0).z;
        if dz <= 0.0 {
            return Err(self.invalid(
                "joint",
                "luff",
                "positive luff lowers the tip; the contract needs + to raise it (flip the axis)",
            ));
        }
        let pivot = crate::kinematics::luff_pivot_in_base(model, &q0);
        let r0 = (tip(q0) - pivot).norm();
        let r1 = (tip(nalgebra::Vector3::new(0.0, 0.0, h)) - pivot).norm();
        if r1 <= r0 {
            return Err(self.invalid(
                "joint",
                "telescope",
                "positive telescope shortens the boom; the contract needs + to extend it",
            ));
        }
        Ok(())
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
