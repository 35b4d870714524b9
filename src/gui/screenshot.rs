//! `gangway-sim screenshot`: run a scenario headless to a time, then render that
//! instant offscreen (panels included unless asked not to) into a PNG.

use crate::drive::scenario::Scenario;
use crate::drive::session::{Each, Flow, Session, SessionError, SessionOptions};
use crate::gui::render::{Camera, CameraPreset, MeshError, Offscreen, RenderError, SceneView};
use crate::gui::ui::{headless, History, Status, UiState, VesselChoice};
use crate::output::trace::{decimation, PLOT_SAMPLE_PERIOD_S};
use crate::plant::sim::{Sample, SimError};
use nalgebra::Isometry3;
use std::time::Instant;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum ScreenshotError {
    #[error(transparent)]
    Session(#[from] SessionError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error("{option} {value}: {reason}")]
    Option {
        option: &'static str,
        value: String,
        reason: String,
    },
}

#[derive(Debug, Clone)]
pub struct ShotOptions {
    /// Simulated time of the picture, s.
    pub time_s: f64,
    pub camera: CameraPreset,
    /// Width and height, pixels.
    pub size: (u32, u32),
    /// Draw the egui panels.
    pub ui: bool,
    pub controller: Option<String>,
    /// Samples per pixel of the 3-D view (1 or 4).
    pub msaa: u32,
    /// The URDF and parameter files (built-in by default).
    pub scene: crate::plant::scene::SceneSource,
    /// Time of day, floodlights, visibility.
    pub conditions: crate::gui::render::lighting::Conditions,
    /// With the panels: the tip's CCTV inset.
    pub cctv_inset: bool,
}

impl Default for ShotOptions {
    fn default() -> Self {
        Self {
            time_s: 0.0,
            camera: CameraPreset::Overview,
            size: (1280, 720),
            ui: true,
            controller: None,
            msaa: 4,
            scene: Default::default(),
            conditions: Default::default(),
            cctv_inset: true,
        }
    }
}

/// The picture and what it shows.
pub struct Shot {
    pub image: image::RgbaImage,
    pub camera: Camera,
    pub sample: Sample,
    pub world_from_vessel: Isometry3<f64>,
    /// The 3-D view's area, pixels (x, y, width, height): the whole image
    /// without the panels; with them, what they leave.
    pub viewport_px: [u32; 4],
    /// Device creation and rendering (not the simulation), s.
    pub render_s: f64,
    pub adapter: String,
}

/// Runs `scenario` to `opts.time_s` and renders it.
pub fn screenshot(scenario: &Scenario, opts: &ShotOptions) -> Result<Shot, ScreenshotError> {
    check_size(opts)?;
    if !(opts.time_s.is_finite() && opts.time_s >= 0.0 && opts.time_s <= scenario.duration_s) {
        return Err(ScreenshotError::Option {
            option: "--time",
            value: opts.time_s.to_string(),
            reason: format!("must be within the scenario's 0 to {} s", scenario.duration_s),
        });
    }
    let session_opts = SessionOptions {
        dt_s: None,
        controller: opts.controller.clone(),
    };
    let mut session = Session::load(scenario.clone(), &opts.scene, &session_opts)?;
    let dt = session.dt_s();
    let mut history = History::default();
    history.push(session.sample());
    let every = decimation(dt, 1.0 / PLOT_SAMPLE_PERIOD_S);
    let mut plot = Each(|s: &Session| {
        if s.steps().is_multiple_of(every) {
            history.push(s.sample());
        }
        Flow::Continue
    });
    session.run(session.step_at(opts.time_s), &mut [&mut plot])?;
    let sample = session.sample();
    let scene = session.scene();
    if !opts.ui {
        return render_view(&scene.model, scene.vessel.as_ref(), &sample, opts);
    }
    let start = Instant::now();
    let view = SceneView::new(&scene.model)?;
    let mut off = Offscreen::new(&view.geometry, &view.sea, opts.size, opts.msaa)?;
    let mut frame = view.frame(&scene.model, scene.vessel.as_ref(), &sample, &opts.conditions, |rig| {
        opts.camera.camera(rig)
    });
    let mut status = Status::from_session(&session, VesselChoice::Scenario);
    status.paused = true;
    let mut state = UiState::new(&scenario.name);
    state.camera = Some(opts.camera);
    state.conditions = opts.conditions;
    state.show_cctv = opts.cctv_inset;
    state.view_camera = Some(frame.camera);
    state.inset_texture = Some(off.renderer.inset_texture());
    let painted = headless::paint(opts.size, 1.0, &mut state, &status, &history);
    frame.viewport = Some(painted.viewport);
    frame.set_inset(crate::gui::ui::view::inset_size_px(&state, 1.0));
    let viewport_px = painted.viewport;
    let image = off.render(
        &frame.input(),
        Some(crate::gui::render::UiPaint {
            primitives: &painted.primitives,
            textures: painted.textures,
            pixels_per_point: painted.pixels_per_point,
            backdrop: painted.backdrop,
        }),
    )?;
    Ok(Shot {
        image,
        camera: frame.camera,
        sample,
        world_from_vessel: frame.world_from_vessel,
        viewport_px,
        render_s: start.elapsed().as_secs_f64(),
        adapter: off.adapter_name.clone(),
    })
}

/// The 3-D view of `sample` on the sea of `motion`, no panels: what a local
/// screenshot without its panels and a remote one both draw.
fn render_view(
    model: &crate::model::Model,
    motion: &dyn crate::plant::vessel::VesselMotion,
    sample: &Sample,
    opts: &ShotOptions,
) -> Result<Shot, ScreenshotError> {
    check_size(opts)?;
    let start = Instant::now();
    let view = SceneView::new(model)?;
    let mut off = Offscreen::new(&view.geometry, &view.sea, opts.size, opts.msaa)?;
    let frame = view.frame(model, motion, sample, &opts.conditions, |rig| opts.camera.camera(rig));
    let image = off.render(&frame.input(), None)?;
    Ok(Shot {
        image,
        camera: frame.camera,
        sample: *sample,
        world_from_vessel: frame.world_from_vessel,
        viewport_px: [0, 0, opts.size.0, opts.size.1],
        render_s: start.elapsed().as_secs_f64(),
        adapter: off.adapter_name.clone(),
    })
}

/// A still of another process's session at the instant of `sample` (a
/// remote view frame), on the sea `vessel` makes, with the local model files
/// of `opts.scene`: the 3-D view, as a viewer's seat sees it.
pub fn screenshot_of(
    sample: &Sample,
    vessel: &crate::plant::vessel::VesselConfig,
    opts: &ShotOptions,
) -> Result<Shot, ScreenshotError> {
    let scene = opts
        .scene
        .load(vessel)
        .map_err(|e| ScreenshotError::Session(SessionError::from(e)))?;
    render_view(&scene.model, scene.vessel.as_ref(), sample, opts)
}

/// The sides an offscreen image may have, pixels (a screenshot's, a
/// window's, each run's picture in a video).
pub const SIDE_PX: std::ops::RangeInclusive<u32> = 16..=8192;

fn check_size(opts: &ShotOptions) -> Result<(), ScreenshotError> {
    let (w, h) = opts.size;
    if !SIDE_PX.contains(&w) || !SIDE_PX.contains(&h) {
        return Err(ScreenshotError::Option {
            option: "--size",
            value: format!("{w}x{h}"),
            reason: "each side must be 16 to 8192 pixels".into(),
        });
    }
    Ok(())
}
