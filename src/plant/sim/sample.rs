//! [`Sample`]: everything the trace, the summary, the plots, the renderer and
//! the panels read about one instant, typed and grouped (SI units).

use crate::model::kinematics::JointVector;
use crate::plant::control::{Alarms, Mode};
use nalgebra::Point3;

/// The joints: slew (rad), luff (rad), telescope (m), in URDF coordinates.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Joints {
    pub position: JointVector,
    /// rad/s, rad/s, m/s.
    pub rate: JointVector,
}

/// A hydraulic cylinder between its mounts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CylinderState {
    pub length_m: f64,
    pub velocity_m_s: f64,
}

/// The actuators' motion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Actuators {
    /// Slew motor shaft speed (the gear ratio times the slew rate), rad/s.
    pub motor_speed_rad_s: f64,
    pub luff_cylinder: CylinderState,
    pub tele_cylinder: CylinderState,
}

/// The two sides of one actuator, absolute Pa: motor lines A/B, or a cylinder's
/// piston side (A) and rod side (B).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinePair {
    pub a_pa: f64,
    pub b_pa: f64,
}

/// Pressures of the network, absolute Pa.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pressures {
    /// Pump outlet (pressure pipe, pump end).
    pub pump_pa: f64,
    pub slew: LinePair,
    pub luff: LinePair,
    pub tele: LinePair,
    /// Lowest pressure of any node (never below zero).
    pub min_pa: f64,
    /// Highest pressure of any actuator line or chamber (the pump side, which
    /// stands at the compensator setting, is not counted).
    pub max_actuator_pa: f64,
}

/// The relief valves of the slew, luff and telescope circuits.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Reliefs {
    pub open: [bool; 3],
    /// m³/s.
    pub flow_m3_s: [f64; 3],
}

/// The vessel's six degrees of freedom in the world (model equations §2): surge, sway,
/// heave (m) and roll, pitch, yaw (rad).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VesselPose {
    pub surge_m: f64,
    pub sway_m: f64,
    pub heave_m: f64,
    pub roll_rad: f64,
    pub pitch_rad: f64,
    pub yaw_rad: f64,
}

impl VesselPose {
    pub fn from_dofs(d: [f64; 6]) -> Self {
        Self {
            surge_m: d[0],
            sway_m: d[1],
            heave_m: d[2],
            roll_rad: d[3],
            pitch_rad: d[4],
            yaw_rad: d[5],
        }
    }
    pub fn dofs(&self) -> [f64; 6] {
        [
            self.surge_m,
            self.sway_m,
            self.heave_m,
            self.roll_rad,
            self.pitch_rad,
            self.yaw_rad,
        ]
    }
}

/// What the control system is doing.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ControlState {
    pub mode: Mode,
    /// Every active alarm (the plant's and the controller's).
    pub alarms: Alarms,
    /// The world tip target in AMC and bumper mode, m.
    pub target_in_world: Option<Point3<f64>>,
    pub safety: SafetySample,
}

/// The safety system's state in a sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SafetySample {
    pub state: crate::plant::safety::SafetyState,
    /// Time left to the automatic lift-off while `alarm` counts down, s.
    pub warning_remaining_s: Option<f64>,
    /// Faults in effect (the instructor's, not what the system has found).
    pub faults: crate::plant::safety::FaultSet,
    /// The alarm horn sounds.
    pub horn: bool,
    /// Every safety condition's confirmed level (the envelope's and the
    /// fault detectors'; the machine's own alarms are `ControlState::alarms`).
    #[serde(default)]
    pub conditions: crate::plant::safety::CondLevels,
    /// A lift-off was due, for this cause, and the scenario's bypass held it back.
    #[serde(default)]
    pub lift_off_held_back: Option<crate::plant::safety::LiftOffCause>,
}

/// One instant of the simulation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sample {
    pub t_s: f64,
    pub joints: Joints,
    pub actuators: Actuators,
    /// Spool commands on the DCVs in [−1, 1]: slew, luff, telescope.
    pub valve_signals: [f64; 3],
    pub pressures: Pressures,
    pub reliefs: Reliefs,
    pub vessel: VesselPose,
    /// The bumper point in the world, m.
    pub tip_in_world: Point3<f64>,
    /// Bumper normal force on the platform, N (≥ 0).
    pub contact_force_n: f64,
    /// The bumper point's distance to the platform face along its normal, m
    /// (the contact model's: negative while the bumper is pressed in; `None`
    /// without a platform).
    pub gap_to_face_m: Option<f64>,
    /// The step that led here ended with its hydraulic Newton iteration
    /// unconverged (it was accepted; see `summary.json`'s `unconverged_at_s`).
    pub solver_unconverged: bool,
    pub control: ControlState,
    /// The wind where the vessel keeps station (`None`: no station keeping).
    #[serde(default)]
    pub wind: Option<crate::plant::station::WindSample>,
}
