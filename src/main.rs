//! `gangway-sim`: the command-line edge. Errors become messages, never panics.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use gangway_sim::kinematics::JointVector;
use gangway_sim::scene::Scene;
use gangway_sim::vessel::{IrregularConfig, RegularConfig, VesselConfig};
use std::path::PathBuf;

/// `println!` for the command's output that ends the process quietly when
/// stdout is a closed pipe (`gangway-sim score REC | head`): every command
/// prints after its files are written, so nothing is lost. (`println!` panics
/// there.)
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout().lock(), $($arg)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            eprintln!("gangway-sim: cannot write the output: {e}");
            std::process::exit(1);
        }
    }};
}

// the binary's own modules (not part of the library)
#[path = "cli/headless.rs"]
mod headless;
#[path = "cli/modes.rs"]
mod modes;
#[path = "cli/training.rs"]
mod training;
use headless::{compare, replay, run_scenario, source, sweep};

#[derive(Parser, Debug)]
#[command(
    name = "gangway-sim",
    version,
    about = "Simulator of an offshore motion-compensated gangway"
)]
struct Cli {
    /// URDF of the scene (default: the built-in assets/gangway.urdf)
    #[arg(long, global = true)]
    urdf: Option<PathBuf>,
    /// Parameter file (default: the built-in assets/params.toml)
    #[arg(long, global = true)]
    params: Option<PathBuf>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run the default scene with the gangway on its brakes: print the tip's world
    /// pose, the bumper force and the holding forces as the vessel moves
    Passive(PassiveArgs),
    /// Load the model and print what it contains
    Info,
    /// Run a scenario headless: writes DIR/trace.csv, DIR/summary.json and PNG plots
    Run(RunArgs),
    /// Replay a recording headless: regenerates DIR/trace.csv and summary.json
    /// bit for bit as the recorded session wrote (or would have written) them
    Replay(ReplayArgs),
    /// Score a recording of an exercise headless: prints JSON (total, each rule,
    /// pass or fail); exit status 0 passed, 2 failed, 1 an error
    Score(training::ScoreArgs),
    /// The debrief report of a recording: one self-contained HTML file (score,
    /// conditions, timeline, notes, plots)
    Report(training::ReportArgs),
    /// Run a scenario once per controller preset: DIR/PRESET/… and DIR/compare.png
    Compare(CompareArgs),
    /// The closed loop's linear modes at an instant of a scenario: continuous,
    /// sampled at each controller rate with the plant exact, and as the fixed
    /// step integrates it (frequency and damping ratio of each mode)
    Modes(modes::ModesArgs),
    /// Operability sweep over sea states: `sweep FILE --out DIR [--jobs N] [--shard K/N]`,
    /// or `sweep merge SHARD_DIR... --out DIR`
    Sweep(SweepArgs),
    /// Run a scenario headless to a time and render that instant to a PNG (no window)
    #[cfg(feature = "gui")]
    Screenshot(ScreenshotArgs),
    /// Open the interactive 3-D window (the default command)
    #[cfg(feature = "gui")]
    Window(WindowArgs),
    /// Write the scene's meshes, generated from the URDF's collision envelopes
    /// and joints, as DIR/meshes/*.obj (DIR: the URDF's directory)
    #[cfg(feature = "gui")]
    Meshes(MeshesArgs),
    /// Open the window on a training exercise: its briefing, then the session
    /// with its objectives, scored at the end (recorded for `score`)
    #[cfg(feature = "gui")]
    Exercise(ExerciseArgs),
}

#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
struct ExerciseArgs {
    /// A built-in exercise (approach-and-connect, hold-for-transfer,
    /// disconnect-and-stow, emergency) or a path to a TOML file
    name: String,
    /// Controller preset, overriding the exercise's
    #[arg(long)]
    controller: Option<String>,
    /// Open the instructor station as well
    #[arg(long)]
    instructor: bool,
    /// Record nothing (by default the session is recorded into recordings/)
    #[arg(long)]
    no_record: bool,
    /// Quit after this many seconds of wall time (the `--bench` report)
    #[arg(long)]
    bench: Option<f64>,
    #[command(flatten)]
    view: ViewArgs,
}

