//! The physical range of every number in the parameter file, with its reason.
//! `Params::from_toml` checks each number against the first pattern that
//! matches its key (`*` matches one key segment) before the per-table checks
//! and the cross-field rules; a test walks every key of `assets/params.toml`
//! and sets it just outside both ends of its range and to `nan`.

use crate::validate::{Checker, Invalid};

/// One key pattern's range: `lo ≤ v ≤ hi`, or strict where `open` says so.
#[derive(Debug, Clone, Copy)]
pub struct KeyRange {
    pub pattern: &'static str,
    pub lo: f64,
    pub hi: f64,
    /// (lower strict, upper strict).
    pub open: (bool, bool),
    pub unit: &'static str,
    pub reason: &'static str,
}

const fn closed(pattern: &'static str, lo: f64, hi: f64, unit: &'static str, reason: &'static str) -> KeyRange {
    KeyRange {
        pattern,
        lo,
        hi,
        open: (false, false),
        unit,
        reason,
    }
}

/// `lo < v ≤ hi`: a quantity that must be positive.
const fn pos(pattern: &'static str, lo: f64, hi: f64, unit: &'static str, reason: &'static str) -> KeyRange {
    KeyRange {
        pattern,
        lo,
        hi,
        open: (true, false),
        unit,
        reason,
    }
}

const FLOW: &str = "a valve's nominal flow: positive, below ten times the pump's 320 l/min";
const VOL: &str = "an oil volume: positive (a zero volume is an infinitely stiff node), below a 200 l tank";
const DEAD: &str = "a dead band is a fraction of the spool travel below 1";
const FRIC_BAR: &str = "breakaway friction as a pressure: 0 (none) to 20 bar, a seized actuator";
const CP: &str = "pressure-dependent friction: a fraction of the pressure force, 0 to 0.2";
const GAIN: &str = "a loop gain: not negative, below 1e4 (a gain that saturates the valve on 0.1 mm)";

