//! Operability sweeps: which sea states can this gangway work in? A sweep file
//! ([`spec`]) gives the axes and the criteria; every case ([`case`]) is a
//! closed-loop run reduced to a few figures. Cases run on every core (rayon),
//! can be split into deterministic shards (`--shard K/N`, or a Slurm job
//! array, or a Kubernetes Indexed Job) and merged; the outputs are the same,
//! bit for bit, however the work was split.
//!
//! An output folder holds `sweep.toml` (the file), `sweep.json` (its
//! fingerprint and the shard), `cases/NNNNN.json` (one per finished case: an
//! interrupted sweep keeps them, and a re-run does only the missing ones) and,
//! once every case is there, `operability.csv`, `operability.json` and
//! `operability.png`.

pub mod case;
pub mod light;
mod merge;
mod report;
pub mod search;
mod shard;
pub mod spec;
pub use merge::merge;
pub use shard::Shard;

pub use case::CaseResult;
pub use spec::{Case, Search, SpecError, SweepMode, SweepSpec};

use crate::plant::scene::{SceneError, SceneSource};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SweepError {
    #[error(transparent)]
    Spec(#[from] SpecError),
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error("--shard {given}: {reason}")]
    Shard { given: String, reason: String },
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {reason}", path.display())]
    Corrupt { path: PathBuf, reason: String },
    #[error("{}: holds the sweep {found}, not {want}: {what}; use another --out", dir.display())]
    OtherSweep {
        dir: PathBuf,
        /// The folder's sweep, its shard and its fingerprint, as it reads.
        found: String,
        want: String,
        /// What differs, as it reads ("the sweep files differ in hs_m, seeds").
        what: String,
    },
    #[error("merge: {0}")]
    Merge(String),
    #[error("control.preset: no preset '{0}' in the parameter file")]
    Preset(String),
    #[error("interrupted: {done} of {total} cases are on disk; run the same command again to finish")]
    Interrupted { done: usize, total: usize },
    #[error(transparent)]
    Plot(#[from] crate::output::plot::PlotError),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// `sweep.json`: what an output folder holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub sweep: String,
    pub fingerprint: String,
    pub shard: Shard,
    pub cases_in_sweep: usize,
    /// The parameter file's in-service sea limit (`[safety.envelope] hs_m`),
    /// which the machine's verdict applies and the compensation's sets aside.
    #[serde(default)]
    pub in_service_hs_m: Option<crate::plant::safety::Limits>,
    /// [`SweepSpec::cases_fingerprint`]: a folder of the same sweep is
    /// judged again when only its criteria change.
    #[serde(default)]
    pub cases_fingerprint: Option<String>,
}

/// How a sweep is run.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    pub out_dir: PathBuf,
    /// Worker threads (default: every core).
    pub jobs: Option<usize>,
    pub shard: Shard,
    pub scene: SceneSource,
    pub progress: bool,
    /// Stop a case whose verdict is already a fail (`--full-runs` turns it off).
    pub early_stop: bool,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutcome {
    /// Cases of this shard.
    pub cases: usize,
    /// Of those, run now (the rest were on disk already).
    pub ran: usize,
    /// Whether the operability outputs were written (a whole sweep, not a shard).
    pub report: bool,
    /// Cases on disk judged again, not run again, because only the
    /// criteria changed since they ran.
    pub rejudged: usize,
}

fn case_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("cases").join(format!("{index:05}.json"))
}

