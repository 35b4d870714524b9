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

/// The power-unit states, which every circuit may couple to.
pub const BORDER: [usize; 6] = [P1, P2, QP, R, QR, ACC];
const NB: usize = BORDER.len();
// the border and the three circuits are every state, once
const _: () = assert!(NB + SLEW_NODES.len() + LUFF_NODES.len() + TELE_NODES.len() == N);

/// Solves `w x = rhs`; `None` if `w` is singular.
pub fn solve_step(w: &Jac, rhs: &State) -> Option<State> {
    // (a non-finite matrix, from non-finite parameters scaling whole rows,
    // has no structure to check: its solution is non-finite and the step's
    // guard reports it)
    debug_assert!(
        circuits_uncoupled(w) || w.iter().any(|v| !v.is_finite()),
        "an element couples two circuits directly: the block solve would be wrong"
    );
    solve_bordered(w, rhs).or_else(|| w.lu().solve(rhs))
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

/// Solves `a x = b` for the `M` columns of `b` by Gaussian elimination with
/// partial pivoting (small fixed sizes, on the stack); `None` where a pivot
/// is zero.
fn gauss<const B: usize, const M: usize>(mut a: [[f64; B]; B], mut b: [[f64; M]; B]) -> Option<[[f64; M]; B]> {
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
            for j in 0..M {
                b[i][j] -= l * b[k][j];
            }
        }
    }
    for k in (0..B).rev() {
        for j in 0..M {
            let mut v = b[k][j];
            for i in k + 1..B {
                v -= a[k][i] * b[i][j];
            }
            b[k][j] = v / a[k][k];
        }
    }
    Some(b)
}

/// One circuit block eliminated: A⁻¹ [C g], its solutions for the border
/// columns (the first `NB`) and for the right-hand side (the last).
struct Eliminated<const B: usize> {
    idx: [usize; B],
    zy: [[f64; NB + 1]; B],
}

/// Eliminates one circuit block: folds −D A⁻¹ C into the border matrix `s`
/// and −D A⁻¹ g into the border right-hand side (its last column).
fn eliminate<const B: usize>(
    w: &Jac,
    rhs: &State,
    idx: [usize; B],
    s: &mut [[f64; NB + 1]; NB],
) -> Option<Eliminated<B>> {
    let a: [[f64; B]; B] = std::array::from_fn(|i| std::array::from_fn(|j| w[(idx[i], idx[j])]));
    let cg: [[f64; NB + 1]; B] =
        std::array::from_fn(|i| std::array::from_fn(|j| if j < NB { w[(idx[i], BORDER[j])] } else { rhs[idx[i]] }));
    let zy = gauss(a, cg)?;
    for (r, row) in s.iter_mut().enumerate() {
        for (k, &col) in idx.iter().enumerate() {
            let d = w[(BORDER[r], col)];
            if d != 0.0 {
                for (j, v) in row.iter_mut().enumerate() {
                    *v -= d * zy[k][j];
                }
            }
        }
    }
    Some(Eliminated { idx, zy })
}

impl<const B: usize> Eliminated<B> {
    /// Back-substitution: x_block = y − Z x_border.
    fn write(&self, xb: &[f64; NB], x: &mut State) {
        for (i, &k) in self.idx.iter().enumerate() {
            let row = &self.zy[i];
            let mut v = row[NB];
            for j in 0..NB {
                v -= row[j] * xb[j];
            }
            x[k] = v;
        }
    }
}

/// The block solve; `None` where a block or the border is singular.
fn solve_bordered(w: &Jac, rhs: &State) -> Option<State> {
    // the border's matrix and right-hand side, side by side
    let mut s: [[f64; NB + 1]; NB] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            if j < NB {
                w[(BORDER[i], BORDER[j])]
            } else {
                rhs[BORDER[i]]
            }
        })
    });
    let slew = eliminate(w, rhs, SLEW_NODES, &mut s)?;
    let luff = eliminate(w, rhs, LUFF_NODES, &mut s)?;
    let tele = eliminate(w, rhs, TELE_NODES, &mut s)?;
    let a: [[f64; NB]; NB] = std::array::from_fn(|i| std::array::from_fn(|j| s[i][j]));
    let b: [[f64; 1]; NB] = std::array::from_fn(|i| [s[i][NB]]);
    let xb: [f64; NB] = gauss(a, b)?.map(|r| r[0]);
    let mut x = State::zeros();
    for (i, &k) in BORDER.iter().enumerate() {
        x[k] = xb[i];
    }
    slew.write(&xb, &mut x);
    luff.write(&xb, &mut x);
    tele.write(&xb, &mut x);
    Some(x)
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
            let block = solve_bordered(&w, &rhs).expect("regular");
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
        assert!(solve_bordered(&w, &rhs).is_none());
        let x = solve_step(&w, &rhs).expect("regular");
        assert!((w * x - rhs).amax() < 1e-12);
    }
}
