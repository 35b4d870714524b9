//! `gangway-sim`: the command-line edge. Errors become messages, never panics.

use anyhow::{Context, Result};
use clap::Parser;
use gangway_sim::model::kinematics::JointVector;
use gangway_sim::plant::scene::Scene;
use gangway_sim::plant::vessel::{IrregularConfig, RegularConfig, VesselConfig};
#[cfg(feature = "gui")]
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
#[path = "cli/args.rs"]
mod args;
#[path = "cli/fmu.rs"]
mod fmu;
#[path = "cli/headless.rs"]
mod headless;
#[path = "cli/modes.rs"]
mod modes;
#[path = "cli/pictures.rs"]
#[cfg(feature = "gui")]
mod pictures;
#[path = "cli/records.rs"]
mod records;
#[path = "cli/serve.rs"]
#[cfg(feature = "server")]
mod serve;
#[path = "cli/training.rs"]
mod training;
use args::*;
#[cfg(any(feature = "gui", feature = "server"))]
use headless::source;
use headless::{compare, replay, run_scenario, sweep};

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
        Command::Records(a) => records::records(&cli, a),
        Command::Compare(a) => compare(&cli, a),
        Command::Sweep(a) => sweep(&cli, a),
        Command::Modes(a) => modes::run(&cli, a),
        Command::Fmu(a) => fmu::run(&cli, a),
        #[cfg(feature = "gui")]
        Command::Screenshot(a) => pictures::screenshot(&cli, a),
        #[cfg(feature = "gui")]
        Command::Video(a) => pictures::video(&cli, a),
        #[cfg(feature = "gui")]
        Command::Window(a) => window(&cli, a),
        #[cfg(feature = "gui")]
        Command::Meshes(a) => meshes(&cli, a),
        #[cfg(feature = "gui")]
        Command::Exercise(a) => exercise(&cli, a),
        #[cfg(feature = "server")]
        Command::Serve(a) => serve::serve(source(&cli), a),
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
            rao: None,
        }),
    };
    let scene = load(cli, &vessel)?;
    let q = JointVector::new(a.joints[0].to_radians(), a.joints[1].to_radians(), a.joints[2]);
    anyhow::ensure!(
        gangway_sim::model::kinematics::within_limits(&scene.model, &q),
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

/// `--size` of a window: as a screenshot's, each side 16 to 8192 pixels.
#[cfg(feature = "gui")]
fn window_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = parse_size(s)?;
    anyhow::ensure!(
        gangway_sim::gui::screenshot::SIDE_PX.contains(&w) && gangway_sim::gui::screenshot::SIDE_PX.contains(&h),
        "--size {s}: each side must be 16 to 8192 pixels"
    );
    Ok((w, h))
}

#[cfg(feature = "gui")]
fn parse_size(s: &str) -> Result<(u32, u32)> {
    gangway_sim::gui::shots::suite::parse_size(s).map_err(|r| anyhow::anyhow!("--size {r}"))
}

#[cfg(feature = "gui")]
fn camera_preset(name: &str) -> Result<gangway_sim::gui::render::CameraPreset> {
    use gangway_sim::gui::render::CameraPreset;
    CameraPreset::parse(name).with_context(|| {
        let names: Vec<&str> = CameraPreset::ALL.iter().map(|p| p.name()).collect();
        format!("--camera {name}: the presets are {}", names.join(", "))
    })
}

#[cfg(feature = "gui")]
fn meshes(cli: &Cli, a: &MeshesArgs) -> Result<()> {
    use gangway_sim::gui::render::meshgen;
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
fn window(cli: &Cli, a: &WindowArgs) -> Result<()> {
    let record_dir = (!a.no_record).then(|| PathBuf::from(gangway_sim::drive::record::DEFAULT_DIR));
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
            let take_over = gangway_sim::drive::live::sim_thread::FromRecording::TakeOver {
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
                let replay = gangway_sim::drive::live::sim_thread::FromRecording::Replay { recording: rec, path };
                (scenario, Some(replay))
            }
            None => (gangway_sim::drive::scenario::Scenario::load(&a.scenario)?, None),
        },
    };
    gangway_sim::gui::app::run(
        source(cli),
        scenario,
        gangway_sim::gui::app::WindowOptions {
            controller: a.controller.clone(),
            bench_s: a.bench,
            msaa: a.msaa,
            instructor: a.instructor,
            record_dir,
            exercise: None,
            trainee: None,
            from_recording: take_over,
            conditions: a.view.conditions()?,
            #[cfg(feature = "server")]
            serve: a.serve.config()?,
            #[cfg(feature = "server")]
            connect: match (&a.connect, &a.token) {
                (Some(addr), Some(token)) => Some(gangway_sim::gui::app::remote::RemoteOptions {
                    addr: addr.clone(),
                    token: token.clone(),
                    seat: gangway_sim::serve::view::Seat::parse(&a.seat)
                        .context("--seat is viewer, operator or deck")?,
                }),
                _ => None,
            },
            camera: a.camera.as_deref().map(camera_preset).transpose()?,
            size: Some(window_size(&a.size)?),
        },
    )?;
    Ok(())
}

#[cfg(feature = "gui")]
fn exercise(cli: &Cli, a: &ExerciseArgs) -> Result<()> {
    let exercise = gangway_sim::drive::exercise::Exercise::load(&a.name)?;
    let record_dir = (!a.no_record).then(|| PathBuf::from(gangway_sim::drive::record::DEFAULT_DIR));
    gangway_sim::gui::app::run(
        source(cli),
        exercise.scenario.clone(),
        gangway_sim::gui::app::WindowOptions {
            controller: a.controller.clone(),
            bench_s: a.bench,
            instructor: a.instructor,
            record_dir,
            exercise: Some(exercise),
            trainee: a.trainee.trainee()?,
            conditions: a.view.conditions()?,
            #[cfg(feature = "server")]
            serve: a.serve.config()?,
            ..Default::default()
        },
    )?;
    Ok(())
}

/// `--msaa`: the renderer draws 1 or 4 samples per pixel, nothing between
/// (another count would be changed to one of these without a word).
#[cfg(feature = "gui")]
fn parse_msaa(s: &str) -> Result<u32> {
    match s.trim() {
        "1" => Ok(1),
        "4" => Ok(4),
        _ => anyhow::bail!("the 3-D view draws 1 or 4 samples per pixel"),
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
        assert_eq!(c, gangway_sim::gui::render::lighting::Conditions::default());
    }
}
