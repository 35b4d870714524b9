//! The graphical front end (feature `gui`): the window and its simulation
//! thread, the renderer, the egui panels, and offscreen screenshots. It
//! depends on the core; nothing in the core depends on it.

pub mod app;
#[cfg(target_os = "linux")]
pub mod joystick;
pub mod render;
pub mod screenshot;
pub mod ui;
