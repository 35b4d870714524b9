//! What a run leaves behind: the trace and its summary, plots, the debrief
//! report, and the comparison of two runs.

pub mod image_diff;
pub(crate) mod plot;
pub mod run_status;
pub mod trace;
pub mod xml;
