//! The machine on its vessel: the scene it is built from (the URDF, the
//! parameters and the vessel's motion), the hydraulic circuit, the vessel's
//! motion, the bumper's contact with the platform, the control system, the
//! safety system, the actions an operator or instructor sends it, the
//! vessel's station keeping (its slow motion under DP, wind and current),
//! and the simulation that steps them together on the mechanics.

pub mod action;
pub mod contact;
pub mod control;
pub mod hydraulics;
pub mod safety;
pub mod scene;
pub mod sim;
pub mod station;
pub mod vessel;
