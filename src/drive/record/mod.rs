//! Recordings: a session is its scenario plus the live actions it received,
//! each at its step, so a recording of those *is* the session (the model is
//! deterministic).
//!
//! Format `gangway-recording`, version 3: UTF-8 JSON lines, append-only.
//! - line 1, the header: `{"format": "gangway-recording", "version": 3,
//!   "build": "0.1.0", "scenario_name": …, "scenario_toml": …, "urdf_fnv64": …,
//!   "params_fnv64": …, "preset": …, "dt_s": …, "references": …}`: the
//!   scenario embedded whole (its seeds with it), the FNV-1a 64 fingerprints
//!   of the URDF and parameter texts, the preset, step, duration and trace
//!   rate given on the command line (null: the scenario's), and the
//!   recording this one resumes.
//! - then one line per live action: `{"step": 1234, "action": …}`, in order;
//!   the action is applied before the step from `step` to `step + 1`;
//! - among them, every [`CHECKPOINT_EVERY_S`] of simulated time, a checkpoint
//!   of the whole session after the step to `step`: `{"checkpoint": {"step":
//!   5000, "fnv64": …, "state": "…"}}`, the state as hex of its bincode bytes
//!   ([`crate::drive::session::Session::state_bytes`]) and their FNV-1a 64. A
//!   playback seeks from them without running the session from the start;
//!   `replay` checks that its session passes through each of them;
//! - last, when the session ends (a window closed, a reset): `{"end_step": N}`,
//!   the steps it ran (a replay without a duration of its own runs that long).
//!
//! The recorder flushes at least every second of wall time and at the end,
//! so a crash loses at most the last second. A reader takes every complete
//! line and stops at the first truncated or corrupt one, saying where.
//! Versions 1 (no checkpoints) and 2 are read as well. A version 2 file's
//! checkpoints hold the session's state as it was before the station keeping
//! and the DP alert (the safety system's conditions grew by one), so they are
//! skipped: its records replay it, and a playback makes its own checkpoints
//! by a first pass, as for version 1.

use crate::drive::session::{Action, Session};
use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use thiserror::Error;

mod checkpoint;
mod paths;
mod replay;
use checkpoint::*;
pub use checkpoint::{fnv64_bytes, Checkpoint};

pub use paths::{default_path, utc_stamp};
pub use replay::{CheckedRecords, CheckpointCheck, RecordsDue, ReplayError, Replayed};

pub const FORMAT: &str = "gangway-recording";
/// The folder the window records into.
pub const DEFAULT_DIR: &str = "recordings";
pub const VERSION: u32 = 3;
/// The first version whose checkpoints this build's session reads.
pub const CHECKPOINTS_SINCE: u32 = 3;
/// The oldest version this build reads.
pub const OLDEST_VERSION: u32 = 1;

/// Simulated time between a recording's checkpoints, s.
pub const CHECKPOINT_EVERY_S: f64 = 10.0;

/// [`CHECKPOINT_EVERY_S`] in steps of `dt_s` (at least one).
pub fn checkpoint_every_steps(dt_s: f64) -> u64 {
    (CHECKPOINT_EVERY_S / dt_s).round().max(1.0) as u64
}

/// How often the recorder flushes, at most this long after a record.
pub const FLUSH_EVERY: Duration = Duration::from_secs(1);

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub format: String,
    pub version: u32,
    /// The build that recorded it (the crate version).
    pub build: String,
    pub scenario_name: String,
    pub scenario_toml: String,
    pub urdf_fnv64: String,
    pub params_fnv64: String,
    pub preset: Option<String>,
    pub dt_s: Option<f64>,
    /// A headless run's duration and trace rate (null: the scenario's, 100 Hz).
    pub duration_s: Option<f64>,
    pub sample_hz: Option<f64>,
    /// The recording this one resumes, if any.
    pub references: Option<String>,
    /// The exercise the session was (its name or file), which `score` uses.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exercise: Option<String>,
    /// The recording of the session that a reset in the same window ended
    /// (the window's sessions in order: each file names the one before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub follows: Option<String>,
    /// Who was at the controls, and who instructed (an exercise with `--trainee`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trainee: Option<crate::drive::records::Person>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instructor: Option<crate::drive::records::Person>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub step: u64,
    pub action: Action,
}

