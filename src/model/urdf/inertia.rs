//! Inertias: each link's URDF `<inertial>` checked (non-negative mass, positive
//! definite, triangle inequality), and the fixed links merged into the three
//! moving bodies.

use super::super::{Body, Link, MassProperties, ModelError, DOF_NAMES, LUFF, NDOF, SLEW, TELESCOPE};
use super::topology::{ancestor_from_link, Chain};
use super::Builder;
use nalgebra::{Matrix3, Point3, SymmetricEigen};

/// Relative tolerance of the inertia checks (positive definite, triangle inequality).
const INERTIA_TOLERANCE: f64 = 1e-9;

/// The moving body a link belongs to (`None`: the vessel's, or above it).
fn body_of_link(links: &[Link], vessel_link: usize, mut i: usize) -> Option<usize> {
    loop {
        if let Some(k) = links[i].dof {
            return Some(k);
        }
        if i == vessel_link {
            return None;
        }
        i = links[i].parent?;
    }
}

impl Builder<'_> {
    pub(super) fn mass_properties(&self, l: &urdf_rs::Link) -> Result<MassProperties, ModelError> {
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

    /// The three moving bodies, each with the fixed links below it merged in.
    pub(super) fn bodies(&self, links: &[Link], chain: &Chain) -> Result<[Body; NDOF], ModelError> {
        let mut masses = [MassProperties::zero(); NDOF];
        for (i, l) in links.iter().enumerate() {
            if let Some(k) = body_of_link(links, chain.vessel_link, i) {
                let body_from_link = ancestor_from_link(links, chain.dof_links[k], i);
                masses[k] = masses[k].combined(&l.mass.transformed(&body_from_link));
            }
        }
        let make_body = |k: usize| -> Result<Body, ModelError> {
            let link = chain.dof_links[k];
            if masses[k].mass_kg <= 0.0 {
                return Err(self.invalid(
                    "link",
                    &links[link].name,
                    format!("joint '{}' moves no mass: its link needs a positive mass", DOF_NAMES[k]),
                ));
            }
            // the joint frame in the parent body (or the vessel)
            let above = links[link].parent.unwrap_or(chain.vessel_link);
            let parent_body = body_of_link(links, chain.vessel_link, above);
            let frame = parent_body.map_or(chain.vessel_link, |p| chain.dof_links[p]);
            Ok(Body {
                parent_body,
                parent_from_joint: ancestor_from_link(links, frame, link),
                joint: links[link].joint,
                mass: masses[k],
                link,
            })
        };
        Ok([make_body(SLEW)?, make_body(LUFF)?, make_body(TELESCOPE)?])
    }
}
