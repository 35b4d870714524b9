//! The part of the loop analysed, and its closed-loop matrices: in
//! continuous time, sampled with the plant exact, and as the fixed-step
//! scheme advances the linearised plant.

use super::linear::{plant_part, ControllerJacobians, Linearisation, CONTINUOUS_DT, PILOTS, PLANT_STATES};
use nalgebra::DMatrix;

/// Which part of the loop to analyse: one axis with the power unit's
/// pressures held (its supply and return as ideal sources, the usual
/// analysis of a valve-controlled actuator), or the whole machine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Part {
    Axis(crate::plant::control::Axis),
    Whole,
}

impl Part {
    /// The plant states kept, in [`plant_vector`](super::plant_vector)'s order.
    pub fn plant_states(self) -> Vec<usize> {
        match self {
            Part::Whole => (0..PLANT_STATES).collect(),
            Part::Axis(axis) => (0..PLANT_STATES).filter(|&i| plant_part(i) == axis.name()).collect(),
        }
    }

    /// The valves kept.
    fn valves(self) -> Vec<usize> {
        match self {
            Part::Whole => vec![0, 1, 2],
            Part::Axis(a) => vec![a as usize],
        }
    }
}

/// The kept rows and columns of `m`.
fn select(m: &DMatrix<f64>, rows: &[usize], cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
}

/// A part's plant and controller, restricted to its states and valves.
struct PartLoop {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: ControllerJacobians,
}

fn part_loop(lin: &Linearisation, c: &ControllerJacobians, part: Part) -> PartLoop {
    let keep = part.plant_states();
    let valves = part.valves();
    // a controller state that nothing reads (a filter of zero time
    // constant, recomputed before it is used) is left out: its own
    // eigenvalue is real, and in continuous time it is −1/dt
    let nc = c.g_c.nrows();
    let live: Vec<usize> = (0..nc)
        .filter(|&j| (0..3).any(|i| c.d_c[(i, j)] != 0.0) || (0..nc).any(|i| i != j && c.g_c[(i, j)] != 0.0))
        .collect();
    PartLoop {
        a: select(&lin.a, &keep, &keep),
        b: select(&lin.b, &keep, &valves),
        c: ControllerJacobians {
            d_y: select(&c.d_y, &valves, &keep),
            d_c: select(&c.d_c, &valves, &live),
            g_y: select(&c.g_y, &live, &keep),
            g_c: select(&c.g_c, &live, &live),
        },
    }
}

/// The closed loop [[P + Q d_y, Q d_c], [g_y, g_c]].
fn close(p: &DMatrix<f64>, q: &DMatrix<f64>, l: &PartLoop, g_y: &DMatrix<f64>, g_c: &DMatrix<f64>) -> DMatrix<f64> {
    let n = p.nrows();
    let nc = g_c.nrows();
    let mut m = DMatrix::zeros(n + nc, n + nc);
    m.view_mut((0, 0), (n, n)).copy_from(&(p + q * &l.c.d_y));
    m.view_mut((n, 0), (nc, n)).copy_from(g_y);
    m.view_mut((0, n), (n, nc)).copy_from(&(q * &l.c.d_c));
    m.view_mut((n, n), (nc, nc)).copy_from(g_c);
    m
}

/// The part's closed loop with the controller in continuous time.
pub fn continuous_matrix(lin: &Linearisation, part: Part) -> DMatrix<f64> {
    let l = part_loop(lin, &lin.continuous, part);
    let nc = l.c.g_c.nrows();
    let g_y = &l.c.g_y / CONTINUOUS_DT;
    let g_c = (&l.c.g_c - DMatrix::identity(nc, nc)) / CONTINUOUS_DT;
    close(&l.a, &l.b, &l, &g_y, &g_c)
}

/// The part's sampled closed loop over one period `dt`: the controller at
/// `dt` (`c`, from [`controller_jacobians`](super::controller_jacobians)) behind a zero-order hold, the
/// plant integrated exactly.
pub fn sampled_matrix(lin: &Linearisation, c: &ControllerJacobians, part: Part, dt: f64) -> DMatrix<f64> {
    let l = part_loop(lin, c, part);
    let n = l.a.nrows();
    let nu = l.b.ncols();
    // [Φ Γ; 0 1] = exp([A B; 0 0] T)
    let mut aug = DMatrix::zeros(n + nu, n + nu);
    aug.view_mut((0, 0), (n, n)).copy_from(&(&l.a * dt));
    aug.view_mut((0, n), (n, nu)).copy_from(&(&l.b * dt));
    let e = aug.exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma = e.view((0, n), (n, nu)).into_owned();
    close(&phi, &gamma, &l, &l.c.g_y, &l.c.g_c)
}

