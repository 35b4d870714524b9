//! The trace: what a run records of its samples. [`schema`] is the one table of
//! columns; [`summary`] gathers `summary.json`; [`plots`] says what is plotted;
//! [`TraceWriter`] writes `trace.csv`.

pub mod decimal;
pub mod json;
pub mod plots;
mod readout;
pub mod schema;
pub mod summary;
mod thinned;

pub use json::to_json_pretty;
pub use readout::readout;
pub use schema::{column, Column, PanelSpec, Scale, Series, COLUMNS};
pub use summary::{ConditionSource, ConditionStat, ForceStats, Range, RunInfo, Summary, SummaryBuilder, SETTLE_S};
pub use thinned::Thinned;

use crate::plant::sim::Sample;
use std::io::Write;

/// Where a trace goes: appended to, and cut back to a length when a write
/// fails (a file; a `Vec` in tests).
pub trait TraceSink: Write {
    /// Cuts the sink back to `len` bytes (the last whole row).
    fn truncate(&mut self, len: u64) -> std::io::Result<()>;
}

impl TraceSink for std::fs::File {
    fn truncate(&mut self, len: u64) -> std::io::Result<()> {
        use std::io::{Seek, SeekFrom};
        self.set_len(len)?;
        self.seek(SeekFrom::Start(len)).map(|_| ())
    }
}

impl TraceSink for Vec<u8> {
    fn truncate(&mut self, len: u64) -> std::io::Result<()> {
        Vec::truncate(self, len as usize);
        Ok(())
    }
}

/// Rows are written to the sink in whole rows, this many bytes at a time at most.
const TRACE_CHUNK_BYTES: usize = 64 * 1024;

/// `trace.csv`: the schema's header, then one row per recorded sample. Rows
/// reach the sink whole: they are gathered in memory and written at row
/// boundaries, and a failed write (a full disk) cuts the file back to its
/// last whole row, so what is on disk is always valid CSV.
pub struct TraceWriter<W: TraceSink> {
    sink: W,
    pending: Vec<u8>,
    /// Bytes known to be on the sink, all whole rows.
    committed: u64,
    /// Numbers with every bit (see [`schema::row_with`]).
    exact: bool,
}

impl<W: TraceSink> TraceWriter<W> {
    pub fn new(sink: W) -> Result<Self, csv::Error> {
        Self::with_precision(sink, false)
    }

    /// A trace whose numbers carry every bit when `exact`.
    pub fn with_precision(sink: W, exact: bool) -> Result<Self, csv::Error> {
        let mut t = Self {
            sink,
            pending: Vec::new(),
            committed: 0,
            exact,
        };
        t.push(schema::header())?;
        t.commit()?;
        Ok(t)
    }

    fn push<I, F>(&mut self, cells: I) -> Result<(), csv::Error>
    where
        I: IntoIterator<Item = F>,
        F: AsRef<[u8]>,
    {
        let mut w = csv::WriterBuilder::new()
            .buffer_capacity(1024)
            .from_writer(&mut self.pending);
        w.write_record(cells)?;
        w.flush()?;
        Ok(())
    }

    /// Writes the pending rows; on failure cuts the sink back to its last
    /// whole row and says why.
    fn commit(&mut self) -> std::io::Result<()> {
        if self.pending.is_empty() {
            return Ok(());
        }
        match self.sink.write_all(&self.pending).and_then(|_| self.sink.flush()) {
            Ok(()) => {
                self.committed += self.pending.len() as u64;
                self.pending.clear();
                Ok(())
            }
            Err(e) => {
                self.pending.clear();
                let _ = self.sink.truncate(self.committed);
                Err(e)
            }
        }
    }

    pub fn write(&mut self, s: &Sample) -> Result<(), csv::Error> {
        self.push(schema::row_with(s, self.exact))?;
        if self.pending.len() >= TRACE_CHUNK_BYTES {
            self.commit()?;
        }
        Ok(())
    }

    /// Writes every pending row.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.commit()
    }

    /// Bytes on the sink, all whole rows.
    pub fn committed_bytes(&self) -> u64 {
        self.committed
    }

    pub fn into_inner(self) -> W {
        self.sink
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A disk with `free` bytes left: writes past it fail half-way, as a full
    /// disk does (the bytes that fit are written, then ENOSPC).
    struct SmallDisk {
        data: Vec<u8>,
        free: usize,
    }

    impl Write for SmallDisk {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            let room = self.free.saturating_sub(self.data.len());
            if room == 0 {
                return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
            }
            let n = room.min(buf.len());
            self.data.extend_from_slice(&buf[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl TraceSink for SmallDisk {
        fn truncate(&mut self, len: u64) -> std::io::Result<()> {
            self.data.truncate(len as usize);
            Ok(())
        }
    }

    #[test]
    fn a_full_disk_leaves_whole_rows_and_says_so() {
        let session = crate::drive::session::Session::load(
            crate::drive::scenario::Scenario::load("amc").expect("built-in"),
            &Default::default(),
            &Default::default(),
        )
        .expect("starts");
        let s = session.sample();
        let mut t = TraceWriter::new(SmallDisk {
            data: Vec::new(),
            free: 200_000,
        })
        .expect("the header fits");
        let mut failed = None;
        for k in 0..2000 {
            if let Err(e) = t.write(&s) {
                failed = Some((k, e.to_string()));
                break;
            }
        }
        let (k, e) = failed.expect("the disk fills");
        assert!(e.contains("No space left") || e.contains("os error 28"), "{e}");
        let disk = t.into_inner().data;
        let text = String::from_utf8(disk).expect("text");
        assert!(text.ends_with('\n'), "the file ends on a whole row");
        let cols = COLUMNS.len();
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<_> = reader.records().collect::<Result<_, _>>().expect("valid CSV");
        assert!(!rows.is_empty() && rows.len() < k, "{} rows kept of {k}", rows.len());
        assert!(rows.iter().all(|r| r.len() == cols), "every row whole");
    }
}
