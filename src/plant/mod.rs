//! The machine on its vessel: the hydraulic circuit, the vessel's motion,
//! the control system, the safety system, and the simulation that steps
//! them together on the mechanics.

pub mod control;
pub mod hydraulics;
pub mod limits;
pub mod safety;
pub mod sim;
pub mod vessel;
