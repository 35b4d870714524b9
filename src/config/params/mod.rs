//! The parameter file (`assets/params.toml`): every number of the model that the
//! URDF does not carry, loaded and validated at start-up. Errors name the key.

pub mod control;
pub mod hydraulics;
pub mod safety;

use crate::config::validate::{parse_toml, read_text, Checker, FileError, Invalid};
use serde::Deserialize;
use std::path::Path;
use thiserror::Error;

/// Why a parameter file was rejected.
#[derive(Debug, Error)]
pub enum ParamsError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{file}: key {source}")]
    Invalid {
        file: String,
        #[source]
        source: Invalid,
    },
}

/// All model parameters.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub simulation: SimulationParams,
    pub environment: EnvironmentParams,
    pub actuators: ActuatorParams,
    pub contact: ContactParams,
    pub hydraulics: hydraulics::HydraulicParams,
    pub control: control::ControlParams,
    pub safety: safety::SafetyParams,
    pub joystick: super::joystick::JoystickParams,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimulationParams {
    /// Default fixed step of the mechanical integrator, s.
    pub dt_s: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentParams {
    /// Gravitational acceleration, m/s² (acts along world −z).
    pub gravity_m_s2: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ActuatorParams {
    /// Slew gear ratio r (motor angle / slew angle).
    pub slew_gear_ratio: f64,
    /// Telescopic cylinder length when fully retracted (s_shortest), m.
    pub tele_cyl_shortest_m: f64,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Bumper stiffness K_b, N/m.
    pub stiffness_n_m: f64,
    /// Bumper damping, N·s/m (0 = the source's pure spring).
    pub damping_n_s_m: f64,
}

/// The longest fixed step accepted, s: a bound on user input, not a
/// stability proof (the convergence tests verify 2 ms against 0.5 ms; the
/// divergence guard stops a run whose step is too long for its oil columns).
pub const DT_MAX_S: f64 = 0.01;

/// The built-in parameter file, compiled in so the binary runs anywhere.
pub const DEFAULT_PARAMS_TOML: &str = include_str!("../../../assets/params.toml");

impl Params {
    /// The fixed step a session takes, s: `asked` (a command line's or a
    /// recording's), else this file's `simulation.dt_s`. A scene checks it
    /// ([`Scene::resolve_step`](crate::plant::scene::Scene::resolve_step)).
    pub fn step_s(&self, asked: Option<f64>) -> f64 {
        asked.unwrap_or(self.simulation.dt_s)
    }

    /// The built-in parameters (`assets/params.toml`).
    pub fn builtin() -> Self {
        Self::from_toml(DEFAULT_PARAMS_TOML, "assets/params.toml")
            .expect("the built-in parameter file is valid (tested)")
    }

    /// Reads and validates a parameter file.
    pub fn from_file(path: &Path) -> Result<Self, ParamsError> {
        let file = path.display().to_string();
        let text = read_text(path, "parameter file")?;
        Self::from_toml(&text, &file)
    }

    /// Parses and validates parameter TOML; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ParamsError> {
        let params: Params = parse_toml(text, file)?;
        // every number against its physical range, then the tables' own rules
        let doc: toml::Table = parse_toml(text, file)?;
        crate::config::param_ranges::check(&doc).map_err(|source| ParamsError::Invalid {
            file: file.to_string(),
            source,
        })?;
        params.validate(file)?;
        Ok(params)
    }

    /// The tables' rules between fields (each number's range is checked
    /// against the range table before).
    fn validate(&self, file: &str) -> Result<(), ParamsError> {
        let mut c = Checker::new("");
        c.nested(self.hydraulics.validate());
        c.nested(self.control.validate());
        c.nested(self.safety.validate());
        c.finish().map_err(|source| ParamsError::Invalid {
            file: file.to_string(),
            source,
        })
    }
}
