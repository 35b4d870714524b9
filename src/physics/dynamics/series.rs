//! The mass matrix D(q) as a finite series in the joint values, exact and
//! found once at start-up, so that a step evaluates a few dozen products
//! where the composite-rigid-body algorithm transforms two inertias.
//!
//! Why a finite series is exact: D does not depend on the first joint (it
//! moves the whole chain rigidly, which changes no kinetic energy), and it
//! depends on every other joint through the bodies' rotations and positions
//! squared at most. A revolute joint's rotation has entries of degree 1 in
//! (cos θ, sin θ) (Rodrigues), so D is a trigonometric polynomial of degree
//! 2 in θ: 1, cos θ, sin θ, cos 2θ, sin 2θ. A prismatic joint's travel s
//! enters positions linearly, so D is a polynomial of degree 2 in s. D is
//! then spanned by the products of the two later joints' bases, and their
//! coefficients follow exactly from D at the products of the bases' nodes:
//! five angles 2πm/5 (a discrete Fourier transform, exact to degree 2) and
//! three travels (the quadratic through them). The series is checked
//! against the algorithm at poses off the nodes; a chain it does not match
//! (a joint of another kind, say) has none, and the algorithm is used.

use crate::model::kinematics::JointVector;
use crate::model::{JointKind, JointLimits, NDOF};
use nalgebra::Matrix3;
use std::f64::consts::TAU;

/// Terms of a joint's basis at most.
const TERMS: usize = 5;
/// The six entries of D's upper triangle, (row, column).
const ENTRIES: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
/// The largest gap the check accepts between the series and the algorithm,
/// relative to D's largest entry. Rounding alone leaves about 1e-15; a
/// dependence the basis lacks leaves a gap of the order of that dependence.
const CHECK_TOLERANCE: f64 = 1e-11;

/// How D depends on one joint after the first.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Basis {
    /// An angle θ: 1, cos θ, sin θ, cos 2θ, sin 2θ.
    Trig,
    /// A travel s through 1, x, x² with x = (s − mid) / half (scaled to
    /// [−1, 1] over the joint's range, for well-conditioned coefficients).
    Poly { mid: f64, half: f64 },
}

/// A joint's range (lower, upper) where both ends are finite and apart.
fn finite_range(limits: &JointLimits, k: usize) -> Option<(f64, f64)> {
    let (lo, hi) = (limits.lower[k], limits.upper[k]);
    (lo.is_finite() && hi.is_finite() && hi > lo).then_some((lo, hi))
}

impl Basis {
    fn for_joint(kind: JointKind, range: Option<(f64, f64)>) -> Option<Self> {
        match kind {
            JointKind::Revolute { .. } => Some(Self::Trig),
            JointKind::Prismatic { .. } => Some(match range {
                Some((lower, upper)) => Self::Poly {
                    mid: 0.5 * (lower + upper),
                    half: 0.5 * (upper - lower),
                },
                None => Self::Poly { mid: 0.0, half: 1.0 },
            }),
            JointKind::Fixed | JointKind::Floating => None,
        }
    }

    fn len(self) -> usize {
        match self {
            Self::Trig => 5,
            Self::Poly { .. } => 3,
        }
    }

    /// The joint values D is sampled at (the first `len` entries).
    fn nodes(self) -> [f64; TERMS] {
        match self {
            Self::Trig => std::array::from_fn(|m| TAU * m as f64 / 5.0),
            Self::Poly { mid, half } => [mid - half, mid, mid + half, 0.0, 0.0],
        }
    }

    /// The basis functions at joint value `v`.
    #[inline]
    fn at(self, v: f64) -> [f64; TERMS] {
        match self {
            Self::Trig => {
                let (s, c) = crate::math::trig::sin_cos(v);
                [1.0, c, s, c * c - s * s, 2.0 * s * c]
            }
            Self::Poly { mid, half } => {
                let x = (v - mid) / half;
                [1.0, x, x * x, 0.0, 0.0]
            }
        }
    }

