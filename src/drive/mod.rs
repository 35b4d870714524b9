//! What drives a session: the session and its one driver, recordings and
//! their replay and playback, exercises and their score, the headless run,
//! and operability sweeps.

pub mod exercise;
pub mod playback;
pub mod record;
pub mod runner;
pub mod session;
pub mod sweep;
