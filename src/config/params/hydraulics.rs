//! The `[hydraulics]` part of the parameter file, in the units of the source's
//! tables (bar, l/min, cm³/rev, litres, as the key names say), converted to SI
//! when the network is built.

use crate::config::validate::{Checker, Invalid};
use serde::Deserialize;

#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicParams {
    pub fluid: FluidParams,
    pub pump: PumpParams,
    pub pressure_pipe: PipeParams,
    pub return_pipe: PipeParams,
    pub slew: SlewParams,
    pub luff: CylinderCircuitParams,
    pub telescope: CylinderCircuitParams,
    pub accumulator: AccumulatorParams,
}

/// `[hydraulics.accumulator]`: the emergency accumulator on the pressure line.
#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct AccumulatorParams {
    pub volume_l: f64,
    pub precharge_bar: f64,
    pub polytropic_index: f64,
    pub port_volume_l: f64,
    pub check_q_nom_l_min: f64,
    pub check_crack_bar: f64,
    pub check_full_open_bar: f64,
    pub charge_q_nom_l_min: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct FluidParams {
    pub density_kg_m3: f64,
    pub bulk_modulus_pa: f64,
    pub viscosity_cst: f64,
    pub tank_pressure_bar: f64,
    pub valve_dp_nom_bar: f64,
    pub orifice_laminar_dp_bar: f64,
    pub cavitation_knee_bar: f64,
    pub initial_low_bar: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct PumpParams {
    pub displacement_cm3_rev: f64,
    pub speed_rpm: f64,
    pub p_set_bar: f64,
    pub dp_dev_bar: f64,
    pub efficiency: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct PipeParams {
    pub length_m: f64,
    pub diameter_m: f64,
    pub roughness_m: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SlewParams {
    pub pcv_q_nom_l_min: f64,
    pub pcv_dp_set_bar: f64,
    pub dcv_q_nom_l_min: f64,
    pub dcv_dead_band: f64,
    pub relief_q_nom_l_min: f64,
    pub relief_crack_bar: f64,
    pub motor_displacement_cm3_rev: f64,
    pub motor_inertia_kg_m2: f64,
    pub motor_viscous_nm_s_rad: f64,
    pub motor_leakage_l_min_bar: f64,
    pub static_friction_bar: f64,
    pub pressure_friction: f64,
    pub smoothing_speed_rad_s: f64,
    pub node_volume_l: f64,
    pub hose_volume_l: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderCircuitParams {
    pub pcv_q_nom_l_min: f64,
    pub pcv_dp_set_bar: f64,
    pub dcv_q_nom_l_min: f64,
    pub dcv_dead_band: f64,
    /// Which lines carry a counterbalance valve: "piston" or "both".
    pub cbv_sides: CbvSides,
    pub cbv_q_nom_l_min: f64,
    pub cbv_crack_bar: f64,
    pub cbv_full_bar: f64,
    pub cbv_pilot_tau_s: f64,
    pub check_q_nom_l_min: f64,
    pub check_full_open_bar: f64,
    pub relief_q_nom_l_min: f64,
    pub relief_crack_bar: f64,
    pub piston_diameter_m: f64,
    pub rod_diameter_m: f64,
    pub inlet_q_factor: f64,
    pub static_friction_bar: f64,
    pub pressure_friction: f64,
    pub smoothing_speed_m_s: f64,
    pub end_stop_stiffness_n_m: f64,
    pub end_stop_damping_n_s_m: f64,
    pub node_volume_l: f64,
    pub hose_volume_l: f64,
    pub dead_volume_l: f64,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CbvSides {
    Piston,
    Both,
}

impl HydraulicParams {
    /// The rules between fields (each number's own range is checked against
    /// the range table first); the first failure names its key.
    pub fn validate(&self) -> Result<(), Invalid> {
        let mut c = Checker::new("");
        let (f, p) = (&self.fluid, &self.pump);
        for (name, cc) in [("luff", &self.luff), ("telescope", &self.telescope)] {
            let k = |n: &str| format!("hydraulics.{name}.{n}");
            c.check(
                &k("cbv_crack_bar"),
                cc.cbv_crack_bar,
                cc.cbv_crack_bar < cc.cbv_full_bar,
                "the crack pressure must be below the full-open pressure (cbv_full_bar)",
            );
            c.check(
                &k("rod_diameter_m"),
                cc.rod_diameter_m,
                cc.rod_diameter_m < cc.piston_diameter_m,
                "the rod must be thinner than the piston (a zero annulus area)",
            );
        }
        // a relief set above the pump's compensator never opens: the pump
        // limits the pressure first, and the relief protects nothing
        for (name, crack) in [
            ("slew", self.slew.relief_crack_bar),
            ("luff", self.luff.relief_crack_bar),
            ("telescope", self.telescope.relief_crack_bar),
        ] {
            c.check(
                &format!("hydraulics.{name}.relief_crack_bar"),
                crack,
                crack < p.p_set_bar,
                format!(
                    "a relief must crack below the pump setting (pump.p_set_bar = {} bar)",
                    p.p_set_bar
                ),
            );
        }
        c.check(
            "hydraulics.fluid.orifice_laminar_dp_bar",
            f.orifice_laminar_dp_bar,
            f.orifice_laminar_dp_bar < f.valve_dp_nom_bar,
            "the laminar transition must lie below the valves' rated drop (fluid.valve_dp_nom_bar)",
        );
        let a = &self.accumulator;
        c.check(
            "hydraulics.accumulator.precharge_bar",
            a.precharge_bar,
            a.precharge_bar < self.pump.p_set_bar,
            "the precharge must be below the pump setting (pump.p_set_bar), or the accumulator never takes oil",
        );
        c.finish()
    }
}
