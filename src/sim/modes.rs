//! The closed loop's linear modes at one instant of a run.
//!
//! The plant (joints, hydraulic network, CBV pilots) is linearised about its
//! state at that instant with the vessel frozen there, ż = A z + B u, by
//! central differences of its own right-hand side. The controller is
//! linearised at the period it runs at, by central differences of its own
//! update: u = D_y y + D_c c, c⁺ = G_y y + G_c c, with y = (q, q̇) what the
//! encoders read and c the loops' integrals and filters. From these come
//! three sets of eigenvalues:
//!
//! - **continuous**: the controller in continuous time, eig(A + B D_y S, …);
//! - **sampled**: the controller at period T behind a zero-order hold, the
//!   plant integrated exactly over the period (Φ = e^{AT}, Γ = ∫₀ᵀ e^{As} ds B);
//! - **scheme**: the map of one control period as the fixed-step scheme
//!   advances the linearised plant (the pilots' exact lag, backward Euler on
//!   the network with the joints' motion held, RK4 on the joints with the
//!   pressures held), which adds the scheme's own damping to the sampled
//!   loop's.
//!
//! An axis is analysed with the power unit's supply and return held (ideal
//! sources), the usual analysis of a valve-controlled actuator. Discrete
//! eigenvalues z are shown as s = ln z / T, so all three compare in
//! one plane: a frequency in Hz and a damping ratio ζ = −Re s / |s|. A mode
//! above the sampled loop's Nyquist frequency shows aliased there.

use super::{Rig, SimError, Simulation};
use crate::control::Measurements;
use crate::hydraulics::{Network, LUFF_NODES, N, QP, QR, SLEW_NODES, TELE_NODES};
use crate::model::{LUFF, SLEW};
use nalgebra::{Complex, DMatrix, DVector};
use thiserror::Error;

/// Plant states: q (3), q̇ (3), the network's states, the 3 pilot lines.
pub const PLANT_STATES: usize = 6 + N + 3;
const PILOTS: usize = 6 + N;

#[derive(Debug, Error)]
pub enum ModesError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("a controller rate must be positive and finite, not {0} Hz")]
    Rate(f64),
}

/// One eigenvalue of a closed loop.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LoopMode {
    /// s = σ + iω, 1/s (for a discrete loop, ln z / T).
    pub s_re: f64,
    pub s_im: f64,
    /// The damped frequency ω / 2π, Hz.
    pub frequency_hz: f64,
    /// ζ = −σ / |s| (1: real and stable; negative: growing).
    pub damping_ratio: f64,
    /// The part of the machine the mode lives in most: `slew`, `luff`,
    /// `telescope` or `power unit` (the largest share of its eigenvector's
    /// plant states, each scaled by its typical size).
    pub part: &'static str,
}

/// The three sets of modes at one instant.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ModeReport {
    pub t_s: f64,
    pub continuous: Vec<LoopMode>,
    /// The controller sampled at each period asked for: (rate Hz, modes).
    pub sampled: Vec<(f64, Vec<LoopMode>)>,
    /// As the rig's own step integrates its own control period:
    /// (step s, control rate Hz, modes).
    pub scheme: (f64, f64, Vec<LoopMode>),
}

/// The typical size of each plant state, for differencing and for weighing
/// an eigenvector: rad or m, rad/s or m/s, Pa, m³/s.
fn plant_scale(i: usize) -> f64 {
    match i {
        0..=5 => 1e-3,
        _ if i == 6 + QP || i == 6 + QR => 1e-4,
        _ => 1e5,
    }
}

/// Which part of the machine plant state `i` belongs to.
fn plant_part(i: usize) -> &'static str {
    let axis = |k: usize| match k {
        SLEW => "slew",
        LUFF => "luff",
        _ => "telescope",
    };
    match i {
        0..=2 => axis(i),
        3..=5 => axis(i - 3),
        _ if i >= PILOTS => {
            if i == PILOTS {
                "luff"
            } else {
                "telescope"
            }
        }
        _ => {
            let n = i - 6;
            if SLEW_NODES.contains(&n) {
                "slew"
            } else if LUFF_NODES.contains(&n) {
                "luff"
            } else if TELE_NODES.contains(&n) {
                "telescope"
            } else {
                "power unit"
            }
        }
    }
}

