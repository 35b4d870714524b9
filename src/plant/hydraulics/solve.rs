//! The linear solve of each Newton iteration, W Δx = r with W = 1 − h J.
//!
//! W is bordered block-diagonal: the three circuits (slew, luff, telescope)
//! couple only through the six power-unit states (the pressure pipe's two
//! ends and its flow, the return line and its flow, the accumulator), so
//! with those ordered last W has no entry between two circuits. Block
//! elimination (a Schur complement on the border) then solves it with LUs of
//! 3 × 3, 5 × 5, 5 × 5 and 6 × 6 matrices instead of one 19 × 19: about a
//! tenth of the arithmetic. Each block is factorised with partial pivoting;
//! where a block or the border is singular the dense LU decides instead.

use super::network::{Jac, State, ACC, LUFF_NODES, N, P1, P2, QP, QR, R, SLEW_NODES, TELE_NODES};
use nalgebra::{SMatrix, SVector};

/// The power-unit states, which every circuit may couple to.
pub const BORDER: [usize; 6] = [P1, P2, QP, R, QR, ACC];
const NB: usize = BORDER.len();
// the border and the three circuits are every state, once
const _: () = assert!(NB + SLEW_NODES.len() + LUFF_NODES.len() + TELE_NODES.len() == N);

/// Solves `w x = rhs` by `factors`, W's block factors ([`factor`]), or by
/// the dense LU where there are none (a block or the border is singular);
/// `None` if `w` is singular.
pub fn solve_step(w: &Jac, factors: Option<&Factors>, rhs: &State) -> Option<State> {
    factors.map(|f| f.solve(rhs)).or_else(|| w.lu().solve(rhs))
}

/// Whether `w` has no entry between two different circuits (the structure
/// the block solve relies on).
pub fn circuits_uncoupled(w: &Jac) -> bool {
    let blocks: [&[usize]; 3] = [&SLEW_NODES, &LUFF_NODES, &TELE_NODES];
    blocks.iter().enumerate().all(|(a, ia)| {
        blocks
            .iter()
            .enumerate()
            .filter(|(b, _)| *b != a)
            .all(|(_, ib)| ia.iter().all(|&i| ib.iter().all(|&j| w[(i, j)] == 0.0)))
    })
}

/// The inverse of a small matrix by Gaussian elimination with partial
/// pivoting (on the stack); `None` where a pivot is zero or not finite.
fn inverse<const B: usize>(m: SMatrix<f64, B, B>) -> Option<SMatrix<f64, B, B>> {
    let mut a: [[f64; B]; B] = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
    let mut b: [[f64; B]; B] = std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }));
    for k in 0..B {
        let p = (k..B).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[p][k] == 0.0 || !a[p][k].is_finite() {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..B {
            let l = a[i][k] / a[k][k];
            if l == 0.0 {
                continue;
            }
            for j in k + 1..B {
                a[i][j] -= l * a[k][j];
            }
            for j in 0..B {
                b[i][j] -= l * b[k][j];
            }
        }
    }
    for k in (0..B).rev() {
        for j in 0..B {
            let mut v = b[k][j];
            for i in k + 1..B {
                v -= a[k][i] * b[i][j];
            }
            b[k][j] = v / a[k][k];
        }
    }
    Some(SMatrix::from_fn(|i, j| b[i][j]))
}

/// One circuit block of W, eliminated: A⁻¹, Z = A⁻¹ C (its solutions for
/// the border columns) and D (the border rows' entries in its columns).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Block<const B: usize> {
    inv: SMatrix<f64, B, B>,
    z: SMatrix<f64, B, NB>,
    d: SMatrix<f64, NB, B>,
}

impl<const B: usize> Block<B> {
    fn new(w: &Jac, idx: [usize; B]) -> Option<Self> {
        let inv = inverse(SMatrix::<f64, B, B>::from_fn(|i, j| w[(idx[i], idx[j])]))?;
        let c = SMatrix::<f64, B, NB>::from_fn(|i, j| w[(idx[i], BORDER[j])]);
        let d = SMatrix::<f64, NB, B>::from_fn(|i, j| w[(BORDER[i], idx[j])]);
        Some(Self { inv, z: inv * c, d })
    }

    /// A⁻¹ g for the block's part of `rhs`.
    fn solve(&self, idx: [usize; B], rhs: &State) -> SVector<f64, B> {
        self.inv * SVector::<f64, B>::from_fn(|i, _| rhs[idx[i]])
    }

    /// Back-substitution: x_block = y − Z x_border.
    fn write(&self, idx: [usize; B], y: &SVector<f64, B>, xb: &SVector<f64, NB>, x: &mut State) {
        let xk = y - self.z * xb;
        for (i, &k) in idx.iter().enumerate() {
            x[k] = xk[i];
        }
    }
}

