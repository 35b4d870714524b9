//! The project's own kinematic tree, built from a URDF (see [`load_urdf_file`]),
//! and its forward and inverse kinematics ([`kinematics`]).
//!
//! Data flows one way: URDF → [`Model`] → dynamics, kinematics and the renderer.
//! The model keeps every link (for forward kinematics and drawing) and, for the
//! dynamics, the three moving bodies `slew`, `luff`, `telescope`, each with the
//! inertia of every link rigidly fixed to it merged in.

pub mod kinematics;

mod error;
mod urdf;

/// The built-in scene URDF (`assets/gangway.urdf`), compiled in.
pub const DEFAULT_URDF: &str = include_str!("../../assets/gangway.urdf");

pub use error::ModelError;
pub use urdf::{load_urdf_file, load_urdf_str};

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

/// Number of actuated degrees of freedom of the gangway: slew, luff, telescope.
pub const NDOF: usize = 3;
/// Index of the `slew` joint in every joint vector.
pub const SLEW: usize = 0;
/// Index of the `luff` joint in every joint vector.
pub const LUFF: usize = 1;
/// Index of the `telescope` joint in every joint vector.
pub const TELESCOPE: usize = 2;
/// Contract names of the three joints, in joint-vector order.
pub const DOF_NAMES: [&str; NDOF] = ["slew", "luff", "telescope"];

/// How a link hangs off its parent.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum JointKind {
    /// Rigid.
    #[default]
    Fixed,
    /// Rotation about `axis` (unit, in the joint frame), value in rad.
    Revolute { axis: Vector3<f64> },
    /// Translation along `axis` (unit, in the joint frame), value in m.
    Prismatic { axis: Vector3<f64> },
    /// The vessel's 6-DOF pose, prescribed by the vessel-motion model.
    Floating,
}

/// m (|c|² 1 − c cᵀ): the inertia of a point mass m at c about the origin
/// (the parallel-axis term), kg·m².
pub fn point_mass_inertia(m: f64, c: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m
}

/// Mass properties of a rigid body, expressed in its link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// kg
    pub mass_kg: f64,
    /// Centre of mass in the link frame, m.
    pub com_in_link: Point3<f64>,
    /// Rotational inertia about the centre of mass, link-frame axes, kg·m².
    pub inertia_about_com: Matrix3<f64>,
}

impl MassProperties {
    /// A body with no mass (decorative links, frames).
    pub fn zero() -> Self {
        Self {
            mass_kg: 0.0,
            com_in_link: Point3::origin(),
            inertia_about_com: Matrix3::zeros(),
        }
    }

    /// These mass properties seen from another frame: `parent_from_self` maps this
    /// body's link frame into the parent frame.
    pub fn transformed(&self, parent_from_self: &Isometry3<f64>) -> Self {
        let rot = parent_from_self.rotation.to_rotation_matrix();
        Self {
            mass_kg: self.mass_kg,
            com_in_link: parent_from_self * self.com_in_link,
            inertia_about_com: rot.matrix() * self.inertia_about_com * rot.matrix().transpose(),
        }
    }

    /// Sum of two rigid bodies expressed in the same frame (parallel-axis theorem).
    pub fn combined(&self, other: &Self) -> Self {
        let mass_kg = self.mass_kg + other.mass_kg;
        if mass_kg <= 0.0 {
            return Self::zero();
        }
        let com =
            Point3::from((self.com_in_link.coords * self.mass_kg + other.com_in_link.coords * other.mass_kg) / mass_kg);
        let shift = |m: f64, c: &Point3<f64>| point_mass_inertia(m, &(c - com));
        Self {
            mass_kg,
            com_in_link: com,
            inertia_about_com: self.inertia_about_com
                + shift(self.mass_kg, &self.com_in_link)
                + other.inertia_about_com
                + shift(other.mass_kg, &other.com_in_link),
        }
    }
}

/// A URDF visual: geometry placed in its link frame, with a colour.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    pub name: String,
    pub link_from_visual: Isometry3<f64>,
    pub geometry: Geometry,
    /// Linear RGBA in 0..1 (URDF material colour; grey when absent).
    pub rgba: [f32; 4],
}

/// A URDF `<collision>`: the space a part takes in its link frame. The physics
/// does not use it (contact is the bumper point against the platform face);
/// the scene's meshes are generated to fit it (`render::meshgen`).
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    pub name: String,
    pub link_from_envelope: Isometry3<f64>,
    pub geometry: Geometry,
}

/// URDF geometry primitives and meshes (sizes in m).
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    Box {
        size_m: Vector3<f64>,
    },
    Cylinder {
        radius_m: f64,
        length_m: f64,
    },
    Sphere {
        radius_m: f64,
    },
    Capsule {
        radius_m: f64,
        length_m: f64,
    },
    Mesh {
        path: std::path::PathBuf,
        scale: Vector3<f64>,
    },
}

