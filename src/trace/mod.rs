//! The trace: what a run records of its samples. [`schema`] is the one table of
//! columns; [`summary`] gathers `summary.json`; [`plots`] says what is plotted;
//! [`TraceWriter`] writes `trace.csv`.

pub mod plots;
pub mod schema;
pub mod summary;
mod thinned;

pub use schema::{column, Column, PanelSpec, Scale, Series, COLUMNS};
pub use summary::{AlarmStat, ForceStats, Range, RunInfo, Summary, SummaryBuilder, SETTLE_S};
pub use thinned::Thinned;

use crate::sim::Sample;
use std::io::Write;

/// `trace.csv`: the schema's header, then one row per recorded sample.
pub struct TraceWriter<W: Write> {
    csv: csv::Writer<W>,
}

impl<W: Write> TraceWriter<W> {
    pub fn new(out: W) -> Result<Self, csv::Error> {
        let mut csv = csv::Writer::from_writer(out);
        csv.write_record(schema::header())?;
        Ok(Self { csv })
    }
    pub fn write(&mut self, s: &Sample) -> Result<(), csv::Error> {
        self.csv.write_record(schema::row(s))
    }
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.csv.flush()
    }
}

/// Points a PNG plot keeps at least (1100 px wide: two points a pixel and more);
/// a longer run is thinned evenly, so memory does not grow with its length.
pub const PLOT_POINTS: usize = 4000;

/// Trace rows and live-plot points are this far apart in simulated time unless
/// asked otherwise, s (50 Hz: smooth lines for the 0.1–1 Hz motions).
pub const PLOT_SAMPLE_PERIOD_S: f64 = 0.02;

/// Every how many steps of `dt_s` a stream of `rate_hz` takes a sample (≥ 1).
pub fn decimation(dt_s: f64, rate_hz: f64) -> u64 {
    ((1.0 / dt_s) / rate_hz).round().max(1.0) as u64
}
