//! How each component's flow enters the network: a flow between two ports
//! stamped into the nodes' balances, with its slopes into the Jacobian.

use super::*;

/// Net flow into each node and its Jacobian, accumulated by the elements.
pub(super) struct Stamps<'a> {
    pub(super) net: State,
    /// The partial derivatives, where wanted (a residual-only evaluation skips them).
    pub(super) jac: Option<&'a mut Jac>,
}

impl Stamps<'_> {
    /// An element carrying `q` from `from` to `to`, with its analytic partial
    /// derivatives ∂q/∂x_j as `(j, slope)`.
    #[inline]
    pub(super) fn flow(&mut self, from: Port, to: Port, q: f64, slopes: &[(usize, f64)]) {
        if let Node(i) = from {
            self.net[i] -= q;
        }
        if let Node(i) = to {
            self.net[i] += q;
        }
        if let Some(jac) = self.jac.as_deref_mut() {
            for &(j, slope) in slopes {
                if let Node(i) = from {
                    jac[(i, j)] -= slope;
                }
                if let Node(i) = to {
                    jac[(i, j)] += slope;
                }
            }
        }
    }

    /// An element whose flow depends on the drop x_a − x_b only, with slope
    /// ∂q/∂(x_a − x_b).
    #[inline]
    pub(super) fn drop_flow(&mut self, from: Port, to: Port, (a, b): (usize, usize), (q, slope): (f64, f64)) {
        self.flow(from, to, q, &[(a, slope), (b, -slope)]);
    }
}

/// Scales row `i` of `jac` by `g` (column-major storage: one entry per
/// column, N apart).
#[inline]
pub(super) fn scale_row(jac: &mut Jac, i: usize, g: f64) {
    jac.as_mut_slice().iter_mut().skip(i).step_by(N).for_each(|v| *v *= g);
}
