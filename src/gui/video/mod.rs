//! `gangway-sim video`: a run rendered offscreen, frame by frame at a fixed
//! frame rate, into a video file; and `compare --video`, the controller
//! presets side by side in one frame.
//!
//! The frames come from the session `run` steps: frame k shows the state at
//! the step nearest `from + k / fps`, the instant a trace row of `run
//! --sample-hz FPS` holds (`--trace` writes those rows beside the video).

pub mod encode;
pub mod overlay;

use crate::drive::scenario::Scenario;
use crate::drive::session::{Session, SessionError, SessionOptions};
use crate::gui::render::{CameraPreset, MeshError, Offscreen, RenderError, SceneView};
use crate::output::trace::TraceWriter;
use crate::plant::sim::{Sample, SimError};
use crate::plant::vessel::VesselConfig;
pub use encode::{EncodeError, EncoderChoice, Written};
use image::RgbaImage;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum VideoError {
    #[error(transparent)]
    Session(#[from] SessionError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error(transparent)]
    Encode(#[from] EncodeError),
    #[error("{option} {value}: {reason}")]
    Option {
        option: &'static str,
        value: String,
        reason: String,
    },
    #[error("{}: the trace: {reason}", path.display())]
    Trace { path: PathBuf, reason: String },
    /// The simulation failed at a frame; the video holds the frames before it.
    #[error("{error} (the video {} holds the {frames} frames before it)", written.display())]
    Sim {
        error: Box<SimError>,
        written: PathBuf,
        frames: u64,
    },
}

#[derive(Debug, Clone)]
pub struct VideoOptions {
    /// Frames per second of simulated time (1 to 120).
    pub fps: u32,
    /// Simulated time of the first frame, s.
    pub from_s: f64,
    /// Simulated time of the last frame at most, s (the scenario's end by default).
    pub to_s: Option<f64>,
    pub camera: CameraPreset,
    /// Width and height of the whole frame, pixels.
    pub size: (u32, u32),
    /// The caption (time, mode, sea state, excursion).
    pub overlay: bool,
    /// Samples per pixel of the 3-D view (1 or 4).
    pub msaa: u32,
    pub scene: crate::plant::scene::SceneSource,
    pub conditions: crate::gui::render::lighting::Conditions,
    pub encoder: EncoderChoice,
    /// A trace row (at every digit) per frame, for each preset in turn.
    pub trace: Option<PathBuf>,
}

impl Default for VideoOptions {
    fn default() -> Self {
        Self {
            fps: 25,
            from_s: 0.0,
            to_s: None,
            camera: CameraPreset::Overview,
            size: (1280, 720),
            overlay: true,
            msaa: 4,
            scene: Default::default(),
            conditions: Default::default(),
            encoder: EncoderChoice::Auto,
            trace: None,
        }
    }
}

/// What `video` did.
#[derive(Debug, Clone)]
pub struct VideoSummary {
    pub written: Written,
    pub planned_frames: u64,
    /// Ctrl-C stopped it: the file holds the frames before.
    pub interrupted: bool,
    /// The whole command's time, s (start-up, simulation, rendering, encoding).
    pub wall_s: f64,
    pub adapter: String,
}

/// The frames from `from_s` to `to_s` at `fps`: their count.
pub fn frame_count(from_s: f64, to_s: f64, fps: u32) -> u64 {
    // a frame exactly at `to_s` counts; 1e-9 s keeps 10.0 * 25 from rounding down
    ((to_s - from_s) * f64::from(fps) + 1e-9).floor() as u64 + 1
}

/// Renders `scenario` with each of `presets` (`None`: the scenario's own
/// controller) side by side, into `out`. `progress` hears (frames done,
/// frames planned). Ctrl-C (`interrupt`) or a simulation error ends the video
/// early, still playable.
pub fn video(
    scenario: &Scenario,
    presets: &[Option<String>],
    opts: &VideoOptions,
    out: &Path,
    interrupt: &AtomicBool,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<VideoSummary, VideoError> {
    let option = |option: &'static str, value: String, reason: &str| VideoError::Option {
        option,
        value,
        reason: reason.into(),
    };
    if !(1..=120).contains(&opts.fps) {
        return Err(option(
            "--fps",
            opts.fps.to_string(),
            "must be 1 to 120 frames a second",
        ));
    }
    let to_s = opts.to_s.unwrap_or(scenario.duration_s);
    let span_ok = opts.from_s.is_finite() && to_s.is_finite() && 0.0 <= opts.from_s && opts.from_s <= to_s;
    if !span_ok || to_s > scenario.duration_s {
        return Err(option(
            "--from/--to",
            format!("{} to {to_s}", opts.from_s),
            &format!("must lie in order within the scenario's 0 to {} s", scenario.duration_s),
        ));
    }
    let n = presets.len().max(1) as u32;
    let panel = (opts.size.0 / n, opts.size.1);
    let side = crate::gui::screenshot::SIDE_PX;
    if !side.contains(&panel.0) || !side.contains(&panel.1) {
        return Err(option(
            "--size",
            format!("{}x{}", opts.size.0, opts.size.1),
            "each side of each run's picture must be 16 to 8192 pixels",
        ));
    }
    let frame_size = (panel.0 * n, panel.1);
    let mut sessions = Vec::new();
    for p in presets {
        let so = SessionOptions {
            dt_s: None,
            controller: p.clone(),
        };
        sessions.push(Session::load(scenario.clone(), &opts.scene, &so)?);
    }
    let planned = frame_count(opts.from_s, to_s, opts.fps);
    let view = SceneView::new(&sessions[0].scene().model)?;
    let mut off = Offscreen::new(&view.geometry, &view.sea, panel, opts.msaa)?;
    let mut trace = match &opts.trace {
        Some(path) => Some(open_trace(path)?),
        None => None,
    };
    let mut encoder = encode::Encoder::open(out, frame_size, opts.fps, planned, opts.encoder)?;
    let mut overlay = overlay::Overlay::default();
    let start = Instant::now();
    let mut failure = None;
    let mut rows: Vec<Vec<Sample>> = vec![Vec::new(); sessions.len()];
    'frames: for k in 0..planned {
        if interrupt.load(Ordering::Relaxed) {
            break;
        }
        let t_s = opts.from_s + k as f64 / f64::from(opts.fps);
        let mut frame = RgbaImage::new(frame_size.0, frame_size.1);
        for (i, session) in sessions.iter_mut().enumerate() {
            if let Err(e) = session.run(session.step_at(t_s), &mut []) {
                failure = Some(e);
                break 'frames;
            }
            let sample = session.sample();
            if trace.is_some() {
                rows[i].push(sample);
            }
            let scene = session.scene();
            let input = view.frame(&scene.model, scene.vessel.as_ref(), &sample, &opts.conditions, |rig| {
                opts.camera.camera(rig)
            });
            let image = if opts.overlay {
                let mut paint = overlay.paint(panel, &caption(session, &sample, presets.len() > 1));
                off.render(&input.input(), Some(paint.ui_paint()))?
            } else {
                off.render(&input.input(), None)?
            };
            image::imageops::replace(&mut frame, &image, i64::from(panel.0) * i as i64, 0);
        }
        encoder.push(&frame)?;
        progress(k + 1, planned);
    }
    let written = encoder.finish()?;
    if let (Some(t), Some(path)) = (&mut trace, &opts.trace) {
        write_rows(t, path, &rows)?;
    }
    if let Some(error) = failure {
        return Err(VideoError::Sim {
            error: Box::new(error),
            written: written.path.clone(),
            frames: written.frames,
        });
    }
    Ok(VideoSummary {
        interrupted: written.frames < planned,
        written,
        planned_frames: planned,
        wall_s: start.elapsed().as_secs_f64(),
        adapter: off.adapter_name.clone(),
    })
}

fn open_trace(path: &Path) -> Result<TraceWriter<std::fs::File>, VideoError> {
    let err = |e: &dyn std::fmt::Display| VideoError::Trace {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    TraceWriter::with_precision(file, true).map_err(|e| err(&e))
}

fn write_rows(t: &mut TraceWriter<std::fs::File>, path: &Path, rows: &[Vec<Sample>]) -> Result<(), VideoError> {
    let err = |e: &dyn std::fmt::Display| VideoError::Trace {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    for s in rows.iter().flatten() {
        t.write(s).map_err(|e| err(&e))?;
    }
    t.flush().map_err(|e| err(&e))
}

/// The caption's lines for one run at one instant.
pub fn caption(session: &Session, sample: &Sample, name_the_preset: bool) -> Vec<String> {
    let preset = session.rig().controller.preset_name().to_string();
    let mut lines = Vec::new();
    if name_the_preset {
        lines.push(format!("controller: {preset}"));
    }
    lines.push(format!(
        "t {:7.2} s   {} mode{}",
        sample.t_s,
        sample.control.mode.name(),
        if name_the_preset {
            String::new()
        } else {
            format!("   {preset}")
        }
    ));
    lines.push(sea_state(&session.scenario().vessel));
    let excursion = sample
        .control
        .target_in_world
        .map(|target| crate::plant::sim::tip_excursion_m(sample.tip_in_world, target, sample.control.mode) * 1e3);
    lines.push(match excursion {
        Some(mm) => format!("tip off its target {mm:6.1} mm"),
        None => "tip off its target    -".to_string(),
    });
    if sample.control.mode == crate::plant::control::Mode::Bumper || sample.contact_force_n > 0.0 {
        lines.push(format!("bumper force {:6.2} kN", sample.contact_force_n / 1e3));
    }
    lines
}

/// The sea state as a caption reads it.
pub fn sea_state(v: &VesselConfig) -> String {
    match v {
        VesselConfig::Still => "calm (vessel still)".into(),
        VesselConfig::Regular(r) => format!(
            "regular: surge ±{:.2} m, heave ±{:.2} m at {:.1} s",
            r.surge.amplitude, r.heave.amplitude, r.heave.period_s
        ),
        VesselConfig::Irregular(c) => format!("Hs {:.1} m  Tp {:.1} s  heading {:.0}°", c.hs_m, c.tp_s, c.heading_deg),
        VesselConfig::Held(_) => "motion from a co-simulation".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_count_both_ends() {
        assert_eq!(frame_count(0.0, 10.0, 25), 251);
        assert_eq!(frame_count(0.0, 0.0, 25), 1);
        assert_eq!(frame_count(1.0, 1.039, 25), 1);
        assert_eq!(frame_count(1.0, 1.04, 25), 2);
    }
}
