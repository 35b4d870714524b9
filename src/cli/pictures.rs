//! The picture commands of the binary: `screenshot` (one still, its
//! comparison with a golden, or a suite of them) and `video` (and the
//! side-by-side video of `compare --video`).

use super::{camera_preset, parse_size, source, Cli, CompareArgs, ScreenshotArgs, VideoArgs, VideoFlags};
use anyhow::{Context, Result};
use gangway_sim::gui::shots::{self, Outcome};
use gangway_sim::gui::video::{self, EncoderChoice, VideoOptions};
use gangway_sim::output::image_diff::{self, Tolerance};
use std::path::Path;

pub(crate) fn screenshot(cli: &Cli, a: &ScreenshotArgs) -> Result<()> {
    if let Some(file) = &a.suite {
        return suite(cli, a, file);
    }
    let opts = gangway_sim::gui::screenshot::ShotOptions {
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
    // the tolerance is checked before anything is rendered
    let tolerance = tolerance(a)?;
    #[cfg(feature = "server")]
    if let Some(addr) = &a.connect {
        // a viewer's seat: the 3-D view of the live session's latest frame
        use gangway_sim::serve::{remote::RemoteView, view::Seat};
        let token = a.token.as_deref().context("--connect needs --token")?;
        let opts = gangway_sim::gui::screenshot::ShotOptions { ui: false, ..opts };
        let mut view = RemoteView::connect(addr, token, Seat::Viewer)?;
        let frame = view.next_frame()?;
        view.close();
        let shot = gangway_sim::gui::screenshot::screenshot_of(&frame.sample, &frame.vessel(), &opts)?;
        // the instant with every digit: `screenshot SCENARIO --time T` draws it again
        save_shot(
            a,
            &opts,
            &shot,
            &format!("the session at {addr} at t = {:?} s", frame.sample.t_s),
        )?;
        return judge(a, &shot.image, &tolerance);
    }
    let scenario = gangway_sim::drive::scenario::Scenario::load(&a.scenario)?;
    let shot = gangway_sim::gui::screenshot::screenshot(&scenario, &opts)?;
    save_shot(
        a,
        &opts,
        &shot,
        &format!("{} at t = {:.2} s", scenario.name, shot.sample.t_s),
    )?;
    judge(a, &shot.image, &tolerance)
}

/// `--threshold`, `--max-share` and `--max-mean` over the defaults, checked.
fn tolerance(a: &ScreenshotArgs) -> Result<Tolerance> {
    let d = Tolerance::default();
    let t = Tolerance {
        threshold: a.tolerance.threshold.unwrap_or(d.threshold),
        max_share: a.tolerance.max_share.unwrap_or(d.max_share),
        max_mean: a.tolerance.max_mean.unwrap_or(d.max_mean),
    };
    t.validate().map_err(|r| anyhow::anyhow!("the tolerance: {r}"))?;
    Ok(t)
}

/// `--compare GOLDEN`: the figures judged, the diff image beside the render,
/// and an error (exit status 1) when the render is outside the tolerance.
fn judge(a: &ScreenshotArgs, render: &image::RgbaImage, tol: &Tolerance) -> Result<()> {
    let Some(golden) = &a.compare else {
        anyhow::ensure!(!a.update, "--update writes a golden: name it with --compare GOLDEN.png");
        return Ok(());
    };
    let diff = image_diff::diff_path(&a.out);
    let _ = std::fs::remove_file(&diff);
    match shots::check(render, golden, &diff, tol, a.update)? {
        Outcome::Updated => outln!("{}: golden written", golden.display()),
        Outcome::Passed(d) => outln!(
            "{} matches {}: {}; diff image {}",
            a.out.display(),
            golden.display(),
            d.describe(tol),
            diff.display()
        ),
        Outcome::Failed(d) => anyhow::bail!(
            "{} differs from {}: {}; the diff image (red where they differ) is {}",
            a.out.display(),
            golden.display(),
            d.describe(tol),
            diff.display()
        ),
        Outcome::Error(e) => anyhow::bail!(e),
    }
    Ok(())
}

/// `--suite FILE`: every shot, a line each as it is judged, the JUnit and
/// HTML reports, and exit status 1 unless all passed.
fn suite(cli: &Cli, a: &ScreenshotArgs, file: &Path) -> Result<()> {
    let suite = shots::Suite::load(file, &source(cli))?;
    let out_dir = &a.out_dir;
    let report = shots::run_suite(&suite, out_dir, a.update, &mut |r| {
        outln!("{:<24} {}", r.name, shots::describe(r));
    })?;
    let junit = a.junit.clone().unwrap_or_else(|| out_dir.join("junit.xml"));
    if let Some(dir) = junit.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot make the folder", dir.display()))?;
    }
    std::fs::write(&junit, shots::junit::to_junit(&report))
        .with_context(|| format!("{}: cannot write the JUnit report", junit.display()))?;
    let html = shots::html::write_html(&report, out_dir)
        .with_context(|| format!("{}: cannot write report.html", out_dir.display()))?;
    let n = report.results.len();
    outln!(
        "{} of {n} shots passed in {:.1} s; JUnit {}, report {}",
        n - report.failures() - report.errors(),
        report.seconds,
        junit.display(),
        html.display()
    );
    anyhow::ensure!(
        report.ok(),
        "{} of {n} shots failed and {} could not be judged",
        report.failures(),
        report.errors()
    );
    Ok(())
}

