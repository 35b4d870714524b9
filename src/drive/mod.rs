//! What drives a session: the session and its one driver, recordings and
//! their replay and playback, exercises and their score, the headless run,
//! and operability sweeps.

pub mod compare;
pub mod exercise;
pub mod live;
pub mod playback;
pub mod record;
pub mod records;
pub mod report;
pub mod runner;
pub mod scenario;
pub mod session;
pub mod sweep;
