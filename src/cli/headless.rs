//! The headless commands of the binary: `run`, `compare` and `sweep` (the
//! printing around the library's runner, comparison and sweep).

use super::{Cli, CompareArgs, ReplayArgs, RunArgs, SweepArgs};
use anyhow::{Context, Result};
use std::path::PathBuf;

/// The URDF and parameter files the command line names (built-in otherwise).
pub(crate) fn source(cli: &Cli) -> gangway_sim::plant::scene::SceneSource {
    gangway_sim::plant::scene::SceneSource {
        urdf: cli.urdf.clone(),
        params: cli.params.clone(),
    }
}

/// The scenario of a headless command and the Ctrl-C flag: Ctrl-C stops the run
/// cleanly, the trace so far flushed and the summary written.
fn headless_setup(
    scenario: &str,
) -> Result<(
    gangway_sim::drive::scenario::Scenario,
    std::sync::Arc<std::sync::atomic::AtomicBool>,
)> {
    let scenario = gangway_sim::drive::scenario::Scenario::load(scenario)?;
    Ok((scenario, interrupt_flag()))
}

/// The flag that Ctrl-C or SIGTERM sets: the command then stops cleanly. One
/// flag for the process (the handler can be set only once), however many
/// parts of a command ask for it.
pub(crate) fn interrupt_flag() -> std::sync::Arc<std::sync::atomic::AtomicBool> {
    static FLAG: std::sync::OnceLock<std::sync::Arc<std::sync::atomic::AtomicBool>> = std::sync::OnceLock::new();
    FLAG.get_or_init(|| {
        let interrupt = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let flag = interrupt.clone();
        let _ = ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::Relaxed));
        interrupt
    })
    .clone()
}

pub(crate) fn run_scenario(cli: &Cli, a: &RunArgs) -> Result<()> {
    let (scenario, interrupt) = headless_setup(&a.scenario)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    let opts = gangway_sim::drive::runner::RunOptions {
        out_dir: out.clone(),
        duration_s: a.duration,
        dt_s: a.dt,
        sample_hz: a.sample_hz,
        progress: true,
        controller: a.controller.clone(),
        scene: source(cli),
        plots: !a.no_plots,
        exact_trace: a.exact_trace,
    };
    let mut recorder = match &a.record {
        Some(path) => {
            let mut header =
                gangway_sim::drive::record::Header::new(&scenario, &opts.scene, a.controller.clone(), a.dt)
                    .with_context(|| format!("{}: reading the model files", path.display()))?;
            header.duration_s = a.duration;
            header.sample_hz = Some(a.sample_hz);
            Some(gangway_sim::drive::record::Recorder::create(path, &header)?)
        }
        None => None,
    };
    let mut sinks: Vec<&mut dyn gangway_sim::drive::session::Sink> = Vec::new();
    if let Some(r) = recorder.as_mut() {
        sinks.push(r);
    }
    let result = gangway_sim::drive::runner::run_with(&scenario, &opts, &interrupt, &mut |_| {}, &mut sinks);
    // the recording is finished whatever became of the run
    if let Some(r) = recorder {
        r.finish()?;
    }
    let summary = result?;
    for r in &summary.refusals {
        eprintln!("warning: {r}");
    }
    outln!(
        "{}: {:.1} s simulated in {:.2} s ({:.0}x real time), controller {}; outputs in {}",
        summary.scenario,
        summary.simulated_s,
        summary.wall_time_s,
        summary.real_time_factor,
        summary.controller,
        out.display()
    );
    for line in gangway_sim::output::trace::readout(&summary) {
        outln!("{line}");
    }
    Ok(())
}

pub(crate) fn compare(cli: &Cli, a: &CompareArgs) -> Result<()> {
    let (scenario, interrupt) = headless_setup(&a.scenario)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}-compare", scenario.name)));
    let opts = gangway_sim::drive::runner::RunOptions {
        out_dir: out.clone(),
        duration_s: a.duration,
        dt_s: None,
        sample_hz: gangway_sim::drive::runner::TRACE_SAMPLE_HZ,
        progress: true,
        controller: None,
        scene: source(cli),
        plots: true,
        exact_trace: false,
    };
    let summaries = gangway_sim::drive::compare::compare(&scenario, &a.presets, &opts, &interrupt)?;
    outln!(
        "| preset | compensation x | compensation z | residual x (mm) | residual z (mm) | force min/mean/max (N) | conditions raised |"
    );
    outln!("|---|---|---|---|---|---|---|");
    for s in &summaries {
        let pct = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.2} %", 100.0 * v));
        let f = &s.contact_force_after_settle_n;
        let force = if f.max > 0.0 {
            format!("{:.0} / {:.0} / {:.0}", f.min, f.mean, f.max)
        } else {
            "-".into()
        };
        let alarms: Vec<&str> = s.conditions.keys().map(String::as_str).collect();
        outln!(
            "| {} | {} | {} | {:.1} | {:.1} | {} | {} |",
            s.controller,
            pct(s.compensation_x),
            pct(s.compensation_z),
            s.residual_tip_range_x_m * 1e3,
            s.residual_tip_range_z_m * 1e3,
            force,
            if alarms.is_empty() {
                "none".into()
            } else {
                alarms.join(", ")
            }
        );
    }
    outln!("plot: {}", out.join("compare.png").display());
    #[cfg(feature = "gui")]
    if let Some(video) = &a.video {
        super::pictures::compare_video(cli, a, video)?;
    }
    Ok(())
}