/// One link of the tree and the joint by which it hangs off its parent.
#[derive(Debug, Clone)]
pub struct Link {
    pub name: String,
    /// Parent link index (always lower than this link's index); `None` for `world`.
    pub parent: Option<usize>,
    /// Name of the joint to the parent (empty for the root).
    pub joint_name: String,
    pub joint: JointKind,
    /// Joint frame (this link's frame at joint value 0) in the parent link frame.
    pub parent_from_joint: Isometry3<f64>,
    /// Index into the joint vector when the joint is slew, luff or telescope.
    pub dof: Option<usize>,
    pub mass: MassProperties,
    pub visuals: Vec<Visual>,
    /// The link's `<collision>` elements.
    pub envelopes: Vec<Envelope>,
}

/// A moving body of the dynamics: one joint with every link rigidly attached to its
/// child link merged in.
#[derive(Debug, Clone)]
pub struct Body {
    /// Index of the parent body in [`Model::bodies`]; `None` when the parent is the
    /// vessel (the moving base).
    pub parent_body: Option<usize>,
    /// Joint frame in the parent body's frame (fixed links in between composed).
    pub parent_from_joint: Isometry3<f64>,
    pub joint: JointKind,
    /// Merged mass properties in this body's (child link) frame.
    pub mass: MassProperties,
    /// Link index of the body's frame.
    pub link: usize,
}

/// Joint position limits of the three degrees of freedom (rad or m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    pub lower: [f64; NDOF],
    pub upper: [f64; NDOF],
}

impl JointLimits {
    /// How much of joint `k`'s travel `q` uses, from mid-range: 0 at the
    /// middle, 1 at an end stop.
    pub fn usage(&self, k: usize, q: f64) -> f64 {
        let (lo, hi) = (self.lower[k], self.upper[k]);
        ((q - 0.5 * (lo + hi)) / (0.5 * (hi - lo))).abs()
    }

    /// The rate of [`Self::usage`] at `q` moving at `qd`, per s.
    pub fn usage_rate(&self, k: usize, q: f64, qd: f64) -> f64 {
        let (lo, hi) = (self.lower[k], self.upper[k]);
        (q - 0.5 * (lo + hi)).signum() * qd / (0.5 * (hi - lo))
    }
}

/// The kinematic tree of the whole scene.
#[derive(Debug, Clone)]
pub struct Model {
    /// Every link, parents before children; index 0 is `world`.
    pub links: Vec<Link>,
    /// The three moving bodies in joint-vector order (slew, luff, telescope).
    pub bodies: [Body; NDOF],
    pub limits: JointLimits,
    /// Link index of the vessel (child of the floating joint).
    pub vessel_link: usize,
    /// Link index of `tip`.
    pub tip_link: usize,
    /// Tip point in the telescope body's frame.
    pub tip_in_tele_body: Isometry3<f64>,
    /// Link index of `platform_face`, if the scene has one (contact face, +x outward).
    pub platform_face_link: Option<usize>,
    /// The directory the URDF was read from (for mesh paths).
    pub source: String,
    /// The luffing pin and the tip at q = 0 (computed on load).
    pub zero_pose: ZeroPose,
    /// The bodies' joints as matrices, for the frames at each q (computed on
    /// load, after the bodies).
    pub chain: crate::model::kinematics::Chain,
}

/// Points of the model at q = 0, in the base frame {0}, m: where the inverse
/// kinematics' closed form starts (500 times a second in the AMC loop).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ZeroPose {
    pub luff_pivot_in_base: Point3<f64>,
    /// The closed form's constants, from the pivot and the tip: the tip's azimuth
    /// about the slew axis (rad), the pivot's distance from that axis (m), and
    /// the pivot-to-tip arm's elevation (rad) and length (m).
    pub tip_azimuth_rad: f64,
    pub pivot_radius_m: f64,
    pub arm_elevation_rad: f64,
    pub arm_length_m: f64,
}

impl ZeroPose {
    /// The zero pose of `model` as its bodies are now.
    pub fn of(model: &Model) -> Self {
        let q0 = crate::model::kinematics::JointVector::zeros();
        let pivot = crate::model::kinematics::luff_pivot_in_base(model, &q0);
        let tip = crate::model::kinematics::tip_in_base(model, &q0);
        let arm = tip - pivot;
        Self {
            luff_pivot_in_base: pivot,
            tip_azimuth_rad: libm::atan2(tip.y, tip.x),
            pivot_radius_m: (pivot.x * pivot.x + pivot.y * pivot.y).sqrt(),
            arm_elevation_rad: libm::atan2(arm.z, (arm.x * arm.x + arm.y * arm.y).sqrt()),
            arm_length_m: arm.norm(),
        }
    }
}

impl Model {
    /// Index of the link with this name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}

/// Isometry from a URDF `origin` (xyz, rpy: roll about x, then pitch about y, then
/// yaw about z, all about fixed axes).
pub fn isometry_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// The transform of a joint at value `q`: maps the child link frame into the
/// joint frame.
pub fn joint_from_child(joint: &JointKind, q: f64) -> Isometry3<f64> {
    match joint {
        JointKind::Revolute { axis } => {
            Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_scaled_axis(axis * q))
        }
        JointKind::Prismatic { axis } => {
            Isometry3::from_parts(Translation3::from(axis * q), UnitQuaternion::identity())
        }
        JointKind::Fixed | JointKind::Floating => Isometry3::identity(),
    }
}
