//! The loop linearised at one instant: the plant's A and B by central
//! differences of its own right-hand side, the controller's Jacobians by
//! central differences of its own update.

use super::super::{Rig, SimError, Simulation};
use crate::model::DOF_NAMES;
use crate::plant::control::Measurements;
use crate::plant::hydraulics::{node_circuit, Network, N, QP, QR};
use nalgebra::{DMatrix, DVector};

/// Plant states: q (3), q̇ (3), the network's states, the 3 pilot lines.
pub const PLANT_STATES: usize = 6 + N + 3;
pub(super) const PILOTS: usize = 6 + N;

/// The typical size of each plant state, for differencing and for weighing
/// an eigenvector: rad or m, rad/s or m/s, Pa, m³/s.
pub(super) fn plant_scale(i: usize) -> f64 {
    match i {
        0..=5 => 1e-3,
        _ if i == 6 + QP || i == 6 + QR => 1e-4,
        _ => 1e5,
    }
}

/// Which part of the machine plant state `i` belongs to: an axis (its
/// joint, its circuit's nodes, its CBV pilots) or the power unit.
pub(super) fn plant_part(i: usize) -> &'static str {
    match i {
        0..=5 => DOF_NAMES[i % 3],
        _ if i == PILOTS => "luff",
        _ if i > PILOTS => "telescope",
        _ => match node_circuit(i - 6) {
            "pump" | "accumulator" => "power unit",
            circuit => circuit,
        },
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
        .map_err(|e| sim.diverged(super::super::Divergence::Dynamics(e)))?;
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
/// the port transmitters, the load cell reading the bumper's force there),
/// `scratch` a copy of the plant that takes the state.
fn measurements_at(scratch: &mut Simulation, base: &Measurements, z: &DVector<f64>) -> Measurements {
    set_plant_vector(scratch, z);
    let mut m = *base;
    m.q = scratch.mech.q;
    m.qd = scratch.mech.qd;
    m.geometry = scratch.geometry_at(&m.q);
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
    scratch: &mut Simulation,
    base: &Measurements,
    y: &DVector<f64>,
    c: &[f64],
    dt: f64,
) -> (DVector<f64>, DVector<f64>) {
    let mut ctl = rig.controller.clone();
    ctl.set_loop_states(c);
    let m = measurements_at(scratch, base, y);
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
    let mut scratch = rig.plant.clone();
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
        let (up, np) = controller_map(rig, &mut scratch, &base, &yp, &cp, dt);
        let (um, nm) = controller_map(rig, &mut scratch, &base, &ym, &cm, dt);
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
pub(super) const CONTINUOUS_DT: f64 = 1e-7;

/// Linearises the loop at the rig's instant.
pub fn linearise(rig: &Rig) -> Result<Linearisation, SimError> {
    let (a, b) = plant_jacobians(&rig.plant)?;
    Ok(Linearisation {
        a,
        b,
        continuous: controller_jacobians(rig, CONTINUOUS_DT),
    })
}

/// The plant states' names, in [`plant_vector`]'s order.
pub fn plant_state_name(i: usize) -> String {
    match i {
        0..=2 => format!("{} position", DOF_NAMES[i]),
        3..=5 => format!("{} rate", DOF_NAMES[i - 3]),
        _ if i >= PILOTS => ["luff CBV A pilot", "telescope CBV A pilot", "telescope CBV B pilot"][i - PILOTS].into(),
        _ => crate::plant::hydraulics::node_name(i - 6).into(),
    }
}