/// The plant's state as one vector (see [`PLANT_STATES`]).
pub fn plant_vector(sim: &Simulation) -> DVector<f64> {
    let mut z = DVector::zeros(PLANT_STATES);
    for k in 0..3 {
        z[k] = sim.mech.q[k];
        z[3 + k] = sim.mech.qd[k];
        z[PILOTS + k] = sim.net.pilots[k];
    }
    for i in 0..N {
        z[6 + i] = sim.net.x[i];
    }
    z
}

/// Puts [`plant_vector`]'s state into `sim`.
pub fn set_plant_vector(sim: &mut Simulation, z: &DVector<f64>) {
    for k in 0..3 {
        sim.mech.q[k] = z[k];
        sim.mech.qd[k] = z[3 + k];
        sim.net.pilots[k] = z[PILOTS + k];
    }
    for i in 0..N {
        sim.net.x[i] = z[6 + i];
    }
}

/// The plant's rate ż at state `z` with spool commands `u`, the vessel held
/// at its state now: the mechanics' accelerations, the network's f(x), the
/// pilots' lag.
fn plant_rate(scratch: &mut Simulation, z: &DVector<f64>, u: &[f64; 3]) -> Result<DVector<f64>, SimError> {
    set_plant_vector(scratch, z);
    let sim = &*scratch;
    let (q, qd) = (sim.mech.q, sim.mech.qd);
    let v = sim.vessel_state();
    let qdd = sim
        .joint_accel(&v, &q, &qd)
        .map_err(|e| sim.diverged(super::Divergence::Dynamics(e)))?;
    let (f, _) = sim.net.derivative(&sim.net.x, &sim.actuator_motion(&q, &qd), u);
    let sources = Network::pilot_sources(&sim.net.x);
    let taus = sim.net.pilot_taus_s();
    let mut r = DVector::zeros(PLANT_STATES);
    for k in 0..3 {
        r[k] = qd[k];
        r[3 + k] = qdd[k];
        r[PILOTS + k] = (sources[k] - sim.net.pilots[k]) / taus[k];
    }
    for i in 0..N {
        r[6 + i] = f[i];
    }
    Ok(r)
}

/// A, B of ż = A z + B u about the plant's state now and its spools, by
/// central differences (steps of 1e-4 of each state's typical size).
pub fn plant_jacobians(sim: &Simulation) -> Result<(DMatrix<f64>, DMatrix<f64>), SimError> {
    let mut scratch = sim.clone();
    let z0 = plant_vector(sim);
    let u0 = sim.spools();
    let mut a = DMatrix::zeros(PLANT_STATES, PLANT_STATES);
    for j in 0..PLANT_STATES {
        let h = 1e-4 * plant_scale(j);
        let (mut zp, mut zm) = (z0.clone(), z0.clone());
        zp[j] += h;
        zm[j] -= h;
        let d = (plant_rate(&mut scratch, &zp, &u0)? - plant_rate(&mut scratch, &zm, &u0)?) / (2.0 * h);
        a.set_column(j, &d);
    }
    let mut b = DMatrix::zeros(PLANT_STATES, 3);
    for j in 0..3 {
        let h = 1e-6;
        let (mut up, mut um) = (u0, u0);
        up[j] += h;
        um[j] -= h;
        let d = (plant_rate(&mut scratch, &z0, &up)? - plant_rate(&mut scratch, &z0, &um)?) / (2.0 * h);
        b.set_column(j, &d);
    }
    Ok((a, b))
}

/// The controller linearised at one period T: u = d_y z + d_c c and
/// c⁺ = g_y z + g_c c, with z the plant state (what the sensors read of it).
#[derive(Debug, Clone)]
pub struct ControllerJacobians {
    pub d_y: DMatrix<f64>,
    pub d_c: DMatrix<f64>,
    pub g_y: DMatrix<f64>,
    pub g_c: DMatrix<f64>,
}

