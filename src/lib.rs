//! gangway-sim: an offshore motion-compensated gangway on a moving vessel,
//! its hydraulics, control and safety systems, driven as a training session.
//!
//! The crate is in layers; each depends only on those above it:
//!
//! | layer | modules | what it is |
//! |---|---|---|
//! | [`model`] | `model` | the URDF read into geometry, inertia and limits |
//! | [`physics`] | `kinematics`, `dynamics`, `contact`, `integrator`, `trig`, `units` | the mechanics |
//! | [`plant`] | `hydraulics`, `vessel`, `control`, `safety`, `sim` | the machine on its vessel, stepped |
//! | [`config`] | `params`, `param_ranges`, `validate`, `scenario`, `scene` | the files a run is made of, checked |
//! | [`drive`] | `session`, `record`, `playback`, `exercise`, `runner`, `sweep` | a session and its one driver |
//! | [`output`] | `trace`, `report`, `compare` | what a run leaves behind |
//! | `gui` (feature `gui`) | `app`, `render`, `ui`, `screenshot` | the window, the renderer, the panels |
//! | `serve` (feature `server`) | `serve` | the instructor console: HTTP + WebSocket |
//!
//! Everything above `gui` builds and tests without any graphics crate
//! (`cargo test --no-default-features --lib`). Data flows one way: URDF +
//! parameters → [`model::Model`] → [`Session`] → [`Sample`] → the trace, the
//! renderer and the panels; inputs go back as [`Action`]s through
//! [`Session::apply`].
//!
//! Each module is also re-exported at the crate root under its own name
//! (`gangway_sim::hydraulics`, `gangway_sim::session`), the paths its
//! documentation uses.

pub mod config;
pub mod drive;
pub mod fmu;
#[cfg(feature = "gui")]
pub mod gui;
pub mod model;
pub mod output;
pub mod physics;
pub mod plant;
#[cfg(feature = "server")]
pub mod serve;

pub use config::{joystick, param_ranges, params, scenario, scene, validate};
pub use drive::{exercise, playback, record, runner, session, sweep};
#[cfg(feature = "gui")]
pub use gui::{app, render, screenshot, ui};
pub(crate) use output::plot;
pub use output::{compare, report, trace};
pub use physics::{contact, dynamics, integrator, kinematics, trig, units};
pub use plant::{control, hydraulics, safety, sim, vessel};

/// The built-in scene URDF (`assets/gangway.urdf`), compiled in.
pub const DEFAULT_URDF: &str = include_str!("../assets/gangway.urdf");

pub use scenario::Scenario;
pub use scene::Scene;
pub use session::{Action, Session};
pub use sim::Sample;