/// How the 3-D view is lit (the panels change it in the window).
#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
struct ViewArgs {
    /// Time of day: day, dusk or night (floodlights on from dusk)
    #[arg(long, default_value = "day")]
    time_of_day: String,
    /// Floodlights: auto (on from dusk, 220 lx on the walkway), emergency (50 lx), off
    #[arg(long, default_value = "auto")]
    floodlights: String,
    /// Meteorological visibility, m: rain or fog shorten it (default: clear, 1800 m)
    #[arg(long)]
    visibility_m: Option<f64>,
}

#[cfg(feature = "gui")]
impl ViewArgs {
    fn conditions(&self) -> Result<gangway_sim::render::lighting::Conditions> {
        use gangway_sim::render::lighting::{Conditions, Floodlights, TimeOfDay};
        let time_of_day = TimeOfDay::parse(&self.time_of_day)
            .with_context(|| format!("--time-of-day {}: it is one of day, dusk, night", self.time_of_day))?;
        let floodlights = Floodlights::parse(&self.floodlights)
            .with_context(|| format!("--floodlights {}: it is one of auto, emergency, off", self.floodlights))?;
        let (lo, hi) = Conditions::VISIBILITY_RANGE_M;
        let visibility_m = self
            .visibility_m
            .unwrap_or(gangway_sim::render::lighting::CLEAR_VISIBILITY_M);
        if !(lo..=hi).contains(&visibility_m) {
            anyhow::bail!("--visibility-m {visibility_m}: must be {lo} to {hi} m");
        }
        Ok(Conditions {
            time_of_day,
            floodlights,
            visibility_m,
            ripples: true,
        })
    }
}

#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
struct MeshesArgs {
    /// Directory the URDF's `meshes/…` names are relative to (default: the
    /// URDF's own directory; `assets` for the built-in one)
    #[arg(long)]
    out: Option<PathBuf>,
}

#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
struct ScreenshotArgs {
    /// A built-in scenario or a path to a TOML file (default: demo, the default scene)
    #[arg(default_value = "demo")]
    scenario: String,
    /// Simulated time of the picture, s
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    time: f64,
    /// Camera preset: overview, operator, side, tip, platform, console, cctv
    #[arg(long, default_value = "overview")]
    camera: String,
    /// Image size, WIDTHxHEIGHT pixels
    #[arg(long, default_value = "1280x720")]
    size: String,
    /// Output PNG
    #[arg(long, default_value = "screenshot.png")]
    out: PathBuf,
    /// Leave the egui panels out
    #[arg(long)]
    no_ui: bool,
    /// Controller preset (reference, enhanced), overriding the scenario's
    #[arg(long)]
    controller: Option<String>,
    /// Samples per pixel of the 3-D view: 4 (MSAA) or 1
    #[arg(long, default_value_t = 4, value_parser = parse_msaa)]
    msaa: u32,
    /// Leave the CCTV inset (the tip camera, shown with the panels) out
    #[arg(long)]
    no_cctv: bool,
    #[command(flatten)]
    view: ViewArgs,
}

#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
struct WindowArgs {
    /// A built-in scenario or a path to a TOML file (default: demo)
    #[arg(default_value = "demo")]
    scenario: String,
    /// Controller preset (reference, enhanced)
    #[arg(long)]
    controller: Option<String>,
    /// Quit after this many seconds of wall time and print the frame rate and the
    /// simulation's drift against wall time (the `--bench` report)
    #[arg(long, allow_negative_numbers = true)]
    bench: Option<f64>,
    /// Samples per pixel of the 3-D view, 4 (MSAA) or 1 (default: 4 on a GPU, 1 on a software renderer)
    #[arg(long, value_parser = parse_msaa)]
    msaa: Option<u32>,
    /// Open the instructor station (faults, sea state, alarm log); `I` toggles it
    #[arg(long)]
    instructor: bool,
    /// Record nothing (by default every session is recorded into recordings/DATE-SCENARIO.jsonl)
    #[arg(long)]
    no_record: bool,
    /// Take over from a recording: its session, rebuilt exactly as it was at
    /// `--at`, goes on live (recorded into a new file that references it)
    #[arg(long, value_name = "RECORDING")]
    take_over: Option<PathBuf>,
    /// The time to take over at, s (default: where the recording ends)
    #[arg(long, requires = "take_over")]
    at: Option<f64>,
    /// Play a recording back with a timeline: play, pause, speed, seek (the
    /// alarms marked on it), and "Take over" to go on live from any moment
    #[arg(long, value_name = "RECORDING", conflicts_with = "take_over")]
    replay: Option<PathBuf>,
    #[command(flatten)]
    view: ViewArgs,
}