fn read_case(path: &Path) -> Result<CaseResult, SweepError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    serde_json::from_str(&text).map_err(|e| SweepError::Corrupt {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

fn write_atomically(path: &Path, text: &str) -> Result<(), SweepError> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// What [`prepare`] found in the folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Prepared {
    /// A new folder, or the same sweep to resume.
    Ready,
    /// The same sweep under other criteria: the stored cases are to be
    /// judged again.
    Rejudge,
}

/// Prepares `dir` for `spec`: a new folder gets the file and the manifest; one
/// that holds the same sweep and shard is resumed; one that holds the same
/// sweep under other criteria gets the new file and manifest, and its cases
/// are judged again; anything else is refused, saying what differs.
fn prepare(
    dir: &Path,
    spec: &SweepSpec,
    text: &str,
    shard: Shard,
    in_service_hs_m: crate::plant::safety::Limits,
) -> Result<Prepared, SweepError> {
    std::fs::create_dir_all(dir.join("cases")).map_err(io(dir))?;
    let manifest = Manifest {
        sweep: spec.name.clone(),
        fingerprint: spec.fingerprint(),
        shard,
        cases_in_sweep: spec.cases().len(),
        in_service_hs_m: Some(in_service_hs_m),
        cases_fingerprint: Some(spec.cases_fingerprint()),
    };
    let path = dir.join("sweep.json");
    if path.exists() {
        let stored = std::fs::read_to_string(&path).map_err(io(&path))?;
        let found: Manifest = serde_json::from_str(&stored).map_err(|e| SweepError::Corrupt {
            path: path.clone(),
            reason: e.to_string(),
        })?;
        if found.fingerprint == manifest.fingerprint && found.shard == shard {
            return Ok(Prepared::Ready);
        }
        if found.cases_fingerprint == manifest.cases_fingerprint && found.shard == shard {
            write_spec(dir, text, &manifest)?;
            return Ok(Prepared::Rejudge);
        }
        return Err(SweepError::OtherSweep {
            dir: dir.to_path_buf(),
            found: format!(
                "'{} shard {}/{}' (fingerprint {})",
                found.sweep, found.shard.index, found.shard.count, found.fingerprint
            ),
            want: format!(
                "'{} shard {}/{}' ({})",
                manifest.sweep, shard.index, shard.count, manifest.fingerprint
            ),
            what: what_differs(dir, &found, spec, shard),
        });
    }
    write_spec(dir, text, &manifest)?;
    Ok(Prepared::Ready)
}

/// The sweep file and the manifest of a folder.
fn write_spec(dir: &Path, text: &str, manifest: &Manifest) -> Result<(), SweepError> {
    write_atomically(&dir.join("sweep.toml"), text)?;
    let json = serde_json::to_string_pretty(manifest).unwrap_or_default();
    write_atomically(&dir.join("sweep.json"), &json)
}

/// Why a folder's sweep is not `spec`, as it reads.
fn what_differs(dir: &Path, found: &Manifest, spec: &SweepSpec, shard: Shard) -> String {
    if found.shard != shard {
        return format!(
            "it is shard {}/{}, not {}/{} (shards count from 0)",
            found.shard.index, found.shard.count, shard.index, shard.count
        );
    }
    let path = dir.join("sweep.toml");
    let stored = std::fs::read_to_string(&path)
        .ok()
        .and_then(|t| SweepSpec::from_toml(&t, &path.display().to_string()).ok());
    let Some(stored) = stored else {
        return "its sweep.toml cannot be read to compare".into();
    };
    let keys = stored.differences(spec);
    if keys.is_empty() {
        return "its cases were judged by an older build of the simulator".into();
    }
    format!("the sweep files differ in {}", keys.join(", "))
}

/// Judges every case of `mine` on disk again by `spec`'s criteria. A case
/// that stopped early holds its figures up to its stop only: it is judged
/// again where the new criteria still find it failed for good there, and
/// removed, to be run again, where they do not.
fn rejudge(dir: &Path, spec: &SweepSpec, mine: &[Case]) -> Result<usize, SweepError> {
    let mut n = 0;
    for c in mine {
        let path = case_path(dir, c.index);
        if !path.exists() {
            continue;
        }
        let r = case::judged(read_case(&path)?, spec);
        let r = match r.stopped_at_s {
            None => r,
            Some(t_s) => match case::still_decided(&r, spec, t_s) {
                Some(by) => CaseResult { stopped_by: by, ..r },
                None => {
                    std::fs::remove_file(&path).map_err(io(&path))?;
                    continue;
                }
            },
        };
        write_atomically(&path, &serde_json::to_string_pretty(&r).unwrap_or_default())?;
        n += 1;
    }
    Ok(n)
}

/// Runs the cases of `opts.shard` that are not on disk yet; a whole sweep then
/// writes the operability report.
pub fn run(
    spec: &SweepSpec,
    text: &str,
    opts: &SweepOptions,
    interrupt: &AtomicBool,
) -> Result<SweepOutcome, SweepError> {
    // the scene once, to check the preset and fail early on a bad file
    let probe = opts.scene.load(&crate::plant::vessel::VesselConfig::Still)?;
    if let Some(p) = &spec.preset {
        if !probe.params.control.presets.contains_key(p) {
            return Err(SweepError::Preset(p.clone()));
        }
    }
    let dir = &opts.out_dir;
    let in_service_hs_m = probe.params.safety.envelope.hs_m;
    let prepared = prepare(dir, spec, text, opts.shard, in_service_hs_m)?;
    let mine = shard_cases(spec, opts.shard);
    let rejudged = match prepared {
        Prepared::Rejudge => rejudge(dir, spec, &mine)?,
        Prepared::Ready => 0,
    };
    let bar = (opts.progress && std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let todo = mine.iter().filter(|c| !case_path(dir, c.index).exists()).count();
        let b = indicatif::ProgressBar::new(todo as u64);
        let what = if spec.search.is_grid() {
            "{bar:40} {pos}/{len} cases, eta {eta}"
        } else {
            "{bar:40} {pos} cases run (the search needs at most {len}), {elapsed}"
        };
        b.set_style(
            indicatif::ProgressStyle::with_template(what).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let ran = std::sync::atomic::AtomicUsize::new(0);
    // a case's result: from disk, or run now and written (`None`: interrupted)
    let eval = |c: &Case| -> Result<Option<CaseResult>, SweepError> {
        let path = case_path(dir, c.index);
        if path.exists() {
            return read_case(&path).map(Some);
        }
        let scene = opts
            .scene
            .load(&crate::plant::vessel::VesselConfig::Irregular(spec.sea(c)))?;
        let Some(r) = case::run_case(spec, c, scene, interrupt, opts.early_stop) else {
            return Ok(None);
        };
        let json = serde_json::to_string_pretty(&r).unwrap_or_default();
        write_atomically(&path, &json)?;
        ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if let Some(b) = &bar {
            b.inc(1);
        }
        Ok(Some(r))
    };
    let work = || -> Result<Option<Vec<CaseResult>>, SweepError> {
        match spec.search {
            Search::Grid => {
                let all: Vec<Option<CaseResult>> = mine.par_iter().map(eval).collect::<Result<_, _>>()?;
                Ok(all.into_iter().collect())
            }
            Search::Limits => {
                let groups: Vec<search::Group> = shard_groups(spec, opts.shard);
                let found: Vec<Option<Vec<CaseResult>>> = groups
                    .par_iter()
                    .map(|g| search::search_group(g, &mut |c| eval(c)))
                    .collect::<Result<_, _>>()?;
                Ok(found
                    .into_iter()
                    .collect::<Option<Vec<_>>>()
                    .map(|v| v.into_iter().flatten().collect()))
            }
        }
    };
    let results = match opts.jobs {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map_err(|e| SweepError::Merge(format!("cannot start {n} worker threads: {e}")))?
            .install(work)?,
        None => work()?,
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let Some(mut results) = results else {
        let done = mine.iter().filter(|c| case_path(dir, c.index).exists()).count();
        return Err(SweepError::Interrupted {
            done,
            total: mine.len(),
        });
    };
    results.sort_by_key(|r| r.case.index);
    let report = opts.shard == Shard::WHOLE;
    if report {
        report::write(dir, spec, &results, Some(in_service_hs_m))?;
    }
    Ok(SweepOutcome {
        cases: results.len(),
        ran: ran.into_inner(),
        report,
        rejudged,
    })
}

/// The cases a shard holds: every K-th case of the grid, or, for a search,
/// every K-th group's (a group is searched whole).
fn shard_cases(spec: &SweepSpec, shard: Shard) -> Vec<Case> {
    match spec.search {
        Search::Grid => spec.cases().into_iter().filter(|c| shard.holds(c.index)).collect(),
        Search::Limits => shard_groups(spec, shard)
            .into_iter()
            .flat_map(|g| g.lines.into_iter().flatten())
            .collect(),
    }
}

fn shard_groups(spec: &SweepSpec, shard: Shard) -> Vec<search::Group> {
    search::groups(spec)
        .into_iter()
        .filter(|g| shard.holds(g.index))
        .collect()
}