/// Every key's range, in file order; the first matching pattern applies.
pub static RANGES: &[KeyRange] = &[
    pos(
        "simulation.dt_s",
        0.0,
        crate::params::DT_MAX_S,
        "s",
        "a fixed step: positive, at most 10 ms (and below the oil-column limit the scene states)",
    ),
    closed(
        "environment.gravity_m_s2",
        9.7,
        9.9,
        "m/s²",
        "gravity at the sea surface lies in 9.78–9.83 m/s²",
    ),
    pos(
        "actuators.slew_gear_ratio",
        1.0,
        5000.0,
        "",
        "a slewing-ring gear ratio",
    ),
    pos(
        "actuators.tele_cyl_shortest_m",
        0.5,
        20.0,
        "m",
        "a telescopic cylinder's retracted length",
    ),
    pos(
        "contact.stiffness_n_m",
        1e3,
        1e8,
        "N/m",
        "a rubber bumper: 1 kN/m (soft foam) to 1e8 N/m (steel on steel)",
    ),
    closed(
        "contact.damping_n_s_m",
        0.0,
        1e6,
        "N·s/m",
        "bumper damping: 0 (a pure spring) to 1e6 N·s/m",
    ),
    closed(
        "hydraulics.fluid.density_kg_m3",
        700.0,
        1100.0,
        "kg/m³",
        "hydraulic oils and water glycols lie in 800–1100 kg/m³",
    ),
    closed(
        "hydraulics.fluid.bulk_modulus_pa",
        1e8,
        2.5e9,
        "Pa",
        "effective bulk modulus: 0.1 GPa (aerated, soft hoses) to 2.5 GPa (water)",
    ),
    closed(
        "hydraulics.fluid.viscosity_cst",
        5.0,
        1000.0,
        "cSt",
        "ISO VG 5 to VG 1000",
    ),
    closed(
        "hydraulics.fluid.tank_pressure_bar",
        0.5,
        5.0,
        "bar",
        "a vented or slightly pressurised tank, absolute",
    ),
    pos(
        "hydraulics.fluid.valve_dp_nom_bar",
        0.0,
        50.0,
        "bar",
        "a valve's rated pressure drop",
    ),
    pos(
        "hydraulics.fluid.orifice_laminar_dp_bar",
        0.0,
        5.0,
        "bar",
        "the laminar transition of an orifice, below its rated drop",
    ),
    pos(
        "hydraulics.fluid.cavitation_knee_bar",
        0.0,
        5.0,
        "bar",
        "the pressure below which released air softens the oil",
    ),
    pos(
        "hydraulics.fluid.initial_low_bar",
        0.0,
        50.0,
        "bar",
        "the low-side pressure at start, absolute",
    ),
    pos(
        "hydraulics.pump.displacement_cm3_rev",
        1.0,
        2000.0,
        "cm³/rev",
        "an axial-piston pump's displacement",
    ),
    pos(
        "hydraulics.pump.speed_rpm",
        100.0,
        4000.0,
        "rpm",
        "an electric motor's speed",
    ),
    pos(
        "hydraulics.pump.p_set_bar",
        10.0,
        450.0,
        "bar",
        "a compensator setting; 450 bar is the top of industrial pumps",
    ),
    pos(
        "hydraulics.pump.dp_dev_bar",
        0.0,
        100.0,
        "bar",
        "the compensator's regulation band",
    ),
    pos(
        "hydraulics.pump.efficiency",
        0.0,
        1.0,
        "",
        "a volumetric efficiency in (0, 1]",
    ),
    pos(
        "hydraulics.*.length_m",
        0.0,
        200.0,
        "m",
        "a pipe from the power unit to the valves",
    ),
    pos("hydraulics.*.diameter_m", 0.001, 0.3, "m", "a pipe bore"),
    closed(
        "hydraulics.*.roughness_m",
        0.0,
        0.01,
        "m",
        "a pipe's absolute roughness, below its bore",
    ),
    pos("hydraulics.*.pcv_q_nom_l_min", 0.0, 3200.0, "l/min", FLOW),
    pos(
        "hydraulics.*.pcv_dp_set_bar",
        0.0,
        50.0,
        "bar",
        "a pressure compensator's set drop",
    ),
    pos("hydraulics.*.dcv_q_nom_l_min", 0.0, 3200.0, "l/min", FLOW),
    closed("hydraulics.*.dcv_dead_band", 0.0, 0.5, "", DEAD),
    pos("hydraulics.*.relief_q_nom_l_min", 0.0, 3200.0, "l/min", FLOW),
    pos(
        "hydraulics.*.relief_crack_bar",
        0.0,
        450.0,
        "bar",
        "a relief setting, below the pump's (cross-checked)",
    ),
    pos(
        "hydraulics.slew.motor_displacement_cm3_rev",
        1.0,
        1000.0,
        "cm³/rev",
        "a slew motor's displacement",
    ),
    pos(
        "hydraulics.slew.motor_inertia_kg_m2",
        1e-5,
        1.0,
        "kg·m²",
        "a motor's rotor and gear input",
    ),
    closed(
        "hydraulics.slew.motor_viscous_nm_s_rad",
        0.0,
        10.0,
        "N·m·s/rad",
        "the motor's viscous friction",
    ),
    closed(
        "hydraulics.slew.motor_leakage_l_min_bar",
        0.0,
        1.0,
        "l/(min·bar)",
        "cross-port leakage, at most 100 l/min at 100 bar",
    ),
    closed("hydraulics.*.static_friction_bar", 0.0, 20.0, "bar", FRIC_BAR),
    closed("hydraulics.*.pressure_friction", 0.0, 0.2, "", CP),
    pos(
        "hydraulics.slew.smoothing_speed_rad_s",
        1e-4,
        100.0,
        "rad/s",
        "the friction law's smoothing speed",
    ),
    pos(
        "hydraulics.*.smoothing_speed_m_s",
        1e-5,
        1.0,
        "m/s",
        "the friction law's smoothing speed",
    ),
    pos("hydraulics.*.node_volume_l", 0.0, 200.0, "l", VOL),
    pos("hydraulics.*.hose_volume_l", 0.0, 200.0, "l", VOL),
    pos("hydraulics.*.dead_volume_l", 0.0, 200.0, "l", VOL),
    pos("hydraulics.*.cbv_q_nom_l_min", 0.0, 3200.0, "l/min", FLOW),
    closed(
        "hydraulics.*.cbv_crack_bar",
        0.0,
        400.0,
        "bar",
        "a counterbalance valve's crack pressure, below its full-open pressure",
    ),
    pos(
        "hydraulics.*.cbv_full_bar",
        0.0,
        450.0,
        "bar",
        "a counterbalance valve's full-open pilot pressure",
    ),
    pos(
        "hydraulics.*.cbv_pilot_tau_s",
        1e-3,
        5.0,
        "s",
        "a pilot line's damping time constant",
    ),
    pos("hydraulics.*.check_q_nom_l_min", 0.0, 3200.0, "l/min", FLOW),
    pos(
        "hydraulics.*.check_full_open_bar",
        0.0,
        50.0,
        "bar",
        "the drop at which a check valve is fully open",
    ),
    pos("hydraulics.*.piston_diameter_m", 0.01, 1.0, "m", "a cylinder bore"),
    pos(
        "hydraulics.*.rod_diameter_m",
        0.005,
        1.0,
        "m",
        "a piston rod, thinner than its bore (cross-checked)",
    ),
    pos(
        "hydraulics.*.inlet_q_factor",
        0.1,
        100.0,
        "",
        "an inlet orifice as a multiple of the DCV's flow",
    ),
    pos(
        "hydraulics.*.end_stop_stiffness_n_m",
        1e5,
        1e10,
        "N/m",
        "a cylinder's end-stop stiffness",
    ),
    closed(
        "hydraulics.*.end_stop_damping_n_s_m",
        0.0,
        1e8,
        "N·s/m",
        "a cylinder's end-stop damping",
    ),
    pos(
        "hydraulics.accumulator.volume_l",
        0.0,
        5000.0,
        "l",
        "an accumulator bank's gas volume",
    ),
    pos(
        "hydraulics.accumulator.precharge_bar",
        1.0,
        450.0,
        "bar",
        "a nitrogen precharge, below the pump's setting (cross-checked)",
    ),
    closed(
        "hydraulics.accumulator.polytropic_index",
        1.0,
        1.67,
        "",
        "a gas's polytropic index: 1 (isothermal) to 1.67 (monatomic, adiabatic)",
    ),
    pos("hydraulics.accumulator.port_volume_l", 0.0, 200.0, "l", VOL),
    pos("hydraulics.accumulator.check_q_nom_l_min", 0.0, 3200.0, "l/min", FLOW),
    closed(
        "hydraulics.accumulator.check_crack_bar",
        0.0,
        50.0,
        "bar",
        "a check valve's crack pressure",
    ),
    pos(
        "hydraulics.accumulator.check_full_open_bar",
        0.0,
        50.0,
        "bar",
        "the drop at which a check valve is fully open",
    ),
    pos("hydraulics.accumulator.charge_q_nom_l_min", 0.0, 3200.0, "l/min", FLOW),
    closed(
        "control.rate_hz",
        50.0,
        5000.0,
        "Hz",
        "a controller rate; at most one cycle per 0.2 ms step",
    ),
    closed("control.joystick_tau_s", 0.0, 5.0, "s", "joystick smoothing"),
    closed("control.soft_start_s", 0.0, 30.0, "s", "the compensation's fade-in"),
    pos(
        "control.tip_speed_max_m_s",
        0.0,
        2.0,
        "m/s",
        "the operator's tip-target speed",
    ),
    closed(
        "control.bumper_engage_distance_m",
        0.0,
        5.0,
        "m",
        "how close the tip must be to engage bumper mode",
    ),
    closed(
        "control.force_target_n",
        100.0,
        50_000.0,
        "N",
        "F_d: a light touch to twice the rated bumper force",
    ),
    pos(
        "control.alarms.pressure_high_bar",
        0.0,
        450.0,
        "bar",
        "the high-pressure alarm",
    ),
    pos(
        "control.alarms.relief_flow_fraction",
        0.0,
        1.0,
        "",
        "the share of a DCV's flow that counts as an open relief",
    ),
    pos(
        "control.alarms.end_stop_margin",
        0.0,
        0.05,
        "rad or m",
        "a joint this near its limit is at its end stop (below a quarter of the stroke: cross-checked)",
    ),
    pos(
        "control.alarms.force_band_fraction",
        0.0,
        1.0,
        "",
        "the force band as a fraction of F_d",
    ),
    closed(
        "control.alarms.force_band_settle_s",
        0.0,
        60.0,
        "s",
        "the time the force band is given to settle",
    ),
    pos(
        "control.alarms.force_max_n",
        100.0,
        200_000.0,
        "N",
        "the bumper's overload limit",
    ),
    closed("control.presets.*.*.k_ff_out", 0.0, 1e3, "", GAIN),
    closed("control.presets.*.*.k_ff_in", 0.0, 1e3, "", GAIN),
    closed("control.presets.*.*.k_p", 0.0, 1e4, "", GAIN),
    closed("control.presets.*.*.k_d", 0.0, 1e4, "", GAIN),
    closed("control.presets.*.*.k_i", 0.0, 1e4, "", GAIN),
    closed(
        "control.presets.*.*.k_pf",
        0.0,
        1.0,
        "1/bar",
        "the dynamic pressure feedback's gain: 1/bar closes the valve fully on 1 bar",
    ),
    closed(
        "control.presets.*.force_k_f",
        0.0,
        1e-3,
        "m/N",
        "the force loop's proportional gain: 1e-3 m/N moves the target 1 m per kN",
    ),
    closed(
        "control.presets.*.force_k_fi",
        0.0,
        1e-2,
        "m/(N·s)",
        "the force loop's integral gain",
    ),
    closed("control.presets.*.dead_band_compensation", 0.0, 0.5, "", DEAD),
    closed(
        "control.presets.*.feedforward_lead_s",
        0.0,
        1.0,
        "s",
        "a feedforward lead",
    ),
    closed(
        "control.presets.*.force_filter_tau_s",
        0.0,
        5.0,
        "s",
        "the load cell's filter",
    ),
    closed(
        "control.presets.*.pressure_feedback_tau_s",
        0.0,
        1.0,
        "s",
        "the dynamic pressure feedback's high-pass",
    ),
    closed(
        "control.presets.*.integral_limit",
        0.0,
        1.0,
        "",
        "an integral term's bound, a fraction of the valve",
    ),
    closed(
        "safety.countdown_s",
        1.0,
        120.0,
        "s",
        "the warning before an automatic lift-off",
    ),
    closed(
        "safety.countdown_extension_s",
        0.0,
        120.0,
        "s",
        "the operator's one extension",
    ),
    closed(
        "safety.hard_limit_horizon_s",
        0.0,
        5.0,
        "s",
        "how far ahead a hard limit is foreseen",
    ),
    closed("safety.confirm_s", 0.0, 5.0, "s", "a detector's confirmation time"),
    pos(
        "safety.mru_stale_s",
        0.0,
        5.0,
        "s",
        "how long unchanged MRU data is stale",
    ),
    pos(
        "safety.mru_disagreement_m",
        0.0,
        5.0,
        "m",
        "MRU disagreement on a position",
    ),
    pos(
        "safety.mru_disagreement_deg",
        0.0,
        10.0,
        "°",
        "MRU disagreement on an angle",
    ),
    pos(
        "safety.load_cell_tolerance_n",
        0.0,
        1e5,
        "N",
        "load cell against deflection",
    ),
    pos(
        "safety.landed_gap_m",
        0.0,
        5.0,
        "m",
        "a landed signal this far off the face is false",
    ),
    pos("safety.spool_tolerance", 0.0, 1.0, "", "spool feedback against command"),
    pos(
        "safety.stall_command",
        0.0,
        1.0,
        "",
        "a valve signal that must move the telescope",
    ),
    pos(
        "safety.stall_speed_m_s",
        0.0,
        1.0,
        "m/s",
        "slower than this under command is a stall",
    ),
    pos("safety.lift_off_luff_deg", 0.0, 30.0, "°", "the lift-off's luff raise"),
    closed(
        "safety.lift_off_telescope_margin_m",
        0.0,
        5.0,
        "m",
        "the lift-off's telescope stop above its limit",
    ),
    pos("safety.lift_off_valve_max", 0.0, 1.0, "", "the lift-off's valve bound"),
    closed(
        "safety.envelope.*_usage.*",
        0.0,
        1.0,
        "",
        "a usage: 0 at mid-range, 1 at the end stop",
    ),
    closed(
        "safety.envelope.slew_deviation_deg.*",
        0.0,
        90.0,
        "°",
        "slew from its set point",
    ),
    closed(
        "safety.envelope.contact_force_n.*",
        0.0,
        200_000.0,
        "N",
        "a bumper force",
    ),
    closed(
        "safety.envelope.valve_saturation_s.*",
        0.0,
        600.0,
        "s",
        "time at full valve",
    ),
    closed(
        "safety.envelope.tip_excursion_m.*",
        0.0,
        10.0,
        "m",
        "tip from its target",
    ),
    closed("safety.envelope.hs_m.*", 0.0, 20.0, "m", "a significant wave height"),
    closed(
        "safety.envelope.accumulator_bar.*",
        0.0,
        450.0,
        "bar",
        "an accumulator pressure",
    ),
];