    /// The coefficients of the function whose values at `nodes` are `f`.
    fn coefficients(self, f: &[f64; TERMS]) -> [f64; TERMS] {
        match self {
            Self::Trig => {
                let mut c = [0.0; TERMS];
                for (fm, th) in f.iter().zip(Self::Trig.nodes()) {
                    let [_, c1, s1, c2, s2] = Self::Trig.at(th);
                    c[0] += fm / 5.0;
                    c[1] += 0.4 * fm * c1;
                    c[2] += 0.4 * fm * s1;
                    c[3] += 0.4 * fm * c2;
                    c[4] += 0.4 * fm * s2;
                }
                c
            }
            Self::Poly { .. } => [f[1], 0.5 * (f[2] - f[0]), 0.5 * (f[2] + f[0]) - f[1], 0.0, 0.0],
        }
    }
}

/// D(q) as the series: coefficients of each upper-triangle entry on the
/// products of the second and third joints' bases.
#[derive(Debug, Clone, PartialEq)]
pub struct MassSeries {
    bases: [Basis; 2],
    /// `coef[entry][i][j]` multiplies basis term i of the second joint and
    /// term j of the third.
    coef: [[[f64; TERMS]; TERMS]; 6],
}

impl MassSeries {
    /// The series of `mass_matrix` (D at q, the armature left out) for a
    /// chain of joints `kinds` within `limits`; `None` where a joint after
    /// the first is neither revolute nor prismatic, or the series does not
    /// reproduce `mass_matrix` off its nodes.
    pub fn fit(
        kinds: &[JointKind; NDOF],
        limits: &JointLimits,
        mass_matrix: impl Fn(&JointVector) -> Matrix3<f64>,
    ) -> Option<Self> {
        let bases = [
            Basis::for_joint(kinds[1], finite_range(limits, 1))?,
            Basis::for_joint(kinds[2], finite_range(limits, 2))?,
        ];
        let (n1, n2) = (bases[0].len(), bases[1].len());
        let (nodes1, nodes2) = (bases[0].nodes(), bases[1].nodes());
        // D at every pair of nodes, entry by entry
        let mut at_nodes = [[[0.0; TERMS]; TERMS]; 6];
        for i in 0..n1 {
            for j in 0..n2 {
                let d = mass_matrix(&JointVector::new(0.0, nodes1[i], nodes2[j]));
                for (e, &(r, c)) in ENTRIES.iter().enumerate() {
                    at_nodes[e][i][j] = d[(r, c)];
                }
            }
        }
        // transform along the third joint, then along the second
        let mut coef = [[[0.0; TERMS]; TERMS]; 6];
        for e in 0..6 {
            let mut along2 = [[0.0; TERMS]; TERMS];
            for i in 0..n1 {
                along2[i] = bases[1].coefficients(&at_nodes[e][i]);
            }
            for j in 0..n2 {
                let column: [f64; TERMS] = std::array::from_fn(|i| along2[i][j]);
                let c = bases[0].coefficients(&column);
                for i in 0..n1 {
                    coef[e][i][j] = c[i];
                }
            }
        }
        let series = Self { bases, coef };
        series.reproduces(limits, &mass_matrix).then_some(series)
    }

    /// Whether the series is `mass_matrix` at poses between the nodes (and
    /// with the first joint turned), within [`CHECK_TOLERANCE`].
    fn reproduces(&self, limits: &JointLimits, mass_matrix: &impl Fn(&JointVector) -> Matrix3<f64>) -> bool {
        // fractions of each joint's span, off every node
        const AT: [(f64, f64, f64); 6] = [
            (0.11, 0.07, 0.19),
            (0.83, 0.31, 0.64),
            (0.37, 0.58, 0.93),
            (0.62, 0.89, 0.41),
            (0.05, 0.46, 0.77),
            (0.94, 0.72, 0.03),
        ];
        let value = |k: usize, frac: f64| match finite_range(limits, k) {
            Some((lo, hi)) => lo + frac * (hi - lo),
            None => TAU * frac - 0.5 * TAU,
        };
        AT.iter().all(|&(a, b, c)| {
            let q = JointVector::new(value(0, a), value(1, b), value(2, c));
            let exact = mass_matrix(&q);
            let scale = exact.amax();
            let gap = (self.mass_matrix(&q) - exact).amax();
            scale.is_finite() && gap <= CHECK_TOLERANCE * scale
        })
    }

