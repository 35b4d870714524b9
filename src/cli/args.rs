//! The command line as clap reads it: the global options, the commands and
//! each command's options (their help is what `--help` prints).

#[cfg(feature = "gui")]
use crate::parse_msaa;
#[cfg(feature = "server")]
use crate::serve;
use crate::{modes, records, training};
#[cfg(feature = "gui")]
use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "gangway-sim",
    version,
    about = "Simulator of an offshore motion-compensated gangway"
)]
pub(crate) struct Cli {
    /// URDF of the scene (default: the built-in assets/gangway.urdf)
    #[arg(long, global = true)]
    pub(crate) urdf: Option<PathBuf>,
    /// Parameter file (default: the built-in assets/params.toml)
    #[arg(long, global = true)]
    pub(crate) params: Option<PathBuf>,
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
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
    /// The training record: `records [trainees]`, `records show ID`,
    /// `records attempts [--exercise NAME] [--since DATE]`, `records forget ID`,
    /// `records export --xapi FILE --home-page URL`
    Records(records::RecordsArgs),
    /// Run a scenario once per controller preset: DIR/PRESET/… and DIR/compare.png
    Compare(CompareArgs),
    /// The closed loop's linear modes at an instant of a scenario: continuous,
    /// sampled at each controller rate with the plant exact, and as the fixed
    /// step integrates it (frequency and damping ratio of each mode)
    Modes(modes::ModesArgs),
    /// Operability sweep over sea states: `sweep FILE --out DIR [--jobs N] [--shard K/N]`,
    /// or `sweep merge SHARD_DIR... --out DIR`
    Sweep(SweepArgs),
    /// Write an FMI 2.0 co-simulation FMU of the gangway (or of the vessel's
    /// motion) for the Open Simulation Platform, FMPy or any FMI 2.0 tool
    Fmu(crate::fmu::FmuArgs),
    /// Run a scenario headless to a time and render that instant to a PNG (no
    /// window); `--compare GOLDEN` judges it, `--suite FILE` runs many
    #[cfg(feature = "gui")]
    Screenshot(ScreenshotArgs),
    /// Render a run offscreen, frame by frame at a fixed rate, into a video
    /// (MP4 through ffmpeg where found, else animated PNG)
    #[cfg(feature = "gui")]
    Video(VideoArgs),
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
    /// Run a scenario or an exercise at 1x with no window and serve the
    /// instructor console (HTTP + WebSocket) until Ctrl-C
    #[cfg(feature = "server")]
    Serve(serve::ServeArgs),
}

#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct ExerciseArgs {
    /// A built-in exercise (approach-and-connect, hold-for-transfer,
    /// disconnect-and-stow, emergency, approach-and-connect-team) or a path to a TOML file
    pub(crate) name: String,
    /// Controller preset, overriding the exercise's
    #[arg(long)]
    pub(crate) controller: Option<String>,
    /// Open the instructor station as well
    #[arg(long)]
    pub(crate) instructor: bool,
    /// Record nothing (by default the session is recorded into recordings/)
    #[arg(long)]
    pub(crate) no_record: bool,
    /// Quit after this many seconds of wall time (the `--bench` report)
    #[arg(long)]
    pub(crate) bench: Option<f64>,
    #[command(flatten)]
    pub(crate) trainee: records::TraineeFlags,
    #[command(flatten)]
    pub(crate) view: ViewArgs,
    #[cfg(feature = "server")]
    #[command(flatten)]
    pub(crate) serve: serve::ServeFlags,
}

/// How the 3-D view is lit (the panels change it in the window).
#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct ViewArgs {
    /// Time of day: day, dusk or night (floodlights on from dusk)
    #[arg(long, default_value = "day")]
    pub(crate) time_of_day: String,
    /// Floodlights: auto (on from dusk, 220 lx on the walkway), emergency (50 lx), off
    #[arg(long, default_value = "auto")]
    pub(crate) floodlights: String,
    /// Meteorological visibility, m: rain or fog shorten it (default: clear, 1800 m)
    #[arg(long)]
    pub(crate) visibility_m: Option<f64>,
}