#[derive(clap::Args, Debug, Clone)]
struct SweepArgs {
    /// A sweep file (or the built-in `standard`); or `merge` followed by shard folders
    #[arg(required = true, num_args = 1..)]
    inputs: Vec<String>,
    /// Output folder
    #[arg(long)]
    out: PathBuf,
    /// Worker threads (default: every core)
    #[arg(long)]
    jobs: Option<usize>,
    /// Run the K-th of N deterministic slices (default: from SLURM_ARRAY_TASK_ID /
    /// SLURM_ARRAY_TASK_COUNT or JOB_COMPLETION_INDEX / JOB_COMPLETIONS when set)
    #[arg(long)]
    shard: Option<String>,
}

#[derive(clap::Args, Debug, Clone)]
struct CompareArgs {
    /// A built-in scenario or a path to a TOML file
    scenario: String,
    /// Output folder (default: out/SCENARIO-compare)
    #[arg(long)]
    out: Option<PathBuf>,
    /// Simulated time, s (default: the scenario's)
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Presets to compare, comma-separated
    #[arg(long, value_delimiter = ',', default_value = "reference,enhanced")]
    presets: Vec<String>,
}

#[derive(clap::Args, Debug, Clone)]
struct RunArgs {
    /// A built-in scenario (slew-test, luff-test, telescope-test, amc, amc-loaded,
    /// amc-contact, bumper, amc-irregular) or a path to a TOML file
    scenario: String,
    /// Controller preset (reference, enhanced), overriding the scenario's
    #[arg(long)]
    controller: Option<String>,
    /// Output folder (default: out/SCENARIO)
    #[arg(long)]
    out: Option<PathBuf>,
    /// Simulated time, s (default: the scenario's)
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Fixed step, s (default: the parameter file's)
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Trace rows per simulated second
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    sample_hz: f64,
    /// Write no PNG plots (trace and summary only)
    #[arg(long)]
    no_plots: bool,
    /// Record the session's live actions into FILE (a `gangway-recording`)
    #[arg(long)]
    record: Option<PathBuf>,
}

#[derive(clap::Args, Debug, Clone)]
struct ReplayArgs {
    /// A recording (`run --record` or the window's `recordings/`)
    file: PathBuf,
    /// Output folder (default: out/SCENARIO-replay)
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replay even if the URDF or parameter file differs from the recording's (with a warning)
    #[arg(long)]
    force: bool,
    /// Write no PNG plots (trace and summary only)
    #[arg(long)]
    no_plots: bool,
}

#[derive(clap::Args, Debug, Clone)]
struct PassiveArgs {
    /// Simulated time, s
    #[arg(long, default_value_t = 24.0, allow_negative_numbers = true)]
    duration: f64,
    /// Print interval, s
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    every: f64,
    /// Vessel motion: the spec's reference regular motion, an irregular sea, or none
    #[arg(long, value_enum, default_value_t = Sea::Regular)]
    sea: Sea,
    /// Significant wave height of the irregular sea, m
    #[arg(long, default_value_t = 2.5, allow_negative_numbers = true)]
    hs: f64,
    /// Peak period of the irregular sea, s
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    tp: f64,
    /// Wave heading (towards, from the bow axis), deg; 180 = head seas
    #[arg(long, default_value_t = 180.0, allow_negative_numbers = true)]
    heading: f64,
    /// Random seed of the irregular sea
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Joint values: slew (deg), luff (deg), telescope (m); default: the AMC pose
    #[arg(long, num_args = 3, value_names = ["SLEW_DEG", "LUFF_DEG", "TELESCOPE_M"], default_values_t = [0.0, 0.0, 1.5], allow_negative_numbers = true)]
    joints: Vec<f64>,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq)]