/// What the sensors give the controller at plant state `z` (the encoders,
/// the port transmitters, the load cell reading the bumper's force there).
fn measurements_at(rig: &Rig, base: &Measurements, z: &DVector<f64>) -> Measurements {
    let mut scratch = rig.plant.clone();
    set_plant_vector(&mut scratch, z);
    let mut m = *base;
    m.q = scratch.mech.q;
    m.qd = scratch.mech.qd;
    m.load_pressure_pa = scratch.load_pressures_pa();
    let force = scratch.contact(&scratch.vessel_state(), &m.q, &m.qd).force_n;
    m.contact_force_n = force.max(0.0);
    m.landed = force > 0.0;
    m
}

/// One controller update of period `dt` from loop states `c` at plant
/// state `y`: the valve signals and the next loop states.
fn controller_map(
    rig: &Rig,
    base: &Measurements,
    y: &DVector<f64>,
    c: &[f64],
    dt: f64,
) -> (DVector<f64>, DVector<f64>) {
    let mut ctl = rig.controller.clone();
    ctl.set_loop_states(c);
    let m = measurements_at(rig, base, y);
    let scene = &rig.plant.scene;
    let u = ctl.update_with_dt(&m, &scene.model, &scene.actuators, dt);
    (DVector::from_column_slice(&u), DVector::from_vec(ctl.loop_states()))
}

/// The controller's Jacobians at period `dt`, by central differences.
pub fn controller_jacobians(rig: &Rig, dt: f64) -> ControllerJacobians {
    let base = rig
        .sensors
        .clone()
        .read(&rig.plant, &rig.faults, rig.safety.params())
        .measurements;
    let y0 = plant_vector(&rig.plant);
    let ny = y0.len();
    let c0 = rig.controller.loop_states();
    let nc = c0.len();
    let mut jac = ControllerJacobians {
        d_y: DMatrix::zeros(3, ny),
        d_c: DMatrix::zeros(3, nc),
        g_y: DMatrix::zeros(nc, ny),
        g_c: DMatrix::zeros(nc, nc),
    };
    for j in 0..ny + nc {
        let (mut yp, mut ym, mut cp, mut cm) = (y0.clone(), y0.clone(), c0.clone(), c0.clone());
        let h = if j < ny {
            let h = 1e-4 * plant_scale(j);
            yp[j] += h;
            ym[j] -= h;
            h
        } else {
            let h = 1e-6 * c0[j - ny].abs().max(1e-3);
            cp[j - ny] += h;
            cm[j - ny] -= h;
            h
        };
        let (up, np) = controller_map(rig, &base, &yp, &cp, dt);
        let (um, nm) = controller_map(rig, &base, &ym, &cm, dt);
        let du = (up - um) / (2.0 * h);
        let dn = (np - nm) / (2.0 * h);
        if j < ny {
            jac.d_y.set_column(j, &du);
            jac.g_y.set_column(j, &dn);
        } else {
            jac.d_c.set_column(j - ny, &du);
            jac.g_c.set_column(j - ny, &dn);
        }
    }
    jac
}

/// The linearised loop at one instant: the plant's A, B and the controller
/// at a vanishing period (continuous) and at each period asked for.
#[derive(Debug, Clone)]
pub struct Linearisation {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    /// The controller at a vanishing period: rates are (c⁺ − c) / CONTINUOUS_DT.
    pub continuous: ControllerJacobians,
}

/// The period at which the controller stands for its continuous self, s.
const CONTINUOUS_DT: f64 = 1e-7;

/// Which part of the loop to analyse: one axis with the power unit's
/// pressures held (its supply and return as ideal sources, the usual
/// analysis of a valve-controlled actuator), or the whole machine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Part {
    Axis(crate::control::Axis),
    Whole,
}

