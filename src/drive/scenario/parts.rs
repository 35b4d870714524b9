//! The tables of a scenario file: its safety settings, faults, control
//! settings, initial state, load, platform and timeline events.

use super::*;

/// `[safety]` in a scenario.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSafety {
    /// false: an engineering test's bypass; the safety system raises and
    /// counts down as ever, and logs the lift-off it would have started.
    #[serde(default = "yes")]
    pub auto_lift_off: bool,
}

impl Default for ScenarioSafety {
    fn default() -> Self {
        Self { auto_lift_off: true }
    }
}

/// `[[faults]]`: a fault injected at `t_s`, cleared at `clear_t_s` if given.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFault {
    pub t_s: f64,
    pub kind: String,
    /// `slew`, `luff` or `telescope`, for the faults on one axis.
    pub axis: Option<String>,
    /// Growth rate of a drift: m/s (`mru_drift`), N/s (`load_cell_drift`).
    pub rate: Option<f64>,
    pub clear_t_s: Option<f64>,
}

impl ScenarioFault {
    /// The fault, once validated.
    pub fn fault(&self) -> Option<Fault> {
        Some(Fault {
            kind: FaultKind::parse(&self.kind)?,
            axis: self.axis.as_deref().and_then(Axis::parse),
            rate: self.rate.unwrap_or(0.0),
        })
    }
}

/// Controller settings of a scenario (the rest comes from `[control]` in the
/// parameter file).
#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ScenarioControl {
    /// Gain preset (`reference`, `enhanced`); default: the parameter file's.
    pub preset: Option<String>,
    /// Joint-mode joystick smoothing, s (0: the valve tests' step commands).
    pub joystick_tau_s: Option<f64>,
    /// Bumper-mode force target F_d, N.
    pub force_target_n: Option<f64>,
}

/// Initial joint values (the gangway starts at rest).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    pub slew_deg: f64,
    pub luff_deg: f64,
    pub telescope_m: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// Live load at the tip, kg.
    #[serde(default)]
    pub tip_mass_kg: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Platform {
    /// Whether the bumper can touch the platform.
    #[serde(default = "yes")]
    pub contact: bool,
    /// World x of the platform face, m (default: the URDF's, 9.29 m).
    pub face_x_m: Option<f64>,
    /// Or the face this far ahead of the bumper at t = 0, with the vessel where
    /// its sea has it then, m (negative: the bumper starts pressed in; −0.004
    /// at 1e6 N/m is 4 kN). An irregular sea moves the vessel by decimetres at
    /// t = 0, so a fixed `face_x_m` cannot start a session in gentle contact.
    pub face_gap_m: Option<f64>,
}

pub(super) fn yes() -> bool {
    true
}

impl Default for Platform {
    fn default() -> Self {
        Self {
            contact: true,
            face_x_m: None,
            face_gap_m: None,
        }
    }
}

/// An operator action at a time; each field given holds from then on.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Event {
    pub t_s: f64,
    /// Joystick axes, −1…1: the valves in joint mode.
    pub u_slew: Option<f64>,
    pub u_luff: Option<f64>,
    pub u_tele: Option<f64>,
    /// Mode request: "joint", "amc" or "bumper" (a refusal is logged in the summary).
    pub mode: Option<String>,
    /// The tip target's world velocity in AMC and bumper mode, m/s (bounded by
    /// the controller's speed limit).
    pub tip_vel_m_s: Option<[f64; 3]>,
    /// The sea's significant wave height from now, m (an irregular sea),
    /// reached over `hs_ramp_s` (default at once).
    pub hs_m: Option<f64>,
    pub hs_ramp_s: Option<f64>,
    /// With `hs_m`: a new peak period, s, and heading, deg (the new sea fades in).
    pub tp_s: Option<f64>,
    pub heading_deg: Option<f64>,
}

impl Event {
    /// The requested mode, if any (validated when the scenario is loaded).
    pub fn mode(&self) -> Option<Mode> {
        self.mode.as_deref().and_then(Mode::parse)
    }

    /// The actions this event stands for, in the order they apply: joystick
    /// axes, then the tip velocity, then the mode request.
    pub fn actions(&self) -> Vec<Action> {
        let axes = [
            (Axis::Slew, self.u_slew),
            (Axis::Luff, self.u_luff),
            (Axis::Telescope, self.u_tele),
        ];
        let mut out: Vec<Action> = axes
            .into_iter()
            .filter_map(|(axis, v)| v.map(|value| Action::JoystickAxis { axis, value }))
            .collect();
        out.extend(self.tip_vel_m_s.map(Action::TipVelocity));
        out.extend(self.mode().map(Action::RequestMode));
        out.extend(self.hs_m.map(|hs_m| Action::SetSeaState {
            hs_m,
            tp_s: self.tp_s,
            heading_deg: self.heading_deg,
            ramp_s: self.hs_ramp_s.unwrap_or(0.0),
        }));
        out
    }
}