enum Sea {
    Regular,
    Irregular,
    Still,
}

fn main() {
    if let Err(e) = run(Cli::parse()) {
        eprintln!("gangway-sim: error: {}", report(&e));
        std::process::exit(1);
    }
}

/// The error and its causes, each cause only where the message above it does
/// not already quote it (the library's messages name their sources).
fn report(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let c = cause.to_string();
        if !text.contains(&c) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&c);
        }
    }
    text
}

/// The command that no subcommand stands for (`window` with the gui, `passive`
/// without), its arguments parsed by clap from an empty list: the defaults are
/// the ones its `--help` shows, from one source.
fn default_command() -> Command {
    #[cfg(feature = "gui")]
    let name = "window";
    #[cfg(not(feature = "gui"))]
    let name = "passive";
    Cli::try_parse_from(["gangway-sim", name])
        .ok()
        .and_then(|c| c.command)
        .expect("the default command parses with no arguments (tested)")
}

fn run(mut cli: Cli) -> Result<()> {
    let command = cli.command.take().unwrap_or_else(default_command);
    match &command {
        Command::Info => info(&cli),
        Command::Passive(a) => passive(&cli, a),
        Command::Run(a) => run_scenario(&cli, a),
        Command::Replay(a) => replay(&cli, a),
        Command::Score(a) => training::score(&cli, a),
        Command::Report(a) => training::report(&cli, a),
        Command::Compare(a) => compare(&cli, a),
        Command::Sweep(a) => sweep(&cli, a),
        Command::Modes(a) => modes::run(&cli, a),
        #[cfg(feature = "gui")]
        Command::Screenshot(a) => screenshot(&cli, a),
        #[cfg(feature = "gui")]
        Command::Window(a) => window(&cli, a),
        #[cfg(feature = "gui")]
        Command::Meshes(a) => meshes(&cli, a),
        #[cfg(feature = "gui")]
        Command::Exercise(a) => exercise(&cli, a),
    }
}

fn load(cli: &Cli, vessel: &VesselConfig) -> Result<Scene> {
    Scene::load(cli.urdf.as_deref(), cli.params.as_deref(), vessel).context("loading the scene")
}

fn info(cli: &Cli) -> Result<()> {
    let scene = load(cli, &VesselConfig::Still)?;
    let m = &scene.model;
    outln!("{} links; moving bodies:", m.links.len());
    for (k, b) in m.bodies.iter().enumerate() {
        outln!(
            "  {:<10} link {:<10} mass {:8.1} kg  limits [{}, {}]",
            gangway_sim::model::DOF_NAMES[k],
            m.links[b.link].name,
            b.mass.mass_kg,
            m.limits.lower[k],
            m.limits.upper[k]
        );
    }
    let q = JointVector::new(0.0, 0.0, 1.5);
    outln!(
        "D(q) at slew 0, luff 0, telescope 1.5 m:\n{}",
        scene.dynamics.mass_matrix(&q)
    );
    outln!("g(q) = {:?}", scene.dynamics.gravity_forces(&q).as_slice());
    Ok(())
}