/// Writes the still and says what it shows.
fn save_shot(
    a: &ScreenshotArgs,
    opts: &gangway_sim::gui::screenshot::ShotOptions,
    shot: &gangway_sim::gui::screenshot::Shot,
    what: &str,
) -> Result<()> {
    shot.image
        .save(&a.out)
        .with_context(|| format!("{}: cannot write the PNG", a.out.display()))?;
    outln!(
        "{}: {what}, camera {}, {}x{} in {:.0} ms on {}",
        a.out.display(),
        a.camera,
        opts.size.0,
        opts.size.1,
        shot.render_s * 1e3,
        shot.adapter
    );
    Ok(())
}

fn video_options(cli: &Cli, f: &VideoFlags) -> Result<VideoOptions> {
    Ok(VideoOptions {
        fps: f.fps,
        from_s: f.from,
        to_s: f.to,
        camera: camera_preset(&f.camera)?,
        size: parse_size(&f.size)?,
        overlay: !f.no_overlay,
        msaa: f.msaa,
        scene: source(cli),
        conditions: f.view.conditions()?,
        encoder: EncoderChoice::parse(&f.encoder)
            .with_context(|| format!("--encoder {}: it is one of auto, ffmpeg, builtin", f.encoder))?,
        trace: f.trace.clone(),
    })
}

pub(crate) fn video(cli: &Cli, a: &VideoArgs) -> Result<()> {
    let scenario = gangway_sim::drive::scenario::Scenario::load(&a.scenario)?;
    let opts = video_options(cli, &a.video)?;
    render_video(&scenario, std::slice::from_ref(&a.controller), &opts, &a.out)
}

/// `compare --video FILE`: the presets side by side.
pub(crate) fn compare_video(cli: &Cli, a: &CompareArgs, file: &Path) -> Result<()> {
    let scenario = gangway_sim::drive::scenario::Scenario::load(&a.scenario)?;
    let mut opts = video_options(cli, &a.video_flags)?;
    opts.to_s = opts.to_s.or(a.duration);
    let presets: Vec<Option<String>> = a.presets.iter().cloned().map(Some).collect();
    render_video(&scenario, &presets, &opts, file)
}

fn render_video(
    scenario: &gangway_sim::drive::scenario::Scenario,
    presets: &[Option<String>],
    opts: &VideoOptions,
    out: &Path,
) -> Result<()> {
    use std::io::IsTerminal as _;
    let interrupt = super::headless::interrupt_flag();
    let terminal = std::io::stderr().is_terminal();
    let start = std::time::Instant::now();
    let mut progress = |done: u64, all: u64| {
        // on a terminal one line, rewritten each frame; elsewhere a line every 10 %
        let every = if terminal { 1 } else { (all / 10).max(1) };
        if done.is_multiple_of(every) || done == all {
            let rate = done as f64 / start.elapsed().as_secs_f64().max(1e-9);
            let text = format!("rendering: frame {done} of {all} ({rate:.1} frames/s)");
            if terminal {
                eprint!("\r{text}");
                if done == all {
                    eprintln!();
                }
            } else {
                eprintln!("{text}");
            }
        }
    };
    let summary = video::video(scenario, presets, opts, out, &interrupt, &mut progress)?;
    let w = &summary.written;
    if let Some(why) = &w.fallback {
        eprintln!("gangway-sim: {why}");
    }
    outln!(
        "{}: {}, {} frames at {} fps, {}x{}; rendered in {:.1} s ({:.1} frames/s) on {}",
        w.path.display(),
        w.format,
        w.frames,
        opts.fps,
        opts.size.0,
        opts.size.1,
        summary.wall_s,
        w.frames as f64 / summary.wall_s.max(1e-9),
        summary.adapter
    );
    if let Some(t) = &opts.trace {
        outln!("trace: {} (a row per frame)", t.display());
    }
    anyhow::ensure!(
        !summary.interrupted,
        "interrupted: {} holds the first {} of {} frames, and plays",
        w.path.display(),
        w.frames,
        summary.planned_frames
    );
    Ok(())
}