#[cfg(feature = "gui")]
impl ViewArgs {
    pub(crate) fn conditions(&self) -> Result<gangway_sim::gui::render::lighting::Conditions> {
        use gangway_sim::gui::render::lighting::{Conditions, Floodlights, TimeOfDay};
        let time_of_day = TimeOfDay::parse(&self.time_of_day)
            .with_context(|| format!("--time-of-day {}: it is one of day, dusk, night", self.time_of_day))?;
        let floodlights = Floodlights::parse(&self.floodlights)
            .with_context(|| format!("--floodlights {}: it is one of auto, emergency, off", self.floodlights))?;
        let (lo, hi) = Conditions::VISIBILITY_RANGE_M;
        let visibility_m = self
            .visibility_m
            .unwrap_or(gangway_sim::gui::render::lighting::CLEAR_VISIBILITY_M);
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
pub(crate) struct MeshesArgs {
    /// Directory the URDF's `meshes/…` names are relative to (default: the
    /// URDF's own directory; `assets` for the built-in one)
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
}

#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct ScreenshotArgs {
    /// A built-in scenario or a path to a TOML file (default: demo, the default scene)
    #[arg(default_value = "demo")]
    pub(crate) scenario: String,
    /// Simulated time of the picture, s
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) time: f64,
    /// Camera preset: overview, operator, side, tip, platform, console, cctv
    #[arg(long, default_value = "overview")]
    pub(crate) camera: String,
    /// Image size, WIDTHxHEIGHT pixels
    #[arg(long, default_value = "1280x720")]
    pub(crate) size: String,
    /// Output PNG
    #[arg(long, default_value = "screenshot.png")]
    pub(crate) out: PathBuf,
    /// Leave the egui panels out
    #[arg(long)]
    pub(crate) no_ui: bool,
    /// Controller preset (reference, enhanced), overriding the scenario's
    #[arg(long)]
    pub(crate) controller: Option<String>,
    /// Samples per pixel of the 3-D view: 4 (MSAA) or 1
    #[arg(long, default_value_t = 4, value_parser = parse_msaa)]
    pub(crate) msaa: u32,
    /// Leave the CCTV inset (the tip camera, shown with the panels) out
    #[arg(long)]
    pub(crate) no_cctv: bool,
    /// A still of the live session that `serve` (or `--serve`) runs at
    /// HOST:PORT, as a viewer's seat sees it (the 3-D view, no panels)
    #[cfg(feature = "server")]
    #[arg(long, value_name = "HOST:PORT", requires = "token")]
    pub(crate) connect: Option<String>,
    /// The access token for --connect (any role's)
    #[cfg(feature = "server")]
    #[arg(long)]
    pub(crate) token: Option<String>,
    /// Compare the render with this golden PNG: print the figures judged,
    /// write OUT's diff image beside it (NAME.diff.png), and exit 0 when
    /// within the tolerance, 1 when not
    #[arg(long, value_name = "GOLDEN.png")]
    pub(crate) compare: Option<PathBuf>,
    /// With --compare or --suite: write the golden from the render instead
    #[arg(long)]
    pub(crate) update: bool,
    /// Render and compare every shot of a suite file (TOML) in one process;
    /// exit 0 when all pass, 1 when not
    #[arg(long, value_name = "FILE.toml", conflicts_with = "compare")]
    pub(crate) suite: Option<PathBuf>,
    /// With --suite: the JUnit XML report (default: OUT_DIR/junit.xml)
    #[arg(long, value_name = "FILE.xml", requires = "suite")]
    pub(crate) junit: Option<PathBuf>,
    /// With --suite: the folder of the renders, the diffs and report.html
    #[arg(long, default_value = "out/screenshots")]
    pub(crate) out_dir: PathBuf,
    #[command(flatten)]
    pub(crate) tolerance: ToleranceArgs,
    #[command(flatten)]
    pub(crate) view: ViewArgs,
}

/// How far a render may differ from its golden (`--compare`; a suite file
/// sets its own).
#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct ToleranceArgs {
    /// A pixel differs when a colour channel differs by more than this many
    /// levels of 255 (default 48)
    #[arg(long, conflicts_with = "suite")]
    pub(crate) threshold: Option<u8>,
    /// The largest share of differing pixels that passes, 0 to 1 (default 0.0005)
    #[arg(long, conflicts_with = "suite")]
    pub(crate) max_share: Option<f64>,
    /// The largest mean channel difference that passes, levels (default 0.5)
    #[arg(long, conflicts_with = "suite")]
    pub(crate) max_mean: Option<f64>,
}