fn passive(cli: &Cli, a: &PassiveArgs) -> Result<()> {
    anyhow::ensure!(
        a.duration.is_finite() && a.duration >= 0.0,
        "--duration must be a non-negative number of seconds"
    );
    anyhow::ensure!(
        a.every.is_finite() && a.every > 0.0,
        "--every must be a positive number of seconds"
    );
    let vessel = match a.sea {
        Sea::Regular => VesselConfig::Regular(RegularConfig::reference()),
        Sea::Still => VesselConfig::Still,
        Sea::Irregular => VesselConfig::Irregular(IrregularConfig {
            hs_m: a.hs,
            tp_s: a.tp,
            gamma: 3.3,
            heading_deg: a.heading,
            seed: a.seed,
            components: 120,
        }),
    };
    let scene = load(cli, &vessel)?;
    let q = JointVector::new(a.joints[0].to_radians(), a.joints[1].to_radians(), a.joints[2]);
    anyhow::ensure!(
        gangway_sim::kinematics::within_limits(&scene.model, &q),
        "--joints {:?} are outside the joint limits",
        a.joints
    );
    outln!(
        "gangway on its brakes at slew {:.1} deg, luff {:.1} deg, telescope {:.2} m; vessel: {:?}",
        a.joints[0],
        a.joints[1],
        a.joints[2],
        a.sea
    );
    outln!(
        "{:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>10} {:>11} {:>11} {:>11}",
        "t_s",
        "ship_x",
        "ship_z",
        "tip_x",
        "tip_y",
        "tip_z",
        "bump_mm",
        "contact_N",
        "motor_Nm",
        "luff_cyl_N",
        "tele_cyl_N"
    );
    let steps = (a.duration / a.every).floor() as usize;
    for i in 0..=steps {
        let t = i as f64 * a.every;
        let s = scene.braked_sample(t, &q);
        outln!(
            "{:6.2} {:8.3} {:8.3} {:8.3} {:8.3} {:8.3} {:8.1} {:10.0} {:11.1} {:11.0} {:11.0}",
            t,
            s.vessel.dof[0],
            s.vessel.dof[2],
            s.tip_in_world.x,
            s.tip_in_world.y,
            s.tip_in_world.z,
            s.contact.penetration_m.max(0.0) * 1e3,
            s.contact.force_n,
            s.holding_actuator_forces[0],
            s.holding_actuator_forces[1],
            s.holding_actuator_forces[2]
        );
    }
    Ok(())
}

#[cfg(feature = "gui")]
fn parse_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .with_context(|| format!("--size {s}: write it as WIDTHxHEIGHT, e.g. 1280x720"))?;
    let w: u32 = w
        .trim()
        .parse()
        .with_context(|| format!("--size {s}: width '{w}' is not a whole number"))?;
    let h: u32 = h
        .trim()
        .parse()
        .with_context(|| format!("--size {s}: height '{h}' is not a whole number"))?;
    Ok((w, h))
}

#[cfg(feature = "gui")]
fn camera_preset(name: &str) -> Result<gangway_sim::render::CameraPreset> {
    use gangway_sim::render::CameraPreset;
    CameraPreset::parse(name).with_context(|| {
        let names: Vec<&str> = CameraPreset::ALL.iter().map(|p| p.name()).collect();
        format!("--camera {name}: the presets are {}", names.join(", "))
    })
}

#[cfg(feature = "gui")]
fn meshes(cli: &Cli, a: &MeshesArgs) -> Result<()> {
    use gangway_sim::render::meshgen;
    let model = load(cli, &VesselConfig::Still)?.model;
    let dir = match (&a.out, &cli.urdf) {
        (Some(d), _) => d.clone(),
        (None, Some(u)) => u.parent().map(PathBuf::from).unwrap_or_default(),
        (None, None) => PathBuf::from("assets"),
    };
    let urdf = cli
        .urdf
        .as_ref()
        .map_or("the built-in URDF".to_string(), |u| u.display().to_string());
    let meshes = meshgen::generate(&model).with_context(|| format!("{urdf}: cannot size the meshes"))?;
    let mut triangles = 0;
    for m in &meshes {
        let path = dir.join(&m.file);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).with_context(|| format!("{}: cannot create it", parent.display()))?;
        }
        std::fs::write(&path, meshgen::obj_text(m)).with_context(|| format!("{}: cannot write it", path.display()))?;
        triangles += m.mesh.indices.len() / 3;
    }
    outln!(
        "{} meshes, {triangles} triangles, from {urdf} into {}",
        meshes.len(),
        dir.join("meshes").display()
    );
    Ok(())
}