/// Whether `key` (dot-separated) matches `pattern` (`*` a whole segment, or a
/// segment's prefix before `*`, as in `*_usage`).
pub fn matches(pattern: &str, key: &str) -> bool {
    let (p, k): (Vec<&str>, Vec<&str>) = (pattern.split('.').collect(), key.split('.').collect());
    p.len() == k.len()
        && p.iter().zip(&k).all(|(p, k)| match p.strip_prefix('*') {
            Some("") => true,
            Some(suffix) => k.ends_with(suffix),
            None => p == k,
        })
}

/// The range that applies to `key`.
pub fn range_of(key: &str) -> Option<&'static KeyRange> {
    RANGES.iter().find(|r| matches(r.pattern, key))
}

impl KeyRange {
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.open.0 { v > self.lo } else { v >= self.lo };
        let below = if self.open.1 { v < self.hi } else { v <= self.hi };
        above && below
    }

    /// The interval as a reader writes it: `(0, 50] bar`.
    pub fn interval(&self) -> String {
        let l = if self.open.0 { '(' } else { '[' };
        let r = if self.open.1 { ')' } else { ']' };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("{l}{}, {}{r}{unit}", self.lo, self.hi)
    }
}

/// Checks every number of a parsed parameter file against its range; a
/// number no pattern covers is refused too (each key has a range).
pub fn check(doc: &toml::Table) -> Result<(), Invalid> {
    let mut c = Checker::new("");
    walk(doc, "", &mut c);
    c.finish()
}

/// Checks a preset's gains as set live (the panel, a recording, a scenario)
/// against the same ranges as the parameter file's
/// `control.presets.NAME.…` keys; a gain that cannot be written as a number
/// (a non-finite one serialises as `nan`/`inf` and is refused by its range).
pub fn check_gains(gains: &crate::control::PresetParams) -> Result<(), Invalid> {
    let table = toml::Table::try_from(gains).map_err(|e| Invalid {
        key: "control.presets.live".into(),
        value: String::new(),
        reason: format!("cannot be read as gains: {e}"),
    })?;
    let mut c = Checker::new("");
    walk(&table, "control.presets.live", &mut c);
    c.finish()
}

fn walk(t: &toml::Table, prefix: &str, c: &mut Checker) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let number = match v {
            toml::Value::Table(t) => {
                walk(t, &key, c);
                continue;
            }
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
            _ => continue,
        };
        match range_of(&key) {
            Some(r) => c.check(
                &key,
                number,
                r.contains(number),
                format!("must be in {}: {}", r.interval(), r.reason),
            ),
            None => c.check_shown(&key, number, false, "no range is known for this key"),
        }
    }
}