    /// D at `q` (the armature left out).
    #[inline]
    pub fn mass_matrix(&self, q: &JointVector) -> Matrix3<f64> {
        let (b1, b2) = (self.bases[0].at(q[1]), self.bases[1].at(q[2]));
        let (n1, n2) = (self.bases[0].len(), self.bases[1].len());
        let mut d = Matrix3::zeros();
        for (e, &(r, c)) in ENTRIES.iter().enumerate() {
            let mut v = 0.0;
            for i in 0..n1 {
                let mut inner = 0.0;
                for j in 0..n2 {
                    inner += self.coef[e][i][j] * b2[j];
                }
                v += b1[i] * inner;
            }
            d[(r, c)] = v;
            d[(c, r)] = v;
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn kinds() -> [JointKind; NDOF] {
        let z = Vector3::z();
        [
            JointKind::Revolute { axis: z },
            JointKind::Revolute { axis: Vector3::y() },
            JointKind::Prismatic { axis: Vector3::x() },
        ]
    }

    fn limits() -> JointLimits {
        JointLimits {
            lower: [f64::NEG_INFINITY, -0.5, 0.0],
            upper: [f64::INFINITY, 1.2, 12.0],
        }
    }

    /// A symmetric matrix whose entries are products of a degree-2
    /// trigonometric polynomial in q[1] and a quadratic in q[2], plus
    /// `extra` (a dependence outside the basis).
    fn in_basis(extra: impl Fn(&JointVector) -> f64) -> impl Fn(&JointVector) -> Matrix3<f64> {
        move |q: &JointVector| {
            let (th, s) = (q[1], q[2]);
            let a = 3.0 + 0.5 * th.cos() - 0.25 * (2.0 * th).sin();
            let b = 1.0 - 0.3 * s + 0.02 * s * s;
            let m = Matrix3::new(
                10.0 * a * b,
                a * s,
                0.4 * th.sin(),
                a * s,
                5.0 + b,
                0.7 * (2.0 * th).cos() * s,
                0.4 * th.sin(),
                0.7 * (2.0 * th).cos() * s,
                2.0,
            );
            m.map(|v| v + extra(q))
        }
    }

    #[test]
    fn a_matrix_in_the_basis_is_reproduced_everywhere() {
        let f = in_basis(|_| 0.0);
        let series = MassSeries::fit(&kinds(), &limits(), &f).expect("in the basis");
        for k in 0..40 {
            let t = k as f64;
            let q = JointVector::new(0.3 * t, -0.5 + 0.043 * t, 0.29 * t);
            let gap = (series.mass_matrix(&q) - f(&q)).amax();
            assert!(gap < 1e-12 * f(&q).amax(), "{gap:e} at {q:?}");
        }
    }

    #[test]
    fn a_dependence_outside_the_basis_has_no_series() {
        // a third harmonic of the second joint, a cubic in the third, the first joint
        let outside: [fn(&JointVector) -> f64; 3] = [
            |q| 1e-3 * (3.0 * q[1]).cos(),
            |q| 1e-4 * q[2].powi(3),
            |q| 1e-3 * q[0].sin(),
        ];
        for extra in outside {
            assert!(MassSeries::fit(&kinds(), &limits(), in_basis(extra)).is_none());
        }
    }

    #[test]
    fn a_fixed_joint_has_no_series() {
        let mut k = kinds();
        k[2] = JointKind::Fixed;
        assert!(MassSeries::fit(&k, &limits(), in_basis(|_| 0.0)).is_none());
    }
}