#[cfg(feature = "gui")]
fn screenshot(cli: &Cli, a: &ScreenshotArgs) -> Result<()> {
    let scenario = gangway_sim::scenario::Scenario::load(&a.scenario)?;
    let opts = gangway_sim::screenshot::ShotOptions {
        time_s: a.time,
        camera: camera_preset(&a.camera)?,
        size: parse_size(&a.size)?,
        ui: !a.no_ui,
        controller: a.controller.clone(),
        msaa: a.msaa,
        scene: source(cli),
        conditions: a.view.conditions()?,
        cctv_inset: !a.no_cctv,
    };
    let shot = gangway_sim::screenshot::screenshot(&scenario, &opts)?;
    shot.image
        .save(&a.out)
        .with_context(|| format!("{}: cannot write the PNG", a.out.display()))?;
    outln!(
        "{}: {} at t = {:.2} s, camera {}, {}x{} in {:.0} ms on {}",
        a.out.display(),
        scenario.name,
        shot.sample.t_s,
        a.camera,
        opts.size.0,
        opts.size.1,
        shot.render_s * 1e3,
        shot.adapter
    );
    Ok(())
}

#[cfg(feature = "gui")]
fn window(cli: &Cli, a: &WindowArgs) -> Result<()> {
    let record_dir = (!a.no_record).then(|| PathBuf::from(gangway_sim::record::DEFAULT_DIR));
    let (scenario, take_over) = match &a.take_over {
        Some(file) => {
            let (rec, scene) = headless::open_recording(cli, file, false, "taking over from")?;
            let path = file.display().to_string();
            let scenario = rec.scenario(&path)?;
            let dt = headless::recorded_dt_s(&rec, &scene)?;
            let end = rec.last_step();
            let step = match a.at {
                Some(t) if t.is_finite() && t >= 0.0 => ((t / dt).round() as u64).min(end),
                Some(t) => anyhow::bail!("--at {t}: must be a time in s, 0 or more"),
                None => end,
            };
            let take_over = gangway_sim::app::sim_thread::FromRecording::TakeOver {
                recording: rec,
                path,
                step,
            };
            (scenario, Some(take_over))
        }
        None => match &a.replay {
            Some(file) => {
                let (rec, _) = headless::open_recording(cli, file, false, "playing back")?;
                let path = file.display().to_string();
                let scenario = rec.scenario(&path)?;
                // without checkpoints of its own, a first pass makes them before the window opens
                if rec.checkpoints.is_empty() {
                    eprintln!(
                        "{path}: preparing the playback (no checkpoints in it: a first pass through its {} steps at the simulator's speed)",
                        rec.last_step()
                    );
                }
                let replay = gangway_sim::app::sim_thread::FromRecording::Replay { recording: rec, path };
                (scenario, Some(replay))
            }
            None => (gangway_sim::scenario::Scenario::load(&a.scenario)?, None),
        },
    };
    gangway_sim::app::run(
        source(cli),
        scenario,
        gangway_sim::app::WindowOptions {
            controller: a.controller.clone(),
            bench_s: a.bench,
            msaa: a.msaa,
            instructor: a.instructor,
            record_dir,
            exercise: None,
            from_recording: take_over,
            conditions: a.view.conditions()?,
        },
    )?;
    Ok(())
}

#[cfg(feature = "gui")]
fn exercise(cli: &Cli, a: &ExerciseArgs) -> Result<()> {
    let exercise = gangway_sim::exercise::Exercise::load(&a.name)?;
    let record_dir = (!a.no_record).then(|| PathBuf::from(gangway_sim::record::DEFAULT_DIR));
    gangway_sim::app::run(
        source(cli),
        exercise.scenario.clone(),
        gangway_sim::app::WindowOptions {
            controller: a.controller.clone(),
            bench_s: a.bench,
            instructor: a.instructor,
            record_dir,
            exercise: Some(exercise),
            conditions: a.view.conditions()?,
            ..Default::default()
        },
    )?;
    Ok(())
}

