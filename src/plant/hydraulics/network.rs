//! The three circuits on one power unit (model equations §6), as a network of pressure nodes
//! joined by flow elements, advanced by a backward-Euler step.
//!
//! Each pressure node obeys ṗ = β_eff/V · (Σ Q_in − V̇); each pipe adds a flow
//! state I Q̇ = Δp − loss(Q). Every element "stamps" its flow and the flow's
//! analytic partial derivatives into the network Jacobian, as circuit
//! simulators do; each step solves its implicit equations by damped Newton
//! iterations on (1 − h J) Δx = −G(x), block by block (`solve.rs`) —
//! L-stable, so the stiff nodes (small volumes behind big orifices,
//! eigenvalues to −10⁶ s⁻¹) never limit the step. Valve openings that
//! depend on slow states (spool commands, the CBV pilots' first-order lag) are
//! held over the step.

use super::{Accumulator, Cbv, Cylinder, Dcv, Motor, Orifice, Pcv, Pipe, Pump, ReliefValve};
use nalgebra::{SMatrix, SVector};

#[path = "newton.rs"]
mod newton;
pub use newton::SolverSettings;
#[path = "nodes.rs"]
mod nodes;
#[path = "stamps.rs"]
mod stamps;
pub use nodes::*;
use stamps::{scale_row, Stamps};

pub type State = SVector<f64, N>;
pub(super) type Jac = SMatrix<f64, N, N>;

/// Where a flow goes: a node of the network or the tank.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
enum Port {
    Node(usize),
    Tank,
}
use Port::{Node, Tank};

/// The slew circuit: PCV, DCV, cross-port reliefs, motor.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SlewCircuit {
    pub pcv: Pcv,
    pub dcv: Dcv,
    pub relief: ReliefValve,
    pub motor: Motor,
    pub node_volume_m3: f64,
    pub hose_volume_m3: f64,
}

/// A cylinder circuit (luff or telescope): PCV, DCV, hoses, CBV(s), inlet
/// orifices, piston-side relief, cylinder.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct CylinderCircuit {
    pub pcv: Pcv,
    pub dcv: Dcv,
    pub cbv_a: Option<Cbv>,
    pub cbv_b: Option<Cbv>,
    pub inlet: Orifice,
    pub relief: ReliefValve,
    pub cylinder: Cylinder,
    pub node_volume_m3: f64,
    pub hose_volume_m3: f64,
}

/// Fluid and power unit.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct PowerUnit {
    pub pump: Pump,
    pub pressure_pipe: Pipe,
    pub return_pipe: Pipe,
    pub tank_pa: f64,
    pub bulk_modulus_pa: f64,
    pub cavitation_knee_pa: f64,
    /// The emergency accumulator at the valve end of the pressure line.
    pub accumulator: Accumulator,
}

/// Failures of hydraulic components an instructor can inject (physical
/// effects, not outcomes).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct HydraulicFaults {
    /// The pump's motor has stopped: no delivery, and its outlet check valve
    /// keeps the line from draining back through the pump.
    pub pump_tripped: bool,
    /// A relief valve's poppet is stuck off its seat (open at any pressure):
    /// slew (its A→B cross-port valve), luff, telescope (piston side).
    pub relief_stuck_open: [bool; 3],
}

/// Actuator motion the hydraulics sees over a step: motor speed (rad/s),
/// cylinder strokes (m from fully retracted) and their speeds (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ActuatorMotion {
    pub motor_speed_rad_s: f64,
    pub luff_stroke_m: f64,
    pub luff_speed_m_s: f64,
    pub tele_stroke_m: f64,
    pub tele_speed_m_s: f64,
}

