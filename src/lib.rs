//! gangway-sim core: the model, kinematics, dynamics, vessel motion and contact of
//! an offshore motion-compensated gangway. No graphics code lives here.
//!
//! Data flows one way: URDF + parameters → [`model::Model`] → simulation state →
//! snapshot → renderer and UI.

#[cfg(feature = "gui")]
pub mod app;
pub mod compare;
pub mod contact;
pub mod control;
pub mod dynamics;
pub mod exercise;
pub mod hydraulics;
pub mod integrator;
pub mod kinematics;
pub mod model;
pub mod param_ranges;
pub mod params;
pub mod playback;
pub(crate) mod plot;
pub mod record;
#[cfg(feature = "gui")]
pub mod render;
pub mod report;
pub mod runner;
pub mod safety;
pub mod scenario;
pub mod scene;
#[cfg(feature = "gui")]
pub mod screenshot;
pub mod session;
pub mod sim;
pub mod sweep;
pub mod trace;
pub mod trig;
#[cfg(feature = "gui")]
pub mod ui;
pub mod units;
pub mod validate;
pub mod vessel;

/// The built-in scene URDF (`assets/gangway.urdf`), compiled in.
pub const DEFAULT_URDF: &str = include_str!("../assets/gangway.urdf");

pub use scenario::Scenario;
pub use scene::Scene;
pub use session::{Action, Session};
pub use sim::Sample;