/// `--msaa`: the renderer draws 1 or 4 samples per pixel, nothing between
/// (another count would be changed to one of these without a word).
#[cfg(feature = "gui")]
fn parse_msaa(s: &str) -> Result<u32, String> {
    match s.trim() {
        "1" => Ok(1),
        "4" => Ok(4),
        _ => Err("the 3-D view draws 1 or 4 samples per pixel".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[cfg(feature = "gui")]
    #[test]
    fn an_msaa_count_the_renderer_cannot_draw_is_refused_by_name() {
        for cmd in ["window", "screenshot"] {
            for good in ["1", "4"] {
                assert!(
                    Cli::try_parse_from(["gangway-sim", cmd, "--msaa", good]).is_ok(),
                    "{cmd} {good}"
                );
            }
            for bad in ["0", "2", "3", "8", "four"] {
                let e = Cli::try_parse_from(["gangway-sim", cmd, "--msaa", bad])
                    .unwrap_err()
                    .to_string();
                assert!(e.contains("--msaa") && e.contains("1 or 4"), "{cmd} --msaa {bad}: {e}");
            }
        }
    }

    /// The values a subcommand's required arguments get in these tests
    /// (parsing only: nothing is loaded).
    fn required(sub: &clap::Command) -> Vec<String> {
        let mut args = Vec::new();
        for a in sub.get_arguments().filter(|a| a.is_required_set()) {
            if let Some(long) = a.get_long() {
                args.push(format!("--{long}"));
            }
            args.push("x".to_string());
        }
        args
    }

    /// Every subcommand's every defaulted option: giving the default its
    /// `--help` shows, spelled out, parses to exactly what leaving the option
    /// out does. So the help never promises a default the code does not use.
    #[test]
    fn every_help_default_is_what_leaving_the_flag_out_gives() {
        let cli = Cli::command();
        let mut checked = 0;
        for sub in cli.get_subcommands() {
            let mut base = vec!["gangway-sim".to_string(), sub.get_name().to_string()];
            base.extend(required(sub));
            let left_out = format!(
                "{:?}",
                Cli::try_parse_from(&base)
                    .unwrap_or_else(|e| panic!("{base:?}: {e}"))
                    .command
            );
            for arg in sub.get_arguments().filter(|a| !a.is_positional()) {
                let defaults: Vec<String> = arg
                    .get_default_values()
                    .iter()
                    .map(|v| v.to_string_lossy().into_owned())
                    .collect();
                if defaults.is_empty() {
                    continue;
                }
                let help = sub.clone().render_long_help().to_string();
                let shown = format!("[default: {}]", defaults.join(" "));
                assert!(
                    help.contains(&shown),
                    "{} --help shows {shown}:\n{help}",
                    sub.get_name()
                );
                let long = arg.get_long().expect("options have a long name");
                let mut given = base.clone();
                given.push(format!("--{long}"));
                given.extend(defaults.iter().cloned());
                let spelled = format!(
                    "{:?}",
                    Cli::try_parse_from(&given)
                        .unwrap_or_else(|e| panic!("{given:?}: {e}"))
                        .command
                );
                assert_eq!(spelled, left_out, "{given:?}");
                checked += 1;
            }
        }
        assert!(checked >= 10, "only {checked} defaulted options found");
    }

    /// No subcommand is the default one with clap's defaults, the same as
    /// naming it with no arguments.
    #[test]
    fn the_bare_command_is_the_default_subcommand_with_its_help_defaults() {
        #[cfg(feature = "gui")]
        let name = "window";
        #[cfg(not(feature = "gui"))]
        let name = "passive";
        let named = Cli::try_parse_from(["gangway-sim", name]).expect("parses").command;
        let bare = Cli::try_parse_from(["gangway-sim"]).expect("parses");
        assert!(bare.command.is_none());
        assert_eq!(format!("{:?}", Some(default_command())), format!("{named:?}"));
    }

    /// The bare command's view settings are valid, and the library's own
    /// defaults agree with the command line's.
    #[cfg(feature = "gui")]
    #[test]
    fn the_bare_commands_view_is_the_librarys_default_view() {
        let Command::Window(w) = default_command() else {
            panic!("the default command is the window")
        };
        assert_eq!(w.scenario, "demo");
        let c = w.view.conditions().expect("the default view is valid");
        assert_eq!(c, gangway_sim::render::lighting::Conditions::default());
    }
}