/// How a video is rendered (`video`, and `compare --video`).
#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct VideoFlags {
    /// Frames per second of simulated time
    #[arg(long, default_value_t = 25)]
    pub(crate) fps: u32,
    /// Simulated time of the first frame, s
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) from: f64,
    /// Simulated time of the last frame, s (default: the run's end)
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) to: Option<f64>,
    /// Camera preset: overview, operator, side, tip, platform, console, cctv
    #[arg(long, default_value = "overview")]
    pub(crate) camera: String,
    /// Frame size, WIDTHxHEIGHT pixels (side by side, each run gets an equal share of the width)
    #[arg(long, default_value = "1280x720")]
    pub(crate) size: String,
    /// Leave the caption (time, mode, sea state, excursion) out
    #[arg(long)]
    pub(crate) no_overlay: bool,
    /// Samples per pixel of the 3-D view: 4 (MSAA) or 1
    #[arg(long, default_value_t = 4, value_parser = parse_msaa)]
    pub(crate) msaa: u32,
    /// auto (MP4 through ffmpeg where found, else animated PNG), ffmpeg, or builtin (animated PNG)
    #[arg(long, default_value = "auto")]
    pub(crate) encoder: String,
    /// Write a trace row (every digit) per frame to this CSV, each run in turn
    #[arg(long, value_name = "FILE.csv")]
    pub(crate) trace: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) view: ViewArgs,
}

#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct VideoArgs {
    /// A built-in scenario or a path to a TOML file (default: demo, the default scene)
    #[arg(default_value = "demo")]
    pub(crate) scenario: String,
    /// The video: .mp4 (H.264, through ffmpeg) or .apng (animated PNG, built in)
    #[arg(long, default_value = "video.mp4")]
    pub(crate) out: PathBuf,
    /// Controller preset (reference, enhanced), overriding the scenario's
    #[arg(long)]
    pub(crate) controller: Option<String>,
    #[command(flatten)]
    pub(crate) video: VideoFlags,
}

