//! Inverse kinematics of the tip position (model equations §4, with the source's erratum).
//!
//! The closed form θ1 = atan2(Y, X), elevation = atan2(Z − L1, r),
//! ℓ = √(r² + (Z − L1)²) is exact for the contract's geometry; it is evaluated
//! with L1, the retracted length and the zero directions read from the model, then
//! polished by Newton steps on the generic forward kinematics, so that an edited
//! URDF (a pivot offset, say) still round-trips to machine precision.

use super::{Frames, JointVector};
use crate::model::Model;
use nalgebra::{Matrix3, Point3, Vector3};
use std::f64::consts::PI;
use thiserror::Error;

/// Why a tip position has no joint solution.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IkError {
    #[error("target ({0:.3}, {1:.3}, {2:.3}) m is on the slewing axis, where the slew angle is undefined")]
    OnSlewAxis(f64, f64, f64),
    #[error("target ({0:.3}, {1:.3}, {2:.3}) m is not a finite point")]
    NotFinite(f64, f64, f64),
    #[error("Newton polish did not converge for target ({0:.3}, {1:.3}, {2:.3}) m (residual {3:.3e} m)")]
    NoConvergence(f64, f64, f64, f64),
}

/// Joint values that put the tip at `tip_in_base` (base frame {0}, m), with the
/// slew angle in (−π, π]. Joint limits are not applied: see `within_limits`.
pub fn inverse_kinematics(model: &Model, tip_in_base: &Point3<f64>) -> Result<JointVector, IkError> {
    inverse_kinematics_near(model, tip_in_base, 0.0)
}

/// As [`inverse_kinematics`], with the slew angle on the branch (2π multiple)
/// nearest to `slew_ref_rad`, so that a continuous slew does not jump.
pub fn inverse_kinematics_near(model: &Model, target: &Point3<f64>, slew_ref_rad: f64) -> Result<JointVector, IkError> {
    inverse_kinematics_with_near(model, target, slew_ref_rad, |_, _, _| ()).map(|(q, ())| q)
}

/// As [`inverse_kinematics_near`], with what `at_solution` reads from the
/// chain's frames, the joint values and the tip Jacobian at the solution
/// (the polish's last ones, where it stopped there), so that a caller needing
/// more of that pose computes no frames of its own.
pub fn inverse_kinematics_with_near<T>(
    model: &Model,
    target: &Point3<f64>,
    slew_ref_rad: f64,
    at_solution: impl FnOnce(&Frames, &JointVector, Matrix3<f64>) -> T,
) -> Result<(JointVector, T), IkError> {
    let (x, y, z) = (target.x, target.y, target.z);
    if !(x.is_finite() && y.is_finite() && z.is_finite()) {
        return Err(IkError::NotFinite(x, y, z));
    }
    let zero = &model.zero_pose;
    let r_target = (x * x + y * y).sqrt();
    if r_target < 1e-9 {
        return Err(IkError::OnSlewAxis(x, y, z));
    }
    // Closed form (errata form: valid for every slew quadrant), from the zero
    // pose's constants
    let slew = libm::atan2(y, x) - zero.tip_azimuth_rad;
    let horiz = r_target - zero.pivot_radius_m;
    let vert = z - zero.luff_pivot_in_base.z;
    let luff = libm::atan2(vert, horiz) - zero.arm_elevation_rad;
    let telescope = (horiz * horiz + vert * vert).sqrt() - zero.arm_length_m;
    let mut q = Vector3::new(wrap_near(slew, slew_ref_rad), luff, telescope);
    // Newton polish on the generic kinematics.
    let mut residual = f64::INFINITY;
    let chain = &model.chain;
    for _ in 0..8 {
        let frames = chain.frames(&q);
        let (tip, jac) = chain.tip_jacobian(&frames);
        let err = target - tip;
        residual = err.norm();
        if residual < 1e-12 * (1.0 + target.coords.norm()) {
            let found = at_solution(&frames, &q, jac);
            return Ok((q, found));
        }
        match jac.lu().solve(&err) {
            Some(dq) => q += dq,
            None => break,
        }
    }
    let tol = 1e-9 * (1.0 + target.coords.norm());
    if residual < tol {
        let frames = chain.frames(&q);
        let found = at_solution(&frames, &q, chain.tip_jacobian(&frames).1);
        Ok((q, found))
    } else {
        Err(IkError::NoConvergence(x, y, z, residual))
    }
}

/// `angle` shifted by a multiple of 2π to lie within π of `reference`.
fn wrap_near(angle: f64, reference: f64) -> f64 {
    angle - 2.0 * PI * ((angle - reference) / (2.0 * PI)).round()
}
