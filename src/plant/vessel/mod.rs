//! Vessel motion: the prescribed 6-DOF motion of the base frame {0} in the world.
//!
//! Degrees of freedom, in the order used everywhere: surge x, sway y, heave z (m,
//! world axes at rest), roll about x, pitch about y, yaw about z (rad), with the
//! rotation `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.

mod held;
pub mod hull;
mod irregular;
mod knots;
mod rao;
mod rao_files;
mod regular;
pub mod ship;

pub use crate::config::sea_limits::{SeaLimits, SEA_LIMITS};
pub use held::HeldMotion;
pub use irregular::{IrregularConfig, IrregularSea, Jonswap};
pub use rao::{RaoError, RaoFrame, RaoTable, DEFAULT_RAO_TOML, DOF_NAMES, SOV_RAO_TOML};
pub use rao_files::{RaoFileConfig, RaoFormat};
pub use regular::{Harmonic, RegularConfig, RegularMotion};

use crate::physics::dynamics::BaseMotion;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Six DOF values (or rates, or accelerations): surge, sway, heave (m), roll,
/// pitch, yaw (rad).
pub type Dof6 = [f64; 6];

/// The vessel's motion at one instant, in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VesselState {
    /// DOF values, their rates and their accelerations.
    pub dof: Dof6,
    pub dof_rate: Dof6,
    pub dof_acc: Dof6,
    pub world_from_vessel: Isometry3<f64>,
    /// Velocity of the vessel origin {0}, m/s.
    pub velocity_in_world: Vector3<f64>,
    /// rad/s
    pub angular_velocity_in_world: Vector3<f64>,
    /// Acceleration of the vessel origin, m/s².
    pub acceleration_in_world: Vector3<f64>,
    /// rad/s²
    pub angular_acceleration_in_world: Vector3<f64>,
}

impl VesselState {
    /// Pose, velocity and acceleration from the six DOFs and their derivatives
    /// (exact Euler-angle kinematics, not small-angle).
    pub fn from_dofs(dof: Dof6, dof_rate: Dof6, dof_acc: Dof6) -> Self {
        let [roll, pitch, yaw] = [dof[3], dof[4], dof[5]];
        let [roll_d, pitch_d, yaw_d] = [dof_rate[3], dof_rate[4], dof_rate[5]];
        let [roll_dd, pitch_dd, yaw_dd] = [dof_acc[3], dof_acc[4], dof_acc[5]];
        let ez = Vector3::z();
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch);
        // ω = ψ̇ ez + θ̇ (Rz ey) + φ̇ (Rz Ry ex)
        let a2 = rz * Vector3::y();
        let a3 = rz * ry * Vector3::x();
        let omega = ez * yaw_d + a2 * pitch_d + a3 * roll_d;
        let a2_dot = (ez * yaw_d).cross(&a2);
        let a3_dot = (ez * yaw_d + a2 * pitch_d).cross(&a3);
        let alpha = ez * yaw_dd + a2 * pitch_dd + a2_dot * pitch_d + a3 * roll_dd + a3_dot * roll_d;
        Self {
            dof,
            dof_rate,
            dof_acc,
            world_from_vessel: Isometry3::from_parts(
                Translation3::new(dof[0], dof[1], dof[2]),
                UnitQuaternion::from_euler_angles(roll, pitch, yaw),
            ),
            velocity_in_world: Vector3::new(dof_rate[0], dof_rate[1], dof_rate[2]),
            angular_velocity_in_world: omega,
            acceleration_in_world: Vector3::new(dof_acc[0], dof_acc[1], dof_acc[2]),
            angular_acceleration_in_world: alpha,
        }
    }

    /// The vessel at rest at the world origin.
    pub fn at_rest() -> Self {
        Self::from_dofs([0.0; 6], [0.0; 6], [0.0; 6])
    }

    /// The moving base as the dynamics takes it.
    pub fn base_motion(&self, gravity_m_s2: f64) -> BaseMotion {
        BaseMotion::from_world(
            &self.world_from_vessel,
            &self.velocity_in_world,
            &self.angular_velocity_in_world,
            &self.acceleration_in_world,
            &self.angular_acceleration_in_world,
            gravity_m_s2,
        )
    }
}

/// A prescribed vessel motion.
pub trait VesselMotion: Send + Sync {
    /// The config that builds this motion again, bit for bit (`None`: it
    /// cannot say, and a session on it cannot be checkpointed to a file).
    fn config(&self) -> Option<VesselConfig> {
        None
    }

    /// The vessel's state at time `t_s` (s).
    fn state(&self, t_s: f64) -> VesselState;
    /// Sea-surface elevation (m, above still water) at world (x, y) at time `t_s`,
    /// consistent with the motion (for drawing the sea).
    fn wave_elevation_m(&self, t_s: f64, x_m: f64, y_m: f64) -> f64;

    /// The elevation on a grid: element `j * xs.len() + i` is at (xs[i], ys[j]).
    /// Models with many components override it with something faster than
    /// point-by-point evaluation.
    fn wave_elevation_grid_m(&self, t_s: f64, xs: &[f64], ys: &[f64]) -> Vec<f64> {
        ys.iter()
            .flat_map(|y| xs.iter().map(move |x| (*x, *y)))
            .map(|(x, y)| self.wave_elevation_m(t_s, x, y))
            .collect()
    }
}

/// Vessel motion as a scenario file or the CLI gives it.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum VesselConfig {
    /// No motion.
    Still,
    /// Harmonic motion per DOF (the source's reference motion by default).
    Regular(RegularConfig),
    /// JONSWAP sea state through response amplitude operators.
    Irregular(IrregularConfig),
    /// Another model's motion, set by a co-simulation master (never in a
    /// file: a session's checkpoint carries it).
    #[serde(skip)]
    Held(HeldMotion),
}

impl VesselConfig {
    /// Checks the motion's settings; keys are written `vessel.…`.
    pub fn validate(&self) -> Result<(), crate::config::validate::Invalid> {
        match self {
            VesselConfig::Still => Ok(()),
            VesselConfig::Regular(c) => c.validate(),
            VesselConfig::Irregular(c) => c.validate(),
            VesselConfig::Held(_) => Ok(()),
        }
    }

    /// Builds the motion model; `rao_toml` is the RAO table text for irregular seas.
    pub fn build(&self) -> Result<Box<dyn VesselMotion>, RaoError> {
        Ok(match self {
            VesselConfig::Still => Box::new(RegularMotion::new(RegularConfig::still())),
            VesselConfig::Regular(c) => Box::new(RegularMotion::new(c.clone())),
            VesselConfig::Irregular(c) => Box::new(IrregularSea::from_config(c)?),
            VesselConfig::Held(m) => Box::new(*m),
        })
    }
}
