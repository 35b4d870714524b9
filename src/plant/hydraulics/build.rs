//! Parameter file → network components (SI), and the initial state.

use super::network::{
    CylinderCircuit, Network, PowerUnit, SlewCircuit, State, LUFF_NODES, P1, P2, R, SLEW_NODES, TELE_NODES,
};
use super::{Accumulator, Cbv, Cylinder, Dcv, Motor, Orifice, Pcv, Pipe, Pump, ReliefValve, BAR, L_MIN};
use crate::config::params::hydraulics::{CbvSides, CylinderCircuitParams, HydraulicParams};
use crate::math::units::{cm3_rev_to_m3_rad, cm3_to_m3, cst_to_m2_s, LITRE, S_PER_MIN};

impl Network {
    /// Builds the network; strokes of the luffing and telescopic cylinders come
    /// from the kinematics (joint limits through the actuator maps).
    pub fn new(p: &HydraulicParams, luff_stroke_m: f64, tele_stroke_m: f64) -> Self {
        let f = &p.fluid;
        let dp_nom = f.valve_dp_nom_bar * BAR;
        let lam = f.orifice_laminar_dp_bar * BAR;
        let orifice = |q_l_min: f64| Orifice::from_nominal(q_l_min * L_MIN, dp_nom, lam);
        let q_max = cm3_to_m3(p.pump.displacement_cm3_rev) * p.pump.speed_rpm / S_PER_MIN;
        let p_set = p.pump.p_set_bar * BAR;
        let pipe = |pp: &super::PipeParams| Pipe {
            length_m: pp.length_m,
            diameter_m: pp.diameter_m,
            roughness_m: pp.roughness_m,
            density_kg_m3: f.density_kg_m3,
            viscosity_m2_s: cst_to_m2_s(f.viscosity_cst),
        };
        let power = PowerUnit {
            pump: Pump {
                q_max_m3_s: q_max,
                p_set_pa: p_set,
                dp_dev_pa: p.pump.dp_dev_bar * BAR,
                leakage: Orifice::from_nominal((1.0 - p.pump.efficiency) * q_max, p_set, lam),
            },
            pressure_pipe: pipe(&p.pressure_pipe),
            return_pipe: pipe(&p.return_pipe),
            tank_pa: f.tank_pressure_bar * BAR,
            bulk_modulus_pa: f.bulk_modulus_pa,
            cavitation_knee_pa: f.cavitation_knee_bar * BAR,
            accumulator: {
                let a = &p.accumulator;
                Accumulator {
                    volume_m3: a.volume_l * LITRE,
                    precharge_pa: a.precharge_bar * BAR,
                    polytropic_index: a.polytropic_index,
                    port_volume_m3: a.port_volume_l * LITRE,
                    check: orifice(a.check_q_nom_l_min),
                    check_crack_pa: a.check_crack_bar * BAR,
                    check_full_open_pa: a.check_full_open_bar * BAR,
                    charge: orifice(a.charge_q_nom_l_min),
                }
            },
        };
        let s = &p.slew;
        let d_m = cm3_rev_to_m3_rad(s.motor_displacement_cm3_rev);
        let slew = SlewCircuit {
            pcv: Pcv {
                orifice: orifice(s.pcv_q_nom_l_min),
                dp_set_pa: s.pcv_dp_set_bar * BAR,
            },
            dcv: Dcv {
                orifice: orifice(s.dcv_q_nom_l_min),
                dead_band: s.dcv_dead_band,
            },
            relief: ReliefValve {
                orifice: orifice(s.relief_q_nom_l_min),
                crack_pa: s.relief_crack_bar * BAR,
            },
            motor: Motor {
                displacement_m3_rad: d_m,
                static_friction_nm: d_m * s.static_friction_bar * BAR,
                pressure_friction: s.pressure_friction,
                smoothing_speed_rad_s: s.smoothing_speed_rad_s,
                viscous_nm_s_rad: s.motor_viscous_nm_s_rad,
                inertia_kg_m2: s.motor_inertia_kg_m2,
                leakage_m3_s_pa: s.motor_leakage_l_min_bar * L_MIN / BAR,
            },
            node_volume_m3: s.node_volume_l * LITRE,
            hose_volume_m3: s.hose_volume_l * LITRE,
        };
        let cyl_circuit = |c: &CylinderCircuitParams, stroke: f64| {
            let cbv = Cbv {
                pilot_valve: orifice(c.cbv_q_nom_l_min),
                crack_pa: c.cbv_crack_bar * BAR,
                full_pa: c.cbv_full_bar * BAR,
                check: orifice(c.check_q_nom_l_min),
                check_full_open_pa: c.check_full_open_bar * BAR,
                pilot_tau_s: c.cbv_pilot_tau_s,
            };
            let (ap, ar) = Cylinder::areas_from_diameters(c.piston_diameter_m, c.rod_diameter_m);
            CylinderCircuit {
                pcv: Pcv {
                    orifice: orifice(c.pcv_q_nom_l_min),
                    dp_set_pa: c.pcv_dp_set_bar * BAR,
                },
                dcv: Dcv {
                    orifice: orifice(c.dcv_q_nom_l_min),
                    dead_band: c.dcv_dead_band,
                },
                cbv_a: Some(cbv),
                cbv_b: (c.cbv_sides == CbvSides::Both).then_some(cbv),
                inlet: orifice(c.inlet_q_factor * c.dcv_q_nom_l_min),
                relief: ReliefValve {
                    orifice: orifice(c.relief_q_nom_l_min),
                    crack_pa: c.relief_crack_bar * BAR,
                },
                cylinder: Cylinder {
                    piston_area_m2: ap,
                    annulus_area_m2: ar,
                    stroke_m: stroke,
                    dead_volume_m3: c.dead_volume_l * LITRE,
                    static_friction_n: ap * c.static_friction_bar * BAR,
                    pressure_friction: c.pressure_friction,
                    smoothing_speed_m_s: c.smoothing_speed_m_s,
                    end_stop_stiffness_n_m: c.end_stop_stiffness_n_m,
                    end_stop_damping_n_s_m: c.end_stop_damping_n_s_m,
                },
                node_volume_m3: c.node_volume_l * LITRE,
                hose_volume_m3: c.hose_volume_l * LITRE,
            }
        };
        let luff = cyl_circuit(&p.luff, luff_stroke_m);
        let tele = cyl_circuit(&p.telescope, tele_stroke_m);
        let low = f.initial_low_bar * BAR;
        let mut net = Network {
            power,
            slew,
            luff,
            tele,
            x: State::from_element(low),
            pilots: [low; 3],
            newton_iterations: 0,
            unconverged_steps: 0,
            substepped_steps: 0,
            solver: super::SolverSettings::default(),
            faults: Default::default(),
            accumulator_valve_open: false,
            last_increment: State::zeros(),
            prev_increment: None,
            chord: None,
            pilot_lag: None,
        };
        net.x[super::QP] = 0.0;
        net.x[super::QR] = 0.0;
        net.x[P1] = net.power.tank_pa + p_set;
        net.x[P2] = net.x[P1];
        // charged by the pump before the gangway starts work
        net.x[super::ACC] = net.x[P1];
        net.x[R] = net.power.tank_pa;
        net
    }

