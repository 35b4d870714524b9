//! The URDF contract's rules on joints (model equations §2): the DOF joints' types, their
//! limits written to full precision, and the sign conventions the mass matrix
//! cannot see.

use super::super::{JointKind, JointLimits, Model, ModelError, DOF_NAMES, LUFF, NDOF, SLEW};
use super::Builder;
use nalgebra::Vector3;

/// Boom elevation range of the contract, rad: [−15°, +25°].
const LUFF_RANGE_RAD: [f64; 2] = [
    -15.0 * std::f64::consts::PI / 180.0,
    25.0 * std::f64::consts::PI / 180.0,
];
/// Telescope extension range of the contract, m: d3 ∈ [2.15, 5.15].
const TELESCOPE_RANGE_M: [f64; 2] = [0.0, 3.0];
/// How far a limit may stray from the contract: tight enough that a limit
/// written to four decimals (0.2618 for 15°) is refused, as the URDF contract asks.
const LIMIT_TOLERANCE: f64 = 1e-9;

impl Builder<'_> {
    /// The URDF joint of DOF `k`, with the type the contract asks for.
    pub(super) fn dof_joint(&self, k: usize) -> Result<&urdf_rs::Joint, ModelError> {
        let name = DOF_NAMES[k];
        let j = self.robot.joints.iter().find(|j| j.name == name).ok_or_else(|| {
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
        Ok(j)
    }

    /// The DOF joints' limits: slew at least ±π (or continuous), luff and
    /// telescope exactly the contract's ranges.
    pub(super) fn limits(&self) -> Result<JointLimits, ModelError> {
        let mut limits = JointLimits {
            lower: [0.0; NDOF],
            upper: [0.0; NDOF],
        };
        for (k, name) in DOF_NAMES.iter().enumerate() {
            let j = self.dof_joint(k)?;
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
        Ok(limits)
    }

    pub(super) fn joint_kind(&self, j: &urdf_rs::Joint) -> Result<JointKind, ModelError> {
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

    /// The sign pitfalls the mass matrix cannot see (model equations §2): slew axis up,
    /// positive luff raises the tip, positive telescope lengthens the boom.
    pub(super) fn check_signs(&self, model: &Model) -> Result<(), ModelError> {
        use crate::model::kinematics::tip_in_base;
        let q0 = Vector3::new(0.0, 0.0, 0.0);
        let up = crate::model::kinematics::joint_axes_in_base(model, &q0)[SLEW];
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
        // a small step of each joint, against the tip's response
        let h = 1e-6;
        let tip = |q: Vector3<f64>| tip_in_base(model, &q);
        let dz = tip(Vector3::new(0.0, h, 0.0)).z - tip(q0).z;
        if dz <= 0.0 {
            return Err(self.invalid(
                "joint",
                "luff",
                "positive luff lowers the tip; the contract needs + to raise it (flip the axis)",
            ));
        }
        let pivot = crate::model::kinematics::luff_pivot_in_base(model, &q0);
        let r0 = (tip(q0) - pivot).norm();
        let r1 = (tip(Vector3::new(0.0, 0.0, h)) - pivot).norm();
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