/// The part's loop over one control period of `steps` steps of `h`, as the
/// fixed-step scheme advances the linearised plant: each step the pilots'
/// exact lag and a backward-Euler step of the network with the joints'
/// motion held, then an RK4 step of the joints with the new pressures held;
/// the controller (`c`, at the period) behind a zero-order hold. (The
/// simulation's mechanical step holds the pose's geometry and bias forces at
/// the step's midpoint: on a linear plant that differs from RK4 only in how
/// the slow geometric and bias terms enter, by O(h²) of them.)
pub fn scheme_matrix(lin: &Linearisation, c: &ControllerJacobians, part: Part, h: f64, steps: u64) -> DMatrix<f64> {
    let l = part_loop(lin, c, part);
    let keep = part.plant_states();
    let n = keep.len();
    let nu = l.b.ncols();
    let mech: Vec<usize> = (0..n).filter(|&i| keep[i] < 6).collect();
    let pil: Vec<usize> = (0..n).filter(|&i| keep[i] >= PILOTS).collect();
    let hyd: Vec<usize> = (0..n).filter(|&i| keep[i] >= 6 && keep[i] < PILOTS).collect();
    // one step as a linear map of (z, u): z⁺ = S_z z + S_u u
    let id = |k: usize| DMatrix::<f64>::identity(k, k);
    let (nm, nh, np) = (mech.len(), hyd.len(), pil.len());
    // pilots: p⁺ = p + (src(x) − p)(1 − e^{−h/τ}), τ from the pilot row (−1/τ on its diagonal)
    let mut pilot_z = DMatrix::zeros(np, n);
    for (r, &i) in pil.iter().enumerate() {
        let inv_tau = -l.a[(i, i)];
        let k = 1.0 - (-h * inv_tau).exp();
        for j in 0..n {
            // the row's off-diagonal entries are src/τ
            let src = if j == i { 0.0 } else { l.a[(i, j)] / inv_tau };
            pilot_z[(r, j)] = src * k;
        }
        pilot_z[(r, i)] += 1.0 - k;
    }
    // network: (1 − h A_hh) x⁺ = x + h (A_hm y + A_hp p⁺ + B_h u)
    let a_hh = select(&l.a, &hyd, &hyd);
    let w = id(nh) - &a_hh * h;
    let w_inv = w
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(nh, nh, f64::NAN));
    let mut rhs_z = DMatrix::zeros(nh, n);
    for (r, &i) in hyd.iter().enumerate() {
        rhs_z[(r, i)] = 1.0;
        for &j in &mech {
            rhs_z[(r, j)] += h * l.a[(i, j)];
        }
    }
    let a_hp = select(&l.a, &hyd, &pil);
    rhs_z += &a_hp * &pilot_z * h;
    let x_z = &w_inv * rhs_z;
    let b_h = DMatrix::from_fn(nh, nu, |r, c| l.b[(hyd[r], c)]);
    let x_u = &w_inv * b_h * h;
    // joints: RK4 of ẏ = A_mm y + g, g = A_mh x⁺ + A_mp p⁺ held:
    // y⁺ = y + h P (A_mm y + g), P = 1 + hA/2 + h²A²/6 + h³A³/24
    let a_mm = select(&l.a, &mech, &mech);
    let ha = &a_mm * h;
    let p = id(nm) + &ha / 2.0 + &ha * &ha / 6.0 + &ha * &ha * &ha / 24.0;
    let hp = &p * h;
    let a_mh = select(&l.a, &mech, &hyd);
    let a_mp = select(&l.a, &mech, &pil);
    let g_z = &a_mh * &x_z + &a_mp * &pilot_z;
    let g_u = &a_mh * &x_u;
    let mut s_z = DMatrix::zeros(n, n);
    let mut s_u = DMatrix::zeros(n, nu);
    let mut y_z = DMatrix::zeros(nm, n);
    for (r, &i) in mech.iter().enumerate() {
        y_z[(r, i)] = 1.0;
    }
    let mech_z = &y_z + &hp * (&a_mm * &y_z + g_z);
    let mech_u = &hp * g_u;
    for (r, &i) in mech.iter().enumerate() {
        s_z.set_row(i, &mech_z.row(r));
        s_u.set_row(i, &mech_u.row(r));
    }
    for (r, &i) in hyd.iter().enumerate() {
        s_z.set_row(i, &x_z.row(r));
        s_u.set_row(i, &x_u.row(r));
    }
    for (r, &i) in pil.iter().enumerate() {
        s_z.set_row(i, &pilot_z.row(r));
    }
    // the control period: u held over `steps` steps
    let mut phi = id(n);
    let mut gamma = DMatrix::zeros(n, nu);
    for _ in 0..steps {
        gamma = &s_z * gamma + &s_u;
        phi = &s_z * phi;
    }
    close(&phi, &gamma, &l, &l.c.g_y, &l.c.g_c)
}