    /// Sets the chamber pressures so that each cylinder holds `luff_force_n` and
    /// `tele_force_n` (the static load) with the other side at the low pressure,
    /// and the PCV nodes at their regulated value: a start without a jolt.
    pub fn preload(&mut self, luff_force_n: f64, tele_force_n: f64) {
        let low = self.x[SLEW_NODES[1]];
        for (c, idx, force) in [
            (&self.luff, LUFF_NODES, luff_force_n),
            (&self.tele, TELE_NODES, tele_force_n),
        ] {
            let cyl = &c.cylinder;
            let (pa, pb) = if force >= 0.0 {
                ((force + cyl.annulus_area_m2 * low) / cyl.piston_area_m2, low)
            } else {
                (low, (cyl.piston_area_m2 * low - force) / cyl.annulus_area_m2)
            };
            self.x[idx[2]] = pa;
            self.x[idx[4]] = pb;
        }
        for (n, a, b, dp) in [
            (SLEW_NODES[0], SLEW_NODES[1], SLEW_NODES[2], self.slew.pcv.dp_set_pa),
            (LUFF_NODES[0], LUFF_NODES[1], LUFF_NODES[3], self.luff.pcv.dp_set_pa),
            (TELE_NODES[0], TELE_NODES[1], TELE_NODES[3], self.tele.pcv.dp_set_pa),
        ] {
            self.x[n] = self.x[a].max(self.x[b]) + dp;
        }
    }
}
