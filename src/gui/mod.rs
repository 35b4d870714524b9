//! The graphical front end (feature `gui`): the window and its simulation
//! thread, the renderer, the egui panels, offscreen screenshots and their
//! comparison with goldens, and videos of runs. It
//! depends on the core; nothing in the core depends on it.

pub mod app;
#[cfg(target_os = "linux")]
pub mod joystick;
pub mod render;
pub mod screenshot;
pub mod shots;
pub mod ui;
pub mod video;
