//! The headless scenario runner: drives a [`Session`], writes `trace.csv`,
//! `summary.json` and PNG plots. On an error or an interrupt the trace written so
//! far is complete and flushed, and the summary says how the run ended.

use crate::drive::scenario::Scenario;
use crate::drive::session::{Ended, Flow, RunStatus, Session, SessionError, SessionOptions, Sink, SinkChain};
use crate::output::plot::{plot_panels, Panel, PlotError};
use crate::output::trace::plots::PNG_PLOTS;
use crate::output::trace::{decimation, RunInfo, SummaryBuilder, Thinned, TraceWriter, PLOT_POINTS};
use crate::plant::sim::{Sample, SimError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use thiserror::Error;

pub use crate::output::trace::{ConditionSource, ConditionStat, ForceStats, Range, Summary, SETTLE_S};

#[derive(Debug, Error)]
pub enum RunError {
    #[error(transparent)]
    Session(#[from] SessionError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("{}: cannot write the output: {source}", path.display())]
    Output {
        path: PathBuf,
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("{option} {value}: {reason}")]
    Option {
        option: &'static str,
        value: f64,
        reason: String,
    },
    #[error("interrupted at t = {0:.3} s; the trace up to then is written")]
    Interrupted(f64),
    #[error("{}: another run (process {pid}) is writing there; give another --out, or remove {LOCK_FILE} if that process is gone", dir.display())]
    Busy { dir: PathBuf, pid: u32 },
}

/// The file that marks an output folder as in use, with the writer's process id.
pub const LOCK_FILE: &str = ".gangway-sim.lock";

/// One run at a time writes to an output folder: two would interleave their
/// rows. The lock is released when dropped; one left by a process that died is
/// taken over.
struct OutputLock(PathBuf);

impl OutputLock {
    fn acquire(dir: &Path) -> Result<Self, RunError> {
        let path = dir.join(LOCK_FILE);
        for _ in 0..2 {
            match std::fs::OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut f) => {
                    let _ = write!(f, "{}", std::process::id());
                    return Ok(Self(path));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let pid: Option<u32> = std::fs::read_to_string(&path).ok().and_then(|t| t.trim().parse().ok());
                    let alive = pid.is_some_and(|p| Path::new(&format!("/proc/{p}")).exists());
                    match pid {
                        Some(pid) if alive => {
                            return Err(RunError::Busy {
                                dir: dir.to_path_buf(),
                                pid,
                            })
                        }
                        // a stale lock (its process is gone, or it is unreadable): take it over
                        _ => {
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => return Err(output_error(&path, e)),
            }
        }
        Err(output_error(
            &path,
            std::io::Error::other("cannot take the output lock"),
        ))
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn output_error(path: &Path, e: impl std::error::Error + Send + Sync + 'static) -> RunError {
    RunError::Output {
        path: path.to_path_buf(),
        source: Box::new(e),
    }
}

/// Trace rows per simulated second that the command line writes unless told
/// (`run --sample-hz`), and that a replay of a recording which names none
/// writes (every fifth step at the default 2 ms step).
pub const TRACE_SAMPLE_HZ: f64 = 100.0;

/// How to run a scenario.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    pub duration_s: Option<f64>,
    pub dt_s: Option<f64>,
    pub sample_hz: f64,
    /// Show a progress bar (on a terminal) for runs that take over a second.
    pub progress: bool,
    /// Controller preset, overriding the scenario's.
    pub controller: Option<String>,
    /// The URDF and parameter files (built-in by default).
    pub scene: crate::plant::scene::SceneSource,
    /// Write the PNG plots (a sweep or a soak does not need them).
    pub plots: bool,
    /// Write every trace number with all its bits (the shortest text that
    /// reads back as the same f64) instead of ten significant digits.
    pub exact_trace: bool,
}

impl RunOptions {
    /// A quiet run into `out_dir`: the scenario's own duration, step and
    /// controller on the built-in model files, a 10 Hz trace at ten digits,
    /// no plots and no progress bar.
    pub fn quiet(out_dir: PathBuf) -> Self {
        Self {
            out_dir,
            duration_s: None,
            dt_s: None,
            sample_hz: 10.0,
            progress: false,
            controller: None,
            scene: Default::default(),
            plots: false,
            exact_trace: false,
        }
    }
}

/// The options besides the step (which the session has resolved), against
/// that step.
fn check_options(opts: &RunOptions, dt: f64, duration: f64) -> Result<(), RunError> {
    let bad = |option, value, reason: String| Err(RunError::Option { option, value, reason });
    if !(duration.is_finite() && duration > 0.0) {
        return bad("--duration", duration, "must be a positive number of seconds".into());
    }
    if !(opts.sample_hz.is_finite() && opts.sample_hz > 0.0 && opts.sample_hz <= 1.0 / dt + 1e-9) {
        return bad(
            "--sample-hz",
            opts.sample_hz,
            format!("must be positive and at most the step rate {:.0} Hz", 1.0 / dt),
        );
    }
    Ok(())
}

/// Runs a scenario and writes its outputs into `opts.out_dir`.
pub fn run(scenario: &Scenario, opts: &RunOptions, interrupt: &AtomicBool) -> Result<Summary, RunError> {
    run_with(scenario, opts, interrupt, &mut |_| {}, &mut [])
}

/// What `session` knows at a run's end, for [`SummaryBuilder::finish`].
pub(crate) fn run_info(session: &Session, status: RunStatus, wall_time_s: f64) -> RunInfo {
    let net = &session.rig().plant.net;
    RunInfo {
        scenario: session.scenario().name.clone(),
        status,
        wall_time_s,
        newton_iterations: net.newton_iterations,
        substepped_steps: net.substepped_steps,
        unconverged_steps: net.unconverged_steps,
        controller: session.rig().controller.preset_name().to_string(),
        refusals: session.refusals().iter().map(|r| r.to_string()).collect(),
        alarm_log: session.rig().safety.log().to_vec(),
        alarm_log_dropped: session.rig().safety.log_dropped(),
    }
}

/// [`run`], handing every trace row's sample to `on_row` as well, with
/// `sinks` on the session's driver before the run's own (a replay's records,
/// a checkpoint check, a test's change of solver).
pub fn run_with(
    scenario: &Scenario,
    opts: &RunOptions,
    interrupt: &AtomicBool,
    on_row: &mut dyn FnMut(&Sample),
    sinks: &mut [&mut dyn Sink],
) -> Result<Summary, RunError> {
    let session_opts = SessionOptions {
        dt_s: opts.dt_s,
        controller: opts.controller.clone(),
    };
    // the session resolves the step (a refused --dt is the option's error);
    // the other options are checked against it before anything is written
    let scene = opts.scene.load(&scenario.vessel).map_err(SessionError::from)?;
    let mut session = Session::new(scenario.clone(), scene, &session_opts).map_err(|e| match (e, opts.dt_s) {
        (SessionError::Step(step), Some(dt)) => RunError::Option {
            option: "--dt",
            value: dt,
            reason: step.reason(),
        },
        (e, _) => RunError::from(e),
    })?;
    let dt = session.dt_s();
    let duration = opts.duration_s.unwrap_or(scenario.duration_s);
    check_options(opts, dt, duration)?;
    let out = &opts.out_dir;
    std::fs::create_dir_all(out).map_err(|e| output_error(out, e))?;
    let _lock = OutputLock::acquire(out)?;
    let trace_path = out.join("trace.csv");
    let file = std::fs::File::create(&trace_path).map_err(|e| output_error(&trace_path, e))?;
    let trace = TraceWriter::with_precision(file, opts.exact_trace).map_err(|e| output_error(&trace_path, e))?;
    let steps = session.step_at(duration);
    let mut rows = RunRows {
        trace,
        trace_path: &trace_path,
        on_row,
        // the plots' samples, thinned: memory stays flat however long the run
        samples: Thinned::new(PLOT_POINTS),
        summary: SummaryBuilder::new(dt, session.rig().plant.scene.model.limits),
        every: decimation(dt, opts.sample_hz),
        last: steps,
        interrupt,
        progress: opts.progress.then(|| Progress::new(steps)),
        error: None,
    };
    // one sample per step serves the summary and, every `every` steps, the trace
    let first = session.sample();
    rows.summary.add(session.steps(), &first);
    rows.record(first)?;
    let start = Instant::now();
    let outcome = match session.run(steps, &mut [&mut SinkChain(sinks), &mut rows]) {
        Ok(Ended::Reached) => Ok(()),
        Ok(Ended::Stopped) => Err(rows.error.take().unwrap_or(RunError::Interrupted(session.t_s()))),
        Err(e) => Err(e.into()),
    };
    if let Some(p) = rows.progress.take() {
        p.finish();
    }
    let wall = start.elapsed().as_secs_f64();
    rows.trace.flush().map_err(|e| output_error(&trace_path, e))?;
    let RunRows { summary, samples, .. } = rows;
    let status = match &outcome {
        Ok(()) => RunStatus::Completed,
        Err(RunError::Interrupted(_)) => RunStatus::Interrupted,
        Err(e) => RunStatus::Error(e.to_string()),
    };
    let summary = summary.finish(run_info(&session, status, wall));
    let summary_path = out.join("summary.json");
    let json = crate::output::trace::to_json_pretty(&summary).map_err(|e| output_error(&summary_path, e))?;
    std::fs::File::create(&summary_path)
        .and_then(|mut f| f.write_all(json.as_bytes()))
        .map_err(|e| output_error(&summary_path, e))?;
    if opts.plots {
        write_plots(out, &scenario.name, &samples.samples(), &summary)?;
    }
    outcome.map(|_| summary)
}

/// A headless run's own sink: every step's sample to the summary, every
/// `every` steps (and the last) a trace row, the plots' history and `on_row`;
/// it stops the run on an interruption or a trace that cannot be written.
struct RunRows<'a> {
    trace: TraceWriter<std::fs::File>,
    trace_path: &'a Path,
    on_row: &'a mut dyn FnMut(&Sample),
    samples: Thinned,
    summary: SummaryBuilder,
    every: u64,
    last: u64,
    interrupt: &'a AtomicBool,
    progress: Option<Progress>,
    error: Option<RunError>,
}

impl RunRows<'_> {
    fn record(&mut self, s: Sample) -> Result<(), RunError> {
        self.trace.write(&s).map_err(|e| output_error(self.trace_path, e))?;
        (self.on_row)(&s);
        self.samples.push(s);
        Ok(())
    }
}

impl Sink for RunRows<'_> {
    fn after_step(&mut self, session: &Session) -> Flow {
        let k = session.steps();
        let sample = session.sample();
        self.summary.add(k, &sample);
        if k.is_multiple_of(self.every) || k == self.last {
            if let Err(e) = self.record(sample) {
                self.error = Some(e);
                return Flow::Stop;
            }
        }
        if self.interrupt.load(Ordering::Relaxed) {
            self.error = Some(RunError::Interrupted(session.t_s()));
            return Flow::Stop;
        }
        if let Some(p) = self.progress.as_mut().filter(|_| k.is_multiple_of(500)) {
            p.at(k);
        }
        Flow::Continue
    }
}

/// The progress bar: shown after a second, on a terminal only.
struct Progress {
    start: Instant,
    steps: u64,
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    fn new(steps: u64) -> Self {
        Self {
            start: Instant::now(),
            steps,
            bar: None,
        }
    }

    fn at(&mut self, k: u64) {
        if self.bar.is_none()
            && self.start.elapsed().as_secs_f64() > 1.0
            && std::io::IsTerminal::is_terminal(&std::io::stderr())
        {
            let b = indicatif::ProgressBar::new(self.steps);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {percent}% simulated, eta {eta}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            self.bar = Some(b);
        }
        if let Some(b) = &self.bar {
            b.set_position(k);
        }
    }

    fn finish(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}

/// What a plot file shows, as its title says it: the figures that matter for
/// it, not its file name.
fn plot_title(name: &str, file: &str, summary: &Summary) -> String {
    let pct = |c: Option<f64>| c.map_or("—".to_string(), |c| format!("{:.1} %", 100.0 * c));
    match file {
        "tip.png" => format!(
            "{name}: compensation x {}, z {}; residual tip range x {:.1} mm, z {:.1} mm",
            pct(summary.compensation_x),
            pct(summary.compensation_z),
            1e3 * summary.residual_tip_range_x_m,
            1e3 * summary.residual_tip_range_z_m
        ),
        "pressures.png" => format!(
            "{name}: pressures (pump peak {:.0} bar)",
            summary.extremes.get("p_pump_bar").map_or(0.0, |r| r.max)
        ),
        _ => format!("{name}: slew, valves, cylinder speeds and joints"),
    }
}

/// The tip's residual motion: tip minus the AMC/bumper target, mm, on its own
/// axis (the tip's absolute position would hide it at the vessel's scale).
fn excursion_panel(samples: &[Sample]) -> Panel {
    let axis = |k: usize| {
        samples
            .iter()
            .filter_map(|s| {
                s.control
                    .target_in_world
                    .map(|t| (s.t_s, 1e3 * (s.tip_in_world[k] - t[k])))
            })
            .collect::<Vec<_>>()
    };
    Panel {
        title: "tip − AMC target, world (mm): the residual the compensation leaves".into(),
        series: vec![("x".into(), axis(0)), ("y".into(), axis(1)), ("z".into(), axis(2))],
    }
}

/// The schema's PNG plots of the recorded samples; the tip plot starts with
/// the tip's excursion from its target in mm, when there is a target.
fn write_plots(out: &Path, name: &str, samples: &[Sample], summary: &Summary) -> Result<(), RunError> {
    for (file, specs) in &PNG_PLOTS {
        let mut panels: Vec<Panel> = specs
            .iter()
            .map(|p| Panel {
                title: p.title.into(),
                series: p
                    .series
                    .iter()
                    .map(|s| (s.label.to_string(), s.points(samples.iter())))
                    .collect(),
            })
            .collect();
        if *file == "tip.png" && samples.iter().any(|s| s.control.target_in_world.is_some()) {
            panels.insert(0, excursion_panel(samples));
        }
        plot_panels(&out.join(file), &plot_title(name, file, summary), &panels)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `p_luff_b_bar.max` of 120 s of `amc-irregular`/enhanced (the reference
    /// run) with the hydraulic solver's settings `solver`.
    fn luff_rod_side_peak_bar(solver: crate::plant::hydraulics::SolverSettings) -> f64 {
        let sc = Scenario::load("amc-irregular").expect("built-in");
        let scratch = tempfile::Builder::new().prefix("gangway-peak-").tempdir().unwrap();
        let opts = RunOptions {
            out_dir: scratch.path().to_path_buf(),
            duration_s: Some(120.0),
            dt_s: None,
            sample_hz: 1.0,
            progress: false,
            controller: Some("enhanced".into()),
            scene: Default::default(),
            plots: false,
            exact_trace: false,
        };
        let mut solve = crate::drive::session::Before(|s: &mut Session| s.rig_mut().plant.net.solver = solver);
        let summary = run_with(&sc, &opts, &AtomicBool::new(false), &mut |_| {}, &mut [&mut solve]).expect("runs");
        let v = serde_json::to_value(&summary).expect("serialises");
        v["p_luff_b_bar"]["max"].as_f64().expect("a peak")
    }

    /// The luff rod side's peak in `amc-irregular`/enhanced is a sharp event
    /// (a counterbalance valve opening): the default tolerances give the
    /// answer of a solve 100 times tighter, within 0.01 %. An earlier build's
    /// 46.578 bar, from a solver that took a step the line search had cut
    /// short for convergence, is 0.79 % off it. This test is that figure's
    /// oracle: the tighter solve.
    #[test]
    fn the_default_solver_gives_the_converged_peak() {
        let default = crate::plant::hydraulics::SolverSettings::default();
        let tight = crate::plant::hydraulics::SolverSettings {
            tolerance_pa: default.tolerance_pa / 100.0,
            residual_tolerance_pa: default.residual_tolerance_pa / 100.0,
            ..default
        };
        let (p, p_tight) = (luff_rod_side_peak_bar(default), luff_rod_side_peak_bar(tight));
        assert!((p - p_tight).abs() < 1e-4 * p_tight, "{p} vs {p_tight} bar");
        assert!(
            (46.578 - p_tight).abs() > 5e-3 * p_tight,
            "the baseline's figure was right after all: {p_tight}"
        );
    }
}
