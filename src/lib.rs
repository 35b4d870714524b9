//! gangway-sim: an offshore motion-compensated gangway on a moving vessel,
//! its hydraulics, control and safety systems, driven as a training session.
//!
//! The crate is in layers, listed from the bottom; each uses only those
//! below it, and every import names the layer it reaches
//! (`crate::plant::hydraulics::Network`):
//!
//! | layer | modules | what it is |
//! |---|---|---|
//! | [`math`] | `trig`, `units` | the sine and cosine every machine computes alike, and unit conversions |
//! | [`config`] | `validate`, `params`, `param_ranges`, `limits`, `sea_limits`, `joystick` | the parameter file, its ranges, and the checker every file is read through |
//! | [`model`] | `kinematics`, the URDF | the URDF read into geometry, inertia and limits, and its kinematics |
//! | [`physics`] | `dynamics`, `integrator` | the mechanics |
//! | [`plant`] | `scene`, `hydraulics`, `vessel`, `contact`, `control`, `safety`, `action`, `sim` | the machine on its vessel, stepped |
//! | [`output`] | `trace`, `plot`, `run_status`, `image_diff`, `xml` | what a run writes, and how |
//! | [`drive`] | `scenario`, `session`, `live`, `record`, `playback`, `exercise`, `runner`, `compare`, `report`, `sweep` | a session, its one driver and what drives it |
//! | [`fmi`] | | the gangway and the vessel as FMI 2.0 co-simulation units |
//! | `serve` (feature `server`) | | the instructor console: HTTP + WebSocket |
//! | `gui` (feature `gui`) | `app`, `render`, `ui`, `screenshot`, `shots`, `video` | the window, the renderer, the panels |
//!
//! `tests/layers.rs` reads every `crate::` path in `src/` and fails on one
//! that reaches up this order. Everything below `gui` builds and tests
//! without a graphics crate (`cargo test --no-default-features --lib`).
//!
//! Data flows one way: URDF + parameters → [`model::Model`] →
//! [`drive::session::Session`] → [`plant::sim::Sample`] → the trace, the
//! renderer and the panels; inputs go back as [`plant::action::Action`]s
//! through [`drive::session::Session::apply`].
//!
//! The crate root re-exports the few types a library user starts from:
//! [`Scenario`], [`Scene`], [`Session`], [`Action`], [`Sample`] and
//! [`DEFAULT_URDF`]. Everything else is reached by its layer's path.

pub mod math;

pub mod config;
pub mod model;

pub mod physics;

pub mod plant;

pub mod output;

pub mod drive;

pub mod fmi;

#[cfg(feature = "server")]
pub mod serve;

#[cfg(feature = "gui")]
pub mod gui;

pub use drive::scenario::Scenario;
pub use drive::session::Session;
pub use model::DEFAULT_URDF;
pub use plant::action::Action;
pub use plant::scene::Scene;
pub use plant::sim::Sample;