/// The whole hydraulic system and its state.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Network {
    pub power: PowerUnit,
    pub slew: SlewCircuit,
    pub luff: CylinderCircuit,
    pub tele: CylinderCircuit,
    /// Pressures (Pa, absolute) and pipe flows (m³/s).
    pub x: State,
    /// Lagged pilot pressures (Pa, absolute): luff CBV A, telescope CBV A, B.
    pub pilots: [f64; 3],
    /// Newton iterations taken so far, and steps that hit the iteration cap.
    pub newton_iterations: u64,
    pub unconverged_steps: u64,
    /// Steps whose Newton iteration did not converge at the full step and
    /// were cut into substeps (see `SolverSettings::max_substep_depth`).
    pub substepped_steps: u64,
    pub solver: SolverSettings,
    pub faults: HydraulicFaults,
    /// The accumulator's isolating valve (normally closed, a solenoid the
    /// control system opens when it sees the pump stop and closes once the
    /// pump has recharged it): closed, the accumulator is cut off from the
    /// line, so normal work is not changed by it.
    pub accumulator_valve_open: bool,
    /// The last step's change of state, the next step's predictor (Newton
    /// starts from x + Δx of the last step: the states move smoothly from
    /// step to step, so it starts closer to the answer than x itself).
    #[serde(default = "zero_state")]
    pub last_increment: State,
    /// The change of state of the step before, where both steps were
    /// smooth: the predictor is then the quadratic through the last three
    /// states, x + 2Δx − Δx₋₁ (measured: 1.12 iterations a step in
    /// `amc-loaded` where the linear one takes 1.24; a cubic, 1.21, is
    /// worse, the states' round-off amplified).
    #[serde(default)]
    pub prev_increment: Option<State>,
    /// The factorised W = 1 − h J of the last step that formed one, and its
    /// h: the next steps' chord iterations solve with it. Part of the state,
    /// so that a run restored from a checkpoint goes on with the same bits.
    #[serde(default)]
    pub(super) chord: Option<Box<Chord>>,
    /// Each pilot line's lag factor 1 − e^(−h/τ) over a step, with the h and
    /// τs it is for: derived from them alone, so not part of the state.
    #[serde(skip)]
    pub(super) pilot_lag: Option<PilotLag>,
}

/// The pilot lines' lag factors over a step of `h` with time constants `taus`.
#[derive(Debug, Clone, Copy)]
pub(super) struct PilotLag {
    pub h: f64,
    pub taus: [f64; 3],
    pub factors: [f64; 3],
}

/// A kept Newton matrix: W's factors and the step h it was formed for.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Chord {
    pub(super) h: f64,
    pub(super) factors: super::solve::Factors,
}

/// The predictor is used after a step that converged in at most this many
/// Newton iterations.
const PREDICT_AFTER_ITERATIONS: u64 = 2;

fn zero_state() -> State {
    State::zeros()
}

#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum HydraulicError {
    #[error("the hydraulic step matrix is singular")]
    Singular,
    #[error("a hydraulic state became non-finite")]
    NonFinite,
}

/// What the node equations hold over a step, from the actuators' motion:
/// each node's volume at the strokes (m³) and its rate V̇ (m³/s).
pub(super) struct Displacement {
    vol: [f64; N],
    vd: State,
}

impl Network {
    /// The node volumes and their rates with the actuators moving as `m`.
    pub(super) fn displacement(&self, m: &ActuatorMotion) -> Displacement {
        Displacement {
            vol: self.volumes(m),
            vd: self.volume_rates(m),
        }
    }

    /// Node volumes (m³) at the current strokes.
    pub fn volumes(&self, m: &ActuatorMotion) -> [f64; N] {
        let mut v = [f64::NAN; N];
        v[P1] = self.power.pressure_pipe.volume_m3() / 2.0;
        v[P2] = v[P1];
        v[R] = self.power.return_pipe.volume_m3() / 2.0;
        v[ACC] = self.power.accumulator.port_volume_m3;
        let [sn, sa, sb] = SLEW_NODES;
        v[sn] = self.slew.node_volume_m3;
        v[sa] = self.slew.hose_volume_m3;
        v[sb] = self.slew.hose_volume_m3;
        for (c, idx, stroke) in [
            (&self.luff, LUFF_NODES, m.luff_stroke_m),
            (&self.tele, TELE_NODES, m.tele_stroke_m),
        ] {
            let (va, vb) = c.cylinder.volumes_m3(stroke);
            v[idx[0]] = c.node_volume_m3;
            v[idx[1]] = c.hose_volume_m3;
            v[idx[2]] = va;
            v[idx[3]] = c.hose_volume_m3;
            v[idx[4]] = vb;
        }
        v
    }