pub(crate) fn sweep(cli: &Cli, a: &SweepArgs) -> Result<()> {
    use gangway_sim::drive::sweep::{self, Shard, SweepOptions, SweepSpec};
    if a.inputs[0] == "merge" {
        let dirs: Vec<PathBuf> = a.inputs[1..].iter().map(PathBuf::from).collect();
        let done = sweep::merge(&dirs, &a.out)?;
        outln!(
            "merged {} cases from {} shards into {}",
            done.cases,
            dirs.len(),
            a.out.display()
        );
        return Ok(());
    }
    if a.inputs.len() > 1 {
        anyhow::bail!(
            "sweep: one sweep file at a time (got {:?}); `sweep merge DIR...` joins shards",
            a.inputs
        );
    }
    let (mut spec, mut text) = SweepSpec::load(&a.inputs[0])?;
    if a.grid && !spec.search.is_grid() {
        // the folder keeps the sweep it ran: this file, as a grid
        spec.search = sweep::Search::Grid;
        text = toml::to_string(&spec).context("writing the sweep as a grid")?;
    }
    let shard = match &a.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::from_env(|k| std::env::var(k).ok())?.unwrap_or(Shard::WHOLE),
    };
    let interrupt = interrupt_flag();
    let opts = SweepOptions {
        out_dir: a.out.clone(),
        jobs: a.jobs,
        shard,
        scene: source(cli),
        progress: true,
        early_stop: !a.full_runs,
    };
    let start = std::time::Instant::now();
    let done = sweep::run(&spec, &text, &opts, &interrupt)?;
    outln!(
        "{}: shard {}/{}, {} cases ({} run now, {} on disk already{}) in {:.1} s; {}",
        spec.name,
        shard.index,
        shard.count,
        done.cases,
        done.ran,
        done.cases - done.ran,
        if done.rejudged > 0 {
            format!(
                ", {} of them judged again by the new criteria without running",
                done.rejudged
            )
        } else {
            String::new()
        },
        start.elapsed().as_secs_f64(),
        if done.report {
            format!("report in {}", a.out.join("operability.csv").display())
        } else {
            "merge the shards with `gangway-sim sweep merge DIR...`".to_string()
        }
    );
    Ok(())
}

pub(crate) fn replay(cli: &Cli, a: &ReplayArgs) -> Result<()> {
    let (rec, scene) = open_recording(cli, &a.file, a.force, "replaying")?;
    let path = a.file.display().to_string();
    let scenario = rec.scenario(&path)?;
    let interrupt = interrupt_flag();
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}-replay", scenario.name)));
    // a window recording ran as long as its end says
    let dt = recorded_dt_s(&rec, &scene)?;
    let duration_s = rec.header.duration_s.or(rec.end_step.map(|n| n as f64 * dt));
    let opts = gangway_sim::drive::runner::RunOptions {
        out_dir: out.clone(),
        duration_s,
        dt_s: rec.header.dt_s,
        sample_hz: rec
            .header
            .sample_hz
            .unwrap_or(gangway_sim::drive::runner::TRACE_SAMPLE_HZ),
        progress: true,
        controller: rec.header.preset.clone(),
        scene,
        plots: !a.no_plots,
        exact_trace: false,
    };
    let mut records = rec.checked_records();
    let summary = gangway_sim::drive::runner::run_with(&scenario, &opts, &interrupt, &mut |_| {}, &mut [&mut records])?;
    let check = records.check;
    outln!(
        "{path}: replayed {} actions over {:.1} s ({:.0}x real time); outputs in {}",
        rec.records.len(),
        summary.simulated_s,
        summary.real_time_factor,
        out.display()
    );
    match check.first_divergence {
        None if check.checked > 0 => outln!(
            "{path}: the replay passed through all {} of the recording's checkpoints, bit for bit",
            check.checked
        ),
        None => {}
        Some(step) => eprintln!(
            "warning: {path}: at step {step} (t = {:.3} s) the replay's state is not the recorded checkpoint's \
             ({} checkpoints compared): from there on this is not the recorded session (another build, or other model files)",
            step as f64 * dt,
            check.checked
        ),
    }
    Ok(())
}

/// Reads a recording for `replay`, `score` or `report` (`doing`: what the
/// warnings say is done anyway): a cut recording warns and gives what it
/// has; one of other model files is refused, or with `force` warned about.
pub(crate) fn open_recording(
    cli: &Cli,
    file: &std::path::Path,
    force: bool,
    doing: &str,
) -> Result<(
    gangway_sim::drive::record::Recording,
    gangway_sim::plant::scene::SceneSource,
)> {
    use gangway_sim::drive::record::Recording;
    let path = file.display().to_string();
    let rec = Recording::read(file)?;
    if let Some(where_) = &rec.stopped {
        eprintln!(
            "warning: {path}: {where_}; {doing} the {} records before it",
            rec.records.len()
        );
    }
    let scene = source(cli);
    if let Err(e) = rec.check_model(&scene, &path) {
        if !force {
            return Err(e.into());
        }
        eprintln!("warning: {e} ({doing} anyway: --force)");
    }
    Ok((rec, scene))
}

/// The step a recording ran at: its own, or the parameter file's.
pub(crate) fn recorded_dt_s(
    rec: &gangway_sim::drive::record::Recording,
    scene: &gangway_sim::plant::scene::SceneSource,
) -> Result<f64> {
    let params = match &scene.params {
        Some(p) => gangway_sim::config::params::Params::from_file(p)?,
        None => gangway_sim::config::params::Params::builtin(),
    };
    Ok(params.step_s(rec.header.dt_s))
}
