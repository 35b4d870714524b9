//! The mechanics of the gangway: forward and inverse kinematics, the
//! articulated-body dynamics, the bumper's contact, the integrator, and the
//! unit conversions and trigonometric tables they share.

pub mod contact;
pub mod dynamics;
pub mod integrator;
pub mod kinematics;
pub mod trig;
pub mod units;