#[cfg(feature = "gui")]
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct WindowArgs {
    /// A built-in scenario or a path to a TOML file (default: demo)
    #[arg(default_value = "demo")]
    pub(crate) scenario: String,
    /// Controller preset (reference, enhanced)
    #[arg(long)]
    pub(crate) controller: Option<String>,
    /// Quit after this many seconds of wall time and print the frame rate and the
    /// simulation's drift against wall time (the `--bench` report)
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) bench: Option<f64>,
    /// Samples per pixel of the 3-D view, 4 (MSAA) or 1 (default: 4 on a GPU, 1 on a software renderer)
    #[arg(long, value_parser = parse_msaa)]
    pub(crate) msaa: Option<u32>,
    /// Open the instructor station (faults, sea state, alarm log); `I` toggles it
    #[arg(long)]
    pub(crate) instructor: bool,
    /// Record nothing (by default every session is recorded into recordings/DATE-SCENARIO.jsonl)
    #[arg(long)]
    pub(crate) no_record: bool,
    /// Take over from a recording: its session, rebuilt exactly as it was at
    /// `--at`, goes on live (recorded into a new file that references it)
    #[arg(long, value_name = "RECORDING")]
    pub(crate) take_over: Option<PathBuf>,
    /// The time to take over at, s (default: where the recording ends)
    #[arg(long, requires = "take_over")]
    pub(crate) at: Option<f64>,
    /// Play a recording back with a timeline: play, pause, speed, seek (the
    /// alarms marked on it), and "Take over" to go on live from any moment
    #[arg(long, value_name = "RECORDING", conflicts_with = "take_over")]
    pub(crate) replay: Option<PathBuf>,
    /// The camera preset at start: overview, operator, side, tip, platform,
    /// console, cctv (a viewer on cctv is the CCTV monitor)
    #[arg(long)]
    pub(crate) camera: Option<String>,
    /// The window's size at start, WIDTHxHEIGHT pixels
    #[arg(long, default_value = "1280x720")]
    pub(crate) size: String,
    /// Open on the session that `serve` (or `--serve`) runs at HOST:PORT
    /// instead of running one: its state drawn, nothing stepped here
    #[cfg(feature = "server")]
    #[arg(long, value_name = "HOST:PORT", requires = "token", conflicts_with_all = ["take_over", "replay", "serve"])]
    pub(crate) connect: Option<String>,
    /// The access token for --connect
    #[cfg(feature = "server")]
    #[arg(long, requires = "connect")]
    pub(crate) token: Option<String>,
    /// The seat taken with --connect: viewer (no panels, no actions),
    /// operator (the joystick, mode keys and safety buttons go to the
    /// session) or deck (a viewer whose C gives the clear to land)
    #[cfg(feature = "server")]
    #[arg(long, default_value = "viewer", value_parser = ["viewer", "operator", "deck"])]
    pub(crate) seat: String,
    #[command(flatten)]
    pub(crate) view: ViewArgs,
    #[cfg(feature = "server")]
    #[command(flatten)]
    pub(crate) serve: serve::ServeFlags,
}

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct SweepArgs {
    /// A sweep file (or the built-in `standard`); or `merge` followed by shard folders
    #[arg(required = true, num_args = 1..)]
    pub(crate) inputs: Vec<String>,
    /// Output folder
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// Worker threads (default: every core)
    #[arg(long)]
    pub(crate) jobs: Option<usize>,
    /// Run the K-th of N deterministic slices (default: from SLURM_ARRAY_TASK_ID /
    /// SLURM_ARRAY_TASK_COUNT or JOB_COMPLETION_INDEX / JOB_COMPLETIONS when set)
    #[arg(long)]
    pub(crate) shard: Option<String>,
    /// Run every case of the grid, though the file asks for the limits by search
    #[arg(long)]
    pub(crate) grid: bool,
    /// Run every case its whole duration, though its verdict is already a fail
    #[arg(long)]
    pub(crate) full_runs: bool,
}

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct CompareArgs {
    /// A built-in scenario or a path to a TOML file
    pub(crate) scenario: String,
    /// Output folder (default: out/SCENARIO-compare)
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Simulated time, s (default: the scenario's)
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) duration: Option<f64>,
    /// Presets to compare, comma-separated
    #[arg(long, value_delimiter = ',', default_value = "reference,enhanced")]
    pub(crate) presets: Vec<String>,
    /// Also render the presets side by side, each with its caption, into this
    /// video (.mp4 or .apng; see `video` for the other options)
    #[cfg(feature = "gui")]
    #[arg(long, value_name = "FILE")]
    pub(crate) video: Option<PathBuf>,
    #[cfg(feature = "gui")]
    #[command(flatten)]
    pub(crate) video_flags: VideoFlags,
}

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct RunArgs {
    /// A built-in scenario (slew-test, luff-test, telescope-test, amc, amc-loaded,
    /// amc-contact, bumper, amc-irregular) or a path to a TOML file
    pub(crate) scenario: String,
    /// Controller preset (reference, enhanced), overriding the scenario's
    #[arg(long)]
    pub(crate) controller: Option<String>,
    /// Output folder (default: out/SCENARIO)
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Simulated time, s (default: the scenario's)
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) duration: Option<f64>,
    /// Fixed step, s (default: the parameter file's)
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) dt: Option<f64>,
    /// Trace rows per simulated second
    #[arg(long, default_value_t = gangway_sim::drive::runner::TRACE_SAMPLE_HZ, allow_negative_numbers = true)]
    pub(crate) sample_hz: f64,
    /// Write no PNG plots (trace and summary only)
    #[arg(long)]
    pub(crate) no_plots: bool,
    /// Write every trace number with all its bits (the shortest text that
    /// reads back as the same f64), not ten significant digits
    #[arg(long)]
    pub(crate) exact_trace: bool,
    /// Record the session's live actions into FILE (a `gangway-recording`)
    #[arg(long)]
    pub(crate) record: Option<PathBuf>,
}

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct ReplayArgs {
    /// A recording (`run --record` or the window's `recordings/`)
    pub(crate) file: PathBuf,
    /// Output folder (default: out/SCENARIO-replay)
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Replay even if the URDF or parameter file differs from the recording's (with a warning)
    #[arg(long)]
    pub(crate) force: bool,
    /// Write no PNG plots (trace and summary only)
    #[arg(long)]
    pub(crate) no_plots: bool,
}

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct PassiveArgs {
    /// Simulated time, s
    #[arg(long, default_value_t = 24.0, allow_negative_numbers = true)]
    pub(crate) duration: f64,
    /// Print interval, s
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub(crate) every: f64,
    /// Vessel motion: the source's reference regular motion, an irregular sea, or none
    #[arg(long, value_enum, default_value_t = Sea::Regular)]
    pub(crate) sea: Sea,
    /// Significant wave height of the irregular sea, m
    #[arg(long, default_value_t = 2.5, allow_negative_numbers = true)]
    pub(crate) hs: f64,
    /// Peak period of the irregular sea, s
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    pub(crate) tp: f64,
    /// Wave heading (towards, from the bow axis), deg; 180 = head seas
    #[arg(long, default_value_t = 180.0, allow_negative_numbers = true)]
    pub(crate) heading: f64,
    /// Random seed of the irregular sea
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Joint values: slew (deg), luff (deg), telescope (m); default: the AMC pose
    #[arg(long, num_args = 3, value_names = ["SLEW_DEG", "LUFF_DEG", "TELESCOPE_M"], default_values_t = [0.0, 0.0, 1.5], allow_negative_numbers = true)]
    pub(crate) joints: Vec<f64>,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq)]
pub(crate) enum Sea {
    Regular,
    Irregular,
    Still,
}