/// The last line of a finished recording.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct End {
    pub end_step: u64,
}

#[derive(Debug, Error)]
pub enum RecordError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: line 1: not a gangway recording header: {reason}")]
    Header { path: String, reason: String },
    #[error("{path}: format version {found} is not this build's {VERSION}")]
    Version { path: String, found: u32 },
    #[error(
        "{path}: recorded with a different {what} (fingerprint {recorded}, this one {here}): the replay would not be the session; give the same files, or --force to replay anyway"
    )]
    Mismatch {
        path: String,
        what: &'static str,
        recorded: String,
        here: String,
    },
    #[error("{path}: the embedded scenario: {source}")]
    Scenario {
        path: String,
        #[source]
        source: Box<crate::drive::scenario::ScenarioError>,
    },
}

/// FNV-1a, 64 bits, of `text`, in hex: a fingerprint of a model file (not a
/// cryptographic hash: it tells two versions of a file apart).
pub fn fnv64(text: &str) -> String {
    fnv64_bytes(text.as_bytes())
}

/// Takes trainee `id`'s name out of the header of the recording at `path`
/// (the first line; the file is written again whole, through a temporary
/// file beside it). Returns whether the header named them.
pub fn scrub_person(path: &Path, id: &str) -> std::io::Result<bool> {
    let text = std::fs::read_to_string(path)?;
    let (first, rest) = text.split_once('\n').unwrap_or((&text, ""));
    let mut header: serde_json::Value =
        serde_json::from_str(first).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))?;
    let named = header.get("trainee").and_then(|t| t.get("id")).and_then(|v| v.as_str()) == Some(id);
    if !named {
        return Ok(false);
    }
    if let Some(h) = header.as_object_mut() {
        h.remove("trainee");
    }
    let tmp = path.with_extension("jsonl.scrub");
    std::fs::write(&tmp, format!("{header}\n{rest}"))?;
    std::fs::rename(&tmp, path)?;
    Ok(true)
}

/// The texts of the URDF and parameter files a scene source reads.
pub fn model_texts(source: &crate::plant::scene::SceneSource) -> std::io::Result<(String, String)> {
    let urdf = match &source.urdf {
        Some(p) => std::fs::read_to_string(p)?,
        None => crate::model::DEFAULT_URDF.to_string(),
    };
    let params = match &source.params {
        Some(p) => std::fs::read_to_string(p)?,
        None => crate::config::params::DEFAULT_PARAMS_TOML.to_string(),
    };
    Ok((urdf, params))
}

impl Header {
    /// The header of a session of `scenario` on `source`'s files.
    pub fn new(
        scenario: &crate::drive::scenario::Scenario,
        source: &crate::plant::scene::SceneSource,
        preset: Option<String>,
        dt_s: Option<f64>,
    ) -> std::io::Result<Self> {
        let (urdf, params) = model_texts(source)?;
        Ok(Self {
            format: FORMAT.into(),
            version: VERSION,
            build: env!("CARGO_PKG_VERSION").into(),
            scenario_name: scenario.name.clone(),
            scenario_toml: scenario.source_text.clone(),
            urdf_fnv64: fnv64(&urdf),
            params_fnv64: fnv64(&params),
            preset,
            dt_s,
            duration_s: None,
            sample_hz: None,
            references: None,
            exercise: None,
            follows: None,
            trainee: None,
            instructor: None,
        })
    }
}

/// Writes a recording as a session runs.
pub struct Recorder {
    out: std::io::BufWriter<std::fs::File>,
    path: PathBuf,
    last_flush: Instant,
    /// The first write error, kept for [`Recorder::finish`].
    error: Option<std::io::Error>,
    /// Whether the session's state can be checkpointed (not when its vessel
    /// motion cannot name its config: a playback then runs from the start).
    can_checkpoint: bool,
}

