//! The mechanics of the gangway: the articulated-body dynamics of the
//! model's three bodies and the integrator that steps them.

pub mod dynamics;
pub mod integrator;