    /// Volume rates V̇ of each node (m³/s): the actuators' displacement flows.
    fn volume_rates(&self, m: &ActuatorMotion) -> State {
        let mut vd = State::zeros();
        let q_motor = self.slew.motor.flow(m.motor_speed_rad_s);
        vd[SLEW_NODES[1]] = q_motor;
        vd[SLEW_NODES[2]] = -q_motor;
        for (c, idx, speed) in [
            (&self.luff, LUFF_NODES, m.luff_speed_m_s),
            (&self.tele, TELE_NODES, m.tele_speed_m_s),
        ] {
            vd[idx[2]] = c.cylinder.piston_area_m2 * speed;
            vd[idx[4]] = -c.cylinder.annulus_area_m2 * speed;
        }
        vd
    }

    /// Net flow into every node (the ΣQ_in of each node equation, before V̇),
    /// and its partial derivatives added into `jac` where given (which must be
    /// zero); for flow states, the pipe law. Every element's slopes are analytic (the
    /// tests compare them with central differences of the flows).
    #[inline(always)]
    fn stamps<'a>(&self, x: &State, u: &[f64; 3], jac: Option<&'a mut Jac>) -> Stamps<'a> {
        debug_assert!(
            jac.as_deref().is_none_or(|j| j.iter().all(|v| *v == 0.0)),
            "the stamps add into a zeroed Jacobian"
        );
        let mut s = Stamps {
            net: State::zeros(),
            jac,
        };
        let pw = &self.power;
        let t = pw.tank_pa;
        // pump into the pump end of the pressure pipe, leakage back to tank
        if !self.faults.pump_tripped {
            let (q, d) = pw.pump.net_flow_and_slope(x[P1] - t);
            s.flow(Tank, Node(P1), q, &[(P1, d)]);
        }
        // the accumulator on the valve end of the pressure line
        let acc = pw
            .accumulator
            .flow_to_line_and_slope(x[ACC], x[P2], self.accumulator_valve_open);
        s.drop_flow(Node(ACC), Node(P2), (ACC, P2), acc);
        // pipe flows as flows between their end volumes
        s.flow(Node(P1), Node(P2), x[QP], &[(QP, 1.0)]);
        s.flow(Node(R), Tank, x[QR], &[(QR, 1.0)]);
        // slew circuit
        let [sn, sa, sb] = SLEW_NODES;
        self.stamp_supply(&mut s, x, &self.slew.pcv, &self.slew.dcv, u[0], sn, sa, sb);
        let relief = self.slew.relief;
        let stuck = self.faults.relief_stuck_open;
        let slew_ab = stuck_open(relief, stuck[0]);
        s.drop_flow(Node(sa), Node(sb), (sa, sb), slew_ab.flow_and_slope(x[sa] - x[sb]));
        s.drop_flow(Node(sb), Node(sa), (sb, sa), relief.flow_and_slope(x[sb] - x[sa]));
        let leak = self.slew.motor.leakage_m3_s_pa;
        s.drop_flow(Node(sa), Node(sb), (sa, sb), (leak * (x[sa] - x[sb]), leak));
        // cylinder circuits
        for (k, (c, idx, u)) in [(&self.luff, LUFF_NODES, u[1]), (&self.tele, TELE_NODES, u[2])]
            .into_iter()
            .enumerate()
        {
            let [n, la, ca, lb, cb] = idx;
            self.stamp_supply(&mut s, x, &c.pcv, &c.dcv, u, n, la, lb);
            let (pilot_a, pilot_b) = if k == 0 {
                (self.pilots[0], 0.0)
            } else {
                (self.pilots[1], self.pilots[2])
            };
            for (line, chamber, cbv, pilot) in [(la, ca, c.cbv_a, pilot_a), (lb, cb, c.cbv_b, pilot_b)] {
                let inlet = c.inlet;
                let dp = x[line] - x[chamber];
                let flow = match cbv {
                    Some(cbv) => {
                        // the CBV in series with the inlet orifice: K(Δp) √Δp
                        let opening = cbv.pilot_opening(pilot - t);
                        let (kc, dkc) = cbv.coefficient_and_slope(opening, dp);
                        let (k, dk) = super::valves::series_and_slope(kc, inlet.k);
                        let (g, dg) = super::valves::signed_root_and_slope(dp, inlet.laminar_dp_pa);
                        (k * g, dk * dkc * g + k * dg)
                    }
                    None => inlet.flow_and_slope(1.0, dp),
                };
                s.drop_flow(Node(line), Node(chamber), (line, chamber), flow);
            }
            let relief = stuck_open(c.relief, stuck[k + 1]);
            s.drop_flow(Node(ca), Node(R), (ca, R), relief.flow_and_slope(x[ca] - x[R]));
        }
        s
    }

    /// PCV from the pressure line to the node, and the DCV's four orifices.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn stamp_supply(&self, s: &mut Stamps, x: &State, pcv: &Pcv, dcv: &Dcv, u: f64, n: usize, a: usize, b: usize) {
        // the PCV senses the higher load port: ξ(x_n − max(x_a, x_b))
        let load = if x[a] >= x[b] { a } else { b };
        let (xi, dxi) = pcv.opening_and_slope(x[n] - x[load]);
        let (q, dq) = pcv.orifice.flow_and_slope(1.0, x[P2] - x[n]);
        s.flow(
            Node(P2),
            Node(n),
            xi * q,
            &[(P2, xi * dq), (n, q * dxi - xi * dq), (load, -q * dxi)],
        );
        let (plus, minus) = dcv.openings(u);
        let o = dcv.orifice;
        if plus > 0.0 {
            s.drop_flow(Node(n), Node(a), (n, a), o.flow_and_slope(plus, x[n] - x[a]));
            s.drop_flow(Node(b), Node(R), (b, R), o.flow_and_slope(plus, x[b] - x[R]));
        }
        if minus > 0.0 {
            s.drop_flow(Node(n), Node(b), (n, b), o.flow_and_slope(minus, x[n] - x[b]));
            s.drop_flow(Node(a), Node(R), (a, R), o.flow_and_slope(minus, x[a] - x[R]));
        }
    }

    /// The state derivative f(x) and its Jacobian.
    pub fn derivative(&self, x: &State, m: &ActuatorMotion, u: &[f64; 3]) -> (State, SMatrix<f64, N, N>) {
        let mut jac = Jac::zeros();
        let f = self.evaluate(x, &self.displacement(m), u, Some(&mut jac));
        (f, jac)
    }

    /// The state derivative f(x) with the actuators' displacement `d`, and its
    /// Jacobian into `jac` where given (zero on entry).
    fn evaluate(&self, x: &State, d: &Displacement, u: &[f64; 3], jac: Option<&mut Jac>) -> State {
        // two copies: without a Jacobian, every slope is dead code the
        // compiler drops (a chord iteration's residuals need none)
        match jac {
            None => self.evaluate_inlined(x, d, u, None),
            Some(jac) => self.evaluate_inlined(x, d, u, Some(jac)),
        }
    }

    #[inline(always)]
    fn evaluate_inlined(&self, x: &State, d: &Displacement, u: &[f64; 3], jac: Option<&mut Jac>) -> State {
        // the node rows of the Jacobian are the stamps' rows scaled in place
        // (the pipe rows, which no element stamps, are set below)
        let mut s = self.stamps(x, u, jac);
        let (vol, vd) = (&d.vol, &d.vd);
        let mut f = State::zeros();
        let (beta, knee) = (self.power.bulk_modulus_pa, self.power.cavitation_knee_pa);
        for i in 0..N {
            if i == QP || i == QR {
                continue;
            }
            let inflow = s.net[i] - vd[i];
            if i == ACC {
                if inflow == 0.0 && s.jac.is_none() {
                    // cut off by its closed valve: no change, whatever its
                    // gas spring (its stiffness is positive and finite, so
                    // the product would be this same zero)
                    f[i] = inflow;
                    continue;
                }
                // the gas spring: dp/dt = (dp/dV_oil) · Q_in
                let acc = &self.power.accumulator;
                let g = acc.stiffness_pa_m3(x[i], beta);
                f[i] = g * inflow;
                if let Some(jac) = s.jac.as_deref_mut() {
                    scale_row(jac, i, g);
                    jac[(i, i)] += acc.stiffness_slope_per_m3(x[i], beta) * inflow;
                }
                continue;
            }
            // A draining volume near zero pressure loses its stiffness (released
            // air, vapour): the pressure cannot pass below zero.
            let beta_eff = if inflow < 0.0 && x[i] < knee {
                beta * x[i].max(0.0) / knee
            } else {
                beta
            };
            let g = beta_eff / vol[i];
            f[i] = g * inflow;
            if let Some(jac) = s.jac.as_deref_mut() {
                scale_row(jac, i, g);
                // below the knee the stiffness itself depends on the pressure:
                // ∂f/∂p = g ∂inflow/∂p + (β / (knee V)) inflow
                if inflow < 0.0 && x[i] > 0.0 && x[i] < knee {
                    jac[(i, i)] += beta / (knee * vol[i]) * inflow;
                }
            }
        }
        let pw = &self.power;
        for (qi, a, b, pipe) in [
            (QP, Some(P1), Some(P2), &pw.pressure_pipe),
            (QR, Some(R), None, &pw.return_pipe),
        ] {
            let inertance = pipe.inertance();
            let pa = a.map_or(pw.tank_pa, |i| x[i]);
            let pb = b.map_or(pw.tank_pa, |i| x[i]);
            // the loss and its slope share the friction factor's powers and logarithm
            let (loss, slope) = pipe.friction_loss_and_slope(x[qi]);
            f[qi] = (pa - pb - loss) / inertance;
            let Some(jac) = s.jac.as_deref_mut() else {
                continue;
            };
            if let Some(a) = a {
                jac[(qi, a)] = 1.0 / inertance;
            }
            if let Some(b) = b {
                jac[(qi, b)] = -1.0 / inertance;
            }
            jac[(qi, qi)] = -slope / inertance;
        }
        f
    }

    /// The pressures the three pilot lines lag behind (Pa): each CBV's pilot
    /// is the opposite line (luff CBV A, telescope CBV A, telescope CBV B).
    pub fn pilot_sources(x: &State) -> [f64; 3] {
        [x[LUFF_NODES[3]], x[TELE_NODES[3]], x[TELE_NODES[1]]]
    }

    /// The pilot lines' time constants, s (1 s where there is no such CBV:
    /// its pilot then drives nothing).
    pub fn pilot_taus_s(&self) -> [f64; 3] {
        [
            self.luff.cbv_a.map_or(1.0, |c| c.pilot_tau_s),
            self.tele.cbv_a.map_or(1.0, |c| c.pilot_tau_s),
            self.tele.cbv_b.map_or(1.0, |c| c.pilot_tau_s),
        ]
    }

    /// Net flow into each node (m³/s) at the current state, before V̇ — for
    /// volume-balance checks.
    pub fn node_inflows(&self, u: &[f64; 3]) -> State {
        self.stamps(&self.x, u, None).net
    }

    /// Pump delivery into the pressure line at the current state, m³/s.
    pub fn pump_flow(&self) -> f64 {
        if self.faults.pump_tripped {
            return 0.0;
        }
        self.power.pump.net_flow(self.x[P1] - self.power.tank_pa)
    }

    /// Net flow from the accumulator into the pressure line, m³/s.
    pub fn accumulator_flow(&self) -> f64 {
        self.power
            .accumulator
            .flow_to_line_m3_s(self.x[ACC], self.x[P2], self.accumulator_valve_open)
    }

    /// Relief valve flows, m³/s: slew (either way), luff, telescope.
    pub fn relief_flows(&self) -> [f64; 3] {
        let [_, sa, sb] = SLEW_NODES;
        let stuck = self.faults.relief_stuck_open;
        let dp_ab = self.x[sa] - self.x[sb];
        [
            stuck_open(self.slew.relief, stuck[0]).flow(dp_ab) + self.slew.relief.flow(-dp_ab),
            stuck_open(self.luff.relief, stuck[1]).flow(self.x[LUFF_NODES[2]] - self.x[R]),
            stuck_open(self.tele.relief, stuck[2]).flow(self.x[TELE_NODES[2]] - self.x[R]),
        ]
    }
}

/// The absolute pressure floor on every node (not the pipe flows): below it
/// the oil cavitates.
fn floor_pressures(x: &mut State) {
    for i in 0..N {
        if i != QP && i != QR {
            x[i] = x[i].max(0.0);
        }
    }
}

/// A relief valve whose poppet is stuck off its seat opens at any pressure.
fn stuck_open(relief: ReliefValve, stuck: bool) -> ReliefValve {
    if stuck {
        ReliefValve {
            crack_pa: 0.0,
            ..relief
        }
    } else {
        relief
    }
}