impl Recorder {
    pub fn create(path: &Path, header: &Header) -> Result<Self, RecordError> {
        let io = |source| RecordError::Io {
            path: path.display().to_string(),
            source,
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let file = std::fs::File::create(path).map_err(io)?;
        let mut r = Self {
            out: std::io::BufWriter::new(file),
            path: path.to_path_buf(),
            last_flush: Instant::now(),
            error: None,
            can_checkpoint: true,
        };
        r.line(&serde_json::to_string(header).map_err(|e| io(e.into()))?);
        r.flush();
        match r.error.take() {
            Some(e) => Err(io(e)),
            None => Ok(r),
        }
    }

    fn line(&mut self, text: &str) {
        if self.error.is_none() {
            if let Err(e) = writeln!(self.out, "{text}") {
                self.error = Some(e);
            }
        }
    }

    /// Records an action applied at `step`.
    pub fn record(&mut self, step: u64, action: &Action) {
        let rec = Record {
            step,
            action: action.clone(),
        };
        match serde_json::to_string(&rec) {
            Ok(t) => self.line(&t),
            Err(e) => self.error = Some(e.into()),
        }
        if self.last_flush.elapsed() >= FLUSH_EVERY {
            self.flush();
        }
    }

    /// Records a checkpoint: the session's `state` after the step to `step`.
    pub fn checkpoint(&mut self, step: u64, state: &[u8]) {
        let line = CheckpointLine {
            checkpoint: CheckpointBody {
                step,
                fnv64: fnv64_bytes(state),
                state: to_hex(state),
            },
        };
        match serde_json::to_string(&line) {
            Ok(t) => self.line(&t),
            Err(e) => self.error = Some(e.into()),
        }
        if self.last_flush.elapsed() >= FLUSH_EVERY {
            self.flush();
        }
    }

    /// Notes that the session ended after `steps` steps (its last line).
    pub fn end(&mut self, steps: u64) {
        match serde_json::to_string(&End { end_step: steps }) {
            Ok(t) => self.line(&t),
            Err(e) => self.error = Some(e.into()),
        }
        self.flush();
    }

    pub fn flush(&mut self) {
        self.last_flush = Instant::now();
        if let Err(e) = self.out.flush() {
            self.error.get_or_insert(e);
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes; the first error of the whole recording, if any.
    pub fn finish(mut self) -> Result<(), RecordError> {
        self.flush();
        match self.error.take() {
            Some(source) => Err(RecordError::Io {
                path: self.path.display().to_string(),
                source,
            }),
            None => Ok(()),
        }
    }
}

/// On the driver, a recorder records every live action the session receives
/// and a checkpoint every [`CHECKPOINT_EVERY_S`]; its owner ends and finishes
/// it.
impl crate::drive::session::Sink for Recorder {
    fn action(&mut self, _session: &Session, applied: &crate::drive::session::AppliedAction) {
        if applied.live {
            self.record(applied.step, &applied.action);
        }
    }

    fn after_step(&mut self, session: &Session) -> crate::drive::session::Flow {
        if self.can_checkpoint && session.steps().is_multiple_of(checkpoint_every_steps(session.dt_s())) {
            match session.state_bytes() {
                Ok(state) => self.checkpoint(session.steps(), &state),
                Err(_) => self.can_checkpoint = false,
            }
        }
        crate::drive::session::Flow::Continue
    }
}

/// A recording as read.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub header: Header,
    pub records: Vec<Record>,
    /// The session's checkpoints, in step order (none in a version 1 file).
    pub checkpoints: Vec<Checkpoint>,
    /// The steps the session ran, when it ended cleanly.
    pub end_step: Option<u64>,
    /// Where the reader stopped before the end: `line N: reason`.
    pub stopped: Option<String>,
}

impl Recording {
    /// Reads `path`: the header must be whole; the records are taken up to
    /// the first one that is truncated, corrupt or out of order.
    pub fn read(path: &Path) -> Result<Self, RecordError> {
        let p = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|source| RecordError::Io {
            path: p.clone(),
            source,
        })?;
        Self::from_reader(std::io::BufReader::new(file), &p)
    }

    pub fn from_reader(reader: impl BufRead, path: &str) -> Result<Self, RecordError> {
        let mut lines = reader.lines();
        let first = match lines.next() {
            Some(Ok(l)) => l,
            Some(Err(e)) => {
                return Err(RecordError::Header {
                    path: path.into(),
                    reason: e.to_string(),
                })
            }
            None => {
                return Err(RecordError::Header {
                    path: path.into(),
                    reason: "the file is empty".into(),
                })
            }
        };
        let header: Header = serde_json::from_str(&first).map_err(|e| RecordError::Header {
            path: path.into(),
            reason: e.to_string(),
        })?;
        if header.format != FORMAT {
            return Err(RecordError::Header {
                path: path.into(),
                reason: format!("format '{}', not '{FORMAT}'", header.format),
            });
        }
        if !(OLDEST_VERSION..=VERSION).contains(&header.version) {
            return Err(RecordError::Version {
                path: path.into(),
                found: header.version,
            });
        }
        let mut records: Vec<Record> = Vec::new();
        let mut checkpoints: Vec<Checkpoint> = Vec::new();
        let mut stopped = None;
        let mut end_step = None;
        for (k, line) in lines.enumerate() {
            let n = k + 2;
            if let Some(end) = line.as_ref().ok().and_then(|l| serde_json::from_str::<End>(l).ok()) {
                end_step = Some(end.end_step);
                continue;
            }
            if end_step.is_some() {
                stopped = Some(format!("line {n}: a record after the end"));
                break;
            }
            let line = match line {
                Ok(l) => l,
                Err(e) => {
                    stopped = Some(format!("line {n}: truncated or corrupt record ({e})"));
                    break;
                }
            };
            // the last step seen: a record or a checkpoint (at or after it)
            let seen = records
                .last()
                .map(|r| r.step)
                .max(checkpoints.last().map(|c| c.step))
                .unwrap_or(0);
            if line.starts_with("{\"checkpoint\"") {
                if header.version < CHECKPOINTS_SINCE {
                    continue;
                }
                let parsed = serde_json::from_str::<CheckpointLine>(&line)
                    .map_err(CheckpointLineError::from)
                    .and_then(CheckpointLine::decode);
                match parsed {
                    Ok((step, _)) if step < seen => {
                        stopped = Some(format!(
                            "line {n}: a checkpoint at step {step} comes before step {seen}"
                        ));
                        break;
                    }
                    Ok((step, state)) => checkpoints.push(Checkpoint {
                        step,
                        next_record: records.len(),
                        state,
                    }),
                    Err(e) => {
                        stopped = Some(format!("line {n}: truncated or corrupt checkpoint ({e})"));
                        break;
                    }
                }
                continue;
            }
            let parsed = serde_json::from_str::<Record>(&line).map_err(|e| e.to_string());
            match parsed {
                Ok(r) if r.step < seen => {
                    stopped = Some(format!(
                        "line {n}: step {} comes before step {seen}, the previous line's",
                        r.step
                    ));
                    break;
                }
                Ok(r) => records.push(r),
                Err(e) => {
                    stopped = Some(format!("line {n}: truncated or corrupt record ({e})"));
                    break;
                }
            }
        }
        Ok(Self {
            header,
            records,
            checkpoints,
            end_step,
            stopped,
        })
    }

    /// Checks the recording against the files a replay would use; `Err`
    /// names what differs.
    pub fn check_model(&self, source: &crate::plant::scene::SceneSource, path: &str) -> Result<(), RecordError> {
        let (urdf, params) = model_texts(source).map_err(|e| RecordError::Io {
            path: path.into(),
            source: e,
        })?;
        for (what, recorded, here) in [
            ("URDF", &self.header.urdf_fnv64, fnv64(&urdf)),
            ("parameter file", &self.header.params_fnv64, fnv64(&params)),
        ] {
            if *recorded != here {
                return Err(RecordError::Mismatch {
                    path: path.into(),
                    what,
                    recorded: recorded.clone(),
                    here,
                });
            }
        }
        Ok(())
    }

    /// The embedded scenario.
    pub fn scenario(&self, path: &str) -> Result<crate::drive::scenario::Scenario, RecordError> {
        let mut s = crate::drive::scenario::Scenario::from_toml(
            &self.header.scenario_toml,
            &format!("{path} (embedded scenario)"),
        )
        .map_err(|source| RecordError::Scenario {
            path: path.into(),
            source: Box::new(source),
        })?;
        s.name = self.header.scenario_name.clone();
        Ok(s)
    }
}