/// W factorised by block elimination: the three circuit blocks and the
/// border's Schur complement S = W_bb − Σ D A⁻¹ C, each inverted. A solve
/// with it is a few small matrix-vector products, so a Newton iteration that keeps
/// an earlier step's W (a chord iteration) costs no factorisation.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Factors {
    slew: Block<3>,
    luff: Block<5>,
    tele: Block<5>,
    /// S⁻¹.
    border: SMatrix<f64, NB, NB>,
}

/// W's block factorisation; `None` where a block or the border is singular
/// (the dense LU decides then).
pub fn factor(w: &Jac) -> Option<Factors> {
    // (a non-finite matrix, from non-finite parameters scaling whole rows,
    // has no structure to check: its solution is non-finite and the step's
    // guard reports it)
    debug_assert!(
        circuits_uncoupled(w) || w.iter().any(|v| !v.is_finite()),
        "an element couples two circuits directly: the block solve would be wrong"
    );
    let slew = Block::new(w, SLEW_NODES)?;
    let luff = Block::new(w, LUFF_NODES)?;
    let tele = Block::new(w, TELE_NODES)?;
    let s = SMatrix::<f64, NB, NB>::from_fn(|i, j| w[(BORDER[i], BORDER[j])])
        - slew.d * slew.z
        - luff.d * luff.z
        - tele.d * tele.z;
    let border = inverse(s)?;
    Some(Factors {
        slew,
        luff,
        tele,
        border,
    })
}

impl Factors {
    /// x with W x = `rhs`.
    pub fn solve(&self, rhs: &State) -> State {
        let ys = self.slew.solve(SLEW_NODES, rhs);
        let yl = self.luff.solve(LUFF_NODES, rhs);
        let yt = self.tele.solve(TELE_NODES, rhs);
        let rb =
            SVector::<f64, NB>::from_fn(|i, _| rhs[BORDER[i]]) - self.slew.d * ys - self.luff.d * yl - self.tele.d * yt;
        let xb = self.border * rb;
        let mut x = State::zeros();
        for (i, &k) in BORDER.iter().enumerate() {
            x[k] = xb[i];
        }
        self.slew.write(SLEW_NODES, &ys, &xb, &mut x);
        self.luff.write(LUFF_NODES, &yl, &xb, &mut x);
        self.tele.write(TELE_NODES, &yt, &xb, &mut x);
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A matrix of the network's structure: diagonally heavy circuit blocks,
    /// a dense border, and couplings between each block and the border.
    fn structured(seed: &mut u64) -> Jac {
        let mut rnd = || {
            *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut w = Jac::zeros();
        let blocks: [&[usize]; 4] = [&BORDER, &SLEW_NODES, &LUFF_NODES, &TELE_NODES];
        for (b, idx) in blocks.iter().enumerate() {
            for &i in idx.iter() {
                for &j in idx.iter() {
                    w[(i, j)] = rnd() * 1e3;
                }
                w[(i, i)] += 3e3;
                if b > 0 {
                    for &k in &BORDER {
                        w[(i, k)] = rnd() * 1e2;
                        w[(k, i)] = rnd() * 1e2;
                    }
                }
            }
        }
        w
    }

    #[test]
    fn the_block_solve_agrees_with_the_dense_lu() {
        let mut seed = 7;
        for _ in 0..200 {
            let w = structured(&mut seed);
            assert!(circuits_uncoupled(&w));
            let rhs = State::from_fn(|i, _| (i as f64 - 9.0) * 1e4);
            let dense = w.lu().solve(&rhs).expect("regular");
            let block = factor(&w).expect("regular").solve(&rhs);
            let err = (block - dense).amax() / dense.amax();
            assert!(err < 1e-12, "relative difference {err:e}");
            // and it solves the system
            let res = (w * block - rhs).amax() / rhs.amax();
            assert!(res < 1e-12, "residual {res:e}");
        }
    }

    #[test]
    fn a_coupling_between_circuits_is_seen() {
        let mut seed = 3;
        let mut w = structured(&mut seed);
        w[(SLEW_NODES[0], LUFF_NODES[1])] = 1.0;
        assert!(!circuits_uncoupled(&w));
    }

    #[test]
    fn a_singular_block_falls_back_to_the_dense_lu() {
        // a zero luff block (singular), made regular overall through the border
        let mut w = Jac::identity();
        for &i in &LUFF_NODES {
            w[(i, i)] = 0.0;
        }
        for (k, &i) in LUFF_NODES.iter().enumerate() {
            w[(i, BORDER[k])] = 1.0;
            w[(BORDER[k], i)] = 1.0;
        }
        let rhs = State::from_fn(|i, _| 1.0 + i as f64);
        assert!(factor(&w).is_none());
        let x = solve_step(&w, factor(&w).as_ref(), &rhs).expect("regular");
        assert!((w * x - rhs).amax() < 1e-12);
    }
}
