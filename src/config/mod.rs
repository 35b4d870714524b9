//! The parameter file, read and checked: every subsystem's parameters, the
//! ranges they are checked against (one table), the sea states the model
//! represents, the joystick's mapping, and the [`validate::Checker`] that
//! every file of a run (parameters, scenarios, sweeps, suites) is checked by.
//! It sits below everything that reads a parameter.

pub mod joystick;
pub mod limits;
pub mod param_ranges;
pub mod params;
pub mod sea_limits;
pub mod validate;
