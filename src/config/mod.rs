//! What a run is made of, read and checked: the parameter file and its range
//! table, the scenario, and the scene (URDF + parameters + vessel motion).

pub mod joystick;
pub mod param_ranges;
pub mod params;
pub mod scenario;
pub mod scene;
pub mod validate;