impl Part {
    /// The plant states kept, in [`plant_vector`]'s order.
    pub fn plant_states(self) -> Vec<usize> {
        use crate::control::Axis;
        match self {
            Part::Whole => (0..PLANT_STATES).collect(),
            Part::Axis(axis) => {
                let k = axis as usize;
                let mut v = vec![k, 3 + k];
                match axis {
                    Axis::Slew => v.extend(SLEW_NODES.iter().map(|i| 6 + i)),
                    Axis::Luff => {
                        v.extend(LUFF_NODES.iter().map(|i| 6 + i));
                        v.push(PILOTS);
                    }
                    Axis::Telescope => {
                        v.extend(TELE_NODES.iter().map(|i| 6 + i));
                        v.extend([PILOTS + 1, PILOTS + 2]);
                    }
                }
                v
            }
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

/// Linearises the loop at the rig's instant.
pub fn linearise(rig: &Rig) -> Result<Linearisation, SimError> {
    let (a, b) = plant_jacobians(&rig.plant)?;
    Ok(Linearisation {
        a,
        b,
        continuous: controller_jacobians(rig, CONTINUOUS_DT),
    })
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
    let all_c: Vec<usize> = (0..nc)
        .filter(|&j| (0..3).any(|i| c.d_c[(i, j)] != 0.0) || (0..nc).any(|i| i != j && c.g_c[(i, j)] != 0.0))
        .collect();
    PartLoop {
        a: select(&lin.a, &keep, &keep),
        b: select(&lin.b, &keep, &valves),
        c: ControllerJacobians {
            d_y: select(&c.d_y, &valves, &keep),
            d_c: select(&c.d_c, &valves, &all_c),
            g_y: select(&c.g_y, &all_c, &keep),
            g_c: select(&c.g_c, &all_c, &all_c),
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
/// `dt` (`c`, from [`controller_jacobians`]) behind a zero-order hold, the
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
/// the controller (`c`, at the period) behind a zero-order hold.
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
    let sel = |rows: &[usize], cols: &[usize], m: &DMatrix<f64>| select(m, rows, cols);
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
    let a_hh = sel(&hyd, &hyd, &l.a);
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
    let a_hp = sel(&hyd, &pil, &l.a);
    rhs_z += &a_hp * &pilot_z * h;
    let x_z = &w_inv * rhs_z;
    let b_h = DMatrix::from_fn(nh, nu, |r, c| l.b[(hyd[r], c)]);
    let x_u = &w_inv * b_h * h;
    // joints: RK4 of ẏ = A_mm y + g, g = A_mh x⁺ + A_mp p⁺ held:
    // y⁺ = y + h P (A_mm y + g), P = 1 + hA/2 + h²A²/6 + h³A³/24
    let a_mm = sel(&mech, &mech, &l.a);
    let ha = &a_mm * h;
    let p = id(nm) + &ha / 2.0 + &ha * &ha / 6.0 + &ha * &ha * &ha / 24.0;
    let hp = &p * h;
    let a_mh = sel(&mech, &hyd, &l.a);
    let a_mp = sel(&mech, &pil, &l.a);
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

/// The eigenvector of `m` for eigenvalue `lambda` (a few steps of inverse
/// iteration), weighed into the part of the machine it lives in most.
fn part_of(m: &DMatrix<f64>, keep: &[usize], lambda: Complex<f64>) -> &'static str {
    let n = m.nrows();
    let shift = lambda + Complex::new(1e-9, 1e-9) * lambda.norm().max(1e-9);
    let a: DMatrix<Complex<f64>> = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(m[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) }
    });
    let lu = a.lu();
    let mut v = DVector::from_element(n, Complex::new(1.0, 0.0));
    for _ in 0..3 {
        match lu.solve(&v) {
            Some(x) => {
                let norm = x.norm();
                if !(norm > 0.0 && norm.is_finite()) {
                    return "?";
                }
                v = x / Complex::new(norm, 0.0);
            }
            None => return "?",
        }
    }
    let mut shares: Vec<(&'static str, f64)> = Vec::new();
    // (the controller's states, of mixed units, are left out of the weighing)
    for i in 0..keep.len() {
        let (part, scale) = (plant_part(keep[i]), plant_scale(keep[i]));
        let w = (v[i].norm() / scale).powi(2);
        match shares.iter_mut().find(|(p, _)| *p == part) {
            Some((_, s)) => *s += w,
            None => shares.push((part, w)),
        }
    }
    shares
        .into_iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or("?", |(p, _)| p)
}

/// The eigenvalues of `m` after balancing it (a diagonal similarity by
/// powers of two, as LAPACK's gebal: rows and columns of each state brought
/// to comparable norms). The loop's states span pascals, metres and newtons,
/// twelve decades; unbalanced, the eigenvalue solver's error on the slow
/// modes grows with the largest entry.
fn eigenvalues(m: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut b = m.clone();
    let n = b.nrows();
    let mut changed = true;
    let mut sweeps = 0;
    while changed && sweeps < 100 {
        changed = false;
        sweeps += 1;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| b[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| b[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if (cc + rr) < 0.95 * (c + r) {
                changed = true;
                for k in 0..n {
                    b[(i, k)] /= f;
                    b[(k, i)] *= f;
                }
            }
        }
    }
    b.complex_eigenvalues().iter().copied().collect()
}

fn mode(s: Complex<f64>, part: &'static str) -> LoopMode {
    LoopMode {
        s_re: s.re,
        s_im: s.im,
        frequency_hz: s.im.abs() / std::f64::consts::TAU,
        damping_ratio: if s.norm() > 0.0 { -s.re / s.norm() } else { 0.0 },
        part,
    }
}

/// The oscillatory modes (one of each conjugate pair) of a continuous
/// closed-loop matrix, lowest frequency first.
pub fn continuous_modes(m: &DMatrix<f64>, part: Part) -> Vec<LoopMode> {
    let keep = part.plant_states();
    let mut out: Vec<LoopMode> = eigenvalues(m)
        .iter()
        .filter(|s| s.im > 1e-9 * s.norm())
        .map(|s| mode(*s, part_of(m, &keep, *s)))
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out
}

/// The oscillatory modes of a discrete map over `dt`, as s = ln z / dt
/// (z on the negative real axis is a mode at the Nyquist frequency; z ≈ 0,
/// a mode far faster than the period, is left out).
pub fn discrete_modes(m: &DMatrix<f64>, part: Part, dt: f64) -> Vec<LoopMode> {
    let keep = part.plant_states();
    let mut out: Vec<LoopMode> = eigenvalues(m)
        .iter()
        .filter(|z| z.norm() > 1e-9 && (z.im > 1e-9 * z.norm() || (z.im == 0.0 && z.re < 0.0)))
        .map(|z| mode(z.ln() / dt, part_of(m, &keep, *z)))
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out
}

/// All three sets for `part` at the rig's instant: continuous, sampled at
/// each of `rates_hz` with the plant exact, and as the rig's own step and
/// control period advance the linearised plant.
pub fn report(rig: &Rig, part: Part, rates_hz: &[f64]) -> Result<ModeReport, ModesError> {
    if let Some(r) = rates_hz.iter().find(|r| !(**r > 0.0 && r.is_finite())) {
        return Err(ModesError::Rate(*r));
    }
    let lin = linearise(rig)?;
    let continuous = continuous_modes(&continuous_matrix(&lin, part), part);
    let mut sampled = Vec::new();
    for &r in rates_hz {
        let dt = 1.0 / r;
        let c = controller_jacobians(rig, dt);
        sampled.push((r, discrete_modes(&sampled_matrix(&lin, &c, part, dt), part, dt)));
    }
    let period = rig.control_period_s();
    let h = rig.plant.options.dt_s;
    let c = controller_jacobians(rig, period);
    let scheme = discrete_modes(&scheme_matrix(&lin, &c, part, h, rig.control_every), part, period);
    Ok(ModeReport {
        // the instant as steps × step (the plant's own clock sums its steps)
        t_s: rig.steps as f64 * h,
        continuous,
        sampled,
        scheme: (h, 1.0 / period, scheme),
    })
}

/// The plant states' names, in [`plant_vector`]'s order.
pub fn plant_state_name(i: usize) -> String {
    const AXES: [&str; 3] = ["slew", "luff", "telescope"];
    match i {
        0..=2 => format!("{} position", AXES[i]),
        3..=5 => format!("{} rate", AXES[i - 3]),
        _ if i >= PILOTS => ["luff CBV A pilot", "telescope CBV A pilot", "telescope CBV B pilot"][i - PILOTS].into(),
        _ => crate::hydraulics::node_name(i - 6).into(),
    }
}
