//! The live session: a [`Session`](crate::drive::session::Session) stepped in
//! real time on its own thread, its handle, the [`Command`]s that go to it
//! and the [`Status`] it publishes. The window and the instructor console are
//! two front ends on it; neither owns it.

mod command;
pub mod sim_thread;
mod status;

pub use command::{Command, VesselChoice, SPEED_RANGE};
pub use status::{SafetyView, Status};
