//! Test oracles: the spec's closed forms (§3–§5), typed from the spec itself so
//! that they are independent of the URDF and of the code under test.
#![allow(dead_code)]

use gangway_sim::model::kinematics::JointVector;
use gangway_sim::model::{load_urdf_str, Model};
use nalgebra::{Matrix3, Vector3};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

pub const L1: f64 = 1.82;
pub const L4: f64 = 5.65;
pub const D3_MIN: f64 = 2.15;
pub const M2: f64 = 532.2;
pub const M3: f64 = 321.2;
pub const YC2: f64 = 3.48;
pub const ZC3: f64 = 2.90;
pub const G: f64 = 9.81;
/// (Ixx, Iyy, Izz) of links 1–3 in their D-H frames (model equations §3).
pub const I1: [f64; 3] = [421.0, 331.0, 524.0];
pub const I2: [f64; 3] = [2170.0, 212.0, 1973.0];
pub const I3: [f64; 3] = [958.0, 888.0, 75.0];

pub fn model() -> Model {
    load_urdf_str(gangway_sim::model::DEFAULT_URDF, "assets/gangway.urdf").expect("built-in URDF loads")
}

/// Thesis variables (θ1, θ2, d3) from URDF joint values.
pub fn thesis(q: &JointVector) -> (f64, f64, f64) {
    (q[0], q[1] + 1.5 * PI, q[2] + D3_MIN)
}

/// Spec §4 tip position in {0}.
pub fn tip_closed_form(q: &JointVector) -> Vector3<f64> {
    let (t1, t2, d3) = thesis(q);
    let l = d3 + L4;
    Vector3::new(-t1.cos() * t2.sin() * l, -t1.sin() * t2.sin() * l, L1 + t2.cos() * l)
}

/// Spec §4 tip Jacobian (columns θ1, θ2, d3 — the same as slew, luff, telescope).
pub fn jacobian_closed_form(q: &JointVector) -> Matrix3<f64> {
    let (t1, t2, d3) = thesis(q);
    let l = d3 + L4;
    let (s1, c1, s2, c2) = (t1.sin(), t1.cos(), t2.sin(), t2.cos());
    Matrix3::new(
        s1 * s2 * l,
        -c1 * c2 * l,
        -c1 * s2,
        -c1 * s2 * l,
        -s1 * c2 * l,
        -s1 * s2,
        0.0,
        -s2 * l,
        c2,
    )
}

/// Spec §5 mass matrix.
pub fn mass_matrix_closed_form(q: &JointVector) -> Matrix3<f64> {
    let (_, t2, d3) = thesis(q);
    let (s2, c2) = (t2.sin(), t2.cos());
    let r3 = ZC3 + d3;
    let d11 = I1[2] + (I2[1] + I3[2]) * c2 * c2 + (I2[0] + I3[0] + M2 * YC2 * YC2 + M3 * r3 * r3) * s2 * s2;
    let d22 = I2[2] + I3[1] + M2 * YC2 * YC2 + M3 * r3 * r3;
    Matrix3::from_diagonal(&Vector3::new(d11, d22, M3))
}

/// Spec §5 gravity vector (with the errata g3 = m3 g c2), gravity `g`.
pub fn gravity_closed_form(q: &JointVector, g: f64) -> Vector3<f64> {
    let (_, t2, d3) = thesis(q);
    Vector3::new(0.0, -(M2 * YC2 + M3 * (ZC3 + d3)) * g * t2.sin(), M3 * g * t2.cos())
}

/// Spec §4 luffing cylinder length and rate factor from a1, b1, a2, b2.
pub fn luff_cylinder_closed_form(luff_rad: f64) -> (f64, f64) {
    let (a1, b1, a2, b2): (f64, f64, f64, f64) = (1.2, 0.8, 2.75, 0.225);
    let c1 = (a1 * a1 + b1 * b1).sqrt();
    let c2 = (a2 * a2 + b2 * b2).sqrt();
    let phi = luff_rad + 1.5 * PI - PI - (b1 / a1).atan() - (b2 / a2).atan();
    let s = (c1 * c1 + c2 * c2 - 2.0 * c1 * c2 * phi.cos()).sqrt();
    (s, c1 * c2 * phi.sin() / s)
}

pub struct Rng(ChaCha8Rng);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(ChaCha8Rng::seed_from_u64(seed))
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// A joint vector anywhere in the workspace (slew all the way round).
    pub fn joints(&mut self) -> JointVector {
        JointVector::new(
            self.uniform(-PI, PI),
            self.uniform(-15f64.to_radians(), 25f64.to_radians()),
            self.uniform(0.0, 3.0),
        )
    }
}

/// Largest |a − b| relative to the largest |b| entry.
pub fn rel_err(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max()
}
